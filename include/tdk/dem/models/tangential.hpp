#pragma once
// The tangential role: a spring-dashpot on an accumulated displacement history with a Coulomb limit
// (Cundall & Strack 1979; the form EDEM's Hertz-Mindlin uses with St = 8 G* a). This is the code the
// engine runs for every contact (contact_forces() in tdk/dem/contact.hpp; the batched Hertz-Mindlin
// kernel repeats it lane by lane and is tested bit for bit against it), and the code the closed-form
// oblique-impact tests run.
#include <cmath>

#include "tdk/dem/vec3.hpp"

namespace tdk::dem::models {

/// Keeps the history in the current tangent plane (unit normal n): its length stays, its direction is
/// the projection's. A history that is all normal is dropped.
inline void rotate_history(Vec3& shear, const Vec3& n) {
  const double s2 = norm2(shear);
  if (s2 > 0.0) {
    const Vec3 sp = shear - dot(shear, n) * n;
    const double sp2 = norm2(sp);
    shear = sp2 > 0.0 ? std::sqrt(s2 / sp2) * sp : Vec3{};
  }
}

/// Tangential force on body i for one step (N). shear (m): history of i relative to j, in the tangent
/// plane, updated in place (shear += vt dt; at the limit set to the spring length that carries the
/// limit force, shear = -F/kt, so unloading is elastic from there); vt (m/s): relative tangential
/// velocity of i's contact point; kt (N/m), ct (N s/m): stiffness and damping; limit (N): the Coulomb
/// bound mu |load| >= 0. `sliding` (optional) is set when the limit was hit.
inline Vec3 tangential_force(Vec3& shear, const Vec3& vt, double dt, double kt, double ct, double limit,
                             bool* sliding = nullptr) {
  shear += dt * vt;
  Vec3 ft = -kt * shear - ct * vt;
  const double ft2 = norm2(ft);
  if (ft2 > limit * limit) {
    // Coulomb: slide at the limit; the spring alone carries it.
    ft *= limit / std::sqrt(ft2);
    shear = kt > 0.0 ? (-1.0 / kt) * ft : Vec3{};
    if (sliding) *sliding = true;
  }
  return ft;
}

/// The tangential force as LIGGGHTS-PUBLIC 3.8 computes it (tangential_model_history.h; the
/// `conventions = "liggghts"` of a pair, docs/dem-models.md): shear += vt dt, then projected onto the
/// tangent plane of the unit normal n (it shortens as n turns); the Coulomb test on the spring force
/// kt |shear| alone; at the limit the spring force scaled to `limit` and shear = -F/kt; while sticking
/// spring + dashpot, which may exceed `limit`. Arguments as tangential_force().
inline Vec3 tangential_force_spring_tested(Vec3& shear, const Vec3& n, const Vec3& vt, double dt, double kt, double ct,
                                           double limit, bool* sliding = nullptr) {
  shear += dt * vt;
  shear -= dot(shear, n) * n;
  Vec3 ft = -kt * shear;
  const double fs2 = norm2(ft);
  if (fs2 > limit * limit) {
    ft *= limit / std::sqrt(fs2);
    shear = kt > 0.0 ? (-1.0 / kt) * ft : Vec3{};
    if (sliding) *sliding = true;
  } else {
    ft -= ct * vt;
  }
  return ft;
}

}  // namespace tdk::dem::models
