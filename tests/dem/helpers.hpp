#pragma once
// Small scenes for the DEM tests: one material, optional floor, built in code.
#include <cmath>
#include <filesystem>
#include <numbers>

#include "common/paths.hpp"
#include "tdk/dem/engine.hpp"

namespace tdk::dem::test {

struct Scene {
  double density = 2500.0, youngs = 1e7, poisson = 0.3;
  double restitution = 0.5, friction = 0.5, rolling_friction = 0.0;
  bool cdt = false;
  Vec3 gravity{0, 0, 0};
  double dt = 1e-6, skin = 2e-4;
  Vec3 lo{-0.05, -0.05, -0.05}, hi{0.05, 0.05, 0.05};

  Model model(bool floor) const {
    Model m;
    m.materials = {Material{"m", density, youngs, poisson}};
    PairParams p;
    p.rolling = cdt ? RollingModel::kCdt : RollingModel::kNone;
    p.restitution = restitution;
    p.friction = friction;
    p.rolling_friction = rolling_friction;
    p.e_star = effective_modulus(m.materials[0], m.materials[0]);
    p.g_star = effective_shear_modulus(m.materials[0], m.materials[0]);
    m.pairs = {p};
    m.gravity = gravity;
    m.dt = dt;
    m.skin = skin;
    m.domain_lo = lo;
    m.domain_hi = hi;
    if (floor) m.walls = {PlaneWall{"floor", {0, 0, 0}, {0, 0, 1}, 0, {}}};
    finalize_model(m);
    return m;
  }
  double mass(double r) const { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }
};

/// The peer bed (shared/bench/settled_bed_20k.csv) beside or above the source tree; empty if absent.
inline std::filesystem::path peer_bed() {
  for (const char* up : {"..", "../.."}) {
    const auto p = std::filesystem::path(TDK_SOURCE_DIR) / up / "shared" / "bench" / "settled_bed_20k.csv";
    if (std::filesystem::exists(p)) return p;
  }
  return {};
}

}  // namespace tdk::dem::test
