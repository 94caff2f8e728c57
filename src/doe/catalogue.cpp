#include "tdk/doe/catalogue.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "tdk/doe/screening.hpp"

namespace tdk::doe {

std::vector<std::string> design_kinds() {
  std::vector<std::string> k = orthogonal_array_names();
  for (const char* d : {"factorial", "fractional", "box_behnken", "ccd", "plackett_burman", "ofat"}) k.emplace_back(d);
  return k;
}

namespace {

Design one_factor_at_a_time(int k, const std::vector<int>& points) {
  if (static_cast<int>(points.size()) != k)
    throw std::invalid_argument(
        fmt::format("a one-factor-at-a-time series needs a point count per factor ({}), has {}", k, points.size()));
  int rows = 0;
  for (int p : points) {
    if (p < 2)
      throw std::invalid_argument(fmt::format("a one-factor-at-a-time series needs at least 2 points, got {}", p));
    rows += p;
  }
  Design d;
  d.kind = DesignKind::kFactorial;
  d.name = fmt::format("one factor at a time, {} series", k);
  d.coded = Eigen::MatrixXd::Zero(rows, k);
  int r = 0;
  for (int f = 0; f < k; ++f)
    for (int i = 0; i < points[static_cast<std::size_t>(f)]; ++i, ++r)
      d.coded(r, f) = -1.0 + 2.0 * i / (points[static_cast<std::size_t>(f)] - 1);
  for (int p : points) d.levels.push_back(p);
  d.notes.push_back("each factor in turn over its range, the others at their base values");
  return d;
}

}  // namespace

Design make_design(const DesignChoice& c) {
  const int k = c.factors;
  if (k < 1) throw std::invalid_argument("a design needs at least one factor");
  if (c.kind == "factorial") return full_factorial(k);
  if (c.kind == "fractional") {
    const int base = k - static_cast<int>(c.generators.size());
    if (base < 1) throw std::invalid_argument("a fractional factorial needs fewer generators than factors");
    return fractional_factorial(base, c.generators);
  }
  if (c.kind == "box_behnken")
    return box_behnken(k, c.centre_points < 0 ? box_behnken_default_centre(k) : c.centre_points);
  if (c.kind == "ccd") {
    const CcdType t = c.ccd_type == "inscribed"      ? CcdType::kInscribed
                      : c.ccd_type == "face_centred" ? CcdType::kFaceCentred
                                                     : CcdType::kCircumscribed;
    return central_composite(k, t, c.alpha, c.centre_points < 0 ? 6 : c.centre_points);
  }
  if (c.kind == "plackett_burman") {
    int runs = c.runs;
    if (runs == 0)
      for (int n : plackett_burman_sizes())
        if (n - 1 >= k) {
          runs = n;
          break;
        }
    if (runs == 0)
      throw std::invalid_argument(fmt::format("{} factors do not fit a Plackett-Burman design of at most 24 runs", k));
    Design d = plackett_burman(runs);
    if (d.cols() < k) throw std::invalid_argument(fmt::format("{} holds {} factors, {} given", d.name, d.cols(), k));
    return d;
  }
  if (c.kind == "ofat") return one_factor_at_a_time(k, c.points);
  return orthogonal_array(c.kind);  // throws for an unknown name
}

}  // namespace tdk::doe
