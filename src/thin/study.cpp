// The study file of `tdk thin` (docs/thin.md).
#include "tdk/thin/study.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include <fmt/format.h>

#include "tdk/core/units.hpp"
#include "tdk/tray/study.hpp"

namespace tdk::thin {

using io::Bounds;
namespace u = tdk::units;
using u::to_mm;

namespace {

constexpr Unit kMmPerS3{"mm_per_s3", 1e-3};

// "r3c4" (1-based row and column) → a cell; a problem at `key` when malformed or off the tray.
std::vector<CellRef> parse_cells(io::Section s, const std::string& key, const tray::Tray* t) {
  std::vector<CellRef> out;
  if (!s.has(key)) return out;
  for (const auto& txt : s.strings(key)) {
    int r = 0, c = 0;
    char tail = 0;
    if (std::sscanf(txt.c_str(), "r%dc%d%c", &r, &c, &tail) != 2 || r < 1 || c < 1) {
      s.problem(key, fmt::format("'{}' is not a cell", txt), "cells are written r<row>c<column>, 1-based: \"r3c4\"");
      continue;
    }
    if (t && (r > t->rows || c > t->cols)) {
      s.problem(key, fmt::format("cell '{}' is outside tray '{}' ({} × {})", txt, t->name, t->rows, t->cols));
      continue;
    }
    out.push_back({r - 1, c - 1});
  }
  return out;
}

// rows = [1, 3] / columns = [...]: 1-based indices → 0-based.
std::vector<int> parse_indices(io::Section s, const std::string& key, int n) {
  std::vector<int> out;
  if (!s.has(key)) return out;
  for (double v : s.numbers(key, std::nullopt, Bounds::closed(1.0, std::max(1, n)))) {
    if (v != std::floor(v)) {
      s.problem(key, fmt::format("{} is not a whole number", v));
      continue;
    }
    out.push_back(static_cast<int>(v) - 1);
  }
  return out;
}

CellRule parse_rule(io::Section s, const std::string& pattern_key, const std::string& exclude_key,
                    const tray::Tray* t) {
  CellRule r;
  const std::string p = s.choice(pattern_key, {"all", "every_other_row", "every_other_column", "checkerboard"}, "all");
  r.pattern = p == "every_other_row"      ? Pattern::kEveryOtherRow
              : p == "every_other_column" ? Pattern::kEveryOtherColumn
              : p == "checkerboard"       ? Pattern::kCheckerboard
                                          : Pattern::kAll;
  r.phase = static_cast<int>(s.integer("phase", 0, 0, 1));
  r.rows = parse_indices(s, "rows", t ? t->rows : 1000);
  r.cols = parse_indices(s, "columns", t ? t->cols : 1000);
  r.exclude = parse_cells(s, exclude_key, t);
  return r;
}

Axis parse_axis(io::Section s, double speed_mm_s, double acc_mm_s2, bool s_curve) {
  Axis a;
  if (s.has("time_table_distance_mm") || s.has("time_table_s")) {
    a.table_distance = s.quantities("time_table_distance_mm", u::mm, std::nullopt, Bounds::positive(), 1);
    a.table_time = s.quantities("time_table_s", u::s, std::nullopt, Bounds::positive(), 1);
    for (const char* k : {"speed_mm_per_s", "acceleration_mm_per_s2", "jerk_mm_per_s3"})
      if (s.has(k)) s.problem(k, "give either the limits or a recorded time table, not both");
    return a;
  }
  a.limits.speed = s.quantity("speed_mm_per_s", u::mm_per_s, speed_mm_s * 1e-3, Bounds::positive());
  a.limits.acceleration = s.quantity("acceleration_mm_per_s2", u::mm_per_s2, acc_mm_s2 * 1e-3, Bounds::positive());
  if (s_curve)
    a.limits.jerk = s.quantity("jerk_mm_per_s3", kMmPerS3, 20.0, Bounds::positive());
  else if (s.has("jerk_mm_per_s3"))
    s.problem("jerk_mm_per_s3", "a jerk limit needs gantry.profile = \"s_curve\"");
  return a;
}

// Records a problem at a dotted key ("gantry.x.acceleration_mm_per_s2").
void problem_at(io::Section root, const std::string& key, const std::string& msg, const std::string& hint) {
  io::Section s = root;
  std::string rest = key;
  for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1))
    s = s.section(rest.substr(0, dot));
  s.problem(rest, msg, hint);
}

std::string axis_text(const Axis& a, bool s_curve) {
  if (a.recorded()) return fmt::format("recorded table, {} points", a.table_distance.size());
  std::string t = fmt::format("{:.0f} mm/s, {:.0f} mm/s²", to_mm(a.limits.speed), to_mm(a.limits.acceleration));
  if (s_curve) t += fmt::format(", {:.0f} mm/s³", to_mm(a.limits.jerk));
  return t;
}

}  // namespace

