#include "tdk/feeding/study.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "tdk/feeding/limits.hpp"
#include "tdk/feeding/push.hpp"

namespace tdk::feeding {

namespace u = units;

namespace {
Problem at_key(std::string key, std::string message, std::string hint) {
  Problem p;
  p.key = std::move(key);
  p.message = std::move(message);
  p.hint = std::move(hint);
  return p;
}
}  // namespace

std::vector<Problem> validate(const FeedSpec& s) {
  std::vector<Problem> out;
  const BlockSpec& B = s.block;
  if (B.edge_min > B.edge_max)
    out.push_back(at_key("block.edge_min_mm",
                         fmt::format("edge_min_mm = {:.4g} is larger than edge_max_mm = {:.4g}", u::to_mm(B.edge_min),
                                     u::to_mm(B.edge_max)),
                         "swap the two values"));
  return out;
}

std::vector<Problem> validate_for_simulation(const FeedSpec& s) {
  std::vector<Problem> out;
  const DeviceSpec& D = s.device;
  const double a1 = belt_acceleration(s.block.mu_belt, D.tilt, D.gravity);
  if (a1 <= 0.0)
    out.push_back(at_key("device.tilt_deg",
                         fmt::format("tilt_deg = {:.4g}: the belt cannot carry a block, a1 = g(μ2 cos α − sin α) = "
                                     "{:.4g} m/s² (eq. 8)",
                                     u::to_deg(D.tilt), a1),
                         fmt::format("keep the tilt below arctan μ2 = {:.4g}° or raise block.friction_belt",
                                     u::to_deg(tilt_max(s.block.mu_belt)))));
  const double row = D.blocks_per_row * s.block.edge_max;
  if (row > D.tray_length * (1.0 + 1e-12))
    out.push_back(at_key("device.blocks_per_row",
                         fmt::format("blocks_per_row = {}: {} blocks of up to {:.4g} mm need {:.4g} mm, above the "
                                     "tray length {:.4g} mm (eq. 3)",
                                     D.blocks_per_row, D.blocks_per_row, u::to_mm(s.block.edge_max), u::to_mm(row),
                                     u::to_mm(D.tray_length)),
                         fmt::format("at most {} blocks per row", static_cast<int>(D.tray_length / s.block.edge_max))));
  if (s.block.edge_max > D.partition_spacing)
    out.push_back(at_key("device.partition_spacing_mm",
                         fmt::format("partition_spacing_mm = {:.4g}: below the largest block edge {:.4g} mm",
                                     u::to_mm(D.partition_spacing), u::to_mm(s.block.edge_max)),
                         "eq. (1): L ≤ L_G ≤ √2·L"));
  return out;
}

namespace {
// Records each problem at its dotted key ("device.tilt_deg") in the study.
void record(io::Section root, const std::vector<Problem>& problems) {
  for (const Problem& p : problems) {
    const auto dot = p.key.find('.');
    root.section(p.key.substr(0, dot)).problem(p.key.substr(dot + 1), p.message, p.hint);
  }
}

bool overridden(const FeedParseOptions& opt, const std::string& key) {
  return std::find(opt.overridden.begin(), opt.overridden.end(), key) != opt.overridden.end();
}

// The paper prints "40 m/s²" in section 2.2 and "40 mm/s" in section 3.1.1: the unit of a is
// therefore always explicit, and one of the two keys is read. A command-line value of one unit
// replaces the study's value of the other.
double lateral_acceleration(io::Section d, const FeedParseOptions& opt, double def) {
  const std::string k_mm = "lateral_acceleration_mm_per_s2", k_m = "lateral_acceleration_m_per_s2";
  bool a_mm = d.has(k_mm), a_m = d.has(k_m);
  if (a_mm && a_m) {
    const bool o_mm = overridden(opt, "device." + k_mm), o_m = overridden(opt, "device." + k_m);
    if (o_mm != o_m) {
      d.accept(o_mm ? k_m : k_mm);
      (o_mm ? a_m : a_mm) = false;
    } else {
      d.problem(k_m, "both lateral_acceleration_mm_per_s2 and lateral_acceleration_m_per_s2 given", "keep one");
    }
  }
  const io::Bounds pos = io::Bounds::positive();
  if (a_m) return d.quantity(k_m, u::m_per_s2, std::nullopt, pos);
  return d.quantity(k_mm, u::mm_per_s2, def, pos);
}

void parse_block(io::Section root, BlockSpec& B) {
  using io::Bounds;
  const Bounds pos = Bounds::positive(), nonneg = Bounds::non_negative();
  // [block]: the substrate blocks (seed 003, section 2.1).
  io::Section b = root.section("block");
  B.edge = b.quantity("edge_mm", u::mm, B.edge, pos);
  B.edge_min = b.quantity("edge_min_mm", u::mm, B.edge_min, pos);
  B.edge_max = b.quantity("edge_max_mm", u::mm, B.edge_max, pos);
  B.mass = b.quantity("mass_g", u::g, B.mass, pos);
  B.mass_mean = b.quantity("mass_mean_g", u::g, B.mass_mean, pos);
  B.mass_cv = b.quantity("mass_cv_percent", u::percent, B.mass_cv, Bounds::closed(0.0, 0.5));
  B.mu_tray = b.number("friction_tray", B.mu_tray, nonneg);
  B.mu_belt = b.number("friction_belt", B.mu_belt, nonneg);
  B.mu_rod = b.number("friction_rod", B.mu_rod, nonneg);
  B.friction_cv = b.quantity("friction_cv_percent", u::percent, B.friction_cv, Bounds::closed(0.0, 0.5));
  B.yield_force = b.quantity("yield_force_N", u::N, B.yield_force, pos);
  B.yield_cv = b.quantity("yield_force_cv_percent", u::percent, B.yield_cv, Bounds::closed(0.0, 0.5));
  B.lean_sd = b.quantity("lean_sd_deg", u::deg, B.lean_sd, Bounds::closed(0.0, u::kPi / 8.0));
}

void parse_device(io::Section root, const FeedParseOptions& opt, DeviceSpec& D) {
  using io::Bounds;
  const Bounds pos = Bounds::positive(), nonneg = Bounds::non_negative();
  // [device]: lateral stage, stop-bar linkage, longitudinal stage.
  io::Section d = root.section("device");
  D.gravity = d.quantity("gravity_m_per_s2", u::m_per_s2, D.gravity, pos);
  D.tilt = d.quantity("tilt_deg", u::deg, D.tilt, Bounds::open(0.0, u::kPi / 2.0));
  D.tray_length = d.quantity("tray_length_mm", u::mm, D.tray_length, pos);
  D.partition_spacing = d.quantity("partition_spacing_mm", u::mm, D.partition_spacing, pos);
  D.frame_rows = static_cast<int>(d.integer("frame_rows", D.frame_rows, 1, 1000));
  D.blocks_per_row = static_cast<int>(d.integer("blocks_per_row", D.blocks_per_row, 1, 1000));
  D.frame_bottom_height = d.quantity("frame_bottom_height_mm", u::mm, D.frame_bottom_height, nonneg);
  D.partition_height = d.quantity("partition_height_mm", u::mm, D.partition_height, pos);
  D.lateral_acceleration = lateral_acceleration(d, opt, D.lateral_acceleration);
  D.lateral_speed = d.quantity("lateral_speed_mm_per_s", u::mm_per_s, D.lateral_speed, pos);
  D.push_law = d.choice("push_law", push_law_names(), D.push_law);
  D.arm_length = d.quantity("arm_length_mm", u::mm, D.arm_length, pos);
  D.arm_angle = d.quantity("arm_angle_deg", u::deg, D.arm_angle, Bounds::open(0.0, u::kPi / 2.0));
  D.slot_lower = d.quantity("slot_lower_mm", u::mm, D.slot_lower, nonneg);
  D.slot_upper = d.quantity("slot_upper_mm", u::mm, D.slot_upper, nonneg);
  D.rod_height = d.quantity("rod_height_mm", u::mm, D.rod_height, pos);
  D.belt_block_tilt = d.quantity("belt_block_tilt_deg", u::deg, D.belt_block_tilt, Bounds::closed(0.0, u::kPi / 4.0));
  D.conveyor_length = d.quantity("conveyor_length_mm", u::mm, D.conveyor_length, pos);
  D.conveyor_blocks = static_cast<int>(d.integer("conveyor_blocks", D.conveyor_blocks, 1, 1000));
  D.conveyor_speed = d.quantity("conveyor_speed_mm_per_s", u::mm_per_s, D.conveyor_speed, pos);
  D.interval = d.quantity("interval_s", u::s, D.interval, nonneg);
  D.stop_bar_time = d.quantity("stop_bar_time_s", u::s, D.stop_bar_time, nonneg);
  D.lines = static_cast<int>(d.integer("lines", D.lines, 1, 64));
}

void parse_pickup_paper_simulate(io::Section root, FeedSpec& s) {
  using io::Bounds;
  const Bounds nonneg = Bounds::non_negative(), pos = Bounds::positive();
  // [pickup]: the pick-up device.
  io::Section p = root.section("pickup");
  PickupSpec& P = s.pickup;
  P.rate = p.quantity("rate_per_min", u::per_min, P.rate, pos);
  P.lead_fraction = p.number("lead_fraction", P.lead_fraction, Bounds::closed(0.0, 1.0));
  P.clear_time = p.quantity("clear_time_s", u::s, P.clear_time, nonneg);
  P.jam_clear_time = p.quantity("jam_clear_time_s", u::s, P.jam_clear_time, nonneg);

  // [paper]: the paper's printed variants (off by default).
  io::Section v = root.section("paper");
  s.paper.eq2_as_printed = v.boolean("eq2_as_printed", s.paper.eq2_as_printed);
  s.paper.slot_cos45 = v.boolean("slot_cos45", s.paper.slot_cos45);

  // [simulate]
  io::Section m = root.section("simulate");
  s.sim.replicates = static_cast<int>(m.integer("replicates", s.sim.replicates, 1, 1000000));
  s.sim.frames = static_cast<int>(m.integer("frames", s.sim.frames, 1, 1000));
  const std::string push = m.choice("push_balance", {"floor_support", "as_printed"},
                                    s.sim.push == PushModel::kAsPrinted ? "as_printed" : "floor_support");
  s.sim.push = push == "as_printed" ? PushModel::kAsPrinted : PushModel::kFloorSupport;
}

}  // namespace

FeedSpec parse_feed_spec(io::Section root, const FeedParseOptions& opt) {
  FeedSpec s;
  parse_block(root, s.block);
  parse_device(root, opt, s.device);
  parse_pickup_paper_simulate(root, s);
  record(root, validate(s));
  if (opt.for_simulation) record(root, validate_for_simulation(s));
  return s;
}

}  // namespace tdk::feeding
