#pragma once
// Every design tdk builds, chosen by name: the one switch from a study file's `design` word to a
// Design, shared by `tdk doe plan` and `tdk sweep`.
#include <string>
#include <vector>

#include "tdk/doe/design.hpp"

namespace tdk::doe {

/// What a study file says about its design.
struct DesignChoice {
  std::string kind;  ///< "factorial", "fractional", "box_behnken", "ccd", "plackett_burman", "ofat", or an array name
                     ///< (L4 .. L27)
  int factors = 0;   ///< number of factors (real ones; a screening design adds dummies)
  int centre_points = -1;                  ///< −1: the design's textbook default
  std::string ccd_type = "circumscribed";  ///< "circumscribed", "inscribed", "face_centred"
  double alpha = 0;                        ///< CCD axial distance, coded; <= 0: rotatable
  std::vector<std::string> generators;     ///< fractional factorial: "D=ABC", ...
  int runs = 0;                            ///< Plackett-Burman run count; 0: the smallest that holds the factors
  std::vector<int> points;                 ///< one-factor-at-a-time: levels of each factor's series (>= 2)
};

/// The kinds `make_design` accepts, orthogonal-array names included.
std::vector<std::string> design_kinds();

/// Builds the design a choice names. One-factor-at-a-time ("ofat") gives each factor a series of
/// `points[i]` equally spaced coded levels from −1 to +1 with every other factor at 0 (its base), the
/// series one after another. Throws std::invalid_argument naming what is wrong.
Design make_design(const DesignChoice& c);

}  // namespace tdk::doe
