// Checkpoints: every array of the State, raw, so that a restored run continues bit-identically
// (the neighbour list, its history and the force buffers are part of the state: rebuilding them
// would change the order of additions).
// Format version 03 (the last two bytes of the magic): the magic, the study tag, the payload (the
// fields below; 02 added the triangle-mesh contact history and loads, mesh_fields), then a checksum:
// FNV-1a 64 of every byte before it. A file of another version is refused with a message saying so;
// a file whose checksum does not match is refused as corrupt; and every index and count inside is
// checked against the model before the state is used (check_loaded), so a file crafted with a valid
// checksum cannot make the engine read out of bounds either.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/io/study.hpp"

namespace tdk::dem {
namespace {

constexpr char kMagic[8] = {'T', 'D', 'K', 'D', 'E', 'M', '0', '3'};
constexpr std::size_t kVersionAt = 6;  // magic = "TDKDEM" + two version digits

struct Writer {
  std::string out;
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Reader {
  std::string_view in;
  std::size_t at = 0;
  std::string file;
  void need(std::size_t n) {
    if (n > in.size() - at) throw RuntimeError(fmt::format("checkpoint {}: corrupt: truncated at byte {}", file, at));
  }
  template <class T>
  void pod(T& v) {
    need(sizeof v);
    std::memcpy(&v, in.data() + at, sizeof v);
    at += sizeof v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (in.size() - at) / sizeof(T)) throw RuntimeError(fmt::format("checkpoint {}: corrupt: array size", file));
    v.resize(n);
    need(n * sizeof(T));
    if (n) std::memcpy(v.data(), in.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};

template <class IO, class S>
void fields(IO& io, S& s) {
  io.vec(s.x);
  io.vec(s.v);
  io.vec(s.w);
  io.vec(s.r);
  io.vec(s.m);
  io.vec(s.inv_m);
  io.vec(s.inv_i);
  io.vec(s.type);
  io.vec(s.id);
  io.vec(s.f);
  io.vec(s.t);
  io.vec(s.wall_shear);
  io.vec(s.wall_aux);
  io.vec(s.wall_force);
  io.vec(s.wall_torque);
  auto& nl = s.nl;
  io.vec(nl.row);
  io.vec(nl.j);
  io.vec(nl.w);
  io.vec(nl.shear);
  io.vec(nl.aux);
  io.vec(nl.ovf_begin);
  io.vec(nl.ovf_row);
  io.vec(nl.ovf_slot);
  io.vec(nl.wall_mask);
  io.vec(nl.x_build);
  io.vec(nl.wall_disp_build);
  io.pod(nl.builds);
  io.pod(s.step);
  io.pod(s.r_max);
  io.vec(s.bonds.list);
  io.pod(s.bonds.broken);
}

// Added in format 02: the last build's step and particle bounds (the reach of turning plane walls,
// plane_wall.cpp), then the mesh-wall contacts (MeshWallState): histories sorted by key, so the file
// does not depend on the hash map's iteration order, each mesh's load and the contact count.
template <class IO, class NL>
void build_fields(IO& io, NL& nl) {
  io.pod(nl.build_step);
  io.pod(nl.build_lo);
  io.pod(nl.build_hi);
}
void mesh_fields(Writer& io, const MeshWallState& m) {
  std::vector<std::uint64_t> keys;
  keys.reserve(m.history.size());
  for (const auto& [k, h] : m.history) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  io.pod(static_cast<std::uint64_t>(keys.size()));
  for (const std::uint64_t k : keys) {
    io.pod(k);
    io.vec(m.history.at(k));
  }
  io.vec(m.force);
  io.vec(m.torque);
  io.pod(m.contacts);
}
void mesh_fields(Reader& io, MeshWallState& m) {
  std::uint64_t count = 0;
  io.pod(count);
  if (count > io.in.size()) throw RuntimeError(fmt::format("checkpoint {}: corrupt: mesh history size", io.file));
  m.history.clear();
  m.history.reserve(count);
  for (std::uint64_t e = 0; e < count; ++e) {
    std::uint64_t k = 0;
    io.pod(k);
    std::vector<MeshContactHistory> h;
    io.vec(h);
    if (!m.history.emplace(k, std::move(h)).second)
      throw RuntimeError(fmt::format("checkpoint {}: corrupt: mesh contact history key repeated", io.file));
  }
  io.vec(m.force);
  io.vec(m.torque);
  io.pod(m.contacts);
}

constexpr std::size_t kChecksumBytes = sizeof(std::uint64_t);

[[noreturn]] void corrupt(const std::string& name, const std::string& what) {
  throw RuntimeError(fmt::format("checkpoint {}: corrupt: {}", name, what));
}

// Offsets into CSR arrays: starts at 0, never decreases, ends at `total`.
void check_offsets(const std::string& name, const char* what, const std::vector<std::uint32_t>& row,
                   std::size_t total) {
  if (row.empty() || row.front() != 0 || row.back() != total)
    corrupt(name, fmt::format("{} offsets do not span their list", what));
  for (std::size_t k = 1; k < row.size(); ++k)
    if (row[k] < row[k - 1]) corrupt(name, fmt::format("{} offsets decrease at {}", what, k));
}

// Every index and count of a loaded state, against the model it is to continue: what the engine
// indexes with must be in range, and the arrays it walks together must agree in length.
void check_loaded(const std::string& name, const State& s, const Model& model) {
  const std::size_t n = s.x.size(), nw = model.walls.size(), nm = model.materials.size();
  const auto size_is = [&](const char* what, std::size_t got, std::size_t want) {
    if (got != want) corrupt(name, fmt::format("{} has {} entries, expected {}", what, got, want));
  };
  if (n > std::numeric_limits<std::uint32_t>::max() / 2) corrupt(name, fmt::format("{} particles", n));
  for (const auto& [what, got] : {std::pair<const char*, std::size_t>{"v", s.v.size()},
                                  {"w", s.w.size()},
                                  {"r", s.r.size()},
                                  {"m", s.m.size()},
                                  {"inv_m", s.inv_m.size()},
                                  {"inv_i", s.inv_i.size()},
                                  {"type", s.type.size()},
                                  {"id", s.id.size()},
                                  {"nl.wall_mask", s.nl.wall_mask.size()},
                                  {"nl.x_build", s.nl.x_build.size()}})
    size_is(what, got, n);
  // Particles: finite positive radii and masses, materials of the model, ids a permutation.
  std::vector<char> seen(n, 0);
  const std::uint32_t wall_bits = nw >= 32 ? ~0u : (1u << nw) - 1u;  // the kernel indexes walls by these bits
  double r_max = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    if (!(s.r[p] > 0.0) || !std::isfinite(s.r[p]) || !(s.m[p] > 0.0) || !std::isfinite(s.m[p]) || !(s.inv_m[p] > 0.0) ||
        !(s.inv_i[p] > 0.0))
      corrupt(name, fmt::format("particle {} has a radius, mass or inertia that is not positive", p));
    if (s.type[p] >= nm) corrupt(name, fmt::format("particle {} has material {}, the study has {}", p, s.type[p], nm));
    if (s.id[p] >= n || seen[s.id[p]])
      corrupt(name, fmt::format("particle {} has id {}, repeated or out of range", p, s.id[p]));
    seen[s.id[p]] = 1;
    r_max = std::max(r_max, s.r[p]);
    // A checkpoint is taken only of a finite state (run.hpp stops at the first non-finite value).
    const Vec3 q[4] = {s.x[p], s.v[p], s.w[p], s.nl.x_build[p]};
    for (const Vec3& a : q)
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.z))
        corrupt(name, fmt::format("particle {} has a non-finite position or velocity", p));
    if (s.nl.wall_mask[p] & ~wall_bits)
      corrupt(name, fmt::format("particle {} names a plane wall beyond the study's {}", p, nw));
  }
  if (s.r_max != r_max) corrupt(name, "the largest radius does not match the particles");
  // Force buffers: the particles' slots, then the overflow slots.
  if (s.f.size() < n || s.t.size() != s.f.size()) corrupt(name, "force buffers shorter than the particle count");
  // Walls: per (particle, wall) history, per wall loads.
  size_is("wall_shear", s.wall_shear.size(), n * nw);
  if (!s.wall_aux.empty()) size_is("wall_aux", s.wall_aux.size(), n * nw);
  if (!s.wall_force.empty() || !s.wall_torque.empty()) {
    size_is("wall_force", s.wall_force.size(), nw);
    size_is("wall_torque", s.wall_torque.size(), nw);
  }
  if (!s.nl.wall_disp_build.empty()) size_is("nl.wall_disp_build", s.nl.wall_disp_build.size(), nw);
  // Neighbour list: rows over j/w/shear(/aux), partners and slots in range.
  const NeighborList& nl = s.nl;
  const std::size_t e = nl.j.size();
  size_is("nl.row", nl.row.size(), n + 1);
  check_offsets(name, "neighbour-list", nl.row, e);
  size_is("nl.w", nl.w.size(), e);
  size_is("nl.shear", nl.shear.size(), e);
  if (!nl.aux.empty()) size_is("nl.aux", nl.aux.size(), e);
  for (std::size_t k = 0; k < e; ++k)
    if (nl.j[k] >= n || nl.w[k] >= s.f.size()) corrupt(name, fmt::format("neighbour-list entry {} out of range", k));
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  size_is("nl.ovf_begin", nl.ovf_begin.size(), nblocks + 1);
  for (std::size_t b = 0; b <= nblocks; ++b)
    if (nl.ovf_begin[b] < n || nl.ovf_begin[b] > s.f.size() || (b > 0 && nl.ovf_begin[b] < nl.ovf_begin[b - 1]))
      corrupt(name, fmt::format("overflow area of block {} out of range", b));
  size_is("nl.ovf_row", nl.ovf_row.size(), n + 1);
  check_offsets(name, "overflow", nl.ovf_row, nl.ovf_slot.size());
  for (const std::uint32_t q : nl.ovf_slot)
    if (q < n || q >= s.f.size()) corrupt(name, fmt::format("overflow slot {} out of range", q));
  constexpr long kMaxCount = 1L << 62;  // the most steps a study may have (spec.cpp)
  if (s.step < 0 || s.step > kMaxCount || nl.builds < 0 || nl.builds > kMaxCount || nl.build_step < 0 ||
      nl.build_step > s.step)
    corrupt(name, fmt::format("step {} (last build {})", s.step, nl.build_step));
  // Bonds name particles by id; the broken flag is a bool byte.
  long broken = 0;
  for (std::size_t b = 0; b < s.bonds.list.size(); ++b) {
    const Bond& bd = s.bonds.list[b];
    unsigned char flag = 0;
    std::memcpy(&flag, reinterpret_cast<const char*>(&bd) + offsetof(Bond, broken), 1);
    if (bd.i >= n || bd.j >= n || bd.i == bd.j || flag > 1 || bd.broke_by > 2)
      corrupt(name, fmt::format("bond {} names particles or a state out of range", b));
    broken += flag;
  }
  if (broken != s.bonds.broken) corrupt(name, "the broken-bond count does not match the bonds");
  for (const auto& h : model.bonded.holds)
    if (h.id >= n) corrupt(name, fmt::format("held particle id {} beyond the {} particles", h.id, n));
  // Mesh walls: histories keyed by particle id and mesh, one load per mesh.
  const std::size_t nmesh = model.meshes.size();
  for (const auto& [key, hs] : s.mesh_walls.history)
    if ((key & 0xffff) >= nmesh || (key >> 16) >= n)
      corrupt(name, fmt::format("mesh contact key {:x} out of range", key));
  if (!s.mesh_walls.force.empty() || !s.mesh_walls.torque.empty()) {
    size_is("mesh force", s.mesh_walls.force.size(), nmesh);
    size_is("mesh torque", s.mesh_walls.torque.size(), nmesh);
  }
}

}  // namespace

