#pragma once
// Units at the edges. Inside tdk everything is SI (m, s, rad, N, kg, Pa). A study-file key or a CSV
// header names its unit as a suffix (`outer_diameter_mm`, `speed_r_per_min`); Unit carries the
// suffix and the factor to SI, so a key and its conversion can never disagree.
#include <limits>
#include <numbers>
#include <string_view>

namespace tdk {

/// A named unit: `suffix` as it appears at the end of a key (without the underscore), `to_si` the
/// factor that turns a value in this unit into SI (value_si = value * to_si).
struct Unit {
  std::string_view suffix;
  double to_si;
};

namespace units {
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();  ///< "no value" in SI results
inline constexpr double kG = 9.80665;  ///< standard gravity, m/s^2 (studies may set their own g)

inline constexpr Unit m{"m", 1.0};
inline constexpr Unit mm{"mm", 1e-3};
inline constexpr Unit um{"um", 1e-6};
inline constexpr Unit rad{"rad", 1.0};
inline constexpr Unit deg{"deg", kPi / 180.0};
inline constexpr Unit s{"s", 1.0};
inline constexpr Unit ms{"ms", 1e-3};
inline constexpr Unit r_per_min{"r_per_min", 2.0 * kPi / 60.0};  ///< to rad/s
inline constexpr Unit per_min{"per_min", 1.0 / 60.0};            ///< to 1/s
inline constexpr Unit m_per_s{"m_per_s", 1.0};
inline constexpr Unit mm_per_s{"mm_per_s", 1e-3};
inline constexpr Unit m_per_s2{"m_per_s2", 1.0};
inline constexpr Unit mm_per_s2{"mm_per_s2", 1e-3};
inline constexpr Unit N{"N", 1.0};
inline constexpr Unit N_mm{"N_mm", 1e-3};  ///< torque N·mm to N·m
inline constexpr Unit N_m{"N_m", 1.0};
inline constexpr Unit kg{"kg", 1.0};
inline constexpr Unit g{"g", 1e-3};
inline constexpr Unit Pa{"Pa", 1.0};
inline constexpr Unit kPa{"kPa", 1e3};
inline constexpr Unit MPa{"MPa", 1e6};
inline constexpr Unit GPa{"GPa", 1e9};
inline constexpr Unit kg_per_m3{"kg_per_m3", 1.0};
inline constexpr Unit J_per_m2{"J_per_m2", 1.0};
inline constexpr Unit percent{"percent", 0.01};
inline constexpr Unit Hz{"Hz", 1.0};  ///< frequency, 1/s
inline constexpr Unit one{"", 1.0};   ///< dimensionless

constexpr double to_deg(double rad_value) { return rad_value * 180.0 / kPi; }
constexpr double to_rad(double deg_value) { return deg_value * kPi / 180.0; }
constexpr double to_mm(double m_value) { return m_value * 1e3; }
constexpr double from_mm(double mm_value) { return mm_value * 1e-3; }
}  // namespace units

}  // namespace tdk
