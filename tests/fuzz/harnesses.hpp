#pragma once
// The fuzzing harnesses: one function per reader of user input, each taking arbitrary bytes. An
// input error (tdk::InputError) or a refused file (tdk::RuntimeError) is the expected answer to
// bad bytes; anything else that escapes (another exception, a crash, a sanitizer report, a hang)
// is a finding. The same functions serve the libFuzzer programs (fuzz_main.cpp, built with
// -DTDK_FUZZ=ON) and the corpus regression test (corpus_test.cpp, in every build), so every input
// kept under corpus/<harness>/ is replayed by CI.
//
// Header-only on purpose: the test folder's glob builds *_test.cpp files, and each libFuzzer
// program is this header plus a one-line entry point.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "tdk/core/error.hpp"
#include "tdk/dem/bench_case.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/stl.hpp"
#include "tdk/doe/study.hpp"
#include "tdk/io/csv.hpp"
#include "tdk/io/study.hpp"

namespace tdk::fuzz {

inline std::string_view bytes(const std::uint8_t* d, std::size_t n) { return {reinterpret_cast<const char*>(d), n}; }

// A scratch file for readers that take a path (one per process; rewritten every input).
inline std::filesystem::path scratch(const std::string& ext, std::string_view content) {
  static const std::filesystem::path dir =
      std::filesystem::exists("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
  const std::filesystem::path p = dir / ("tdk_fuzz_" + std::to_string(::getpid()) + ext);
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(content.data(), static_cast<std::streamsize>(content.size()));
  return p;
}

// Runs one input; the expected errors are swallowed, anything else propagates (a finding).
template <class F>
int expect_input_errors(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    static_cast<void>(e.what());
  } catch (const RuntimeError& e) {
    static_cast<void>(e.what());
  }
  return 0;
}

// Reads every key of a section with the reader its type calls for, as the capability parsers do.
inline void read_all(io::Section s, int depth) {
  for (const std::string& k : s.keys()) {
    // Each reader in turn: a wrong type is a recorded problem, never an exception.
    s.number(k, 0.0);
    s.integer(k, 0);
    s.boolean(k, false);
    s.string(k, "");
    s.numbers(k, std::vector<double>{});
    s.strings(k, std::vector<std::string>{});
    s.choice(k, {"a", "b"}, "a");
    if (depth < io::Study::kMaxDepth + 2) {
      read_all(s.section(k), depth + 1);
      // sections() accepts a single table as an array of one: that table was read just above, and
      // reading it again at every level would visit 2^depth tables (the set harness ran out of memory).
      for (io::Section e : s.sections(k))
        if (e.path() != s.key_path(k)) read_all(e, depth + 1);
    }
  }
}

/// The study reader: TOML text into io::Study, every key read, finish().
inline int study(const std::uint8_t* d, std::size_t n) {
  return expect_input_errors([&] {
    io::Study st = io::Study::parse(bytes(d, n), "fuzz.toml");
    read_all(st.root(), 0);
    st.finish();
  });
}

/// The `--set KEY=VALUE` parser: each input line is one override, applied to a study with tables,
/// arrays and arrays of tables.
inline int set(const std::uint8_t* d, std::size_t n) {
  static constexpr std::string_view kBase =
      "title = \"base\"\nx = [1.0, 2.0, 3.0]\n[a]\nb_mm = 2.5\nc = { d = 1, e = [1, 2] }\n"
      "[[s]]\nname = \"one\"\nv = 1\n[[s]]\nname = \"two\"\nv = 2\n";
  io::Overrides o;
  const std::string_view in = bytes(d, n);
  std::size_t start = 0;
  while (start <= in.size() && o.size() < 64) {
    const std::size_t end = std::min(in.find('\n', start), in.size());
    const std::string_view line = in.substr(start, end - start);
    const std::size_t eq = line.find('=');
    if (eq != std::string_view::npos && eq > 0)
      o.emplace_back(std::string(line.substr(0, eq)), std::string(line.substr(eq + 1)));
    start = end + 1;
  }
  return expect_input_errors([&] {
    io::Study st = io::Study::parse(kBase, "base.toml", o);
    read_all(st.root(), 0);
    st.finish();
  });
}

/// The CSV reader: every column as numbers (what the planetary --poses reader and the DEM motion
/// and bond tables do with it), and the streaming reader row by row.
inline int csv(const std::uint8_t* d, std::size_t n) {
  const std::string text(bytes(d, n));
  expect_input_errors([&] {
    const io::CsvData c = io::parse_csv(text, "fuzz.csv");
    for (const auto& h : c.header) {
      expect_input_errors([&] { c.numbers(h); });
      expect_input_errors([&] { c.numbers(h, true); });
    }
  });
  return expect_input_errors([&] {
    io::CsvReader r(text, "fuzz.csv");
    while (r.next())
      for (std::size_t c = 0; c < r.cells().size(); ++c) expect_input_errors([&] { r.number(c, true); });
  });
}

/// The DEM particle CSV reader (x_m, y_m, z_m, radius_m).
inline int particles(const std::uint8_t* d, std::size_t n) {
  const auto f = scratch(".csv", bytes(d, n));
  return expect_input_errors([&] { dem::read_particle_csv(f); });
}

/// The `doe analyze` data reader and the regression on what it read (three coded factors A, B, C
/// and a response Y; the quadratic model and the model comparison).
inline int doe_data(const std::uint8_t* d, std::size_t n) {
  const auto f = scratch(".csv", bytes(d, n));
  return expect_input_errors([&] {
    io::Study st = io::Study::parse(
        "data = \"" + f.string() + "\"\nfactors = [\"A\", \"B\", \"C\"]\nresponses = [\"Y\"]\ncoded = true\n",
        "fuzz.toml");
    const doe::AnalyzeSpec s = doe::parse_analyze(st.root(), st, {});
    st.finish();
    const doe::Data data = doe::read_data(s);
    doe::RegressionSpec rs;
    rs.factors = s.names;
    try {
      doe::analyze_regression(data.x, data.y[0], rs, "Y");
      doe::fit_summary(data.x, data.y[0], s.names);
    } catch (const doe::ModelError&) {
    }
  });
}

/// The STL reader (binary and ASCII), as a mesh wall or fill region reads it.
inline int stl(const std::uint8_t* d, std::size_t n) {
  return expect_input_errors([&] { dem::parse_stl(bytes(d, n), "fuzz.stl", 1e-3); });
}

/// The DEM checkpoint decoder, against a model of two materials, six plane walls and no meshes.
/// The input is a checkpoint without its checksum: the harness takes the study tag from bytes 8..15
/// (after the magic) and appends the FNV-1a checksum, so that inputs get past both checks to the
/// arrays and indices behind them (which is where a damaged file could do harm).
inline int checkpoint(const std::uint8_t* d, std::size_t n) {
  static const dem::Model model = [] {
    dem::Model m;
    m.materials = {dem::Material{"a", 1500.0, 5e6, 0.3}, dem::Material{"b", 7800.0, 2e11, 0.3}};
    for (int w = 0; w < 6; ++w) m.walls.push_back({"w" + std::to_string(w), {0, 0, 0}, {0, 0, 1}, 0, {}});
    return m;
  }();
  std::uint64_t tag = 0;
  if (n >= 16) std::memcpy(&tag, d + 8, sizeof tag);
  std::string bytes_with_sum(bytes(d, n));
  const std::uint64_t sum = io::fnv1a64(bytes_with_sum);
  bytes_with_sum.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return expect_input_errors([&] { dem::decode_checkpoint(bytes_with_sum, tag, model, "fuzz.ckpt"); });
}

struct Harness {
  const char* name;
  int (*run)(const std::uint8_t*, std::size_t);
};

inline constexpr Harness kHarnesses[] = {
    {"study", study},           {"set", set},           {"csv", csv},
    {"particles", particles},   {"doe_data", doe_data}, {"stl", stl},
    {"checkpoint", checkpoint},
};

/// The harness called `name`, or null.
inline const Harness* find(std::string_view name) {
  for (const Harness& h : kHarnesses)
    if (name == h.name) return &h;
  return nullptr;
}

}  // namespace tdk::fuzz
