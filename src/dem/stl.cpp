// STL reader and writer (see stl.hpp).
#include "tdk/dem/stl.hpp"

#include <fmt/format.h>

#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "tdk/core/error.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::dem {

namespace {

[[noreturn]] void fail(const std::string& name, int line, std::string message, std::string hint = {}) {
  Problem p;
  p.file = name;
  p.line = line;
  p.message = std::move(message);
  p.hint = hint.empty() ? "export the mesh again as STL (ASCII or binary)" : std::move(hint);
  throw InputError(p);
}

float read_f32(const char* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return std::bit_cast<float>(u);
}
std::uint32_t read_u32(const char* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return u;
}
void put_u32(std::string& s, std::uint32_t u) {
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  char b[4];
  std::memcpy(b, &u, 4);
  s.append(b, 4);
}
void put_f32(std::string& s, double v) { put_u32(s, std::bit_cast<std::uint32_t>(static_cast<float>(v))); }

void finish_mesh(TriangleMesh& m, const std::string& name) {
  if (m.triangles.empty()) fail(name, 0, "the STL holds no facets");
  weld_vertices(m, 0.0);
  if (m.triangles.empty()) fail(name, 0, "every facet of the STL is degenerate (repeated vertices)");
}

TriangleMesh parse_binary(std::string_view b, const std::string& name, double scale) {
  TriangleMesh m;
  m.name = name;
  const std::uint32_t n = read_u32(b.data() + 80);
  m.vertices.reserve(3u * n);
  m.triangles.reserve(n);
  for (std::uint32_t f = 0; f < n; ++f) {
    const char* rec = b.data() + 84 + 50u * f;  // normal (3 f32), 3 vertices (9 f32), attribute (u16)
    for (int v = 0; v < 3; ++v) {
      Eigen::Vector3d x;
      for (int d = 0; d < 3; ++d) {
        const float c = read_f32(rec + 12 + 12 * v + 4 * d);
        if (!std::isfinite(c))
          fail(name, 0,
               fmt::format("facet {} (of {}) has a non-finite coordinate (vertex {}, component {})", f + 1, n, v + 1,
                           "xyz"[d]));
        x[d] = static_cast<double>(c) * scale;
      }
      m.vertices.push_back(x);
    }
    const int base = static_cast<int>(3 * f);
    m.triangles.push_back({base, base + 1, base + 2});
  }
  finish_mesh(m, name);
  return m;
}

// A tokenizer over ASCII STL that tracks line numbers for messages.
struct Tokens {
  std::string_view s;
  std::size_t pos = 0;
  int line = 1;
  std::string_view next() {
    while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) {
      if (s[pos] == '\n') ++line;
      ++pos;
    }
    const std::size_t b = pos;
    while (pos < s.size() && !std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
    return s.substr(b, pos - b);
  }
  void rest_of_line() {
    while (pos < s.size() && s[pos] != '\n') ++pos;
  }
};

TriangleMesh parse_ascii(std::string_view text, const std::string& name, double scale) {
  TriangleMesh m;
  m.name = name;
  Tokens tk{text};
  tk.next();          // "solid"
  tk.rest_of_line();  // solid name
  auto expect = [&](std::string_view want) {
    const std::string_view got = tk.next();
    if (got != want)
      fail(name, tk.line,
           got.empty() ? fmt::format("the file ends where '{}' was expected", want)
                       : fmt::format("expected '{}', found '{}'", want, got));
  };
  auto number = [&](const char* what) {
    const std::string_view t = tk.next();
    double v = 0.0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty()) fail(name, tk.line, fmt::format("the file ends inside a facet ({} expected)", what));
    if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v))
      fail(name, tk.line, fmt::format("'{}' is not a finite number ({} expected)", t, what));
    return v;
  };
  for (;;) {
    const std::string_view w = tk.next();
    if (w == "endsolid") break;
    if (w.empty()) fail(name, tk.line, "the file ends without 'endsolid'");
    if (w != "facet") fail(name, tk.line, fmt::format("expected 'facet' or 'endsolid', found '{}'", w));
    expect("normal");
    for (int d = 0; d < 3; ++d) number("a normal component");
    expect("outer");
    expect("loop");
    const int base = static_cast<int>(m.vertices.size());
    for (int v = 0; v < 3; ++v) {
      const std::string_view vw = tk.next();
      if (vw != "vertex")
        fail(name, tk.line,
             vw == "endloop" ? fmt::format("facet {} has {} vertices, 3 are needed", m.triangles.size() + 1, v)
                             : fmt::format("expected 'vertex', found '{}'", vw));
      Eigen::Vector3d x;
      for (int d = 0; d < 3; ++d) x[d] = number("a vertex coordinate") * scale;
      m.vertices.push_back(x);
    }
    const std::string_view e = tk.next();
    if (e != "endloop")
      fail(name, tk.line,
           e == "vertex"
               ? fmt::format("facet {} has more than 3 vertices (only triangles are STL)", m.triangles.size() + 1)
               : fmt::format("expected 'endloop', found '{}'", e));
    expect("endfacet");
    m.triangles.push_back({base, base + 1, base + 2});
  }
  finish_mesh(m, name);
  return m;
}

}  // namespace

