#include "tdk/doe/design.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace tdk::doe {

const char* to_string(DesignKind k) {
  switch (k) {
    case DesignKind::kOrthogonalArray: return "orthogonal_array";
    case DesignKind::kFactorial: return "factorial";
    case DesignKind::kBoxBehnken: return "box_behnken";
    case DesignKind::kCentralComposite: return "central_composite";
    case DesignKind::kPlackettBurman: return "plackett_burman";
  }
  return "?";
}

namespace {
std::vector<int> distinct_levels(const Eigen::MatrixXd& m) {
  std::vector<int> out;
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    std::set<long long> s;
    for (Eigen::Index r = 0; r < m.rows(); ++r) s.insert(std::llround(m(r, c) * 1e9));
    out.push_back(static_cast<int>(s.size()));
  }
  return out;
}
char letter(int i) { return static_cast<char>('A' + i); }
}  // namespace

Design full_factorial(int k) {
  if (k < 1 || k > 15) throw std::invalid_argument(fmt::format("a full factorial needs 1 to 15 factors, got {}", k));
  Design d;
  d.kind = DesignKind::kFactorial;
  d.name = fmt::format("2^{} full factorial", k);
  const int n = 1 << k;
  d.coded.resize(n, k);
  // Standard (Yates) order: factor i changes sign every 2^i runs.
  for (int r = 0; r < n; ++r)
    for (int i = 0; i < k; ++i) d.coded(r, i) = ((r >> i) & 1) ? 1.0 : -1.0;
  d.levels.assign(static_cast<std::size_t>(k), 2);
  return d;
}

Design fractional_factorial(int base, const std::vector<std::string>& generators) {
  Design d = full_factorial(base);
  const int k = base + static_cast<int>(generators.size());
  if (k > 26) throw std::invalid_argument("at most 26 factors (A to Z)");
  d.coded.conservativeResize(Eigen::NoChange, k);
  std::vector<std::string> words;
  for (std::size_t g = 0; g < generators.size(); ++g) {
    const int col = base + static_cast<int>(g);
    std::string s;
    for (char c : generators[g])
      if (c != ' ') s += c;
    // "D=ABC" or "D=-ABC": the new factor's letter, '=', an optional sign, base letters.
    if (s.size() < 3 || s[0] != letter(col) || s[1] != '=')
      throw std::invalid_argument(fmt::format("generator '{}' must read '{}=<product of {}..{}>', e.g. '{}=AB'",
                                              generators[g], letter(col), letter(0), letter(base - 1), letter(col)));
    std::size_t pos = 2;
    double sign = 1.0;
    if (s[pos] == '-' || s[pos] == '+') {
      sign = s[pos] == '-' ? -1.0 : 1.0;
      ++pos;
    }
    std::set<int> used;
    std::string lets;
    Eigen::VectorXd v = Eigen::VectorXd::Constant(d.coded.rows(), sign);
    for (; pos < s.size(); ++pos) {
      const int f = s[pos] - 'A';
      if (f < 0 || f >= base)
        throw std::invalid_argument(fmt::format("generator '{}': '{}' is not a base factor ({}..{})", generators[g],
                                                s[pos], letter(0), letter(base - 1)));
      if (!used.insert(f).second)
        throw std::invalid_argument(fmt::format("generator '{}': factor '{}' appears twice", generators[g], s[pos]));
      v = v.cwiseProduct(d.coded.col(f));
      lets += s[pos];
    }
    if (used.size() < 2)
      throw std::invalid_argument(
          fmt::format("generator '{}' must be a product of at least two base factors "
                      "(otherwise two factors are fully aliased)",
                      generators[g]));
    d.coded.col(col) = v;
    words.push_back(fmt::format("I = {}{}{}", sign < 0 ? "-" : "", lets, letter(col)));
  }
  d.levels.assign(static_cast<std::size_t>(k), 2);
  d.name = generators.empty() ? d.name : fmt::format("2^({}-{}) fractional factorial", k, generators.size());
  std::string gens;
  for (const auto& g : generators) gens += (gens.empty() ? "" : ", ") + g;
  if (!generators.empty()) d.notes.push_back("generators: " + gens);
  for (const auto& w : words) d.notes.push_back("defining word: " + w);
  return d;
}

