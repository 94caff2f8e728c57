// Parsing of the planetary study (seed 002): poses, synthesis options, gears, operation, planting
// definitions, requirements and tolerances; every key checked, units at the edge.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "planetary_study.hpp"
#include "tdk/core/units.hpp"
#include "tdk/io/csv.hpp"

namespace tdk::app::planetary_detail {

using namespace tdk::planetary;
namespace u = tdk::units;

namespace {
// Poses from a CSV (x_mm, y_mm, angle_deg) or from the study's [poses] arrays.
std::vector<Pose> read_poses(io::Study& st, const Invocation& inv) {
  io::Section root = st.root();
  io::Section ps = root.section("poses");
  std::vector<double> x, y, a;
  std::string where = st.file() + ": [poses]";
  if (auto f = inv.option("poses")) {
    const io::CsvData csv = io::read_csv(*f);
    x = csv.numbers("x_mm");
    y = csv.numbers("y_mm");
    a = csv.numbers("angle_deg");
    where = *f;
    for (double& v : x) v = u::from_mm(v);
    for (double& v : y) v = u::from_mm(v);
    for (double& v : a) v = u::to_rad(v);
  } else {
    x = ps.quantities("x_mm", u::mm, std::vector<double>{});
    y = ps.quantities("y_mm", u::mm, std::vector<double>{});
    a = ps.quantities("angle_deg", u::deg, std::vector<double>{});
  }
  if (x.size() != y.size() || x.size() != a.size()) {
    ps.problem("x_mm", fmt::format("x_mm, y_mm and angle_deg need the same length (have {}, {}, {})", x.size(), y.size(),
                                   a.size()));
    return {};
  }
  if (x.empty()) {
    ps.problem("x_mm", "no key poses given", "give [poses] x_mm, y_mm, angle_deg arrays or --poses FILE.csv");
    return {};
  }
  // Absurd values: angles that look like radians, positions that look like metres.
  double amax = 0.0, pmax = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    amax = std::max(amax, std::abs(a[i]));
    pmax = std::max({pmax, std::abs(x[i]), std::abs(y[i])});
  }
  if (x.size() >= 3 && u::to_deg(amax) < 3.2)
    ps.problem("angle_deg", fmt::format("every clamp angle in {} is within ±{:.3g}°: these look like radians", where,
                                        u::to_deg(amax)),
               "give the angles in degrees (a transplanting clamp turns tens of degrees)");
  if (u::to_deg(amax) > 360.0)
    ps.problem("angle_deg", fmt::format("clamp angle {:.4g}° in {} is beyond one turn", u::to_deg(amax), where));
  if (u::to_mm(pmax) < 2.0)
    ps.problem("x_mm", fmt::format("every coordinate in {} is within ±{:.3g} mm: these look like metres", where, u::to_mm(pmax)),
               "give the positions in millimetres");
  std::vector<Pose> q;
  for (std::size_t i = 0; i < x.size(); ++i) q.push_back({x[i], y[i], a[i]});
  return q;
}

int pose_index(io::Section& s, const char* key, long long def, std::size_t n) {
  const long long v = s.integer(key, def, 1, std::max<long long>(1, static_cast<long long>(n)));
  return static_cast<int>(v - 1);
}
}  // namespace

