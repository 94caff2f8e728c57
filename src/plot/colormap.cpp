#include "colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

namespace tdk::plot {

namespace {
// Viridis sampled at 9 points (matplotlib's table, public domain CC0), interpolated linearly.
constexpr std::array<std::array<double, 3>, 9> kViridis = {{{0.267, 0.005, 0.329},
                                                            {0.283, 0.141, 0.458},
                                                            {0.254, 0.265, 0.530},
                                                            {0.207, 0.372, 0.553},
                                                            {0.164, 0.471, 0.558},
                                                            {0.128, 0.567, 0.551},
                                                            {0.135, 0.659, 0.518},
                                                            {0.478, 0.821, 0.318},
                                                            {0.993, 0.906, 0.144}}};
// Moreland's cool-warm, 5 points.
constexpr std::array<std::array<double, 3>, 5> kCoolWarm = {{{0.230, 0.299, 0.754},
                                                             {0.552, 0.690, 0.996},
                                                             {0.866, 0.866, 0.866},
                                                             {0.956, 0.604, 0.486},
                                                             {0.706, 0.016, 0.150}}};

template <std::size_t N>
std::string lerp(const std::array<std::array<double, 3>, N>& tab, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double s = t * (N - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(s), N - 2);
  const double f = s - static_cast<double>(i);
  int c[3];
  for (int k = 0; k < 3; ++k) c[k] = static_cast<int>(std::lround(255.0 * (tab[i][k] * (1 - f) + tab[i + 1][k] * f)));
  return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
}
}  // namespace

std::string colormap(Colormap m, double t) {
  switch (m) {
    case Colormap::kViridis: return lerp(kViridis, t);
    case Colormap::kCoolWarm: return lerp(kCoolWarm, t);
    case Colormap::kGray: {
      const int g = static_cast<int>(std::lround(255.0 * (0.15 + 0.8 * std::clamp(t, 0.0, 1.0))));
      return fmt::format("#{:02x}{:02x}{:02x}", g, g, g);
    }
  }
  return "#000000";
}

}  // namespace tdk::plot
