#pragma once
// The two-way progressive feeding device of seed 003 (Hu et al. 2022): a frame of rows of
// substrate blocks is pushed sideways, one row at a time, onto a belt conveyor per line (the
// lateral stage); stop bars release the row, the belt carries the blocks under an upper guide rod
// to the pick-up point (the longitudinal stage), where the pick-up device takes one block per
// cycle. FeedSpec holds everything a study gives; every field is SI (m, s, rad, N, kg).
#include <cstdint>
#include <string>

namespace tdk::feeding {

/// The substrate blocks (seed 003, section 2.1) and their spread.
struct BlockSpec {
  double edge = 0.040;         ///< L, edge used by the limits, m (paper: 40 mm)
  double edge_min = 0.0390;    ///< smallest edge, m (blocks drawn uniform in [min, max])
  double edge_max = 0.0425;    ///< largest edge, m
  double mass = 0.085;         ///< m, mass used by the limits, kg (paper: 0.085 kg)
  double mass_mean = 0.08537;  ///< mean mass of the population, kg (85.37 g)
  double mass_cv = 0.0818;     ///< coefficient of variation of the mass (8.18 %)
  double mu_tray = 0.587;      ///< μ1, block on the steel tray
  double mu_belt = 0.754;      ///< μ2, block on the PVC belt
  double mu_rod = 0.494;       ///< μ3, block on the stainless guide rod
  double friction_cv = 0.05;   ///< CV of every friction coefficient (simulation)
  double yield_force = 92.24;  ///< F', yield force of a block, N
  double yield_cv = 0.10;      ///< CV of the yield force (simulation)
  double lean_sd = 0.0524;     ///< sd of a block's forward lean on the belt, rad (3°; simulation)
};

/// The device: lateral stage, stop-bar linkage, longitudinal stage.
struct DeviceSpec {
  double gravity = 9.8;                            ///< g, m/s² (the notes use 9.8)
  double tilt = 0.5235987755982988;                ///< α, device against the horizontal, rad (30°)
  double tray_length = 0.340;                      ///< L_M, m
  double partition_spacing = 0.045;                ///< L_G, m (also the lateral push stroke per row)
  int frame_rows = 6;                              ///< rows in one frame
  int blocks_per_row = 8;                          ///< n
  double frame_bottom_height = 0.0107;             ///< d, frame bottom above the tray floor, m
  double partition_height = 0.050;                 ///< frame partition height, m (section 2.2: 50 mm)
  double lateral_acceleration = 0.04;              ///< a, peak lateral push acceleration, m/s²
  double lateral_speed = 0.040;                    ///< top lateral push speed, m/s (section 3.1.1: 40 mm/s)
  std::string push_law = "constant_acceleration";  ///< motion law of the push (motion-law engine)
  double arm_length = 0.040;                       ///< L_x, stop-bar rotating arm, m
  double arm_angle = 0.5235987755982988;           ///< θ, arm against the Y axis when closed, rad (30°)
  double slot_lower = 0.015;                       ///< L_D1, pin start to the lower slot end, m
  double slot_upper = 0.025;                       ///< L_D2, pin start to the upper slot end, m
  double rod_height = 0.050;                       ///< L_s, upper guide rod above the belt, m
  double belt_block_tilt = 0.0;                    ///< γ in eq. (5)/(6), the block's lean for the limit, rad
  double conveyor_length = 0.490;                  ///< L_k, stop bar to pick-up point, m
  int conveyor_blocks = 12;                        ///< n', most blocks on one belt
  double conveyor_speed = 0.140;                   ///< v2, m/s
  double interval = 5.0;                           ///< t, lateral push interval, s
  double stop_bar_time = 0.2;                      ///< stop bars opening or closing, s (simulation)
  int lines = 4;                                   ///< conveyor lines, each fed from its own frame
};

/// The pick-up device.
struct PickupSpec {
  double rate = 50.0 / 60.0;    ///< picks per line per second (50 plants/row/min)
  double lead_fraction = 0.5;   ///< a block must be in place this fraction of a cycle before the grip (eq. 8: T/2)
  double clear_time = 0.30;     ///< time the picker needs to lift a block clear, s (assumed; paper gives none)
  double jam_clear_time = 2.0;  ///< time to clear a block jammed under the guide rod, s (assumed)
};

/// The paper's printed variants, each off by default (tdk follows the equations).
struct PaperVariants {
  bool eq2_as_printed = false;  ///< d_max from eq. (2) as printed (n kept, bracket sin α − (1+μ1)cos α)
  bool slot_cos45 = false;      ///< L_D2 lower bound L_x(cos θ − cos 45°), as the paper's 6.36 mm implies
};

/// How the simulation balances a pushed block (eq. 1).
enum class PushModel {
  kFloorSupport,  ///< supports as supports, restoring moment N·L/2 (feeding::push_balance); tips near d = 28 mm
  kAsPrinted,     ///< eq. (1) as printed (feeding::tip_height_max): μ1 inside the supports; tips near d = 94 mm
};

/// The simulation.
struct SimSpec {
  int replicates = 100;                       ///< independent frame loads
  int frames = 1;                             ///< frames loaded one after the other in one replicate
  PushModel push = PushModel::kFloorSupport;  ///< the lateral push's moment balance
};

struct FeedSpec {
  BlockSpec block;
  DeviceSpec device;
  PickupSpec pickup;
  PaperVariants paper;
  SimSpec sim;

  /// Pick-up cycle T, s.
  double pick_period() const { return 1.0 / pickup.rate; }
};

}  // namespace tdk::feeding
