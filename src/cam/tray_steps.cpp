// Pitch steps between trays against the cam's spacing steps, and a cam sized to match them.
#include "tdk/cam/tray_steps.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tdk/cam/study.hpp"
#include "tdk/core/units.hpp"
#include "tdk/tray/study.hpp"

namespace tdk::cam {

namespace u = tdk::units;
using u::to_deg;
using u::to_mm;

TrayStepsSpec parse_tray_steps(io::Study& st) {
  TrayStepsSpec sp;
  io::Section root = st.root();
  sp.user = tray::parse_user_trays(root);
  sp.base = parse_geometry(root.section("cam"));
  io::Section s = root.section("steps", true);
  const auto from = s.strings("from");
  const auto to = s.strings("to");
  sp.side = s.choice("side", {"long", "short"}, tray::to_string(sp.side)) == std::string("short") ? tray::Side::kShort
                                                                                                  : tray::Side::kLong;
  if (s.has("cam_spacing_steps_mm")) sp.cam_steps = s.quantities("cam_spacing_steps_mm", u::mm);
  sp.tolerance = s.quantity("mismatch_tolerance_mm", u::mm, sp.tolerance, io::Bounds::non_negative());
  if (from.size() != to.size())
    s.problem("to", fmt::format("{} 'from' trays but {} 'to' trays", from.size(), to.size()));
  if (!sp.cam_steps.empty() && sp.cam_steps.size() != from.size())
    s.problem("cam_spacing_steps_mm", fmt::format("{} steps for {} tray pairs", sp.cam_steps.size(), from.size()));
  for (std::size_t i = 0; i < std::min(from.size(), to.size()); ++i) {
    const bool ok = tray::resolve_tray(s, "from", from[i], sp.user) != nullptr;
    if (tray::resolve_tray(s, "to", to[i], sp.user) && ok) sp.pairs.emplace_back(from[i], to[i]);
  }
  return sp;
}

namespace {

// The cam that matches the trays exactly: s = 0 at the smallest pitch, lift to the largest (the
// base cam's law and radius), with the follower position and cam angle of every tray.
void size_cam(const TrayStepsSpec& sp, TrayStepsResult& r) {
  std::vector<double> pitches;
  for (const auto& s : r.steps) pitches.insert(pitches.end(), {s.pitch_from, s.pitch_to});
  r.positions = Table({"tray", "pitch_mm", "follower_s_mm", "cam_angle_deg"});
  const auto [mn, mx] = std::minmax_element(pitches.begin(), pitches.end());
  if (pitches.empty() || !(*mx > *mn)) return;
  r.sized = true;
  r.sized_cam = sp.base;
  r.sized_cam.min_spacing = *mn;
  r.sized_cam.lift = 0.5 * (*mx - *mn);
  std::vector<std::string> seen;
  for (const auto& [from, to] : sp.pairs)
    for (const std::string& name : {from, to}) {
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
      seen.push_back(name);
      const double p = tray::pitch(*tray::find_tray(name, sp.user), sp.side);
      const double sl = lift_for_spacing(r.sized_cam, p);
      r.positions.add_row({name, to_mm(p), to_mm(sl), to_deg(angle_for_lift(r.sized_cam, sl))});
    }
  r.sized_pressure_angle = pressure_angle_peaks(r.sized_cam)[0].angle;
  r.checks.add(make_check(
      "tray.sized_cam_pressure_angle", "sized cam: max pressure angle at r_m ≤ [φ]", "deg",
      to_deg(r.sized_pressure_angle), -INFINITY, to_deg(r.sized_cam.pressure_angle_limit),
      fmt::format("lift {:.3f} mm on r_m = {:.2f} mm", to_mm(r.sized_cam.lift), to_mm(mean_radius(r.sized_cam)))));
}

}  // namespace

TrayStepsResult run_tray_steps(const TrayStepsSpec& sp) {
  TrayStepsResult r;
  const bool long_side = sp.side == tray::Side::kLong;
  for (std::size_t i = 0; i < sp.pairs.size(); ++i) {
    const tray::Tray& a = *tray::find_tray(sp.pairs[i].first, sp.user);
    const tray::Tray& b = *tray::find_tray(sp.pairs[i].second, sp.user);
    const auto ps = tray::pitch_step(a, b);
    TrayStep s{ps.from,
               ps.to,
               tray::pitch(a, sp.side),
               tray::pitch(b, sp.side),
               long_side ? ps.step_long : ps.step_short,
               long_side ? ps.step_short : ps.step_long,
               sp.cam_steps.empty() ? NAN : sp.cam_steps[i]};
    if (!sp.cam_steps.empty())
      r.checks.add(make_check(fmt::format("tray.step_{}_{}", s.from, s.to),
                              fmt::format("cam spacing step {} → {} matches the pitch step", s.from, s.to), "mm",
                              to_mm(s.cam_step - s.step), -to_mm(sp.tolerance), to_mm(sp.tolerance),
                              "mismatch = cam step − pitch step"));
    r.steps.push_back(s);
  }
  size_cam(sp, r);
  return r;
}

}  // namespace tdk::cam
