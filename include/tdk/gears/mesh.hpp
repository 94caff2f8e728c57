#pragma once
// A meshing pair of generated noncircular gears and the checks per tooth (Litvin et al. 2009,
// "Noncircular Gears", the chapters on centrodes, on generation and on the conditions of
// non-undercutting and contact): undercut from the generation, pointed teeth, interference over the
// whole cycle by a collision test of the two outlines at each mesh position, the contact ratio of
// every tooth pair, concave centrode parts against the cutter, and the rim under the root.
//
// Placement (the convention of the pitch-curve figures): the driver in its own body frame, centre
// at the origin, turned by −θ1(s); the driven gear mirrored (y → −y) in its body frame, centre at
// (a, 0), turned by π + θ2(s), where s is the rolled arc and θ1, θ2 the body angles of the point of
// tangency on each centrode. Both centrodes then touch at (r1, 0) and roll without slip.
#include <string>
#include <vector>

#include "tdk/core/check.hpp"
#include "tdk/gears/generation.hpp"

namespace tdk::gears {

/// The bore and keyway of a gear, in its body frame.
struct Bore {
  double diameter = 0.0;      ///< m; 0: no bore
  double keyway_width = 0.0;  ///< m; 0: no keyway
  double keyway_depth = 0.0;  ///< how far the keyway reaches beyond the bore's radius, m
  double keyway_angle = 0.0;  ///< direction of the keyway's axis, rad
};
/// The bore with its keyway as one closed counter-clockwise loop (m); empty without a bore.
std::vector<P2> bore_outline(const Bore& b, int segments = 96);

/// Limits of the tooth checks.
struct ToothLimits {
  double min_top_land = 0.25;            ///< top land ≥ this × m (pointed teeth)
  double min_contact_ratio = 1.2;        ///< every tooth pair
  double min_rim = 1.0;                  ///< rim between the root and the bore/keyway ≥ this × m
  double interference_tolerance = 1e-6;  ///< penetration deeper than this is interference, m
  int positions_per_tooth = 8;           ///< mesh positions per pitch in the collision test
};

/// One check of one gear (or of the pair), with the teeth that fail it.
struct ToothCheck {
  std::string id;    ///< undercut | pointed | concave | rim | interference | contact_ratio
  std::string gear;  ///< the gear's name, or "<driver>/<driven>" for the pair checks
  std::string name;  ///< in words
  std::string unit;  ///< of value and bounds, as shown ("mm", "", "teeth")
  double value = 0.0;
  double lower = -1e300, upper = 1e300;
  bool pass = true;
  std::vector<int> failing;  ///< tooth numbers (0-based; the driver's for the pair checks)
  std::string note;
};

struct ToothChecks {
  std::vector<ToothCheck> checks;
  bool all_pass() const;
  /// The checks as requirement rows, ids "teeth.<gear>.<id>", failing teeth in the note. Values are
  /// stored as shown (mm for lengths).
  CheckList to_checks() const;
};

struct PairSpec {
  std::string driver_name = "driver", driven_name = "driven";
  GenerationSpec driver, driven;  ///< how each is cut (thinning and phasing are set by the pair)
  double backlash = 0.0;          ///< circumferential backlash allowance of the pair, m (each tooth thinned by half)
  Closure closure = Closure::kAdjustModule;
  bool identical = false;  ///< the two gears are one part: odd tooth count, same profile
  Bore driver_bore, driven_bore;
  ToothLimits limits;
};

struct MeshedPair {
  ToothCount count;  ///< the closure: teeth, module, scale
  int driven_teeth = 0;
  double center_distance = 0.0;              ///< after scaling, m
  std::vector<Centrode> centrodes;           ///< driver, driven (scaled)
  GearTeeth driver, driven;                  ///< driven in its unmirrored body frame (see driven_body())
  std::vector<P2> driver_bore, driven_bore;  ///< bore loops (body frames; the driven's mirrored)
  std::vector<double> mesh_s;                ///< rolled arc of each collision-test position, m
  std::vector<double> penetration;           ///< deepest penetration at each position, m (0: clear)
  std::vector<double> contact_ratio;         ///< per driver tooth: the smaller of its two flank pairs
  ToothChecks checks;

  /// The driven gear's outline in its physical (mirrored) body frame, counter-clockwise.
  std::vector<P2> driven_body() const;
  /// Body angles (rad) of the two gears' points of tangency after a rolled arc s (m).
  void angles(double s, double& theta1, double& theta2) const;
};

/// Generates both gears with the tooth count closed on the driver (the driven count follows from the
/// perimeters, which must hold a whole number of the driver's pitches), phased tooth-to-space at the
/// start (a driver tooth and a driven space centred at s = 0), and runs every check. Both curves
/// must be closed; `a` is the centre distance before any scaling (m).
MeshedPair mesh_pair(const PitchCurve& driver, const PitchCurve& driven, double a, const PairSpec& s);
/// The same for a PitchPair (driver and driven closed).
MeshedPair mesh_pair(const PitchPair& p, const PairSpec& s);

/// The outlines of both gears at a rolled arc s, in the pair's frame (see the header comment).
void pose_pair(const MeshedPair& m, double s, std::vector<P2>& driver, std::vector<P2>& driven);
/// Deepest penetration (m, ≥ 0) of two posed outlines (centres ca, cb) near the point `at`: each
/// outline's vertices within `window` of it that lie inside the other, depth = distance to the
/// other's boundary (the other's boundary near `at`, closed through its centre, is the test polygon).
double penetration(const std::vector<P2>& a, P2 ca, const std::vector<P2>& b, P2 cb, P2 at, double window);

/// The textbook contact ratio of two external involute spur gears at their standard centre
/// distance: [√(ra1² − rb1²) + √(ra2² − rb2²) − a sin α] / (π m cos α).
double involute_contact_ratio(int z1, int z2, double module, double pressure_angle, double addendum);

}  // namespace tdk::gears
