#pragma once
// Experimental designs: Taguchi orthogonal arrays in the standard Taguchi layouts, two-level full
// and fractional factorials with generators, Box–Behnken and central composite designs.
//
// A Design holds its runs in standard order, coded: Taguchi arrays with levels 1..s, factorials
// and response-surface designs in −1/0/+1 units (axial points at ±alpha).
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace tdk::doe {

enum class DesignKind { kOrthogonalArray, kFactorial, kBoxBehnken, kCentralComposite, kPlackettBurman };
const char* to_string(DesignKind k);

struct Design {
  DesignKind kind = DesignKind::kFactorial;
  std::string name;                ///< "L9(3^4)", "2^(4-1) D=ABC", "Box-Behnken k=3", "CCD circumscribed k=3"
  Eigen::MatrixXd coded;           ///< runs × columns, standard order
  std::vector<int> levels;         ///< levels of each column (OA: s; others: distinct coded values)
  std::vector<std::string> notes;  ///< construction, alias structure, alpha, ...
  double alpha = 0;                ///< CCD axial distance in coded units (0 otherwise)
  int centre_points = 0;
  int rows() const { return static_cast<int>(coded.rows()); }
  int cols() const { return static_cast<int>(coded.cols()); }
};

/// The names of the orthogonal arrays tdk builds.
const std::vector<std::string>& orthogonal_array_names();
/// A Taguchi orthogonal array by name ("L4", "L8", "L9", "L12", "L16", "L16_4", "L18", "L25", "L27"),
/// levels 1..s. Two-, three- and five-level arrays (and the four-level L16) come from their
/// GF(s) linear constructions (column j = a_j · u over GF(s), columns in Taguchi's order); L12 and
/// L18 are the standard tables. Throws std::invalid_argument for an unknown name.
Design orthogonal_array(const std::string& name);

/// Two-level full factorial 2^k in standard (Yates) order: the first factor alternates fastest.
Design full_factorial(int k);
/// Two-level fractional factorial: `base` factors in a full factorial, each generator such as
/// "D=ABC" or "E=-ABD" defining a further column as a product of base columns. Factor letters are
/// A, B, C, ... in column order. Throws std::invalid_argument with the reason on a bad generator.
Design fractional_factorial(int base, const std::vector<std::string>& generators);

/// Box–Behnken design for 3 to 7 factors, with `centre` centre points (Box & Behnken 1960):
/// 3–5 factors: a 2² factorial on every pair of factors, the others at 0; 6 and 7 factors: the
/// published incomplete-block designs (a 2³ factorial on each block of three factors).
Design box_behnken(int k, int centre);
/// The textbook number of centre points of a Box–Behnken design (3, 3, 6, 6, 6 for k = 3..7).
int box_behnken_default_centre(int k);

enum class CcdType { kCircumscribed, kInscribed, kFaceCentred };
/// Central composite design: 2^k factorial, 2k axial points, `centre` centre points. alpha <= 0:
/// rotatable, alpha = (2^k)^(1/4) (Box & Hunter 1957). Face-centred has alpha = 1; inscribed
/// scales the design so the axial points sit at ±1 (factorial points at ±1/alpha).
Design central_composite(int k, CcdType type, double alpha, int centre);

}  // namespace tdk::doe
