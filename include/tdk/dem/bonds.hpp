#pragma once
// Parallel bonds between particles (Potyondy & Cundall 2004, IJRMMS 41:1329), for roots and fibres.
// A bond is a short elastic beam of circular section glued between two particles:
//   radius        Rb = lambda min(R_i, R_j);  A = pi Rb^2,  I = pi Rb^4 / 4,  J = pi Rb^4 / 2
//   stiffnesses   Kn = Eb A / L,  Ks = Gb A / L,  Kb = Eb I / L,  Kt = Gb J / L  (bond moduli over
//                 the bond length L = centre distance at creation; k_n = Eb/L is P&C's k-bar_n)
//   normal force  Fn = -Kn (d - L)                 (taken from the current length, so no drift)
//   shear force   dFs = -Ks dUs,  dUs = vs dt      (incremental, as P&C)
//   twisting      dMt = -Kt dtheta_n               (about n)
//   bending       dMb = -Kb dtheta_s               (about an axis in the section plane)
//   The stored shear force and moments are turned into the new section plane every step.
//   damping       each mode gets a dashpot 2 beta sqrt(K m*) (or sqrt(K I*) for moments), like
//                 LIGGGHTS_Flexible_Fibers' bond_gran; it is not part of the stored (breaking) loads.
//   breakage      sigma = -Fn/A + |Mb| Rb / I >= sigma_c   (tension), or
//                 tau   = |Fs|/A + |Mt| Rb / J >= tau_c     (shear)       (P&C 2004, eq. 12)
// n points from j to i; the forces returned act on i (j gets the opposite force).
#include <cstdint>
#include <limits>
#include <vector>

#include "tdk/dem/vec3.hpp"

namespace tdk::dem {

/// The bond material of a pair of particle materials. SI.
struct BondMaterial {
  double radius_multiplier = 1.0;                                     ///< lambda (-), > 0: Rb = lambda min(R_i, R_j)
  double youngs_modulus = 0.0;                                        ///< Eb (Pa), > 0
  double shear_modulus = 0.0;                                         ///< Gb (Pa), > 0 (Eb / (2 (1 + nu)))
  double tensile_strength = std::numeric_limits<double>::infinity();  ///< sigma_c (Pa)
  double shear_strength = std::numeric_limits<double>::infinity();    ///< tau_c (Pa)
  double damping_ratio = 0.0;                                         ///< beta (-), >= 0, per mode
};

/// One bond and its stored loads.
struct Bond {
  std::uint32_t i = 0, j = 0;  ///< particle indices (creation order)
  double length0 = 0.0;        ///< L (m)
  double radius = 0.0;         ///< Rb (m)
  Vec3 fs;                     ///< stored shear force on i (N)
  Vec3 mt;                     ///< stored twisting moment on i (N m), along n
  Vec3 mb;                     ///< stored bending moment on i (N m), in the section plane
  bool broken = false;
  std::uint8_t broke_by = 0;  ///< 1 tension, 2 shear, when broken
};

/// The kinematic state of one particle as a bond sees it.
struct BondBody {
  Vec3 x, v, w;          ///< centre (m), velocity (m/s), angular velocity (rad/s)
  double r = 0.0;        ///< radius (m)
  double m = 0.0;        ///< mass (kg)
  double inertia = 0.0;  ///< moment of inertia (kg m^2)
};

/// Forces of one bond on i (f, t_i) and the torque on j (t_j); j's force is -f.
struct BondForces {
  Vec3 f, t_i, t_j;
};

/// A new bond between bodies a (index i) and b (index j) at their current distance.
Bond make_bond(std::uint32_t i, std::uint32_t j, const BondBody& a, const BondBody& b, const BondMaterial& mat);

/// Advances one bond by dt (s): updates the stored loads, tests breakage (a bond that breaks gives no
/// force from this step on) and returns the forces.
BondForces bond_step(const BondMaterial& mat, Bond& bond, const BondBody& a, const BondBody& b, double dt);

/// Tensile and shear stress of a bond's stored loads (Pa), the quantities its strengths bound.
struct BondStress {
  double sigma = 0.0;
  double tau = 0.0;
};
BondStress bond_stress(const Bond& bond, const BondBody& a, const BondBody& b, const BondMaterial& mat);

/// Bonds between every pair of particles whose gap is at most `gap_fraction` (r_i + r_j), in a fixed
/// order (i ascending, then j). A cell grid keeps this O(N). `x` (m), `r` (m).
std::vector<std::pair<std::uint32_t, std::uint32_t>> touching_pairs(const std::vector<Vec3>& x,
                                                                    const std::vector<double>& r, double gap_fraction);

}  // namespace tdk::dem
