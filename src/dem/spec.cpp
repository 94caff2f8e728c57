// The DEM study-file parser: every [dem] key, in one place (contact-model keys in
// parse_pair_models(), where a new contact model adds its keys).
#include "tdk/dem/spec.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>

#include <unistd.h>

#include <fmt/format.h>

#include "dem/spec_motion.hpp"
#include "spec_internal.hpp"
#include "tdk/dem/bench_case.hpp"
#include "tdk/dem/contact_models.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/insertion.hpp"
#include "tdk/dem/stl.hpp"

namespace tdk::dem {

int material_index(io::Section& sec, const std::string& key, const std::string& name,
                   const std::map<std::string, int>& by_name) {
  auto it = by_name.find(name);
  if (it != by_name.end()) return it->second;
  std::string known;
  for (const auto& [n, k] : by_name) known += (known.empty() ? "" : ", ") + n;
  sec.problem(key, fmt::format("unknown material '{}'", name), fmt::format("materials are: {}", known));
  return -1;
}

namespace {

Vec3 vec3(const std::vector<double>& v) { return v.size() == 3 ? Vec3{v[0], v[1], v[2]} : Vec3{}; }

// ---- Memory: a study's particles are counted before they are made ----
// Bytes a particle costs a run: the State's arrays and the neighbour list with its history (under
// 1 KiB, tests/dem/engine_test.cpp), the ParticleInit it is made from, and the frame buffers.
constexpr double kBytesPerParticle = 1536.0;

/// The most particles a study may make, from max_memory_GB (default: the machine's memory).
struct MemoryLimit {
  double bytes = 0.0;
  bool from_key = false;
  std::string text() const {
    return fmt::format("{:.3g} GB ({})", bytes / 1e9,
                       from_key ? "max_memory_GB" : "this machine's memory; set max_memory_GB to change");
  }
};

MemoryLimit memory_limit(io::Section& s) {
  MemoryLimit m;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double machine = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 1e12;
  m.from_key = s.has("max_memory_GB");
  m.bytes = 1e9 * s.number("max_memory_GB", machine / 1e9, io::Bounds{0.0, 1e9, true, false});
  if (!std::isfinite(m.bytes)) m.bytes = machine;
  return m;
}

/// True when `more` particles (besides `have`) fit the limit; else a problem on `key` with the estimate.
bool fits_memory(io::Section& sec, const std::string& key, double more, std::size_t have, const MemoryLimit& lim,
                 const std::string& what) {
  const double bytes = (more + static_cast<double>(have)) * kBytesPerParticle;
  if (bytes <= lim.bytes) return true;
  sec.problem(
      key,
      fmt::format("{} {:.4g} particles: the run would need about {:.3g} GB ({:.0f} B per particle), more than {}", what,
                  more, bytes / 1e9, kBytesPerParticle, lim.text()),
      "make fewer or larger particles, or raise max_memory_GB if the machine has the memory");
  return false;
}

// ---- Times: finite, a whole number of steps within 2^62, intervals of at least half a step and no
// longer than the run (a schedule the run loop can keep; run.hpp) ----
constexpr double kMaxSteps = 4611686018427387904.0;  // 2^62

void check_times(io::Section& s, const DemSpec& d) {
  const double dt = d.model.dt;
  if (!(dt > 0.0)) return;  // its own problem is recorded
  if (!std::isfinite(dt)) {
    s.problem("time_step_s", "is not finite", "time_step_s = 1e-5");
    return;
  }
  if (!(d.duration > 0.0)) return;
  if (!std::isfinite(d.duration)) {
    s.problem("duration_s", "is not finite", "duration_s = 0.5");
    return;
  }
  const double steps = d.duration / dt;
  if (!(steps <= kMaxSteps)) {
    s.problem("duration_s",
              fmt::format("{:g} s at time_step_s = {:g} s is {:.3g} steps, more than 2^62", d.duration, dt, steps),
              "shorten the run or raise time_step_s");
    return;
  }
  if (std::llround(steps) < 1) {
    s.problem("duration_s", fmt::format("{:g} s is shorter than half the time step {:g} s: the run would take no step",
                                        d.duration, dt));
    return;
  }
  const auto interval = [&](const char* key, double v, bool zero_ok) {
    if (zero_ok && v == 0.0) return;
    if (!std::isfinite(v))
      s.problem(key, "is not finite");
    else if (v < 0.5 * dt)
      s.problem(key, fmt::format("{:g} s is shorter than half the time step {:g} s", v, dt),
                fmt::format("{} >= {:g}", key, dt));
    else if (v > d.duration * (1.0 + 1e-9))
      s.problem(key, fmt::format("{:g} s is longer than the run (duration_s = {:g} s)", v, d.duration),
                fmt::format("{} <= {:g}", key, d.duration));
  };
  interval("record_interval_s", d.record_interval, false);
  interval("output_interval_s", d.output_interval, true);
  if (d.checkpoint_every > std::llround(steps))
    s.problem("checkpoint_every_steps",
              fmt::format("{} steps is longer than the run ({} steps)", d.checkpoint_every, std::llround(steps)),
              "0 (a checkpoint at the end only) or fewer steps");
}

}  // namespace

// ---- model keys: the one place where a pair's contact-model keys are read ----
void parse_pair_models(io::Section& s, PairParams& p, const PairParams* defaults) {
  // Defaults: the caller's pair (a study that ships a calibrated set), else dem's own.
  const auto def_law = [&](auto law, const std::vector<std::string>& names) {
    return names[static_cast<std::size_t>(law)];
  };
  // The laws by keyword (the table of contact_models.hpp); damping: the normal law's default unless named.
  static const std::vector<std::string> normals = normal_keywords(), rollings = rolling_keywords(),
                                        dampings = damping_keywords();
  p.normal =
      law_of<NormalModel>(normals, s.choice("normal", normals, defaults ? def_law(defaults->normal, normals) : "hertz"))
          .value_or(NormalModel::kHertz);
  const std::string rolling = s.choice("rolling", rollings, defaults ? def_law(defaults->rolling, rollings) : "none");
  p.rolling = law_of<RollingModel>(rollings, rolling).value_or(RollingModel::kNone);
  p.damping =
      s.has("damping")
          ? law_of<DampingModel>(dampings, s.choice("damping", dampings, dampings[0])).value_or(DampingModel::kAuto)
          : DampingModel::kAuto;
  // Whose definitions of lever arm, history rotation, Coulomb test and CDT size (docs/dem-models.md).
  p.conventions =
      s.choice("conventions", {"tdk", "liggghts"}, "tdk") == "liggghts" ? Conventions::kLiggghts : Conventions::kTdk;
  p.restitution = s.number("restitution", defaults ? std::optional<double>(defaults->restitution) : std::nullopt,
                           io::Bounds{0.0, 1.0, true, false});
  p.friction = s.number("friction", defaults ? defaults->friction : 0.5, io::Bounds::non_negative());
  p.rolling_friction = s.number("rolling_friction",
                                defaults            ? std::optional<double>(defaults->rolling_friction)
                                : rolling == "none" ? std::optional<double>(0.0)
                                                    : std::nullopt,
                                io::Bounds::non_negative());
  // dem-models keys, asked only for the model named (any other is an unknown key).
  constexpr Unit n_per_m{"N_per_m", 1.0};
  if (p.normal == NormalModel::kLinear) {
    p.linear.kn = s.quantity("kn_N_per_m", n_per_m, std::nullopt, io::Bounds::positive());
    p.linear.kt = s.quantity("kt_N_per_m", n_per_m, 2.0 / 7.0 * p.linear.kn, io::Bounds::non_negative());
    p.linear.allow_tension = s.boolean("allow_tension", false);
  }
  if (p.normal == NormalModel::kJkr)
    p.jkr.work_of_adhesion =
        s.quantity("work_of_adhesion_J_per_m2", units::J_per_m2, std::nullopt, io::Bounds::positive());
  if (p.normal == NormalModel::kEepa) {
    // Thakur et al. 2014; k1 in N/m^n (0 or absent: from E*, see EepaNormal).
    p.eepa.n = s.number("slope_exponent", defaults ? defaults->eepa.n : 1.5, io::Bounds{1.0, 3.0, false, false});
    p.eepa.chi = s.number("tensile_exponent", defaults ? defaults->eepa.chi : 1.5, io::Bounds{0.0, 3.0, true, false});
    p.eepa.k1 = s.number("k1_N_per_m_n", 0.0, io::Bounds::non_negative());
    p.eepa.plasticity_ratio = s.number("plasticity_ratio", defaults ? defaults->eepa.plasticity_ratio : 0.5,
                                       io::Bounds{0.0, 1.0, false, true});
    p.eepa.f0 = s.quantity("constant_pull_off_force_N", units::N, defaults ? defaults->eepa.f0 : 0.0,
                           io::Bounds{-INFINITY, 0.0, false, false});
    p.eepa.surface_energy = s.quantity("surface_energy_J_per_m2", units::J_per_m2,
                                       defaults ? defaults->eepa.surface_energy : 0.0, io::Bounds::non_negative());
    p.eepa.tangential_stiffness_multiplier =
        s.number("tangential_stiffness_multiplier", 1.0, io::Bounds::non_negative());
    if (p.eepa.n != 1.0 && p.eepa.n != 1.5 && !(p.eepa.k1 > 0.0))
      s.problem("k1_N_per_m_n",
                fmt::format("slope_exponent {} needs k1_N_per_m_n (E* gives k1 only for n = 1 or 1.5)", p.eepa.n));
  }
  if (p.rolling == RollingModel::kEpsd) {
    p.epsd.mu_r = p.rolling_friction;
    p.epsd.eta_r = s.number("rolling_damping", 0.3, io::Bounds::non_negative());
    p.epsd.f_full = s.boolean("rolling_damping_when_sliding", false) ? 1.0 : 0.0;
  }
}

namespace {

// ---- dem-models: [[dem.mesh]] walls, one STL each, fixed or moved by a one-segment programme or a table ----
void parse_meshes(io::Section& s, const std::map<std::string, int>& mats, const std::filesystem::path& base, Model& m) {
  for (auto ms : s.sections("mesh")) {
    const std::string name = ms.string("name");
    std::filesystem::path f = ms.string("file");
    if (f.is_relative()) f = base / f;
    const std::string unit = ms.choice("stl_unit", {"mm", "m"}, "mm");
    const int mat = material_index(ms, "material", ms.string("material"), mats);
    const Eigen::Vector3d offset = [&] {
      const auto o = ms.quantities("offset_mm", units::mm, std::vector<double>{0, 0, 0}, {}, 3, 3);
      return o.size() == 3 ? Eigen::Vector3d(o[0], o[1], o[2]) : Eigen::Vector3d::Zero();
    }();
    const auto pv = ms.quantities("pivot_mm", units::mm, std::vector<double>{0, 0, 0}, {}, 3, 3);
    const Eigen::Vector3d pivot = pv.size() == 3 ? Eigen::Vector3d(pv[0], pv[1], pv[2]) + offset : offset;
    const auto vel = ms.quantities("velocity_mm_per_s", units::mm_per_s, std::vector<double>{0, 0, 0}, {}, 3, 3);
    const auto om =
        ms.quantities("angular_velocity_r_per_min", units::r_per_min, std::vector<double>{0, 0, 0}, {}, 3, 3);
    const double dur = ms.quantity("motion_duration_s", units::s, 1e30, io::Bounds::positive());
    // dem-walls: a programme of segments or a time table (spec_motion.hpp) instead of the one segment.
    const bool one_segment =
        ms.has("velocity_mm_per_s") || ms.has("angular_velocity_r_per_min") || ms.has("motion_duration_s");
    std::optional<PrescribedMotion> prescribed = parse_prescribed_motion(ms, pivot, base);
    if (prescribed && one_segment)
      ms.problem("velocity_mm_per_s",
                 "give either velocity_mm_per_s / angular_velocity_r_per_min / motion_duration_s "
                 "or a [[...segment]] programme or motion table, not both");
    PrescribedMotion motion;
    if (prescribed)
      motion = *prescribed;
    else if (vel.size() == 3 && om.size() == 3 && (vel[0] || vel[1] || vel[2] || om[0] || om[1] || om[2]))
      motion = PrescribedMotion::programme(
          {{dur, Eigen::Vector3d(vel[0], vel[1], vel[2]), Eigen::Vector3d(om[0], om[1], om[2])}}, pivot);
    else
      motion = PrescribedMotion::programme({}, pivot);
    if (mat < 0) continue;
    try {
      TriangleMesh mesh = read_stl(f, unit == "mm" ? 1e-3 : 1.0);
      transform(mesh, Eigen::Matrix3d::Identity(), offset);
      m.meshes.push_back(make_mesh_wall(name, std::move(mesh), std::move(motion), mat));
    } catch (const InputError& e) {
      for (const auto& pr : e.problems()) ms.problem("file", pr.str());
    }
  }
}

void parse_particles(io::Section& sec, const std::map<std::string, int>& mats, const std::filesystem::path& base,
                     std::mt19937_64& rng, const MemoryLimit& lim, std::vector<ParticleInit>& out) {
  const std::string kind = sec.choice("kind", {"csv", "lattice", "random"});
  const int mat = material_index(sec, "material", sec.string("material"), mats);
  const Vec3 v0 = vec3(sec.quantities("velocity_m_per_s", units::m_per_s, std::vector<double>{0, 0, 0}, {}, 3, 3));
  if (kind == "csv") {
    std::filesystem::path f = sec.string("file");
    if (f.is_relative()) f = base / f;
    if (mat < 0) return;
    try {
      for (auto p : read_particle_csv(f, mat)) {
        p.v = v0;
        out.push_back(p);
      }
    } catch (const InputError& e) {
      for (const auto& pr : e.problems()) sec.problem("file", pr.str());
    }
    return;
  }
  if (kind == "random") {
    // dem-models: random sequential fill of a box or a cylinder (insertion.hpp), seeded.
    FillSpec fs;
    std::optional<TriangleMesh> region_mesh;  // outlives the fill below
    const std::string region = sec.choice("region", {"box", "cylinder", "mesh"}, "box");
    if (region == "mesh") {
      // dem-walls: a closed STL (mesh_file, stl_unit, offset_mm); holes are an input error naming the
      // file and how many edges are open.
      std::filesystem::path f = sec.string("mesh_file");
      if (f.is_relative()) f = base / f;
      const std::string unit = sec.choice("stl_unit", {"mm", "m"}, "mm");
      const Vec3 off = vec3(sec.quantities("offset_mm", units::mm, std::vector<double>{0, 0, 0}, {}, 3, 3));
      try {
        TriangleMesh mesh = read_stl(f, unit == "mm" ? 1e-3 : 1.0);
        transform(mesh, Eigen::Matrix3d::Identity(), Eigen::Vector3d(off.x, off.y, off.z));
        const ClosedCheck c = check_closed(mesh, build_topology(mesh));
        if (c.closed)
          region_mesh = std::move(mesh);
        else
          sec.problem("mesh_file",
                      fmt::format("{}: a mesh with holes where a closed one is needed (to fill it with particles): {}",
                                  f.string(), mesh.triangles.empty() ? std::string("no triangles") : c.message()),
                      "close the surface in the CAD tool (or repair it, e.g. with meshlab or admesh)");
      } catch (const InputError& e) {
        for (const auto& pr : e.problems()) sec.problem("mesh_file", pr.str());
      }
      if (region_mesh) fs.region = Region::closed_mesh(&*region_mesh);
    } else if (region == "box") {
      fs.region = Region::box(vec3(sec.quantities("min_mm", units::mm, std::nullopt, {}, 3, 3)),
                              vec3(sec.quantities("max_mm", units::mm, std::nullopt, {}, 3, 3)));
    } else {
      const Vec3 base = vec3(sec.quantities("base_mm", units::mm, std::nullopt, {}, 3, 3));
      const double rc = sec.quantity("cylinder_radius_mm", units::mm, std::nullopt, io::Bounds::positive());
      const double hc = sec.quantity("height_mm", units::mm, std::nullopt, io::Bounds::positive());
      fs.region = Region::cylinder(base, {0, 0, 1}, rc, hc);
    }
    const std::string dist =
        sec.choice("size_distribution", {"constant", "uniform", "normal", "lognormal"}, "constant");
    if (dist == "constant") {
      fs.sizes = SizeDistribution::constant(sec.quantity("radius_mm", units::mm, std::nullopt, io::Bounds::positive()));
    } else {
      const double lo = sec.quantity("radius_min_mm", units::mm, std::nullopt, io::Bounds::positive());
      const double hi = sec.quantity("radius_max_mm", units::mm, std::nullopt, io::Bounds::positive());
      if (dist == "uniform")
        fs.sizes = SizeDistribution::uniform(lo, hi);
      else {
        const double mid = sec.quantity(dist == "normal" ? "radius_mean_mm" : "radius_median_mm", units::mm,
                                        std::nullopt, io::Bounds::positive());
        const double sd = dist == "normal"
                              ? sec.quantity("radius_sd_mm", units::mm, std::nullopt, io::Bounds::positive())
                              : sec.number("log_sd", std::nullopt, io::Bounds::positive());
        fs.sizes =
            dist == "normal" ? SizeDistribution::normal(mid, sd, lo, hi) : SizeDistribution::lognormal(mid, sd, lo, hi);
      }
    }
    for (const auto& e : fs.sizes.validate()) sec.problem("size_distribution", e);
    fs.count = sec.integer("count", 0, 0);
    fs.solid_fraction = sec.number("solid_fraction", 0.0, io::Bounds{0.0, 1.0, false, true});
    if ((fs.count > 0) == (fs.solid_fraction > 0.0))
      sec.problem("count", "give exactly one of count and solid_fraction");
    fs.seed = rng();
    fs.velocity = v0;
    if (mat < 0 || !fs.sizes.validate().empty() || (fs.count > 0) == (fs.solid_fraction > 0.0)) return;
    if (region == "mesh" && !region_mesh) return;
    if (!fits_memory(sec, "count", static_cast<double>(fs.count), out.size(), lim, "a random fill of")) return;
    fs.mix.materials = {mat};
    const FillResult r = random_fill(fs);
    if (!r.reached) sec.problem(fs.count > 0 ? "count" : "solid_fraction", r.message);
    out.insert(out.end(), r.particles.begin(), r.particles.end());
    return;
  }
  // Lattice: simple cubic points in the box, optionally jittered (seeded, deterministic).
  const Vec3 lo = vec3(sec.quantities("min_mm", units::mm, std::nullopt, {}, 3, 3));
  const Vec3 hi = vec3(sec.quantities("max_mm", units::mm, std::nullopt, {}, 3, 3));
  const double r = sec.quantity("radius_mm", units::mm, std::nullopt, io::Bounds::positive());
  const double a = sec.quantity("spacing_mm", units::mm, 2.1 * r, io::Bounds::positive());  // defaults are SI
  const double jit = sec.quantity("jitter_mm", units::mm, 0.0, io::Bounds::non_negative());
  const long cap = sec.integer("count", 0, 0);
  if (mat < 0 || !(r > 0) || !(a > 0)) return;
  if (a < 2.0 * (r + jit)) {
    sec.problem("spacing_mm", fmt::format("spacing {:g} mm < 2 (radius + jitter) = {:g} mm: spheres would overlap",
                                          a * 1e3, 2e3 * (r + jit)));
    return;
  }
  std::uniform_real_distribution<double> u(-jit, jit);
  long made = 0;
  // Centres keep radius + jitter from the box faces, so no sphere starts across them. The lattice is
  // counted first: a spacing below the coordinates' resolution would never advance, a huge box would
  // not fit in memory.
  const double m0 = r + jit;
  double points = 1.0;
  for (const auto& [l, h] : {std::pair{lo.x, hi.x}, std::pair{lo.y, hi.y}, std::pair{lo.z, hi.z}}) {
    if (!std::isfinite(l + m0 + a) || l + m0 + a == l + m0) {
      sec.problem("spacing_mm",
                  fmt::format("spacing {:g} mm does not advance at a coordinate of {:g} mm (below the "
                              "resolution of a double there)",
                              a * 1e3, l * 1e3),
                  "place the lattice nearer the origin");
      return;
    }
    points *= h - m0 + 1e-12 >= l + m0 ? std::floor((h - m0 + 1e-12 - (l + m0)) / a) + 1.0 : 0.0;
  }
  if (cap > 0) points = std::min(points, static_cast<double>(cap));
  if (!fits_memory(sec, "max_mm", points, out.size(), lim, "the lattice box holds")) return;
  for (double z = lo.z + m0; z <= hi.z - m0 + 1e-12; z += a)
    for (double y = lo.y + m0; y <= hi.y - m0 + 1e-12; y += a)
      for (double x = lo.x + m0; x <= hi.x - m0 + 1e-12; x += a) {
        if (cap > 0 && made >= cap) return;
        ParticleInit p;
        p.x = {x, y, z};
        if (jit > 0) p.x += Vec3{u(rng), u(rng), u(rng)};
        p.radius = r;
        p.material = mat;
        p.v = v0;
        out.push_back(p);
        ++made;
      }
  if (made == 0) sec.problem("min_mm", "the lattice box holds no sphere of this radius");
}

}  // namespace

DemSpec parse_dem_spec(io::Section root, const std::filesystem::path& base_dir, std::uint64_t seed) {
  DemSpec d;
  d.seed = seed;
  io::Section s = root.section("dem", true);
  Model& m = d.model;
  m.dt = s.quantity("time_step_s", units::s, std::nullopt, io::Bounds::positive());
  d.duration = s.quantity("duration_s", units::s, std::nullopt, io::Bounds::positive());
  d.output_interval = s.quantity("output_interval_s", units::s, 0.0, io::Bounds::non_negative());
  d.record_interval = s.quantity("record_interval_s", units::s, std::nullopt, io::Bounds::positive());
  d.checkpoint_every = s.integer("checkpoint_every_steps", 0, 0);
  d.write_contacts = s.boolean("write_contacts", true);
  d.vtk_binary = s.boolean("vtk_binary", false);
  d.vtk_unstructured = s.boolean("vtk_unstructured", false);
  d.allow_large_time_step = s.boolean("allow_large_time_step", false);
  d.impact_speed = s.quantity("impact_speed_m_per_s", units::m_per_s, 1.0, io::Bounds::positive());
  check_times(s, d);
  m.gravity = vec3(s.quantities("gravity_m_per_s2", units::m_per_s2, std::vector<double>{0, 0, -9.81}, {}, 3, 3));
  m.skin = s.quantity("skin_mm", units::mm, std::nullopt, io::Bounds::positive());
  m.domain_lo = vec3(s.quantities("domain_min_mm", units::mm, std::nullopt, {}, 3, 3));
  m.domain_hi = vec3(s.quantities("domain_max_mm", units::mm, std::nullopt, {}, 3, 3));
  const Vec3 ext = m.domain_hi - m.domain_lo;
  if (!(ext.x > 0 && ext.y > 0 && ext.z > 0)) s.problem("domain_max_mm", "must exceed domain_min_mm on every axis");

  // --- Materials ---
  std::map<std::string, int> mats;
  for (auto ms : s.sections("material")) {
    Material mat;
    mat.name = ms.string("name");
    mat.density = ms.quantity("density_kg_per_m3", units::kg_per_m3, std::nullopt, io::Bounds::positive());
    mat.youngs_modulus = ms.quantity("youngs_modulus_MPa", units::MPa, std::nullopt, io::Bounds::positive());
    mat.poisson_ratio = ms.number("poisson_ratio", std::nullopt, io::Bounds{0.0, 0.5, false, true});
    if (mats.count(mat.name)) ms.problem("name", fmt::format("material '{}' defined twice", mat.name));
    mats[mat.name] = static_cast<int>(m.materials.size());
    m.materials.push_back(mat);
  }
  if (m.materials.empty()) s.problem("material", "no [[dem.material]]", "add at least one material table");
  const std::size_t nm = m.materials.size();

  // --- Material pairs: every pair of materials that can meet needs one ---
  m.pairs.assign(nm * nm, PairParams{});
  std::vector<char> given(nm * nm, 0);
  for (auto ps : s.sections("pair")) {
    const auto names = ps.strings("materials");
    if (names.size() != 2) {
      ps.problem("materials", "expected two material names", "materials = [\"soil\", \"steel\"]");
      continue;
    }
    const int a = material_index(ps, "materials", names[0], mats), b = material_index(ps, "materials", names[1], mats);
    PairParams p;
    parse_pair_models(ps, p);
    if (a < 0 || b < 0) continue;
    if (given[static_cast<std::size_t>(a) * nm + static_cast<std::size_t>(b)])
      ps.problem("materials", fmt::format("pair {}-{} given twice", names[0], names[1]));
    p.e_star = effective_modulus(m.materials[static_cast<std::size_t>(a)], m.materials[static_cast<std::size_t>(b)]);
    p.g_star =
        effective_shear_modulus(m.materials[static_cast<std::size_t>(a)], m.materials[static_cast<std::size_t>(b)]);
    m.pair(a, b) = p;
    m.pair(b, a) = p;
    given[static_cast<std::size_t>(a) * nm + static_cast<std::size_t>(b)] = 1;
    given[static_cast<std::size_t>(b) * nm + static_cast<std::size_t>(a)] = 1;
  }

  // --- Walls ---
  for (auto ws : s.sections("wall")) {
    PlaneWall w;
    w.name = ws.string("name");
    w.point = vec3(ws.quantities("point_mm", units::mm, std::nullopt, {}, 3, 3));
    w.normal = vec3(ws.numbers("normal", std::nullopt, {}, 3, 3));
    const double nn = norm(w.normal);
    if (nn > 0)
      w.normal *= 1.0 / nn;
    else
      ws.problem("normal", "must not be zero");
    w.material = material_index(ws, "material", ws.string("material"), mats);
    w.motion.velocity = vec3(ws.quantities("velocity_m_per_s", units::m_per_s, std::vector<double>{0, 0, 0}, {}, 3, 3));
    w.motion.start_s = ws.quantity("motion_start_s", units::s, 0.0, io::Bounds::non_negative());
    w.motion.stop_s =
        ws.quantity("motion_stop_s", units::s, std::numeric_limits<double>::infinity(), io::Bounds::non_negative());
    w.motion.amplitude = vec3(ws.quantities("amplitude_mm", units::mm, std::vector<double>{0, 0, 0}, {}, 3, 3));
    w.motion.frequency_hz = ws.quantity("frequency_Hz", units::Hz, 0.0, io::Bounds::non_negative());
    // dem-walls: translation and rotation about pivot_mm (default point_mm) by a programme or a time
    // table, as for meshes; it replaces the translation keys above.
    const auto pv =
        ws.quantities("pivot_mm", units::mm, std::vector<double>{w.point.x, w.point.y, w.point.z}, {}, 3, 3);
    const Eigen::Vector3d pivot = pv.size() == 3 ? Eigen::Vector3d(pv[0], pv[1], pv[2]) : Eigen::Vector3d::Zero();
    if (auto pm = parse_prescribed_motion(ws, pivot, base_dir)) {
      for (const char* k : {"velocity_m_per_s", "motion_start_s", "motion_stop_s", "amplitude_mm", "frequency_Hz"})
        if (ws.has(k))
          ws.problem(k,
                     "give either the translation keys (velocity_m_per_s, motion_start_s, motion_stop_s, amplitude_mm, "
                     "frequency_Hz) or a [[...segment]] programme or motion table, not both");
      w.motion.prescribed = std::move(*pm);
    }
    if (w.material < 0) w.material = 0;
    m.walls.push_back(w);
  }
  if (m.walls.size() > 32) s.problem("wall", "at most 32 plane walls");

  parse_meshes(s, mats, base_dir, m);

  // --- Particles ---
  std::mt19937_64 rng(seed);
  const MemoryLimit lim = memory_limit(s);
  for (auto ps : s.sections("particles")) parse_particles(ps, mats, base_dir, rng, lim, d.particles);
  parse_bonded(s, mats, base_dir, d);  // bond materials, chains, bonds (bond_spec.cpp)
  if (d.particles.empty())
    s.problem("particles", "no particles", "add a [[dem.particles]] table (kind = \"csv\" or \"lattice\")");

  // --- Every material pair that can meet must have contact parameters ---
  std::vector<char> used(nm, 0);
  for (const auto& p : d.particles)
    if (p.material >= 0) used[static_cast<std::size_t>(p.material)] = 1;
  std::vector<char> wall_mat(nm, 0);
  for (const auto& w : m.walls) wall_mat[static_cast<std::size_t>(w.material)] = 1;
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = a; b < nm; ++b) {
      const bool meets = (used[a] && used[b]) || (used[a] && wall_mat[b]) || (used[b] && wall_mat[a]);
      if (meets && !given[a * nm + b])
        s.problem(
            "pair",
            fmt::format("no contact parameters for materials '{}' and '{}'", m.materials[a].name, m.materials[b].name),
            fmt::format("add [[dem.pair]] materials = [\"{}\", \"{}\"]", m.materials[a].name, m.materials[b].name));
      if (!given[a * nm + b]) {  // never used: keep the table well-defined
        PairParams& p = m.pair(static_cast<int>(a), static_cast<int>(b));
        p.restitution = 1.0;
        p.e_star = effective_modulus(m.materials[a], m.materials[b]);
        p.g_star = effective_shear_modulus(m.materials[a], m.materials[b]);
        m.pair(static_cast<int>(b), static_cast<int>(a)) = p;
      }
    }
  // dem-models: a JKR neck reaches furthest for the largest R* (a sphere of the largest radius on a wall).
  double r_max = 0.0;
  for (const auto& p : d.particles) r_max = std::max(r_max, p.radius);
  for (auto& p : m.pairs)
    if (p.normal == NormalModel::kJkr) p.jkr.r_eff = r_max;
  if (!m.materials.empty()) finalize_model(m);
  return d;
}