int box_behnken_default_centre(int k) { return k <= 4 ? 3 : 6; }

Design box_behnken(int k, int centre) {
  if (k < 3 || k > 7)
    throw std::invalid_argument(fmt::format("Box–Behnken designs are tabulated for 3 to 7 factors, got {}", k));
  if (centre < 0) throw std::invalid_argument("the number of centre points must be >= 0");
  // The blocks of factors that share a factorial (Box & Behnken 1960): every pair for k <= 5;
  // for 6 and 7 factors the published balanced incomplete blocks of three.
  std::vector<std::vector<int>> blocks;
  if (k <= 5) {
    for (int i = 0; i < k; ++i)
      for (int j = i + 1; j < k; ++j) blocks.push_back({i, j});
  } else if (k == 6) {
    blocks = {{0, 1, 3}, {1, 2, 4}, {2, 3, 5}, {0, 3, 4}, {1, 4, 5}, {0, 2, 5}};
  } else {
    blocks = {{3, 4, 5}, {0, 5, 6}, {1, 4, 6}, {0, 1, 3}, {2, 3, 6}, {0, 2, 4}, {1, 2, 5}};
  }
  const int per = 1 << blocks.front().size();
  const int n = static_cast<int>(blocks.size()) * per + centre;
  Design d;
  d.kind = DesignKind::kBoxBehnken;
  d.name = fmt::format("Box-Behnken, {} factors, {} centre points", k, centre);
  d.coded = Eigen::MatrixXd::Zero(n, k);
  int r = 0;
  for (const auto& b : blocks)
    for (int s = 0; s < per; ++s, ++r)  // the block's factorial in standard order
      for (std::size_t q = 0; q < b.size(); ++q) d.coded(r, b[q]) = ((s >> q) & 1) ? 1.0 : -1.0;
  d.centre_points = centre;
  d.levels = distinct_levels(d.coded);
  d.notes.push_back(fmt::format("{} blocks of {} factors, each a 2^{} factorial; {} centre points", blocks.size(),
                                blocks.front().size(), blocks.front().size(), centre));
  return d;
}

Design central_composite(int k, CcdType type, double alpha, int centre) {
  if (k < 2 || k > 10)
    throw std::invalid_argument(fmt::format("a central composite design needs 2 to 10 factors, got {}", k));
  if (centre < 0) throw std::invalid_argument("the number of centre points must be >= 0");
  if (!std::isfinite(alpha))
    throw std::invalid_argument(fmt::format("the axial distance alpha must be finite, got {}", alpha));
  const Design f = full_factorial(k);
  const int nf = f.rows();
  // Rotatable: alpha = (number of factorial points)^(1/4) (Box & Hunter 1957).
  const double rot = std::pow(static_cast<double>(nf), 0.25);
  if (type == CcdType::kFaceCentred)
    alpha = 1.0;
  else if (alpha <= 0)
    alpha = rot;
  const int n = nf + 2 * k + centre;
  Design d;
  d.kind = DesignKind::kCentralComposite;
  d.alpha = alpha;
  d.centre_points = centre;
  d.coded = Eigen::MatrixXd::Zero(n, k);
  d.coded.topRows(nf) = f.coded;
  for (int i = 0; i < k; ++i) {
    d.coded(nf + 2 * i, i) = -alpha;
    d.coded(nf + 2 * i + 1, i) = alpha;
  }
  const char* tname = type == CcdType::kCircumscribed ? "circumscribed"
                      : type == CcdType::kInscribed   ? "inscribed"
                                                      : "face-centred";
  if (type == CcdType::kInscribed) d.coded /= alpha;  // axial points at ±1, factorial at ±1/alpha
  d.levels = distinct_levels(d.coded);
  d.name = fmt::format("central composite ({}), {} factors, alpha = {:.4f}", tname, k, alpha);
  d.notes.push_back(fmt::format("2^{} factorial + {} axial + {} centre points; alpha = {:.6g}{}", k, 2 * k, centre,
                                alpha, std::fabs(alpha - rot) < 1e-12 ? " (rotatable)" : ""));
  return d;
}

}  // namespace tdk::doe