ThinStudy parse_study(io::Study& st, const DriveReader& drive) {
  ThinStudy r;
  JobSpec& j = r.spec;
  io::Section root = st.root();
  r.title = root.string("title", "thinning job");
  const auto user = tray::parse_user_trays(root);

  // The trays and their rules.
  io::Section src = root.section("source"), tgt = root.section("target");
  const tray::Tray* ts = tray::resolve_tray(src, "tray", src.string("tray", "seed001_128"), user);
  const tray::Tray* tt = tray::resolve_tray(tgt, "tray", tgt.string("tray", "seed001_72"), user);
  if (ts) j.source.tray = *ts;
  if (tt) j.target.tray = *tt;
  j.source.x = src.quantity("x_mm", u::mm, 0.0);
  j.source.y = src.quantity("y_mm", u::mm, 0.0);
  j.target.x = tgt.quantity("x_mm", u::mm, 0.0);
  j.target.y = tgt.quantity("y_mm", u::mm, (ts ? ts->width : 0.28) + 0.05);
  j.pick = parse_rule(src, "pick", "empty_cells", ts);
  j.fill = parse_rule(tgt, "fill", "filled_cells", tt);
  j.plan.source_stride = static_cast<int>(src.integer("stride", 1, 1, 100));
  j.plan.target_stride = static_cast<int>(tgt.integer("stride", 1, 1, 100));

  // The end-effector: fingers on the cam, the cam's motor.
  io::Section ee = root.section("end_effector");
  j.machine.fingers = static_cast<int>(ee.integer("fingers", 2, 1, 64));
  j.plan.fingers = j.machine.fingers;
  j.plan.axis = ee.choice("axis", {"long", "short"}, "long") == "short" ? FingerAxis::kShort : FingerAxis::kLong;
  j.machine.spacing_start = ee.choice("spacing_start", {"after_rise", "with_rise"}, "after_rise") == "with_rise"
                                ? SpacingStart::kWithRise
                                : SpacingStart::kAfterRise;
  const DriveReading dr = drive(root);
  r.drive_origin = dr.origin;
  j.machine.drive = dr.drive;

  // The pen cylinders.
  io::Section cy = root.section("cylinder");
  j.machine.cylinder.stroke = cy.quantity("stroke_mm", u::mm, 0.050, Bounds::positive());
  j.machine.cylinder.extend_speed = cy.quantity("extend_speed_mm_per_s", u::mm_per_s, 0.1, Bounds::positive());
  j.machine.cylinder.retract_speed =
      cy.quantity("retract_speed_mm_per_s", u::mm_per_s, j.machine.cylinder.extend_speed, Bounds::positive());
  j.machine.cylinder.delay = cy.quantity("delay_s", u::s, 0.0, Bounds::non_negative());

  // The gantry.
  io::Section g = root.section("gantry");
  const bool s_curve = g.choice("profile", {"trapezoid", "s_curve"}, "trapezoid") == "s_curve";
  j.machine.gantry.x = parse_axis(g.section("x"), 250.0, 1000.0, s_curve);
  j.machine.gantry.y = parse_axis(g.section("y"), 250.0, 1000.0, s_curve);
  j.machine.gantry.z = parse_axis(g.section("z"), 150.0, 1000.0, s_curve);
  j.machine.gantry.travel_height = g.quantity("travel_height_mm", u::mm, 0.06, Bounds::positive());
  j.machine.gantry.pick_depth = g.quantity("pick_depth_mm", u::mm, 0.0, Bounds::non_negative());
  j.machine.gantry.place_depth = g.quantity("place_depth_mm", u::mm, 0.0, Bounds::non_negative());
  j.machine.gantry.home = {g.quantity("home_x_mm", u::mm, 0.0), g.quantity("home_y_mm", u::mm, 0.0)};
  j.machine.gantry.return_home = g.boolean("return_home", true);

  io::Section job = root.section("job");
  j.plan.plants = static_cast<int>(job.integer("plants", 0, 0, 1000000));
  j.route_passes = static_cast<int>(job.integer("route_passes", 200, 1, 100000));

  // The paper's figures for the comparison.
  io::Section p = root.section("paper");
  if (p.has("plants_per_min")) r.paper.plants_per_min = p.number("plants_per_min", std::nullopt, Bounds::positive());
  r.paper.plants_tested = static_cast<int>(p.integer("plants_tested", 0, 0, 1000000));
  r.paper.plants_transplanted = static_cast<int>(p.integer("plants_transplanted", 0, 0, r.paper.plants_tested));
  if (p.has("success_rate_percent"))
    r.paper.success_percent = p.number("success_rate_percent", std::nullopt, Bounds::closed(0.0, 100.0));
  r.paper.given = p.strings("given", std::vector<std::string>{});

  // Checks across keys (only on a spec whose parts all parsed).
  if (st.problems().empty() && ts && tt)
    for (const auto& q : validate(j)) problem_at(root, q.key, q.message, q.hint);

  // The inputs as used, each from the paper or assumed.
  const auto& m = j.machine;
  auto add = [&](std::string key, std::string what, std::string value) {
    bool given = false;
    for (const auto& k : r.paper.given) given = given || key == k || key.rfind(k + ".", 0) == 0;
    r.inputs.push_back({std::move(key), std::move(what), std::move(value), given});
  };
  add("source.tray", "source tray",
      fmt::format("{} (pitch {:.2f} mm)", j.source.tray.name, to_mm(axis_pitch(j.source.tray, j.plan.axis))));
  add("target.tray", "target tray",
      fmt::format("{} (pitch {:.2f} mm)", j.target.tray.name, to_mm(axis_pitch(j.target.tray, j.plan.axis))));
  add("target.y_mm", "tray layout: target tray offset",
      fmt::format("{:.0f}, {:.0f} mm", to_mm(j.target.x - j.source.x), to_mm(j.target.y - j.source.y)));
  add("end_effector.fingers", "fingers", fmt::format("{}", m.fingers));
  add("cam", "cam: spacing range, followers",
      fmt::format("{:.1f}–{:.1f} mm, {} followers", to_mm(m.drive.min_spacing), to_mm(m.drive.max_spacing),
                  m.drive.followers));
  add(dr.speed_key, "cam motor speed", r.drive_origin);
  add("cam_drive.acceleration_rad_per_s2", "cam motor acceleration",
      std::isinf(m.drive.motor.acceleration) ? std::string("unlimited (full-speed start)")
                                             : fmt::format("{:.1f} rad/s²", m.drive.motor.acceleration));
  add("cylinder.stroke_mm", "pen cylinder stroke", fmt::format("{:.0f} mm", to_mm(m.cylinder.stroke)));
  add("cylinder.extend_speed_mm_per_s", "pen cylinder speed (extend / retract)",
      fmt::format("{:.0f} / {:.0f} mm/s", to_mm(m.cylinder.extend_speed), to_mm(m.cylinder.retract_speed)));
  add("cylinder.delay_s", "valve delay per stroke", fmt::format("{:.3f} s", m.cylinder.delay));
  add("gantry.x", "gantry X", axis_text(m.gantry.x, s_curve));
  add("gantry.y", "gantry Y", axis_text(m.gantry.y, s_curve));
  add("gantry.z", "gantry Z", axis_text(m.gantry.z, s_curve));
  add("gantry.travel_height_mm", "travel height above the pick height",
      fmt::format("{:.0f} mm", to_mm(m.gantry.travel_height)));
  add("end_effector.spacing_start", "spacing change starts",
      m.spacing_start == SpacingStart::kAfterRise ? "after the rise" : "with the rise");
  return r;
}

