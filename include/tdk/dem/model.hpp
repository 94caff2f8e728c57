#pragma once
// The immutable description of a DEM simulation (MuJoCo's mjModel in spirit): materials, the
// material-pair contact table, plane walls and their prescribed motion, gravity, time step and the
// neighbour-list skin. A run mutates a State (state.hpp); the model never changes during it.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tdk/dem/bonded.hpp"
#include "tdk/dem/contact.hpp"
#include "tdk/dem/mesh_wall.hpp"
#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// A bulk material. SI.
struct Material {
  std::string name;
  double density = 1500.0;      ///< kg/m^3, > 0
  double youngs_modulus = 5e6;  ///< Pa, > 0
  double poisson_ratio = 0.3;   ///< in [0, 0.5)
};

/// Prescribed motion of a plane wall: x(t) = x0 + velocity * clamp(t, start, stop) - velocity * start
/// + amplitude * sin(2 pi f t), a translation; or, when `prescribed` is not fixed, a translation and
/// rotation by a table or a programme (mesh_motion.hpp, as for meshes) in place of the above.
struct WallMotion {
  Vec3 velocity;                                            ///< constant velocity while moving (m/s)
  double start_s = 0.0;                                     ///< constant motion starts (s)
  double stop_s = std::numeric_limits<double>::infinity();  ///< and stops (s)
  Vec3 amplitude;                                           ///< oscillation amplitude (m), zero for none
  double frequency_hz = 0.0;                                ///< oscillation frequency (Hz)
  /// Translation and rotation (dem-walls). When not fixed it replaces the members above: the plane's
  /// point and normal are carried by the pose (the normal turns with it), the wall's velocity at a
  /// contact point is v + omega x (x - pivot), and torques are taken about the moving pivot,
  /// prescribed.pivot() + translation (the study's pivot_mm, by default point_mm).
  PrescribedMotion prescribed;

  Vec3 displacement(double t) const;  ///< from the initial position (m)
  Vec3 velocity_at(double t) const;   ///< m/s
  /// Largest |displacement(t1) - displacement(t0)| bound over [t0, t1] is not needed: the engine
  /// measures the displacement since the last neighbour-list build directly.
};

/// An infinite plane; particles live on the side its normal points to.
struct PlaneWall {
  std::string name;
  Vec3 point;        ///< a point of the plane at t = 0 (m); torques are taken about it (moving with the wall)
  Vec3 normal;       ///< unit normal into the particle side
  int material = 0;  ///< index into Model::materials
  WallMotion motion;
};

/// A plane wall at one instant: a point of it, its normal, the rigid motion's rates and the point
/// torques are taken about (m, m/s, rad/s). Without prescribed motion: omega = 0, pivot = point.
struct PlaneNow {
  Vec3 point, normal, velocity, omega, pivot;
  /// Velocity of the wall's material point at world position x (m/s).
  Vec3 velocity_at(const Vec3& x) const { return velocity + cross(omega, x - pivot); }
};
PlaneNow plane_at(const PlaneWall& w, double t);

struct Model {
  std::vector<Material> materials;
  std::vector<PairParams> pairs;             ///< materials.size()^2, symmetric; pair(a, b)
  std::vector<PlaneWall> walls;              ///< at most 32
  std::vector<MeshWall> meshes;              ///< triangle-mesh walls (dem-models: mesh_wall.hpp)
  Vec3 gravity{0.0, 0.0, -9.81};             ///< m/s^2
  double dt = 1e-6;                          ///< time step (s)
  double skin = 3e-4;                        ///< neighbour-list skin (m), > 0
  Vec3 domain_lo, domain_hi;                 ///< box of the cell grid (m); particles outside are binned at its faces
  ModelCombo combo = ModelCombo::kHertzCdt;  ///< the kernel instance (set by finalize_model)
  double max_gap = 0.0;                      ///< largest interaction_gap of any pair (m)
  bool uses_aux = false;                     ///< some pair's model keeps ContactAux history (set by finalize_model)
  BondedModel bonded;                        ///< bond materials, held particles, loads (bonded.hpp)

  const PairParams& pair(int a, int b) const {
    return pairs[static_cast<std::size_t>(a) * materials.size() + static_cast<std::size_t>(b)];
  }
  PairParams& pair(int a, int b) {
    return pairs[static_cast<std::size_t>(a) * materials.size() + static_cast<std::size_t>(b)];
  }
};

/// Effective moduli of two materials: 1/E* = sum (1 - nu^2)/E, 1/G* = sum 2(2 - nu)(1 + nu)/E
/// (Hertz 1882; Mindlin 1949, as EDEM writes them).
double effective_modulus(const Material& a, const Material& b);
double effective_shear_modulus(const Material& a, const Material& b);

/// Derives every pair's constants and the kernel combination. Call after filling the model.
void finalize_model(Model& m);

/// Rayleigh time of a sphere, T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2(1+nu)) (s)
/// (Rayleigh-wave speed approximation used by EDEM; Li et al. 2005).
double rayleigh_time(const Material& mat, double radius);
/// Hertz collision time of two bodies, t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) (s) (Hertz 1882;
/// Johnson 1985, eq. 11.24), for an impact speed v > 0.
double hertz_contact_time(double m_eff, double r_eff, double e_star, double v);

}  // namespace tdk::dem
