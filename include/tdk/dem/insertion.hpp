#pragma once
// Initial particle sets: random non-overlapping fill of a box, a cylinder or a closed mesh (random
// sequential addition, to a count or a solid fraction), regular lattices, any size distribution and
// a material mix. Deterministic: the same spec and seed give the same particles bit for bit on any
// platform (std::mt19937_64 is fully specified; the variates below are computed here, not by the
// library's distributions, whose algorithms differ between standard libraries).
//
// Random sequential addition jams near a solid fraction of 0.38 for equal spheres (Widom 1966;
// Torquato et al. 2006 give 0.3841); denser beds are made by filling loosely and settling under
// gravity. A target the fill cannot reach is reported (`reached = false`), never faked.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "tdk/dem/mesh.hpp"
#include "tdk/dem/state.hpp"
#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// Particle radii. All in m.
struct SizeDistribution {
  enum class Kind { kConstant, kUniform, kNormal, kLognormal, kDiscrete };
  Kind kind = Kind::kConstant;
  double radius = 0.0;          ///< kConstant: the radius; kNormal: mean; kLognormal: median (m)
  double sd = 0.0;              ///< kNormal: standard deviation (m); kLognormal: sigma of ln r (-)
  double min = 0.0;             ///< kUniform, kNormal, kLognormal: lower bound (m), > 0
  double max = 0.0;             ///< upper bound (m); the normal and lognormal are truncated to [min, max]
  std::vector<double> radii;    ///< kDiscrete: the radii (m)
  std::vector<double> weights;  ///< kDiscrete: number fractions (any positive scale)

  static SizeDistribution constant(double r) {
    SizeDistribution d;
    d.radius = r;
    return d;
  }
  static SizeDistribution uniform(double lo, double hi) {
    SizeDistribution d;
    d.kind = Kind::kUniform;
    d.min = lo;
    d.max = hi;
    return d;
  }
  static SizeDistribution normal(double mean, double sd, double lo, double hi) {
    SizeDistribution d;
    d.kind = Kind::kNormal;
    d.radius = mean;
    d.sd = sd;
    d.min = lo;
    d.max = hi;
    return d;
  }
  static SizeDistribution lognormal(double median, double sigma_ln, double lo, double hi) {
    SizeDistribution d;
    d.kind = Kind::kLognormal;
    d.radius = median;
    d.sd = sigma_ln;
    d.min = lo;
    d.max = hi;
    return d;
  }
  static SizeDistribution discrete(std::vector<double> radii, std::vector<double> weights) {
    SizeDistribution d;
    d.kind = Kind::kDiscrete;
    d.radii = std::move(radii);
    d.weights = std::move(weights);
    return d;
  }

  /// Problems with the definition (empty when valid), each naming the field.
  std::vector<std::string> validate() const;
  /// The largest radius the distribution can give (m).
  double largest() const;
};

/// Which material each particle gets: sampled by number fraction (one material: always that one).
struct MaterialMix {
  std::vector<int> materials{0};
  std::vector<double> fractions{1.0};
};

/// The random stream used by insertion (mt19937_64 and portable variates).
class InsertionRng {
 public:
  explicit InsertionRng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double normal();                                                          ///< N(0, 1), Box–Muller
  double radius(const SizeDistribution& d);
  int pick(const std::vector<double>& weights);  ///< index drawn by weight

 private:
  std::mt19937_64 g_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// A region particles are put in. Box: lo/hi. Cylinder: base centre, unit axis, radius, height.
/// Mesh: a closed triangle mesh (checked; holes are an InputError).
struct Region {
  enum class Kind { kBox, kCylinder, kMesh };
  Kind kind = Kind::kBox;
  Vec3 lo, hi;                         ///< box corners (m)
  Vec3 base;                           ///< cylinder base centre (m)
  Vec3 axis{0, 0, 1};                  ///< cylinder axis (unit)
  double radius = 0.0;                 ///< cylinder radius (m)
  double height = 0.0;                 ///< cylinder height (m)
  const TriangleMesh* mesh = nullptr;  ///< closed mesh (not owned)

  static Region box(const Vec3& lo, const Vec3& hi) {
    Region g;
    g.lo = lo;
    g.hi = hi;
    return g;
  }
  static Region cylinder(const Vec3& base, const Vec3& axis, double radius, double height) {
    Region g;
    g.kind = Kind::kCylinder;
    g.base = base;
    g.axis = (1.0 / norm(axis)) * axis;
    g.radius = radius;
    g.height = height;
    return g;
  }
  static Region closed_mesh(const TriangleMesh* m) {
    Region g;
    g.kind = Kind::kMesh;
    g.mesh = m;
    return g;
  }

  double volume() const;                  ///< m^3
  void bounds(Vec3& lo, Vec3& hi) const;  ///< axis-aligned bounds (m)
};

struct FillSpec {
  Region region;
  SizeDistribution sizes;
  MaterialMix mix;
  long count = 0;                    ///< target number of particles (> 0), or
  double solid_fraction = 0.0;       ///< target solid fraction in (0, 1) when count == 0
  int attempts_per_particle = 2000;  ///< tries before the fill gives up
  std::uint64_t seed = 1;
  Vec3 velocity;  ///< initial velocity of every particle (m/s)
};

struct FillResult {
  std::vector<ParticleInit> particles;
  double solid_fraction = 0.0;  ///< placed solid volume / region volume
  bool reached = false;         ///< the target count/fraction was placed
  long attempts = 0;            ///< positions tried
  std::string message;          ///< why not, when !reached
};

/// Random sequential addition: radii are drawn first (to the count, or until their volume reaches
/// the target fraction), sorted large to small, then each is put at uniformly random positions
/// until one lies inside the region without overlapping any placed sphere.
FillResult random_fill(const FillSpec& spec);

/// Regular lattices: simple cubic or face-centred cubic, spacing 2 r_max (1 + gap), origin at the
/// region's low corner + r_max; points whose sphere lies inside the region are kept (in x, y, z
/// lexicographic order). Radii and materials are drawn from the distribution and mix.
enum class Lattice { kCubic, kFcc };
FillResult lattice_fill(const Region& region, Lattice lattice, double gap, const SizeDistribution& sizes,
                        const MaterialMix& mix, std::uint64_t seed, long max_count = 0);

/// Whether a sphere (centre x, radius r) lies entirely inside the region. For a mesh region the
/// topology and index of `region.mesh` must be passed.
bool sphere_inside(const Region& region, const Vec3& x, double r, const MeshTopology* topo = nullptr,
                   const MeshIndex* index = nullptr);

}  // namespace tdk::dem