std::string encode_checkpoint(const State& s, std::uint64_t tag) {
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.pod(tag);
  fields(w, s);
  build_fields(w, s.nl);
  mesh_fields(w, s.mesh_walls);
  w.pod(io::fnv1a64(w.out));
  return std::move(w.out);
}

State decode_checkpoint(std::string_view data, std::uint64_t tag, const Model& model, const std::string& name) {
  // --- The envelope: magic, version, checksum, tag ---
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, kVersionAt) != 0)
    throw RuntimeError(fmt::format("checkpoint {}: not a tdk DEM checkpoint", name));
  if (std::memcmp(data.data() + kVersionAt, kMagic + kVersionAt, sizeof kMagic - kVersionAt) != 0)
    throw RuntimeError(
        fmt::format("checkpoint {}: format version {}, this tdk reads version {} (03 added a checksum); "
                    "rerun from the start",
                    name, std::string(data.data() + kVersionAt, 2), std::string(kMagic + kVersionAt, 2)));
  if (data.size() < sizeof kMagic + sizeof(std::uint64_t) + kChecksumBytes) corrupt(name, "truncated");
  const std::string_view body = data.substr(0, data.size() - kChecksumBytes);
  std::uint64_t sum = 0;
  std::memcpy(&sum, data.data() + body.size(), sizeof sum);
  if (sum != io::fnv1a64(body)) corrupt(name, "checksum mismatch (the file was damaged or cut short)");
  Reader r{body, sizeof kMagic, name};
  std::uint64_t t = 0;
  r.pod(t);
  if (t != tag)
    throw RuntimeError(
        fmt::format("checkpoint {}: written for a different study (tag {:016x}, expected {:016x})", name, t, tag));
  // --- The payload, then every index in it ---
  State s;
  fields(r, s);
  build_fields(r, s.nl);
  mesh_fields(r, s.mesh_walls);
  if (r.at != body.size()) corrupt(name, "trailing bytes");
  check_loaded(name, s, model);
  return s;
}

void save_checkpoint(const std::filesystem::path& file, const State& s, std::uint64_t tag) {
  io::write_file_atomic(file, encode_checkpoint(s, tag));
}

State load_checkpoint(const std::filesystem::path& file, std::uint64_t tag, const Model& model) {
  std::string data;
  try {
    data = io::read_file(file);
  } catch (const std::exception&) {
    throw RuntimeError(fmt::format("checkpoint {}: cannot be read", file.string()));
  }
  return decode_checkpoint(data, tag, model, file.string());
}

}  // namespace tdk::dem
