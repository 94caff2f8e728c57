// The planetary study (seed 002): every key read and checked, units at the edge, then the whole spec
// validated, and only then the values that default to other keys filled in.
#include "tdk/planetary/study.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "tdk/core/units.hpp"
#include "tdk/io/csv.hpp"
#include "tdk/io/study.hpp"

namespace tdk::planetary {

namespace u = tdk::units;
using u::to_deg;
using u::to_mm;

namespace {

// ---------------------------------------------------------------- reading
// Poses from a CSV (x_mm, y_mm, angle_deg) or from the study's [poses] arrays. The unit checks
// (radians given as degrees, metres as millimetres) belong to the edge and are made here.
std::vector<Pose> read_poses(io::Study& st, const StudyInputs& in) {
  io::Section ps = st.root().section("poses");
  std::vector<double> x, y, a;
  std::string where = st.file() + ": [poses]";
  if (in.poses_csv) {
    const io::CsvData csv = io::read_csv(*in.poses_csv);
    x = csv.numbers("x_mm");
    y = csv.numbers("y_mm");
    a = csv.numbers("angle_deg");
    where = in.poses_csv->string();
    for (double& v : x) v = u::from_mm(v);
    for (double& v : y) v = u::from_mm(v);
    for (double& v : a) v = u::to_rad(v);
  } else {
    x = ps.quantities("x_mm", u::mm, std::vector<double>{});
    y = ps.quantities("y_mm", u::mm, std::vector<double>{});
    a = ps.quantities("angle_deg", u::deg, std::vector<double>{});
  }
  if (x.size() != y.size() || x.size() != a.size()) {
    ps.problem("x_mm", fmt::format("x_mm, y_mm and angle_deg need the same length (have {}, {}, {})", x.size(),
                                   y.size(), a.size()));
    return {};
  }
  if (x.empty()) {
    ps.problem("x_mm", "no key poses given", "give [poses] x_mm, y_mm, angle_deg arrays or --poses FILE.csv");
    return {};
  }
  if (x.size() > kMaxPoses) {
    ps.problem("x_mm", fmt::format("{} key poses in {}: at most {} are accepted", x.size(), where, kMaxPoses),
               "key poses are the few positions the clamp must pass (the seed gives 10); a sampled path is not a "
               "key-pose set");
    return {};
  }
  double amax = 0.0, pmax = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    amax = std::max(amax, std::abs(a[i]));
    pmax = std::max({pmax, std::abs(x[i]), std::abs(y[i])});
  }
  if (x.size() >= 3 && to_deg(amax) < 3.2)
    ps.problem("angle_deg",
               fmt::format("every clamp angle in {} is within ±{:.3g}°: these look like radians", where, to_deg(amax)),
               "give the angles in degrees (a transplanting clamp turns tens of degrees)");
  if (to_deg(amax) > 360.0)
    ps.problem("angle_deg", fmt::format("clamp angle {:.4g}° in {} is beyond one turn", to_deg(amax), where));
  if (to_mm(pmax) < 2.0)
    ps.problem("x_mm",
               fmt::format("every coordinate in {} is within ±{:.3g} mm: these look like metres", where, to_mm(pmax)),
               "give the positions in millimetres");
  std::vector<Pose> q;
  for (std::size_t i = 0; i < x.size(); ++i) q.push_back({x[i], y[i], a[i]});
  return q;
}

// An optional point [x, y] in mm.
std::optional<Vec2> read_point(io::Section& s, const char* key) {
  if (!s.has(key)) return std::nullopt;
  const auto v = s.quantities(key, u::mm, std::nullopt, {}, 2, 2);
  if (v.size() != 2) return std::nullopt;
  return Vec2(v[0], v[1]);
}

void read_paper(io::Section root, StudySpec& s) {
  io::Section pa = root.section("paper");
  auto& p = s.paper;
  p.bound = pa.quantity("bound_mm", u::mm, p.bound, io::Bounds::positive());
  p.grid = static_cast<int>(pa.integer("grid", p.grid, 5, 1001));
  p.polish_starts = static_cast<int>(pa.integer("polish_starts", p.polish_starts, 1, 100));
  if (pa.has("fixed_pivot_mm") || pa.has("moving_pivot_mm")) {
    s.paper_A = read_point(pa, "fixed_pivot_mm");
    s.paper_B1 = read_point(pa, "moving_pivot_mm");
  }
}

void read_buildable(io::Section b, BuildableOptions& o) {
  o.harmonics = static_cast<int>(b.integer("harmonics", o.harmonics, 1, 12));
  o.samples = static_cast<int>(b.integer("samples", o.samples, 36, 7200));
  o.final_samples = static_cast<int>(b.integer("final_samples", o.final_samples, 360, 36000));
  o.ratio_min = b.number("ratio_min", o.ratio_min, io::Bounds::positive());
  o.ratio_max = b.number("ratio_max", o.ratio_max, io::Bounds::positive());
  o.max_slope = b.quantity("max_slope_deg", u::deg, o.max_slope, io::Bounds::open(0.0, u::to_rad(86.0)));
  o.max_gearbox_radius = b.quantity("max_gearbox_radius_mm", u::mm, o.max_gearbox_radius, io::Bounds::positive());
  o.gearbox_allowance = b.quantity("gearbox_allowance_mm", u::mm, o.gearbox_allowance, io::Bounds::non_negative());
  o.max_below_lowest = b.quantity("max_below_lowest_mm", u::mm, o.max_below_lowest, io::Bounds::non_negative());
  // mm per degree to m per rad, as the key is written (the default stays the struct's, bit for bit).
  if (b.has("angle_weight_mm_per_deg"))
    o.angle_weight =
        b.number("angle_weight_mm_per_deg", std::nullopt, io::Bounds::non_negative()) * 1e-3 / u::deg.to_si;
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
  const bool cw = b.choice("carrier", {"clockwise", "anticlockwise"},
                           o.direction < 0 ? "clockwise" : "anticlockwise") == "clockwise";
  o.direction = cw ? -1 : 1;
}

void read_gears(io::Section g, StudySpec& s) {
  auto& o = s.build;
  o.a12 = g.quantity("a12_mm", u::mm, o.a12, io::Bounds::positive());
  o.a34 = g.quantity("a34_mm", u::mm, o.a34, io::Bounds::non_negative());
  s.gears.module = g.quantity("module_mm", u::mm, s.gears.module, io::Bounds::positive());
  const char* split = s.gears.split == Split::kLegacyKs1 ? "legacy_ks1" : "closing";
  s.gears.split =
      g.choice("split", {"closing", "legacy_ks1"}, split) == "legacy_ks1" ? Split::kLegacyKs1 : Split::kClosing;
  s.gears.pressure_angle =
      g.quantity("pressure_angle_deg", u::deg, s.gears.pressure_angle, io::Bounds::open(0.0, u::to_rad(45.0)));
}

// A 1-based pose number in [1, n]; its default is the struct's pose, or the last pose where fewer are
// given. Without poses (already a problem) the bound is the largest pose set; validate() checks the
// index against the poses again for specs built in code.
int read_pose_index(io::Section& s, const char* key, int def0, std::size_t n) {
  const long long last = n > 0 ? static_cast<long long>(n) : static_cast<long long>(kMaxPoses);
  const long long v = s.integer(key, std::min<long long>(def0 + 1, last), 1, last);
  return static_cast<int>(v - 1);
}

void read_operation_and_planting(io::Section root, StudySpec& s) {
  const std::size_t n = s.poses.size();
  auto& p = s.build.planting;
  io::Section op = root.section("operation");
  // The carrier speed follows from plants per minute and arms; its default is PlantingSpec's ω.
  const double plants_def = p.omega * s.arms / (2.0 * u::kPi);
  const double plants = op.quantity("plants_per_min", u::per_min, plants_def, io::Bounds::positive());
  s.arms = static_cast<int>(op.integer("arms", s.arms, 1, 8));
  p.omega = 2.0 * u::kPi * plants / s.arms;
  p.forward_speed = op.quantity("forward_speed_m_per_s", u::m_per_s, p.forward_speed, io::Bounds::non_negative());
  io::Section pl = root.section("planting");
  p.picking_pose = read_pose_index(pl, "picking_pose", p.picking_pose, n);
  p.picking_end_pose = read_pose_index(pl, "picking_end_pose", p.picking_end_pose, n);
  p.planting_pose = read_pose_index(pl, "planting_pose", p.planting_pose, n);
  p.hole_pose_a = read_pose_index(pl, "hole_pose_a", p.hole_pose_a, n);
  p.hole_pose_b = read_pose_index(pl, "hole_pose_b", p.hole_pose_b, n);
  // The picking stroke starts at the last pose of the cycle (q10 of the seed's ten) unless given.
  p.picking_start_pose =
      read_pose_index(pl, "picking_start_pose", static_cast<int>(std::max<std::size_t>(n, 1)) - 1, n);
  if (pl.has("surface_y_mm")) p.surface_y = pl.quantity("surface_y_mm", u::mm);
  p.tray_angle = pl.quantity("tray_angle_deg", u::deg, p.tray_angle, io::Bounds::open(0.0, u::kPi));
  if (auto e = read_point(pl, "tray_edge_mm")) p.tray_edge = e;
}

void read_requirements(io::Section rq, StudySpec& s) {
  auto& r = s.build.requirements;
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
  r.uprightness_min =
      rq.quantity("uprightness_min_deg", u::deg, r.uprightness_min, io::Bounds::closed(0.0, u::kPi / 2));
  r.tray_clearance_min = rq.quantity("tray_clearance_min_mm", u::mm, r.tray_clearance_min);
  // Which requirements the buildable search enforces: all of them, or a named subset.
  const bool all = rq.boolean("enforce", false);
  const auto& names = requirement_names();
  if (all) r.enforce = (1u << kRequirementCount) - 1u;
  if (rq.has("enforce_only")) {
    if (all) rq.problem("enforce_only", "give either enforce = true (every requirement) or enforce_only, not both");
    for (const auto& nm : rq.strings("enforce_only")) {
      const auto it = std::find(names.begin(), names.end(), nm);
      if (it != names.end()) {
        r.enforce |= 1u << static_cast<unsigned>(it - names.begin());
        continue;
      }
      std::string list;
      for (const auto& x : names) list += (list.empty() ? "" : ", ") + x;
      rq.problem("enforce_only", fmt::format("unknown requirement \"{}\"", nm), "one of: " + list);
    }
  }
  s.price = rq.boolean("price", s.price);
}

void read_tolerance(io::Section tl, ToleranceSpec& t) {
  t.runs = static_cast<int>(tl.integer("runs", t.runs, 1, 100000));
  t.backlash = tl.quantity("backlash_mm", u::mm, t.backlash, io::Bounds::non_negative());
  t.center_distance_error =
      tl.quantity("center_distance_error_mm", u::mm, t.center_distance_error, io::Bounds::non_negative());
  // The load that decides the flank in contact (docs/planetary.md, "Tolerance study").
  t.arm_mass = tl.quantity("arm_mass_kg", u::kg, t.arm_mass, io::Bounds::positive());
  t.arm_cg_fraction = tl.number("arm_cg_fraction", t.arm_cg_fraction, io::Bounds::closed(0.0, 1.0));
  t.arm_gyration_radius =
      tl.quantity("arm_gyration_radius_mm", u::mm, t.arm_gyration_radius, io::Bounds::non_negative());
}

void read_design(io::Section d, StudySpec& s) {
  GivenDesign g;
  auto& x = g.design;
  if (auto A = read_point(d, "fixed_pivot_mm"))
    x.A = *A;
  else if (!d.has("fixed_pivot_mm"))
    d.problem("fixed_pivot_mm", "missing required key", "add `fixed_pivot_mm = [x, y]`");
  x.L1 = d.quantity("L1_mm", u::mm, std::nullopt, io::Bounds::positive());
  x.L2 = d.quantity("L2_mm", u::mm, std::nullopt, io::Bounds::positive());
  x.theta10 = d.quantity("carrier_angle_deg", u::deg, std::nullopt);
  x.theta20 = d.quantity("arm_angle_deg", u::deg, std::nullopt);
  x.clamp_offset = d.quantity("clamp_offset_deg", u::deg, std::nullopt);
  g.fourier = d.numbers("fourier", std::nullopt, io::Bounds::closed(-5.0, 5.0), 2, 24);
  s.given = std::move(g);
}

StudySpec read_keys(io::Study& st, const StudyInputs& in) {
  StudySpec s;
  io::Section root = st.root();
  s.poses = read_poses(st, in);
  s.method = root.section("synthesis").choice("method", {"paper", "buildable"}, "buildable") == "paper"
                 ? Method::kPaper
                 : Method::kBuildable;
  read_paper(root, s);
  read_buildable(root.section("buildable"), s.build);
  read_gears(root.section("gears"), s);
  read_operation_and_planting(root, s);
  read_requirements(root.section("requirements"), s);
  read_tolerance(root.section("tolerance"), s.tolerance);
  io::Section teeth = root.section("teeth");
  s.teeth = parse_teeth(teeth, s.gears.module, s.gears.pressure_angle, s.tolerance.backlash);
  // The tooth checks as constraints of the search: a rack cuts teeth without undercut on a convex
  // pitch curve whose radius of curvature is at least m·h_a*/sin²α (z_min = 2 h_a*/sin²α on a circle,
  // Litvin et al. 2009, the chapter on undercutting), and cannot generate a concave part.
  if (root.section("buildable").boolean("rack_cuttable", false)) {
    const double sa = std::sin(s.gears.pressure_angle);
    s.build.min_curvature_radius = s.gears.module * s.teeth.cut.tooth.addendum / (sa * sa);
  }
  if (root.has("design")) {
    io::Section d = root.section("design");
    read_design(d, s);
    if (!in.design_allowed) d.problem("L1_mm", "synth designs; give a [design] to `simulate` instead");
  }
  return s;
}

// Records a problem of validate() at its dotted key, so that it carries the key's file position.
void record(io::Study& st, const Problem& p) {
  io::Section s = st.root();
  std::string key = p.key;
  for (auto dot = key.find('.'); dot != std::string::npos; dot = key.find('.')) {
    s = s.section(key.substr(0, dot));
    key = key.substr(dot + 1);
  }
  s.problem(key, p.message, p.hint);
}

// ---------------------------------------------------------------- validation
struct Problems {
  std::vector<Problem> list;
  void add(std::string key, std::string message, std::string hint = {}) {
    list.push_back(Problem{"", 0, 0, std::move(key), std::move(message), std::move(hint)});
  }
};

void validate_poses(const StudySpec& s, Problems& p) {
  const std::size_t n = s.poses.size();
  if (n == 0)
    p.add("poses.x_mm", "no key poses given", "give [poses] x_mm, y_mm, angle_deg arrays or --poses FILE.csv");
  if (n > kMaxPoses) p.add("poses.x_mm", fmt::format("{} key poses: at most {} are accepted", n, kMaxPoses));
  if (s.method == Method::kPaper && n > 0 && n < 5)
    p.add("poses.x_mm",
          fmt::format("the paper's method has 4 unknowns and N − 1 equations: it needs at least 5 poses, got {}", n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(s.poses[i].x) || !std::isfinite(s.poses[i].y) || !std::isfinite(s.poses[i].phi))
      p.add("poses.x_mm", fmt::format("pose {} is not finite", pose_name(i)));
}

void validate_planting(const StudySpec& s, Problems& p) {
  const std::size_t n = s.poses.size();
  if (n == 0) return;
  const auto& pl = s.build.planting;
  for (const auto& [key, pose] : metric_poses(pl))
    if (pose < 0 || static_cast<std::size_t>(pose) >= n)
      p.add(std::string("planting.") + key,
            fmt::format("{} = {} names no pose: the study gives {} (must be in [1, {}])", key, pose + 1, n, n),
            "name which key pose plays this role");
  if (!(pl.omega > 0.0 && std::isfinite(pl.omega)))
    p.add("operation.plants_per_min", fmt::format("carrier speed {} rad/s must be finite and positive", pl.omega));
}

void validate_requirements(const StudySpec& s, Problems& p) {
  const auto& r = s.build.requirements;
  auto range = [&](const char* key, double lo, double hi, double to_unit, const char* unit) {
    if (lo > hi)
      p.add(std::string("requirements.") + key,
            fmt::format("this requirement's lower bound {:g} {} exceeds its upper bound {:g} {}: no design can meet it",
                        lo * to_unit, unit, hi * to_unit, unit));
  };
  range("picking_angle_max_deg", r.picking_angle_min, r.picking_angle_max, to_deg(1.0), "deg");
  range("angle_difference_max_deg", r.difference_min, r.difference_max, to_deg(1.0), "deg");
  range("planting_depth_max_mm", r.planting_depth_min, r.planting_depth_max, 1e3, "mm");
  if (r.enforce >= (1u << kRequirementCount))
    p.add("requirements.enforce_only", "names a requirement that does not exist");
  if (s.price && r.enforce == 0)
    p.add("requirements.price", "the price of the requirements needs some of them enforced",
          "add enforce = true or enforce_only");
  if (r.enforce != 0 && s.method == Method::kPaper)
    p.add(r.enforce == (1u << kRequirementCount) - 1u ? "requirements.enforce" : "requirements.enforce_only",
          "requirements are constraints of the buildable search only",
          "set [synthesis] method = \"buildable\" or drop the key");
}

void validate_given(const StudySpec& s, Problems& p) {
  if (!s.given) return;
  const auto& g = *s.given;
  if (g.fourier.size() % 2)
    p.add("design.fourier", fmt::format("{} coefficients: needs pairs a_k, b_k (an even count)", g.fourier.size()));
  if (!(g.design.L1 > s.build.a12))
    p.add("design.L1_mm", fmt::format("L1_mm = {:g} must exceed a12 = {:g} mm (the second stage needs room)",
                                      to_mm(g.design.L1), to_mm(s.build.a12)));
  if (!(g.design.L2 > 0.0)) p.add("design.L2_mm", fmt::format("L2_mm = {:g} must be positive", to_mm(g.design.L2)));
}

}  // namespace

// ---------------------------------------------------------------- public
std::vector<Problem> validate(const StudySpec& s) {
  Problems p;
  p.list = validate(s.build);
  validate_poses(s, p);
  validate_planting(s, p);
  validate_requirements(s, p);
  validate_given(s, p);
  if (s.paper_A.has_value() != s.paper_B1.has_value())
    p.add(s.paper_A ? "paper.moving_pivot_mm" : "paper.fixed_pivot_mm", "the paper's point needs both pivots");
  return p.list;
}

void resolve_defaults(StudySpec& s) {
  auto& pl = s.build.planting;
  pl.gearbox_allowance = s.build.gearbox_allowance;
  // Soil surface: the target level of the hole poses q5, q7 (where the clamp is meant to enter and
  // leave the soil), fixed by the poses, not moved by the design's path.
  const auto at = [&s](int i) { return s.poses[static_cast<std::size_t>(i)]; };
  if (!pl.surface_y && !s.poses.empty()) pl.surface_y = 0.5 * (at(pl.hole_pose_a).y + at(pl.hole_pose_b).y);
  // The seedling box's lower edge: where the clamp grips the seedling, the target q1.
  if (!pl.tray_edge && !s.poses.empty()) pl.tray_edge = at(pl.picking_pose).p();
  s.tolerance.pressure_angle = s.gears.pressure_angle;  // Δj = 2 Δa tan α with the teeth's α
  if (s.given) {
    s.given->design.direction = s.build.direction;
    s.given->design.a12 = s.build.a12;
    s.given->design.a34 = s.build.a34;
  }
}

StudySpec parse_study(io::Study& st, const StudyInputs& in) {
  StudySpec s = read_keys(st, in);
  // A value that failed its check is never used: stop here with every problem so far.
  if (!st.problems().empty()) st.finish();
  for (const Problem& p : validate(s)) record(st, p);
  st.finish();  // throws with every problem, and with every key nobody read
  resolve_defaults(s);
  return s;
}

}  // namespace tdk::planetary
