// Teeth on the four gears of a planetary train (seed 002, Fig. 1: sun 1, gears 2 and 3 on one shaft,
// planet 4), generated and checked by the gears engine, and the CAD and figures written from them.
#include "tdk/planetary/teeth.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"
#include "tdk/gears/animation.hpp"
#include "tdk/io/dxf.hpp"
#include "tdk/io/step.hpp"
#include "tdk/planetary/study.hpp"

namespace tdk::planetary {

namespace u = tdk::units;
using gears::P2;

namespace {

using tdk::units::kPi;
const char* kNames[4] = {"sun1", "gear2", "gear3", "planet4"};

std::vector<P2> mirror(const std::vector<P2>& v) {
  std::vector<P2> o(v.rbegin(), v.rend());
  for (P2& q : o) q.y = -q.y;
  return o;
}

io::Loop loop_of(const std::vector<P2>& v) {
  io::Loop l;
  l.reserve(v.size());
  for (const P2& q : v) l.push_back({q.x, q.y});
  return l;
}

// A plate round both ends of the segment from the origin to (len, 0), half width h.
std::vector<P2> stadium(double len, double h, int n = 24) {
  std::vector<P2> o;
  for (int k = 0; k <= n; ++k) {
    const double a = -0.5 * kPi + kPi * k / n;
    o.push_back({len + h * std::cos(a), h * std::sin(a)});
  }
  for (int k = 0; k <= n; ++k) {
    const double a = 0.5 * kPi + kPi * k / n;
    o.push_back({h * std::cos(a), h * std::sin(a)});
  }
  return o;
}

std::vector<P2> circle_at(double cx, double r, int n = 48) {
  std::vector<P2> o;
  for (int k = 0; k < n; ++k) o.push_back({cx + r * std::cos(2 * kPi * k / n), r * std::sin(2 * kPi * k / n)});
  return o;
}

// Each gear's outline and bore in its physical body frame. The pair convention draws the driver as
// sampled and the driven mirrored, for a driver turning clockwise in the carrier's frame; gears 2
// and 3 share a shaft, so stage 2 is the mirror of that convention. With the carrier clockwise
// (direction −1) the sun turns anticlockwise relative to it, and everything is mirrored once more.
void bodies(const TrainTeeth& tt, int direction, std::vector<P2> (&out)[4], std::vector<P2> (&bore)[4]) {
  const auto& s1 = tt.stage1;
  const auto& s2 = tt.stage2;
  out[0] = s1.driver.outline;
  bore[0] = s1.driver_bore;
  out[1] = s1.driven_body();
  bore[1] = s1.driven_bore;
  out[2] = mirror(s2.driver.outline);
  bore[2] = mirror(s2.driver_bore);
  out[3] = mirror(s2.driven_body());
  bore[3] = mirror(s2.driven_bore);
  if (direction < 0)
    for (int k = 0; k < 4; ++k) {
      out[k] = mirror(out[k]);
      bore[k] = mirror(bore[k]);
    }
}

const gears::GearTeeth& gear_of(const TrainTeeth& tt, int k) {
  return k == 0 ? tt.stage1.driver : k == 1 ? tt.stage1.driven : k == 2 ? tt.stage2.driver : tt.stage2.driven;
}

}  // namespace

TeethSpec parse_teeth(io::Section s, double module, double pressure_angle, double backlash) {
  TeethSpec t;
  auto& ts = t.cut.tooth;
  ts.module = module;
  ts.pressure_angle = pressure_angle;
  const std::string cutter = s.choice("cutter", {"rack", "shaper"}, "rack");
  t.cut.cutter.kind = cutter == "rack" ? gears::CutterKind::kRack : gears::CutterKind::kShaper;
  t.cut.cutter.shaper_teeth = static_cast<int>(s.integer("shaper_teeth", 24, 12, 200));
  ts.addendum = s.number("addendum_coefficient", 1.0, io::Bounds::open(0.0, 3.0));
  ts.dedendum = s.number("dedendum_coefficient", 1.25, io::Bounds::open(0.0, 3.0));
  ts.tip_radius = s.number("tip_radius_coefficient", 0.38, io::Bounds::closed(0.0, 1.0));
  if (ts.dedendum <= ts.addendum)
    s.problem("dedendum_coefficient",
              fmt::format("{} leaves no clearance under the mating tip (addendum {})", ts.dedendum, ts.addendum),
              "give a dedendum larger than the addendum (1.25 with 1.0)");
  t.cut.shift = s.number("profile_shift", 0.0, io::Bounds::closed(-1.0, 1.5));
  t.cut.shift_along = s.numbers("profile_shift_along", std::vector<double>{}, io::Bounds::closed(-1.0, 1.5));
  if (t.cut.shift_along.size() == 1 || t.cut.shift_along.size() > 720)
    s.problem("profile_shift_along", "give 2 to 720 values (x at equal steps of arc along each driver centrode)");
  t.backlash = s.quantity("backlash_mm", u::mm, backlash, io::Bounds::closed(0.0, 1.0));
  t.closure = s.choice("closure", {"module", "scale"}, "module") == "module" ? gears::Closure::kAdjustModule
                                                                             : gears::Closure::kScaleCurve;
  t.limits.min_top_land = s.number("min_top_land_coefficient", 0.25, io::Bounds::non_negative());
  t.limits.min_contact_ratio = s.number("min_contact_ratio", 1.2, io::Bounds::non_negative());
  t.limits.min_rim = s.number("min_rim_coefficient", 1.0, io::Bounds::non_negative());
  t.limits.interference_tolerance = s.quantity("interference_tolerance_mm", u::mm, 1e-6, io::Bounds::non_negative());
  t.limits.positions_per_tooth = static_cast<int>(s.integer("positions_per_tooth", 8, 1, 200));
  t.face_width = s.quantity("face_width_mm", u::mm, 0.010, io::Bounds::positive());
  t.bore.diameter = s.quantity("bore_diameter_mm", u::mm, 0.008, io::Bounds::non_negative());
  t.bore.keyway_width = s.quantity("keyway_width_mm", u::mm, 0.003, io::Bounds::non_negative());
  t.bore.keyway_depth = s.quantity("keyway_depth_mm", u::mm, 0.0014, io::Bounds::non_negative());
  t.plate_thickness = s.quantity("plate_thickness_mm", u::mm, 0.005, io::Bounds::positive());
  t.plate_width = s.quantity("plate_width_mm", u::mm, 0.030, io::Bounds::positive());
  t.pivot_diameter = s.quantity("pivot_diameter_mm", u::mm, 0.010, io::Bounds::positive());
  if (t.pivot_diameter >= t.plate_width)
    s.problem("pivot_diameter_mm", "the pivot holes must be narrower than the plates",
              "reduce pivot_diameter_mm or widen plate_width_mm");
  if (t.bore.keyway_width >= t.bore.diameter && t.bore.diameter > 0)
    s.problem("keyway_width_mm", "the keyway must be narrower than the bore");
  t.frames = static_cast<int>(s.integer("frames", 72, 2, 720));
  t.check = s.boolean("check", true);
  return t;
}

TrainTeeth train_teeth(const TrainGears& g, const TeethSpec& t) {
  TrainTeeth tt;
  auto pair_spec = [&](const char* a, const char* b) {
    gears::PairSpec s;
    s.driver_name = a;
    s.driven_name = b;
    s.driver = s.driven = t.cut;
    s.driven.shift = -t.cut.shift;  // x1 + x2 = 0: the centrodes keep their centre distance
    for (double& x : s.driven.shift_along) x = -x;
    s.backlash = t.backlash;
    s.closure = t.closure;
    s.limits = t.limits;
    s.driver_bore = s.driven_bore = t.bore;
    return s;
  };
  tt.stage1 = gears::mesh_pair(g.stage1, pair_spec(kNames[0], kNames[1]));
  tt.stage2 = gears::mesh_pair(g.stage2, pair_spec(kNames[2], kNames[3]));
  for (const auto* m : {&tt.stage1, &tt.stage2})
    for (const auto& c : m->checks.checks) tt.checks.checks.push_back(c);
  // Summary.
  const char* cutter = t.cut.cutter.kind == gears::CutterKind::kRack ? "rack cutter (hob)" : "shaper cutter";
  std::size_t pass = 0;
  for (const auto& c : tt.checks.checks) pass += c.pass;
  tt.text = fmt::format("teeth by {} (α {:.0f}°, h_a {:.2f}, h_f {:.2f}, ρ {:.2f}, x {:+.2f}, backlash {:.3g} mm):\n",
                        cutter, u::to_deg(t.cut.tooth.pressure_angle), t.cut.tooth.addendum, t.cut.tooth.dedendum,
                        t.cut.tooth.tip_radius, t.cut.shift, u::to_mm(t.backlash));
  for (const auto* m : {&tt.stage1, &tt.stage2}) {
    double cr = 1e9, pen = 0;
    for (double c : m->contact_ratio) cr = std::min(cr, c);
    for (double p : m->penetration) pen = std::max(pen, p);
    tt.text += fmt::format("  {} z = {}, {} z = {}: {}; contact ratio min {:.3f}, deepest penetration {:.2f} µm\n",
                           m == &tt.stage1 ? kNames[0] : kNames[2], m->count.teeth,
                           m == &tt.stage1 ? kNames[1] : kNames[3], m->driven_teeth, m->count.note, cr, pen * 1e6);
  }
  tt.text += fmt::format("  tooth checks: {} of {} pass\n", pass, tt.checks.checks.size());
  for (const auto& c : tt.checks.checks)
    if (!c.pass)
      tt.text += fmt::format("  - teeth.{}.{}: {:.4g} {} against {}; {}\n", c.gear, c.id, c.value, c.unit,
                             make_check("", "", "", c.value, c.lower, c.upper).bound_text(), c.note);
  // JSON.
  nlohmann::json gj = nlohmann::json::array();
  for (int k = 0; k < 4; ++k) {
    const auto& gt = gear_of(tt, k);
    const auto& m = k < 2 ? tt.stage1 : tt.stage2;
    double land = 1e9, uc = 0;
    for (const auto& th : gt.tooth) land = std::min(land, th.top_land);
    for (const auto& sp : gt.spaces) uc = std::max(uc, sp.undercut_area);
    gj.push_back({{"gear", kNames[k]},
                  {"teeth", gt.teeth},
                  {"module_mm", u::to_mm(gt.module)},
                  {"closure", m.count.note},
                  {"scale", m.count.scale},
                  {"min_top_land_mm", u::to_mm(land)},
                  {"max_undercut_area_mm2", uc * 1e6}});
  }
  nlohmann::json cj = nlohmann::json::array();
  for (const auto& c : tt.checks.checks)
    cj.push_back({{"id", "teeth." + c.gear + "." + c.id},
                  {"name", c.name},
                  {"unit", c.unit},
                  {"value", c.value},
                  {"pass", c.pass},
                  {"failing_teeth", c.failing},
                  {"note", c.note}});
  tt.json = {{"cutter", t.cut.cutter.kind == gears::CutterKind::kRack ? "rack" : "shaper"},
             {"backlash_mm", u::to_mm(t.backlash)},
             {"gears", gj},
             {"checks", cj},
             {"all_pass", tt.checks.all_pass()},
             {"identical_planets", "one planet outline serves both arms (the two sides are the same part)"}};
  return tt;
}

DesignTeeth design_teeth(const StudySpec& s) {
  BuildableResult b = evaluate_design(s.poses, s.given->design, s.given->fourier, s.build);
  const TrainGears g = build_gears(b.design, s.gears.split == Split::kLegacyKs1 ? 1.0 : 0.0);
  if (!gears_close(g))
    throw RuntimeError(
        "the design's gears do not close (gear 2 or the planet does not turn once per carrier turn): no teeth "
        "can be cut on them");
  TrainTeeth tt = train_teeth(g, s.teeth);
  return {std::move(b), std::move(tt)};
}

CheckList verdict_tooth_checks(const TrainGears& g, const TeethSpec& t) {
  try {
    return train_teeth(g, t).checks.to_checks();
  } catch (const RuntimeError& e) {
    CheckList l;
    Check c = make_check("teeth.cut", "teeth can be cut on the pitch curves", "", 0.0, 1.0,
                         std::numeric_limits<double>::infinity(), e.what());
    c.pass = false;
    l.add(c);
    return l;
  }
}

void teeth_report(const TrainTeeth& tt, const TeethSpec& t, report::Section& sec) {
  const double tol = t.limits.interference_tolerance;
  sec.checks(tt.checks.to_checks(), "Tooth checks per gear and per mesh (failing teeth in the notes)");
  gears::AnimationSpec a;
  a.frames = t.frames;
  a.title = "Stage 1: sun 1 (relative to the carrier) and gear 2 over one turn";
  a.driver_label = kNames[0];
  a.driven_label = kNames[1];
  sec.figure(
      gears::mesh_animation_svg(tt.stage1, a, tol),
      "Meshing animation of stage 1; each frame is the collision test (pitch point red where the outlines penetrate)");
  a.title = "Stage 2: gear 3 and planet 4 over one turn";
  a.driver_label = kNames[2];
  a.driven_label = kNames[3];
  sec.figure(gears::mesh_animation_svg(tt.stage2, a, tol), "Meshing animation of stage 2");
}

std::vector<io::Prism> train_parts(const TrainTeeth& tt, const TrainDesign& d, const TeethSpec& t) {
  std::vector<P2> body[4], bore[4];
  bodies(tt, d.direction, body, bore);
  // The assembly at α = 0: the carrier along θ10 from A; gears 2 and 3 on the shaft at a12, the planet at
  // a12 + a34; stage 1 in z ∈ [0, w], stage 2 above it, the carrier plate below and the arm on top.
  const double th = d.theta10;
  const double ux = std::cos(th), uy = std::sin(th);
  const double a12 = tt.stage1.center_distance, a34 = tt.stage2.center_distance;
  const P2 A{d.A.x(), d.A.y()}, S{A.x + a12 * ux, A.y + a12 * uy}, B{S.x + a34 * ux, S.y + a34 * uy};
  const double gap = 0.001, w = t.face_width;
  std::vector<io::Prism> parts;
  const P2 centre[4] = {A, S, S, B};
  const double rot[4] = {th, th + kPi, th, th + kPi};
  const double z0[4] = {0.0, 0.0, w + gap, w + gap};
  for (int k = 0; k < 4; ++k) {
    io::Prism p;
    p.name = kNames[k];
    p.outer = loop_of(body[k]);
    if (!bore[k].empty()) p.holes.push_back(loop_of(bore[k]));
    p.z0 = z0[k];
    p.thickness = w;
    p.x = centre[k].x;
    p.y = centre[k].y;
    p.rotation = rot[k];
    parts.push_back(p);
  }
  const double hw = 0.5 * t.plate_width, rp = 0.5 * t.pivot_diameter;
  io::Prism carrier;
  carrier.name = "carrier";
  carrier.outer = loop_of(stadium(a12 + a34, hw));
  for (double cx : {0.0, a12, a12 + a34}) carrier.holes.push_back(loop_of(circle_at(cx, rp)));
  carrier.z0 = -gap - t.plate_thickness;
  carrier.thickness = t.plate_thickness;
  carrier.x = A.x;
  carrier.y = A.y;
  carrier.rotation = th;
  parts.push_back(carrier);
  const Pose c = clamp_pose(d, 0.0, 0.0);
  const double arm_len = std::hypot(c.x - B.x, c.y - B.y);
  io::Prism arm;
  arm.name = "arm";
  arm.outer = loop_of(stadium(arm_len, 0.6 * hw));
  arm.holes.push_back(loop_of(circle_at(0.0, rp)));
  arm.z0 = 2 * w + 2 * gap;
  arm.thickness = t.plate_thickness;
  arm.x = B.x;
  arm.y = B.y;
  arm.rotation = std::atan2(c.y - B.y, c.x - B.x);
  parts.push_back(arm);
  return parts;
}

std::vector<io::Prism> solid_parts(const TrainTeeth& tt, const TrainDesign& d, const TeethSpec& t,
                                   std::vector<std::string>& notes) {
  // A gear whose outline crosses itself (a concave centrode part a rack cannot cut) is no solid: it is
  // left out of the assembly, with a note naming the failing check, instead of writing a face that is
  // not one (the writers refuse such a loop too).
  std::vector<io::Prism> parts;
  for (io::Prism& p : train_parts(tt, d, t)) {
    bool simple = true;
    for (const auto& c : tt.checks.checks) simple = simple && !(c.gear == p.name && c.id == "outline" && !c.pass);
    if (simple)
      parts.push_back(std::move(p));
    else
      notes.push_back(
          fmt::format("{} left out of train.step and train.stl: its outline crosses itself "
                      "(teeth.{}.outline fails)",
                      p.name, p.name));
  }
  return parts;
}

void write_teeth_files(const TrainTeeth& tt, const TrainDesign& d, const TeethSpec& t, io::OutputDir& out, bool cad,
                       std::vector<std::string>& notes) {
  std::vector<P2> body[4], bore[4];
  bodies(tt, d.direction, body, bore);
  // Outlines: CSV per gear and one DXF, one layer per gear, side by side along x.
  io::DxfWriter dxf;
  double x0 = 0.0;
  for (int k = 0; k < 4; ++k) {
    Table tb({"x_mm", "y_mm"});
    double rmax = 0.0;
    std::vector<double> xs, ys;
    for (const P2& q : body[k]) {
      tb.add_row({u::to_mm(q.x), u::to_mm(q.y)});
      rmax = std::max(rmax, std::hypot(q.x, q.y));
    }
    out.write_csv(fmt::format("teeth_{}.csv", kNames[k]), tb);
    if (k) x0 += rmax + 0.01;
    std::string layer = kNames[k];
    for (char& c : layer) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    dxf.layer(layer, k + 1);
    for (const P2& q : body[k]) xs.push_back(q.x + x0), ys.push_back(q.y);
    dxf.polyline(layer, xs, ys, true);
    if (!bore[k].empty()) {
      xs.clear();
      ys.clear();
      for (const P2& q : bore[k]) xs.push_back(q.x + x0), ys.push_back(q.y);
      dxf.polyline(layer, xs, ys, true);
    }
    dxf.text(layer, x0 - 0.5 * rmax, -rmax - 0.006, 0.003,
             fmt::format("{} z={} m={:.4f}", kNames[k], gear_of(tt, k).teeth, u::to_mm(gear_of(tt, k).module)));
    x0 += rmax;
  }
  out.write_text("gear_outlines.dxf", dxf.str());
  gears::AnimationSpec a;
  a.frames = t.frames;
  a.title = "Stage 1: sun 1 (relative to the carrier) and gear 2";
  a.driver_label = kNames[0];
  a.driven_label = kNames[1];
  out.write_svg("mesh_stage1.svg", gears::mesh_animation_svg(tt.stage1, a, t.limits.interference_tolerance));
  a.title = "Stage 2: gear 3 and planet 4";
  a.driver_label = kNames[2];
  a.driven_label = kNames[3];
  out.write_svg("mesh_stage2.svg", gears::mesh_animation_svg(tt.stage2, a, t.limits.interference_tolerance));
  if (!cad) return;
  const std::vector<io::Prism> parts = solid_parts(tt, d, t, notes);
  io::write_stl(out.dir() / "train.stl", parts);
  notes.push_back("train.stl");
  if (!io::occt_available()) {
    notes.push_back("train.step not written: this tdk was built without Open CASCADE");
    return;
  }
  io::write_step(out.dir() / "train.step", parts);
  notes.push_back("train.step");
}

}  // namespace tdk::planetary
