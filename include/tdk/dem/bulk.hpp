#pragma once
// Bulk measures of a particle bed: the solid fraction in a box (exact sphere–box intersection
// volumes), the coordination number, and the angle of repose of a heap (a robust fit of its free
// surface). Pure functions of positions and radii (SI), so they serve a live State, a bed read from
// CSV (shared/bench/settled_bed_20k.csv) and hand-made test geometry alike.
#include <string>
#include <vector>

#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// Volume of the intersection of a sphere (centre c, radius r > 0) and the axis-aligned box
/// [lo, hi] (m^3). The area of each horizontal slice (a disk cut by a rectangle) is exact in closed
/// form; the slices are integrated over z piecewise between the heights where the slice's circle
/// meets a box edge or corner, each piece by 24-point Gauss–Legendre after a smoothstep change of
/// variable that makes the (z − z_b)^{3/2} behaviour at those heights smooth. Error below
/// 1e-12 of the sphere volume (tested against the cap, octant and partition identities).
double sphere_box_volume(const Vec3& c, double r, const Vec3& lo, const Vec3& hi);

/// Area of a disk (centre at the origin, radius rho >= 0) inside the rectangle [x0, x1] x [y0, y1]
/// (m^2), exact.
double disk_rectangle_area(double rho, double x0, double x1, double y0, double y1);

/// Solid fraction of the box [lo, hi]: the sum of every sphere's intersection volume with the box
/// over the box volume. Lens-shaped overlaps of touching soft spheres are counted twice; they are
/// O(delta^2 r) per contact, below 1e-4 of the particle volume at the overlaps of a settled bed.
struct SolidFraction {
  double fraction = 0.0;       ///< solid volume / box volume (-)
  double solid_volume = 0.0;   ///< m^3
  double region_volume = 0.0;  ///< m^3
  long particles = 0;          ///< spheres that reach into the box
};
SolidFraction solid_fraction(const std::vector<Vec3>& x, const std::vector<double>& r, const Vec3& lo, const Vec3& hi);

/// Coordination number of the particles whose centres lie in [lo, hi]: contacts are pairs with
/// |x_i − x_j| < r_i + r_j + gap (gap >= 0, m), counted with any particle, inside the box or not.
/// Rattlers are particles with fewer than 2 contacts (they carry no load; Silbert 2010 excludes
/// them the same way); `mean_without_rattlers` averages over the others.
struct Coordination {
  double mean = 0.0;                   ///< contacts per particle (-)
  double mean_without_rattlers = 0.0;  ///< over particles with >= 2 contacts (-)
  long particles = 0;                  ///< centres in the box
  long rattlers = 0;                   ///< of them, with fewer than 2 contacts
};
Coordination coordination(const std::vector<Vec3>& x, const std::vector<double>& r, const Vec3& lo, const Vec3& hi,
                          double gap = 0.0);

/// How the free surface of a heap is profiled (gravity along −z).
///   kRadial: a conical heap about the vertical axis through `axis`; s = horizontal distance from
///            it; the circle is cut into `sectors` equal sectors.
///   kX:      a heap whose crest runs along y (a slot or a ridge); s = x; one sector.
/// Definition of the angle of repose used here: bin s in `bin_width` steps; in each (bin, sector)
/// the surface height is the highest particle top z + r above `floor_z`; a bin's height is the
/// median over its occupied sectors. H is the largest bin height (the crest). The flank is the run
/// of bins between the crest and the toe whose height lies in [fit_from H, fit_to H] (the toe, where
/// the heap runs out in single particles, and the rounded crest are left out); its slope is the
/// Theil–Sen estimate (median of the pairwise slopes; Sen 1968), and the angle is atan(|slope|).
/// kX fits the flanks on both sides of the crest and reports their mean.
struct HeapSpec {
  enum class Profile { kRadial, kX };
  Profile profile = Profile::kRadial;
  Vec3 axis;               ///< kRadial: a point of the heap axis (m); z ignored
  double floor_z = 0.0;    ///< height of the floor the heap stands on (m)
  double bin_width = 0.0;  ///< m, > 0; about one particle diameter
  int sectors = 8;         ///< kRadial: azimuthal sectors (>= 1)
  double fit_from = 0.2;   ///< lower end of the fitted flank, fraction of H (toe excluded)
  double fit_to = 0.8;     ///< upper end, fraction of H (crest excluded); fit_from < fit_to <= 1
};

struct HeapFlank {
  double angle = 0.0;         ///< rad; NaN when fewer than 3 bins qualify
  double slope = 0.0;         ///< dh/ds of the fit (-)
  double intercept = 0.0;     ///< h at s = 0 (m, above the floor)
  std::vector<int> bins;      ///< indices into HeapProfile::s of the fitted bins
  double rms_residual = 0.0;  ///< of the fitted bins about the line (m)
};

struct HeapProfile {
  std::vector<double> s;  ///< bin centres (m)
  std::vector<double> h;  ///< surface height above the floor (m); NaN for an empty bin
  double height = 0.0;    ///< H (m)
  double crest_s = 0.0;   ///< s of the crest bin (m)
  HeapFlank left, right;  ///< kX: both sides of the crest; kRadial: `right` only
  double angle = 0.0;     ///< the angle of repose (rad): kRadial right.angle, kX the mean of the valid flanks
  std::string message;    ///< why the angle is NaN, when it is
};
HeapProfile fit_heap(const std::vector<Vec3>& x, const std::vector<double>& r, const HeapSpec& spec);

/// Theil–Sen line through (s, h): slope = median of (h_j − h_i)/(s_j − s_i) over i < j with
/// s_j != s_i; intercept = median of h − slope s. Needs at least 2 distinct s.
void theil_sen(const std::vector<double>& s, const std::vector<double>& h, double& slope, double& intercept);

}  // namespace tdk::dem