TriangleMesh parse_stl(std::string_view bytes, const std::string& name, double scale) {
  // Binary when the size matches the facet count in the header (some binary files also begin with
  // "solid", so the size test comes first).
  if (bytes.size() >= 84) {
    const std::uint64_t n = read_u32(bytes.data() + 80);
    if (bytes.size() == 84 + 50 * n) return parse_binary(bytes, name, scale);
  }
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  if (bytes.substr(i, 5) == "solid") {
    // Binary files starting with "solid" whose size is off are truncated binaries: say so.
    if (bytes.find('\0') != std::string_view::npos && bytes.size() >= 84)
      fail(name, 0,
           fmt::format("binary STL of {} bytes, but its header announces {} facets ({} bytes)", bytes.size(),
                       read_u32(bytes.data() + 80), 84 + 50ull * read_u32(bytes.data() + 80)),
           "the file is truncated or damaged; export it again");
    return parse_ascii(bytes, name, scale);
  }
  if (bytes.size() < 84)
    fail(name, 0,
         fmt::format("{} bytes is too short for a binary STL (84-byte header) and it does not start with 'solid'",
                     bytes.size()));
  fail(name, 0,
       fmt::format("binary STL of {} bytes, but its header announces {} facets ({} bytes)", bytes.size(),
                   read_u32(bytes.data() + 80), 84 + 50ull * read_u32(bytes.data() + 80)),
       "the file is truncated or damaged; export it again");
}

TriangleMesh read_stl(const std::filesystem::path& path, double scale) {
  return parse_stl(io::read_file(path), path.string(), scale);
}

std::string stl_ascii(const TriangleMesh& mesh, double scale) {
  const MeshTopology topo = build_topology(mesh);
  std::string s = fmt::format("solid {}\n", mesh.name.empty() ? "tdk" : mesh.name);
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& n = topo.normals[k];
    s += fmt::format("  facet normal {} {} {}\n    outer loop\n", n.x(), n.y(), n.z());
    for (int v : mesh.triangles[k]) {
      const Eigen::Vector3d x = mesh.vertices[v] / scale;
      s += fmt::format("      vertex {} {} {}\n", x.x(), x.y(), x.z());
    }
    s += "    endloop\n  endfacet\n";
  }
  s += fmt::format("endsolid {}\n", mesh.name.empty() ? "tdk" : mesh.name);
  return s;
}

std::string stl_binary(const TriangleMesh& mesh, double scale) {
  const MeshTopology topo = build_topology(mesh);
  std::string s = "binary STL written by tdk";  // must not begin with "solid"
  s.resize(80, ' ');
  put_u32(s, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    for (int d = 0; d < 3; ++d) put_f32(s, topo.normals[k][d]);
    for (int v : mesh.triangles[k])
      for (int d = 0; d < 3; ++d) put_f32(s, mesh.vertices[v][d] / scale);
    s.append(2, '\0');
  }
  return s;
}

void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh, bool ascii, double scale) {
  io::write_file_atomic(path, ascii ? stl_ascii(mesh, scale) : stl_binary(mesh, scale));
}

}  // namespace tdk::dem