SweepSpec parse_sweep(io::Section root, bool required) {
  SweepSpec w;
  io::Section s = root.section("sweep", required);
  for (io::Section c : s.sections("curve")) {
    SweepCurve k;
    k.name = c.string("name");
    k.keys = c.strings("keys");
    k.values = c.numbers("values", std::nullopt, {}, 2);
    k.label = c.string("label", k.name);
    if (k.keys.empty()) c.problem("keys", "no study key to vary", "keys = [\"gantry.x.speed_mm_per_s\"]");
    w.curves.push_back(std::move(k));
  }
  io::Section d = s.section("design");
  w.design = d.choice("design", {"box_behnken", "factorial", "face_centred", "none"}, "box_behnken");
  w.centre_points = static_cast<int>(d.integer("centre_points", 1, 1, 20));
  for (io::Section f : s.sections("factor")) {
    SweepFactor k;
    k.name = f.string("name");
    k.keys = f.strings("keys");
    k.unit = f.string("unit", "");
    k.low = f.number("low");
    k.high = f.number("high");
    if (!(k.high > k.low)) f.problem("high", fmt::format("high {} must exceed low {}", k.high, k.low));
    w.factors.push_back(std::move(k));
  }
  const auto nf = static_cast<int>(w.factors.size());
  if (w.design == "box_behnken" && nf > 0 && (nf < 3 || nf > 7))
    d.problem("design", fmt::format("a Box-Behnken design needs 3 to 7 factors, {} given", nf),
              "design = \"face_centred\"");
  if (w.design != "none" && nf == 0 && !w.curves.empty()) w.design = "none";
  return w;
}

}  // namespace tdk::thin