std::uint64_t checkpoint_tag(const DemSpec& d) {
  std::string key = fmt::format("{}|{}|{}|{}|{}", d.particles.size(), d.model.dt, d.model.skin,
                                d.model.materials.size(), d.model.walls.size());
  for (const auto& p : d.particles) key += fmt::format("|{}", p.radius);
  key += fmt::format("|bonds {}|holds {}", d.bonds.size(), d.model.bonded.holds.size());
  for (const auto& m : d.model.meshes) key += "|mesh " + m.name;  // mesh histories are keyed by index
  return io::fnv1a64(key);
}

std::vector<std::string> validate_dem_spec(const DemSpec& d, io::Section root) {
  std::vector<std::string> warnings;
  io::Section s = root.section("dem");
  const Model& m = d.model;
  if (d.particles.empty() || m.materials.empty()) return warnings;
  double rmax = 0.0;
  for (const auto& p : d.particles) rmax = std::max(rmax, p.radius);
  const Vec3 ext = m.domain_hi - m.domain_lo;
  const double cutoff = 2.0 * rmax + m.skin + m.max_gap;
  const double smallest = std::min({ext.x, ext.y, ext.z});
  if (cutoff > smallest)
    s.problem("domain_min_mm",
              fmt::format("the largest particle (diameter {:g} mm) plus the skin ({:g} mm) exceeds the "
                          "smallest domain extent ({:g} mm): the cell grid cannot hold it",
                          2e3 * rmax, m.skin * 1e3, smallest * 1e3),
              "enlarge the domain or reduce the particle radius / skin");
  // Time step against the Rayleigh time (EDEM's rule: 20 %) and the Hertz collision time.
  State probe;
  probe.r.resize(d.particles.size());
  probe.type.resize(d.particles.size());
  for (std::size_t k = 0; k < d.particles.size(); ++k) {
    probe.r[k] = d.particles[k].radius;
    probe.type[k] = static_cast<std::uint16_t>(d.particles[k].material);
  }
  const TimeStepCheck c = check_time_step(m, probe, d.impact_speed);
  if (c.fraction > 1.0 && !d.allow_large_time_step)
    s.problem(
        "time_step_s",
        fmt::format("time step {:g} s exceeds the Rayleigh time {:g} s of the smallest particle "
                    "({:.0f} %): the run would be unstable",
                    m.dt, c.rayleigh_s, 100 * c.fraction),
        fmt::format("use time_step_s <= {:.3g} (20 % of it), or set allow_large_time_step = true", 0.2 * c.rayleigh_s));
  else if (c.fraction > 0.2)
    warnings.push_back(fmt::format("time step is {:.0f} % of the Rayleigh time {:.3g} s (more than 20 %)",
                                   100 * c.fraction, c.rayleigh_s));
  check_bond_time_step(d, s, warnings);
  if (c.steps_per_collision < 20)
    warnings.push_back(
        fmt::format("only {:.1f} steps per Hertz collision at {:g} m/s (t_c = {:.3g} s): forces are under-resolved",
                    c.steps_per_collision, d.impact_speed, c.hertz_s));
  return warnings;
}

}  // namespace tdk::dem
