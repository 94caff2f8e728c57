#pragma once
// The [dem] study header the DEM tests share: time step, duration, record interval, skin, domain,
// gravity, a soil (and optionally a steel) material and their contact pairs. Each test appends its
// own particles, walls and model keys to the returned text.
//
//   const std::string toml = tdk::test::dem_header({.duration_s = 0.01}) + "[[dem.particles]]\n...";
#include <array>
#include <optional>
#include <string>

#include <fmt/format.h>

namespace tdk::test {

struct DemHeader {
  double time_step_s = 5e-6;
  double duration_s = 0.001;
  double record_interval_s = 0.001;
  double skin_mm = 0.3;
  std::array<double, 3> domain_min_mm{-10, -10, -2};
  std::array<double, 3> domain_max_mm{10, 10, 20};
  std::optional<std::array<double, 3>> gravity_m_per_s2 = {};  ///< none: the study's default
  bool steel = true;                                           ///< a second material "steel" and the soil–steel pair
  double restitution = 0.5;                                    ///< of both pairs
  std::string soil_pair_keys = {};   ///< more keys of the soil–soil pair ("rolling = \"cdt\"\n")
  std::string steel_pair_keys = {};  ///< more keys of the soil–steel pair
  std::string dem_keys = {};         ///< more keys of [dem] ("impact_speed_m_per_s = 0.5\n")
};

inline std::string dem_header(const DemHeader& h = {}) {
  auto vec = [](const std::array<double, 3>& v) { return fmt::format("[{:g}, {:g}, {:g}]", v[0], v[1], v[2]); };
  std::string s = fmt::format(
      "[dem]\ntime_step_s = {:g}\nduration_s = {:g}\nrecord_interval_s = {:g}\nskin_mm = {:g}\n"
      "domain_min_mm = {}\ndomain_max_mm = {}\n",
      h.time_step_s, h.duration_s, h.record_interval_s, h.skin_mm, vec(h.domain_min_mm), vec(h.domain_max_mm));
  if (h.gravity_m_per_s2) s += "gravity_m_per_s2 = " + vec(*h.gravity_m_per_s2) + "\n";
  s += h.dem_keys;
  s += "\n[[dem.material]]\nname = \"soil\"\ndensity_kg_per_m3 = 1500\nyoungs_modulus_MPa = 5\npoisson_ratio = 0.3\n";
  if (h.steel)
    s += "\n[[dem.material]]\nname = \"steel\"\ndensity_kg_per_m3 = 7800\nyoungs_modulus_MPa = 200000\n"
         "poisson_ratio = 0.3\n";
  s += fmt::format("\n[[dem.pair]]\nmaterials = [\"soil\", \"soil\"]\nrestitution = {:g}\n{}", h.restitution,
                   h.soil_pair_keys);
  if (h.steel)
    s += fmt::format("\n[[dem.pair]]\nmaterials = [\"soil\", \"steel\"]\nrestitution = {:g}\n{}", h.restitution,
                     h.steel_pair_keys);
  return s + "\n";
}

}  // namespace tdk::test
