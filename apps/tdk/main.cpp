// tdk: the command line. Thin: builds CLI11 subcommands from the capability registry, turns flags
// into an Invocation, runs the verb, prints the summary (or JSON) and maps errors to exit codes:
// 0 ok, 1 runtime or I/O error, 2 usage or input error, 3 finished but not converged / design
// fails its requirements, 130 interrupted.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "tdk/app/capability.hpp"
#include "tdk/core/error.hpp"
#include "tdk/version.hpp"

namespace {

std::atomic<bool> g_cancel{false};
std::atomic<bool> g_bar_open{false};  // a progress bar line is on stderr without its newline

// First Ctrl-C: ask the run to stop at its next check (results so far are complete files, as every
// write is atomic). Second: stop now (only async-signal-safe calls here).
extern "C" void on_sigint(int) {
  if (g_cancel.exchange(true)) ::_exit(130);
  static const char msg[] = "\ntdk: interrupting at the next step (Ctrl-C again to stop at once)\n";
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
}

struct Globals {
  std::string out;
  bool json = false;
  std::uint64_t seed = 1;
  int threads = 1;
  bool quiet = false;
  int verbose = 0;
  std::string progress = "auto";
  bool png = false;
  bool bom = false;
  std::vector<std::string> sets;
};

// Progress on stderr: a bar on a terminal, JSON lines on request, nothing otherwise.
tdk::ProgressFn make_progress(const std::string& mode, bool quiet) {
  if (quiet || mode == "none") return {};
  if (mode == "json")
    return [](double f, std::string_view msg) {
      // The message through a JSON encoder: quotes, backslashes and control characters escaped.
      const std::string m = nlohmann::json(std::string(msg)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      std::fprintf(stderr, "{\"progress\": %.4f, \"message\": %s}\n", std::clamp(f, 0.0, 1.0), m.c_str());
    };
  if (!::isatty(STDERR_FILENO)) return {};
  auto start = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  auto last = std::make_shared<double>(-1.0);
  return [start, last](double f, std::string_view msg) {
    if (f - *last < 0.002 && f < 1.0) return;
    *last = f;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - *start).count();
    const double eta = f > 1e-6 ? el * (1 - f) / f : 0.0;
    const int w = 30, n = static_cast<int>(f * w);
    std::string bar(static_cast<std::size_t>(n), '#');
    bar.resize(w, '.');
    std::fprintf(stderr, "\r[%s] %5.1f%% ETA %6.1fs %-40.40s", bar.c_str(), 100 * f, eta, std::string(msg).c_str());
    g_bar_open = true;
    if (f >= 1.0) std::fprintf(stderr, "\n"), g_bar_open = false;
    std::fflush(stderr);
  };
}

void add_globals(CLI::App& app, Globals& g) {
  app.add_option("-o,--out", g.out, "Output folder (default out/<study>)");
  app.add_flag("--json", g.json, "Print results as one JSON document on stdout");
  // A negative seed would wrap to 2^64 - 1 silently: refused.
  app.add_option("--seed", g.seed, "Seed of every random stream (default 1)")->check(CLI::NonNegativeNumber);
  app.add_option("-j,--threads", g.threads, "Worker threads (results identical at any count)")->check(CLI::Range(1, 1024));
  app.add_flag("-q,--quiet", g.quiet, "No logs or progress on stderr");
  app.add_flag("-v,--verbose", g.verbose, "More logs on stderr");
  app.add_option("--progress", g.progress, "Progress on stderr: auto (bar on a terminal), json, none")
      ->check(CLI::IsMember({"auto", "json", "none"}));
  app.add_flag("--png", g.png, "Also write a PNG beside every SVG (needs rsvg-convert)");
  app.add_flag("--bom", g.bom, "Write CSV with a UTF-8 byte-order mark (Excel and Chinese headers)");
  app.add_option("--set", g.sets, "Override any study key: --set section.key=value (repeatable)");
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);

