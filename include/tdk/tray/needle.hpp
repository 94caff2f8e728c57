#pragma once
// The seedling-picking finger of seed 001 (§2.2, seed 001, eq. (6); seed 001, eq. (7); seed 001, eq. (8); seed 001, eq.
// (9); seed 001, eq. (10)) against one tray cell: root and tip openings, included angle against the ridge angle, the
// admissible entry-angle range from the triangle of seed 001, eq. (8), the needle length against the cell depth, and
// the needle-spacing window.
//
// Angle convention. Eq. (8)'s β is measured FROM THE HORIZONTAL: β_min = 90° − θ is a needle
// parallel to the cell wall. The same needle has a tilt 90° − β from the vertical (towards the
// cell centre) and an angle β − β_min to the wall. A finger states which of the three its entry
// angle uses (EntryConvention); tdk converts and reports all three.
#include <optional>
#include <string>
#include <vector>

#include "tdk/core/audit.hpp"
#include "tdk/core/check.hpp"
#include "tdk/tray/tray.hpp"

namespace tdk::tray {

enum class EntryConvention {
  kHorizontal,  ///< β from the horizontal (seed 001, eq. (8)'s convention)
  kVertical,    ///< tilt from the vertical, towards the cell centre: β = 90° − angle
  kWall,        ///< angle between the needle and the cell wall (ridge line): β = β_min + angle
};
const char* to_string(EntryConvention c);

/// Which ridge angle θ the constraints use.
enum class RidgeSource {
  kComputed,  ///< seed 001, eq. (7) from top, bottom and depth (default)
  kMeasured,  ///< the tray's measured value (seed 001: 11.2° / 11.9°), when given
};

/// Which form of seed 001, eq. (9) bounds the needle length.
enum class NeedleLengthForm {
  kPrinted,    ///< l/cos α = h_z ≤ h_k, as printed: l ≤ h_k·cos α
  kGeometric,  ///< a needle inclined by α reaches depth l·cos α: l ≤ h_k/cos α
};

/// The finger, SI (angles in rad).
struct Finger {
  double root_opening = 0.028;                  ///< d₁, m (seed: 28 mm)
  double included_angle = 0.17453292519943295;  ///< α between the two needles of a side, rad (seed: 10°)
  double entry_angle = 0.06981317007977318;     ///< β in `convention`, rad (seed: 4°)
  EntryConvention convention = EntryConvention::kVertical;
  double needle_spacing = 0.008;          ///< d₃, m (seed: 8 mm)
  double edge_distance = 0.003;           ///< ε, insertion distance from the wall, m (seed: 3 mm)
  std::optional<double> needle_length;    ///< l, m (the paper gives none)
  std::optional<double> insertion_depth;  ///< h_z, m (default: the cell depth h_k)
};

struct NeedleOptions {
  RidgeSource ridge = RidgeSource::kComputed;
  NeedleLengthForm length_form = NeedleLengthForm::kPrinted;
};

/// The triangle ABC of seed 001, eq. (8) (Fig. 9): A the needle's entry point, B the top of the ridge line,
/// C the point on the wall at depth h_z. Angles in rad, lengths in m.
struct EntryRange {
  double theta = 0.0;  ///< ridge angle used
  double l_AB = 0.0, l_BC = 0.0, l_AC = 0.0;
  double angle_C = 0.0;   ///< β_max − β_min
  double lambda = 0.0;    ///< λ, seed 001, eq. (8)
  double beta_min = 0.0;  ///< 90° − θ (from horizontal)
  double beta_max = 0.0;  ///< 180° − λ (from horizontal)
};
/// Solves seed 001, eq. (8) by the law of cosines as printed. Preconditions: θ ∈ [0, 90°), ε > 0, h_z > 0.
EntryRange entry_angle_range(double theta, double eps, double h_z);

/// β from the horizontal for an angle in a convention (needs θ for kWall), rad.
double beta_from_horizontal(double angle, EntryConvention c, double theta);

/// Tip opening d₂ = d₁ − 2h_k·tan(α/2): the paper gives no d₂; this takes the needles of each side
/// converging by α/2 over the cell depth (design-equations.md part 1, row 15). m.
double tip_opening(double d1, double alpha, double h_k);

/// Depth at which a needle entering ε from the wall with tilt δ from the vertical (towards the
/// centre) meets a wall leaning in by θ: ε/(tan θ − tan δ); +infinity when δ ≥ θ. m.
double wall_contact_depth(double theta, double tilt_from_vertical, double eps);

/// The finger against one cell: every constraint with value, limit, pass and margin.
struct NeedleFit {
  std::string tray;
  double theta = 0.0;           ///< ridge angle used, rad
  double theta_computed = 0.0;  ///< seed 001, eq. (7), rad
  EntryRange range;
  double beta = 0.0;                          ///< the finger's β from the horizontal, rad
  double tip_opening = 0.0;                   ///< d₂, m
  double alpha_for_tip = 0.0;                 ///< smallest α with d₂ < l₂, rad
  double wall_contact_depth = 0.0;            ///< m (infinite: the needle never meets the wall)
  double length_limit = 0.0;                  ///< seed 001, eq. (9) bound on l, m
  double d3_lo = 0.0, d3_hi = 0.0;            ///< seed 001, eq. (10) window for every β of the admissible range, m
  double d3_lo_beta = 0.0, d3_hi_beta = 0.0;  ///< seed 001, eq. (10) window at the finger's β, m
  CheckList checks;
};

/// Checks a finger against a tray. Precondition: t.has_cell_geometry() and tray_problems(t) empty.
NeedleFit check_needle(const Finger& f, const Tray& t, const NeedleOptions& o = {});

/// The paper's figures for a finger against two trays (the paper's 72- and 128-cell trays by
/// default), next to what tdk computes for them (design-equations.md part 1, rows 11-19). Every
/// reason is built from the numbers of the finger and trays given.
Audit seed001_needle_audit(const Finger& f = {}, const Tray* t72 = nullptr, const Tray* t128 = nullptr);

}  // namespace tdk::tray