PlanetarySpec parse_spec(io::Study& st, const Invocation& inv) {
  PlanetarySpec s;
  io::Section root = st.root();
  s.poses = read_poses(st, inv);
  const std::size_t n = s.poses.size();
  io::Section syn = root.section("synthesis");
  s.method = syn.choice("method", {"paper", "buildable"}, "buildable");
  // The paper's method.
  io::Section pa = root.section("paper");
  s.paper.bound = pa.quantity("bound_mm", u::mm, 300.0 * 1e-3, io::Bounds::positive());
  s.paper.grid = static_cast<int>(pa.integer("grid", 41, 5, 1001));
  s.paper.polish_starts = static_cast<int>(pa.integer("polish_starts", 4, 1, 100));
  if (pa.has("fixed_pivot_mm") || pa.has("moving_pivot_mm")) {
    const auto A = pa.quantities("fixed_pivot_mm", u::mm, std::nullopt, {}, 2, 2);
    const auto B = pa.quantities("moving_pivot_mm", u::mm, std::nullopt, {}, 2, 2);
    if (A.size() == 2 && B.size() == 2) {
      s.paper_A = Vec2(A[0], A[1]);
      s.paper_B1 = Vec2(B[0], B[1]);
    }
  }
  if (s.method == "paper" && n > 0 && n < 5)
    root.section("poses").problem("x_mm", fmt::format("the paper's method has 4 unknowns and N − 1 equations: it needs at "
                                                      "least 5 poses, got {}", n));
  // Buildable synthesis.
  io::Section b = root.section("buildable");
  auto& o = s.build;
  o.harmonics = static_cast<int>(b.integer("harmonics", o.harmonics, 1, 12));
  o.samples = static_cast<int>(b.integer("samples", o.samples, 36, 7200));
  o.final_samples = static_cast<int>(b.integer("final_samples", o.final_samples, 360, 36000));
  o.ratio_min = b.number("ratio_min", o.ratio_min, io::Bounds::positive());
  o.ratio_max = b.number("ratio_max", o.ratio_max, io::Bounds::positive());
  o.max_slope = b.quantity("max_slope_deg", u::deg, o.max_slope, io::Bounds::open(0.0, u::to_rad(86.0)));
  o.max_gearbox_radius = b.quantity("max_gearbox_radius_mm", u::mm, o.max_gearbox_radius, io::Bounds::positive());
  o.gearbox_allowance = b.quantity("gearbox_allowance_mm", u::mm, o.gearbox_allowance, io::Bounds::non_negative());
  o.max_below_lowest = b.quantity("max_below_lowest_mm", u::mm, o.max_below_lowest, io::Bounds::non_negative());
  o.angle_weight = b.number("angle_weight_mm_per_deg", 1.0, io::Bounds::non_negative()) * 1e-3 / u::deg.to_si;
  o.position_cap = b.quantity("position_cap_mm", u::mm, o.position_cap, io::Bounds::positive());
  o.angle_cap = b.quantity("angle_cap_deg", u::deg, o.angle_cap, io::Bounds::positive());
  o.L1_min = b.quantity("L1_min_mm", u::mm, o.L1_min, io::Bounds::positive());
  o.L1_max = b.quantity("L1_max_mm", u::mm, o.L1_max, io::Bounds::positive());
  o.L2_min = b.quantity("L2_min_mm", u::mm, o.L2_min, io::Bounds::positive());
  o.L2_max = b.quantity("L2_max_mm", u::mm, o.L2_max, io::Bounds::positive());
  o.pivot_box = b.quantity("pivot_box_mm", u::mm, o.pivot_box, io::Bounds::positive());
  o.starts = static_cast<int>(b.integer("starts", o.starts, 1, 64));
  o.generations = static_cast<int>(b.integer("generations", o.generations, 1, 100000));
  o.population = static_cast<int>(b.integer("population", o.population, 0, 100000));
  if (o.population > 0 && o.population < 4)
    b.problem("population", fmt::format("{} individuals cannot evolve: each trial mixes three others", o.population),
              "give at least 4, or 0 for 12 x the unknowns");
  o.direction = b.choice("carrier", {"clockwise", "anticlockwise"}, "clockwise") == "clockwise" ? -1 : 1;
  o.seed = inv.run.seed;
  o.threads = inv.run.threads;
  // Gears.
  io::Section g = root.section("gears");
  o.a12 = g.quantity("a12_mm", u::mm, 0.040, io::Bounds::positive());
  o.a34 = g.quantity("a34_mm", u::mm, 0.0, io::Bounds::non_negative());
  s.module = g.quantity("module_mm", u::mm, 0.0015, io::Bounds::positive());
  s.legacy_ks1 = g.choice("split", {"closing", "legacy_ks1"}, "closing") == "legacy_ks1";
  s.pressure_angle = g.quantity("pressure_angle_deg", u::deg, u::to_rad(20.0), io::Bounds::open(0.0, u::to_rad(45.0)));
  for (const auto& p : validate(o)) b.problem("ratio_min", p);
  // Operation and planting definitions.
  io::Section op = root.section("operation");
  const double plants = op.quantity("plants_per_min", u::per_min, 120.0 / 60.0, io::Bounds::positive());
  const int arms = static_cast<int>(op.integer("arms", 2, 1, 8));
  s.planting.omega = 2.0 * u::kPi * plants / arms;
  s.planting.forward_speed = op.quantity("forward_speed_m_per_s", u::m_per_s, 0.6, io::Bounds::non_negative());
  s.planting.gearbox_allowance = o.gearbox_allowance;
  io::Section pl = root.section("planting");
  s.planting.picking_pose = pose_index(pl, "picking_pose", 1, n);
  s.planting.picking_end_pose = pose_index(pl, "picking_end_pose", std::min<long long>(3, static_cast<long long>(n)), n);
  s.planting.planting_pose = pose_index(pl, "planting_pose", std::min<long long>(6, static_cast<long long>(n)), n);
  s.planting.hole_pose_a = pose_index(pl, "hole_pose_a", std::min<long long>(5, static_cast<long long>(n)), n);
  s.planting.hole_pose_b = pose_index(pl, "hole_pose_b", std::min<long long>(7, static_cast<long long>(n)), n);
  s.planting.picking_start_pose = pose_index(pl, "picking_start_pose", static_cast<long long>(std::max<std::size_t>(n, 1)), n);
  // Soil surface: given, or the target level of the hole poses q5, q7 (where the clamp is meant to
  // enter and leave the soil); fixed by the poses, not moved by the design's path.
  if (pl.has("surface_y_mm")) s.planting.surface_y = pl.quantity("surface_y_mm", u::mm);
  else if (n > 0)
    s.planting.surface_y = 0.5 * (s.poses[static_cast<std::size_t>(s.planting.hole_pose_a)].y +
                                  s.poses[static_cast<std::size_t>(s.planting.hole_pose_b)].y);
  // The seedling box (docs/planetary.md): face at 55° (seed 002, §1.2.1 (1)), lower edge at q1 unless given.
  s.planting.tray_angle = pl.quantity("tray_angle_deg", u::deg, u::to_rad(55.0), io::Bounds::open(0.0, u::kPi));
  if (pl.has("tray_edge_mm")) {
    const auto e = pl.quantities("tray_edge_mm", u::mm, std::nullopt, {}, 2, 2);
    if (e.size() == 2) s.planting.tray_edge = Vec2(e[0], e[1]);
  } else if (n > 0) {
    s.planting.tray_edge = s.poses[static_cast<std::size_t>(s.planting.picking_pose)].p();
  }
  // Requirements (seed 002, §1.2.1).
  io::Section rq = root.section("requirements");
  auto& r = s.req;
  r.picking_angle_min = rq.quantity("picking_angle_min_deg", u::deg, r.picking_angle_min);
  r.picking_angle_max = rq.quantity("picking_angle_max_deg", u::deg, r.picking_angle_max);
  r.pushing_angle_min = rq.quantity("pushing_angle_min_deg", u::deg, r.pushing_angle_min);
  r.difference_min = rq.quantity("angle_difference_min_deg", u::deg, r.difference_min);
  r.difference_max = rq.quantity("angle_difference_max_deg", u::deg, r.difference_max);
  r.picking_depth_min = rq.quantity("picking_depth_min_mm", u::mm, r.picking_depth_min);
  r.gearbox_radius_max = rq.quantity("gearbox_radius_max_mm", u::mm, r.gearbox_radius_max, io::Bounds::positive());
  r.planting_depth_min = rq.quantity("planting_depth_min_mm", u::mm, r.planting_depth_min);
  r.planting_depth_max = rq.quantity("planting_depth_max_mm", u::mm, r.planting_depth_max);
  r.hole_width_max = rq.quantity("hole_width_max_mm", u::mm, r.hole_width_max, io::Bounds::positive());
  r.uprightness_min = rq.quantity("uprightness_min_deg", u::deg, r.uprightness_min, io::Bounds::closed(0.0, u::kPi / 2));
  r.tray_clearance_min = rq.quantity("tray_clearance_min_mm", u::mm, r.tray_clearance_min);
  // Which requirements the buildable search enforces: all of them, or a named subset.
  const bool all = rq.boolean("enforce", false);
  const auto& names = requirement_names();
  if (all) r.enforce = (1u << kRequirementCount) - 1u;
  if (rq.has("enforce_only")) {
    if (all) rq.problem("enforce_only", "give either enforce = true (every requirement) or enforce_only, not both");
    for (const auto& nm : rq.strings("enforce_only")) {
      const auto it = std::find(names.begin(), names.end(), nm);
      if (it == names.end()) {
        std::string list;
        for (const auto& x : names) list += (list.empty() ? "" : ", ") + x;
        rq.problem("enforce_only", fmt::format("unknown requirement \"{}\"", nm), "one of: " + list);
      } else {
        r.enforce |= 1u << static_cast<unsigned>(it - names.begin());
      }
    }
  }
  s.price = rq.boolean("price", false);
  if (s.price && r.enforce == 0)
    rq.problem("price", "the price of the requirements needs some of them enforced", "add enforce = true or enforce_only");
  auto empty_range = [&](const char* key, double lo, double hi) {
    if (lo > hi) rq.problem(key, "this requirement's lower bound exceeds its upper bound: no design can meet it");
  };
  empty_range("picking_angle_max_deg", r.picking_angle_min, r.picking_angle_max);
  empty_range("angle_difference_max_deg", r.difference_min, r.difference_max);
  empty_range("planting_depth_max_mm", r.planting_depth_min, r.planting_depth_max);
  s.build.planting = s.planting;
  s.build.requirements = r;
  if (r.enforce != 0 && s.method == "paper")
    rq.problem(all ? "enforce" : "enforce_only", "requirements are constraints of the buildable search only",
               "set [synthesis] method = \"buildable\" or drop the key");
  // Tolerances.
  io::Section tl = root.section("tolerance");
  s.tol.runs = static_cast<int>(tl.integer("runs", 200, 1, 100000));
  s.tol.backlash = tl.quantity("backlash_mm", u::mm, 0.1e-3, io::Bounds::non_negative());
  s.tol.center_distance_error = tl.quantity("center_distance_error_mm", u::mm, 0.05e-3, io::Bounds::non_negative());
  // The load that decides the flank in contact (docs/planetary.md, "Tolerance study").
  s.tol.arm_mass = tl.quantity("arm_mass_kg", u::kg, 0.5, io::Bounds::positive());
  s.tol.arm_cg_fraction = tl.number("arm_cg_fraction", 0.5, io::Bounds::closed(0.0, 1.0));
  s.tol.arm_gyration_radius = tl.quantity("arm_gyration_radius_mm", u::mm, 0.0, io::Bounds::non_negative());
  s.tol.pressure_angle = s.pressure_angle;  // [gears] pressure_angle_deg: Δj = 2 Δa tan α
  s.tol.seed = inv.run.seed;
  s.teeth = gear_detail::parse_teeth(root.section("teeth"), s.module, s.pressure_angle, s.tol.backlash);
  // A given design (simulate).
  if (root.has("design")) {
    io::Section d = root.section("design");
    s.has_design = true;
    auto& x = s.design;
    const auto A = d.quantities("fixed_pivot_mm", u::mm, std::nullopt, {}, 2, 2);
    if (A.size() == 2) x.A = Vec2(A[0], A[1]);
    x.L1 = d.quantity("L1_mm", u::mm, std::nullopt, io::Bounds::positive());
    x.L2 = d.quantity("L2_mm", u::mm, std::nullopt, io::Bounds::positive());
    x.theta10 = d.quantity("carrier_angle_deg", u::deg, std::nullopt);
    x.theta20 = d.quantity("arm_angle_deg", u::deg, std::nullopt);
    x.clamp_offset = d.quantity("clamp_offset_deg", u::deg, std::nullopt);
    s.fourier = d.numbers("fourier", std::nullopt, io::Bounds::closed(-5.0, 5.0), 2, 24);
    if (s.fourier.size() % 2) d.problem("fourier", "needs pairs a_k, b_k (an even count)");
    x.direction = o.direction;
    x.a12 = o.a12;
    x.a34 = o.a34;
    if (x.L1 <= o.a12) d.problem("L1_mm", fmt::format("L1 must exceed a12 = {} mm (the second stage needs room)", u::to_mm(o.a12)));
  }
  return s;
}

}  // namespace tdk::app::planetary_detail
