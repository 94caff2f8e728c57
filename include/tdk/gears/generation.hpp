#pragma once
// Tooth profiles of noncircular gears by simulated generation (Litvin, Fuentes-Aznar, Gonzalez-Perez
// & Hayasaka 2009, "Noncircular Gears: Design and Generation", the chapter on the generation of
// planar noncircular gears by a rack cutter (hob) and by a shaper). The cutter rolls without slip
// along the closed centrode; every cutter point touches the gear where the common normal passes
// through the instantaneous centre of rotation, the point of tangency of the centrodes (the
// equation of meshing in its planar form, Litvin & Fuentes 2004, "Gear Geometry and Applied
// Theory", §6.1 and §7.7). Each cutter point thus gives one point of the generated envelope; where
// the envelope of the straight flank folds back (a swallowtail), the fillet curve cuts into the
// flank: that is the undercut, taken from the generation itself and trimmed away.
//
// Frames: the gear's own body frame (centre at the origin); arc length s runs counter-clockwise
// along the centrode from its body angle θ = 0. The cutter's rack frame at the point of tangency:
// u along the tangent t, h along the outward normal n (h > 0 away from the gear).
#include <string>
#include <vector>

#include "tdk/gears/centrode.hpp"

namespace tdk::gears {

/// The basic rack of the tooth system (lengths in modules; ISO 53 profile A: 20°, 1, 1.25, 0.38).
struct ToothSystem {
  double module = 0.0015;                      ///< nominal module m, m (closure may adjust it)
  double pressure_angle = 0.3490658503988659;  ///< α, rad (20°)
  double addendum = 1.0;                       ///< gear addendum h_a / m
  double dedendum = 1.25;                      ///< gear dedendum h_f / m (the cutter's addendum)
  double tip_radius = 0.38;                    ///< the rack cutter's tip round ρ / m (0: sharp corner)
};

enum class CutterKind { kRack, kShaper };

struct Cutter {
  CutterKind kind = CutterKind::kRack;  ///< rack cutter (hob) or shaper cutter
  int shaper_teeth = 24;                ///< z0 of a shaper, ≥ 12 (its pitch radius m·z0/2)
};

/// How one gear is cut.
struct GenerationSpec {
  ToothSystem tooth;
  Cutter cutter;
  double shift = 0.0;               ///< profile shift coefficient x: the cutter moved out by x·m
  std::vector<double> shift_along;  ///< optional: x at s = L·k/K, k = 0..K−1 (periodic, linear); overrides `shift`
  double thinning = 0.0;            ///< tooth thinned along the centrode by this much, m (half a pair's backlash)
  bool tooth_at_start = true;       ///< phasing: a tooth (true) or a space centred at s = 0
  int flank_points = 28;            ///< samples on each cutter flank
  int fillet_points = 16;           ///< samples on each cutter tip round (or corner fan)
};

/// A flank's active profile, given by the cutter heights h (m) that generated its ends (for a rack,
/// h is the rack ordinate; for a shaper, the ordinate of the rack that made the shaper, changed in sign).
struct FlankRange {
  double form = 0.0;  ///< lowest generated flank point kept (the form point: fillet or undercut below)
  double tip = 0.0;   ///< where the flank meets the tip curve
};

/// One tooth space, as generated.
struct Space {
  double s = 0.0;                  ///< arc length of its centre on the centrode, m
  double undercut_area = 0.0;      ///< area the fillet cut into the flank envelope (swallowtails trimmed), m²
  bool undercut = false;           ///< the flank envelope folds back (a singular point), or a loop was cut
  FlankRange lower, upper;         ///< flank on the decreasing-s side and on the increasing-s side
  std::size_t begin = 0, end = 0;  ///< its vertices in the outline, [begin, end)
};

/// One tooth.
struct Tooth {
  double s = 0.0;         ///< arc length of its centre, m
  double top_land = 0.0;  ///< length of the tip land, m (0 when pointed)
  bool pointed = false;   ///< the flanks meet below the tip curve
};

struct GearTeeth {
  int teeth = 0;
  double module = 0.0;               ///< module of the closed count: length / (π z), m
  double tip_offset = 0.0;           ///< tip curve: the centrode offset outward by (h_a + x)·m at x = shift, m
  std::vector<P2> outline;           ///< closed, counter-clockwise, last point not repeated, body frame, m
  std::vector<Space> spaces;         ///< space k centred at (k + ½)·p (tooth at start) or k·p
  std::vector<Tooth> tooth;          ///< tooth k centred at k·p (tooth at start) or (k + ½)·p
  std::vector<P2> cutter;            ///< the cutter tooth as used, in its own frame (rack: (u, h); shaper: body), m
  double cutter_pitch_radius = 0.0;  ///< shaper: m·z0/2; rack: 0 (infinite)
};

/// Generates z teeth on the centrode; the module is length/(π z). Preconditions: z ≥ 3, the spec's
/// lengths positive. Throws tdk::RuntimeError when the cutter does not fit (tip round wider than
/// the cutter tooth).
GearTeeth generate_teeth(const Centrode& c, int z, const GenerationSpec& g);

/// The profile shift at arc fraction u = s/L (periodic, linear between the samples).
double shift_at(const GenerationSpec& g, double u);

/// Tooth count closure on a closed centrode of perimeter L at nominal module m: z = round(L/(π m));
/// either the module is adjusted to L/(π z) (the curve kept) or the curve is scaled by π m z / L
/// (the module kept; the centre distance scales with it).
enum class Closure { kAdjustModule, kScaleCurve };
struct ToothCount {
  int teeth = 0;
  double module = 0.0;  ///< module the teeth are cut with, m
  double scale = 1.0;   ///< factor on every radius and the centre distance
  std::string note;     ///< the choice, in words
};
/// `odd`: identical gears phased tooth-to-space need an odd count (the nearest odd integer is taken).
ToothCount close_tooth_count(double perimeter, double module, Closure how, bool odd = false);

/// Polygon helpers (m): signed area (> 0 counter-clockwise) and whether a closed polygon is simple.
double polygon_area(const std::vector<P2>& p);
bool polygon_is_simple(const std::vector<P2>& p);

}  // namespace tdk::gears
