// `tdk tray`: the plug-tray catalogue and the pitch steps a spacing cam must make (seed 001).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "tdk/cam/study.hpp"
#include "tdk/cam/tray_steps.hpp"
#include "tdk/core/text.hpp"
#include "tdk/core/units.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/figure.hpp"
#include "tdk/tray/study.hpp"

namespace tdk::app {
namespace {

using io::Bounds;
using nlohmann::json;
namespace u = tdk::units;
using u::to_deg;
using u::to_mm;

double opt_mm(const std::optional<double>& v) { return v ? to_mm(*v) : NAN; }

Table tray_table(const std::vector<tray::Tray>& trays) {
  Table t({"name", "label", "cells", "rows", "cols", "length_mm", "width_mm", "pitch_long_mm", "pitch_short_mm",
           "cell_top_mm", "cell_bottom_mm", "depth_mm", "ridge_eq7_deg", "ridge_measured_deg", "source"});
  for (const auto& x : trays)
    t.add_row({x.name, x.label, static_cast<long long>(x.cells), static_cast<long long>(x.rows),
               static_cast<long long>(x.cols), to_mm(x.length), to_mm(x.width),
               to_mm(tray::pitch(x, tray::Side::kLong)), to_mm(tray::pitch(x, tray::Side::kShort)), opt_mm(x.cell_top),
               opt_mm(x.cell_bottom), opt_mm(x.depth), x.has_cell_geometry() ? to_deg(tray::ridge_angle(x)) : NAN,
               x.ridge_measured ? to_deg(*x.ridge_measured) : NAN, x.source});
  return t;
}

std::vector<tray::Tray> all_trays(const std::vector<tray::Tray>& user) {
  std::vector<tray::Tray> v = user;
  for (const auto& t : tray::catalogue()) v.push_back(t);
  return v;
}

VerbResult tray_list(VerbContext& ctx) {
  io::Study& st = ctx.study;
  const auto user = tray::parse_user_trays(st.root());
  // A tray study may also hold what `tray steps` reads; `list` checks it the same way and ignores it.
  {
    io::Section root = st.root();
    cam::parse_geometry(root.section("cam"));
    io::Section steps = root.section("steps");
    for (const auto& k : steps.keys()) steps.accept(k);
  }
  st.finish();
  const auto trays = all_trays(user);
  const Table t = tray_table(trays);
  VerbResult out;
  out.json = {{"capability", "tray list"}, {"trays", t.to_json()}};
  for (const auto& x : trays)
    out.text += fmt::format("{:<12} {:>4} cells {:>2}×{:<2} {:>5.0f}×{:<4.0f} mm pitch {:6.2f} / {:6.2f} mm{}\n",
                            x.name, x.cells, x.rows, x.cols, to_mm(x.length), to_mm(x.width),
                            to_mm(tray::pitch(x, tray::Side::kLong)), to_mm(tray::pitch(x, tray::Side::kShort)),
                            x.has_cell_geometry()
                                ? fmt::format(", cell {:.0f}/{:.0f}/{:.0f} mm, θ = {:.2f}°", to_mm(*x.cell_top),
                                              to_mm(*x.cell_bottom), to_mm(*x.depth), to_deg(tray::ridge_angle(x)))
                                : std::string());
  out.section = report::Section("tray_list", "Plug-tray catalogue");
  out.section.table(t, "Trays: pitch = footprint/count unless measured; θ by eq. (7)", 5);
  ctx.out.csv("trays.csv", t);
  return out;
}

// The bar chart of the pitch steps, with the cam's steps beside them.
plot::Figure steps_figure(const cam::TrayStepsResult& r, const std::string& side) {
  std::vector<std::string> cats;
  std::vector<double> pv, cv;
  for (const auto& s : r.steps) {
    cats.push_back(s.from + " → " + s.to);
    pv.push_back(to_mm(s.step));
    if (std::isfinite(s.cam_step)) cv.push_back(to_mm(s.cam_step));
  }
  plot::Figure f("Spacing steps between trays", "tray change", "spacing step (mm)");
  f.bar(cats, pv, fmt::format("tray pitch step ({} side)", side));
  if (!cv.empty()) f.bar(cats, cv, "what the cam gives");
  f.ymin = 0;
  double top = 0.0;
  for (double v : pv) top = std::max(top, v);
  for (double v : cv) top = std::max(top, v);
  f.ymax = 1.35 * top;  // room for the legend above the bars
  return f;
}

VerbResult tray_steps(VerbContext& ctx) {
  const cam::TrayStepsSpec sp = cam::parse_tray_steps(ctx.study);
  ctx.study.finish();
  const cam::TrayStepsResult r = cam::run_tray_steps(sp);
  const std::string side = tray::to_string(sp.side);
  const bool with_cam = !sp.cam_steps.empty();

  VerbResult out;
  Table t({"from", "to", "pitch_from_mm", "pitch_to_mm", "pitch_step_mm", "pitch_step_other_side_mm", "cam_step_mm",
           "mismatch_mm"});
  json steps = json::array();
  for (const auto& s : r.steps) {
    const double cs = to_mm(s.cam_step), mismatch = to_mm(s.cam_step - s.step);
    t.add_row({s.from, s.to, to_mm(s.pitch_from), to_mm(s.pitch_to), to_mm(s.step), to_mm(s.other_side), cs, mismatch});
    steps.push_back({{"from", s.from},
                     {"to", s.to},
                     {"pitch_step_mm", to_mm(s.step)},
                     {"other_side_step_mm", to_mm(s.other_side)},
                     {"cam_step_mm", with_cam ? json(cs) : json(nullptr)},
                     {"mismatch_mm", with_cam ? json(mismatch) : json(nullptr)}});
    out.text += fmt::format(
        "{} → {}: pitch step {:.2f} mm ({} side){}\n", s.from, s.to, to_mm(s.step), side,
        with_cam ? fmt::format(", cam gives {:.2f} mm, mismatch {} mm", cs, signed_fixed(mismatch, 2)) : std::string());
  }
  json sized = json::object();
  if (r.sized) {
    sized = {{"min_spacing_mm", to_mm(r.sized_cam.min_spacing)},
             {"lift_mm", to_mm(r.sized_cam.lift)},
             {"pressure_angle_mean_deg", to_deg(r.sized_pressure_angle)},
             {"positions", r.positions.to_json()}};
    out.text += fmt::format("matching cam: spacing {:.2f} mm at s = 0, lift {:.3f} mm, pressure angle {:.2f}° at r_m\n",
                            to_mm(r.sized_cam.min_spacing), to_mm(r.sized_cam.lift), to_deg(r.sized_pressure_angle));
  }
  out.json = {{"capability", "tray steps"},
              {"side", side},
              {"steps", steps},
              {"sized_cam", sized},
              {"checks", r.checks.to_json()},
              {"pass", r.checks.all_pass()}};

  const plot::Figure f = steps_figure(r, side);
  out.section = report::Section("tray_steps", "Pitch steps between trays against the cam");
  out.section.figure(f.svg(), "Pitch steps between trays and the cam's spacing steps");
  out.section.table(t, "Pitch steps (mm)", 5);
  if (!r.positions.empty()) out.section.table(r.positions, "A cam sized to match the trays exactly", 5);
  out.section.checks(r.checks, "Matching");
  ctx.out.csv("steps.csv", t);
  if (!r.positions.empty()) ctx.out.csv("sized_cam.csv", r.positions);
  ctx.out.svg("steps.svg", f.svg());
  ctx.out.csv("checks.csv", r.checks.to_table());
  out.outcome = r.checks.all_pass() ? Outcome::kOk : Outcome::kFailsRequirements;
  return out;
}

}  // namespace

Capability make_tray_capability() {
  Capability c;
  c.name = "tray";
  c.help = "Plug trays: catalogue, pitch, ridge angle, and the pitch steps a spacing cam must make";
  c.report_title = "The cam end-effector paper (Cui et al. 2022): plug trays and spacing steps";
  c.verbs = {
      {.name = "list",
       .help = "The tray catalogue (China 540 × 280, Japan 300 × 590, the seed's trays) and the study's trays",
       .body = tray_list},
      {.name = "steps",
       .help = "Pitch steps between trays, against the cam's steps, and a cam sized to match",
       .flags = {key_flag("steps.side", "Pitch along the long or short side")},
       .body = tray_steps},
  };
  c.demo = {{"list", "seed001_trays.toml", "seed001_trays"}, {"steps", "seed001_trays.toml", "seed001_tray_steps"}};
  return c;
}

}  // namespace tdk::app