  CLI::App app{fmt::format("tdk {} — Transplanter Design Kit: design, simulate and test seedling transplanting "
                           "machines.\nUsage: tdk <noun> <verb> [STUDY.toml] [flags]",
                           tdk::kVersion)};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(tdk::kVersion) + " (" + tdk::kGitRevision + ")");
  Globals g;

  // What the chosen verb needs, filled by CLI11 callbacks.
  struct Chosen {
    std::string cap, verb;
    std::string study;
    std::map<std::string, std::string> values;  // flag name -> value
    const tdk::app::Verb* spec = nullptr;
  } chosen;
  std::vector<std::unique_ptr<std::string>> storage;
  std::vector<std::unique_ptr<bool>> switches;

  for (const auto& cap : tdk::app::registry()) {
    CLI::App* noun = app.add_subcommand(cap.name, cap.help);
    noun->require_subcommand(1);
    for (const auto& verb : cap.verbs) {
      CLI::App* v = noun->add_subcommand(verb.name, verb.help);
      add_globals(*v, g);
      if (verb.takes_study) v->add_option("study", chosen.study, "Study file (TOML)");
      for (const auto& f : verb.flags) {
        if (f.is_switch) {
          switches.push_back(std::make_unique<bool>(false));
          bool* b = switches.back().get();
          v->add_flag("--" + f.name, *b, f.help)->each([&chosen, name = f.name](const std::string&) {
            chosen.values[name] = "true";
          });
        } else {
          storage.push_back(std::make_unique<std::string>());
          v->add_option("--" + f.name, *storage.back(), f.help)
              ->type_name(f.value_name)
              ->each([&chosen, name = f.name](const std::string& s) { chosen.values[name] = s; });
        }
      }
      v->callback([&chosen, c = &cap, vb = &verb] {
        chosen.cap = c->name;
        chosen.verb = vb->name;
        chosen.spec = vb;
      });
    }
  }
  CLI::App* demo = app.add_subcommand("demo", "Run every built-in study of the three papers and write one HTML report");
  add_globals(*demo, g);
  bool demo_quick = false;
  demo->add_flag("--quick", demo_quick,
                 "Smoke run: every study with cut search budgets and run lengths (same code paths; not the "
                 "studies' results)");
  bool run_demo = false;
  demo->callback([&] { run_demo = true; });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  tdk::app::Invocation inv;
  inv.json = g.json;
  inv.png = g.png;
  inv.bom = g.bom;
  inv.verbosity = g.quiet ? -1 : g.verbose;
  inv.run.seed = g.seed;
  inv.run.threads = g.threads;
  inv.run.cancel = &g_cancel;
  inv.run.progress = make_progress(g.progress, g.quiet);

  // Ends an unfinished progress bar line so that what follows starts on its own line.
  auto close_bar = [] {
    if (g_bar_open.exchange(false)) std::fprintf(stderr, "\n");
  };
  try {
    tdk::app::VerbResult r;
    if (run_demo) {
      inv.out_dir = g.out.empty() ? std::filesystem::path("out/demo") : std::filesystem::path(g.out);
      inv.quick = demo_quick;
      r = tdk::app::run_demo(inv);
    } else {
      if (!chosen.study.empty()) inv.study = chosen.study;
      for (const auto& f : chosen.spec->flags) {
        auto it = chosen.values.find(f.name);
        if (it == chosen.values.end()) continue;
        if (f.study_key) inv.overrides.emplace_back(f.key.empty() ? f.name : f.key, it->second);
        else inv.options[f.name] = it->second;
      }
      for (const auto& s : g.sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0) {
          std::fprintf(stderr, "tdk: --set needs key=value, got '%s'\n", s.c_str());
          return 2;
        }
        inv.overrides.emplace_back(s.substr(0, eq), s.substr(eq + 1));
      }
      const std::string stem = inv.study ? inv.study->stem().string() : chosen.cap + "_" + chosen.verb;
      inv.out_dir = g.out.empty() ? std::filesystem::path("out") / stem : std::filesystem::path(g.out);
      r = tdk::app::run_verb(chosen.cap, chosen.verb, inv);
    }
    close_bar();
    if (inv.json) std::cout << r.json.dump(2) << "\n";
    else std::cout << r.text << (r.text.empty() || r.text.back() == '\n' ? "" : "\n");
    if (!inv.json && !r.files.empty() && inv.verbosity >= 0)
      std::fprintf(stderr, "tdk: %zu files in %s\n", r.files.size(), inv.out_dir.string().c_str());
    return r.exit_code;
  } catch (const tdk::InputError& e) {
    close_bar();
    std::fprintf(stderr, "tdk: input error:\n");
    for (const auto& p : e.problems()) std::fprintf(stderr, "  %s\n", p.str().c_str());
    return 2;
  } catch (const tdk::Cancelled&) {
    close_bar();
    std::fprintf(stderr, "tdk: interrupted\n");
    return 130;
  } catch (const std::exception& e) {
    close_bar();
    std::fprintf(stderr, "tdk: error: %s\n", e.what());
    return 1;
  }
}
