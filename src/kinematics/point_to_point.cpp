// Rest-to-rest moves under speed, acceleration and jerk limits (Biagiotti & Melchiorri 2008,
// §3.2 and §3.4).
#include "tdk/kinematics/point_to_point.hpp"

#include <algorithm>
#include <cmath>

#include "tdk/core/error.hpp"

namespace tdk::kinematics {

namespace {

// The acceleration phase to a peak speed vp: its duration T1, the jerk time Tj, the constant-
// acceleration time Ta and the acceleration reached. The phase is symmetric about its middle, so
// it covers vp·T1/2.
struct AccelPhase {
  double T1 = 0.0, Tj = 0.0, Ta = 0.0, ap = 0.0;
};

AccelPhase accel_phase(double vp, const MoveLimits& L) {
  AccelPhase p;
  if (vp <= 0.0) return p;
  const bool a_inf = std::isinf(L.acceleration), j_inf = std::isinf(L.jerk);
  if (j_inf) {
    // Trapezoid: a constant acceleration (a velocity step when it is unlimited too).
    p.ap = L.acceleration;
    p.Ta = a_inf ? 0.0 : vp / L.acceleration;
    p.T1 = p.Ta;
    return p;
  }
  if (!a_inf && vp * L.jerk >= L.acceleration * L.acceleration) {
    p.ap = L.acceleration;
    p.Tj = L.acceleration / L.jerk;
    p.Ta = std::max(0.0, vp / L.acceleration - p.Tj);
  } else {
    // The acceleration limit is not reached: a triangle of acceleration.
    p.Tj = std::sqrt(vp / L.jerk);
    p.ap = L.jerk * p.Tj;
    p.Ta = 0.0;
  }
  p.T1 = 2.0 * p.Tj + p.Ta;
  return p;
}

// Peak speed of a move too short to cruise: d = vp·T1(vp).
double short_move_speed(double d, const MoveLimits& L) {
  if (std::isinf(L.jerk)) return std::sqrt(d * L.acceleration);
  if (!std::isinf(L.acceleration)) {
    const double a = L.acceleration, j = L.jerk;
    const double vp = 0.5 * a * (-a / j + std::sqrt(a * a / (j * j) + 4.0 * d / a));
    if (vp * j >= a * a) return vp;
  }
  return std::cbrt(0.5 * d * std::sqrt(L.jerk)) * std::cbrt(0.5 * d * std::sqrt(L.jerk));  // (d√j/2)^(2/3)
}

// Advances a state by τ under constant jerk j from acceleration a0.
MoveState advance(MoveState s, double a0, double j, double tau) {
  MoveState r;
  r.s = s.s + s.v * tau + 0.5 * a0 * tau * tau + j * tau * tau * tau / 6.0;
  r.v = s.v + a0 * tau + 0.5 * j * tau * tau;
  r.a = a0 + j * tau;
  return r;
}

}  // namespace

MoveProfile plan_move(double distance, const MoveLimits& L) {
  TDK_ASSERT(std::isfinite(L.speed) && L.speed > 0.0 && L.acceleration > 0.0 && L.jerk > 0.0);
  MoveProfile p;
  p.distance = std::abs(distance);
  const double d = p.distance;
  if (d == 0.0) return p;

  // Peak speed: the limit when the move is long enough to reach it, else the short-move speed.
  AccelPhase ph = accel_phase(L.speed, L);
  double cruise = 0.0;
  if (d >= L.speed * ph.T1) {
    p.peak_speed = L.speed;
    p.reaches_speed = true;
    cruise = d / L.speed - ph.T1;
  } else {
    p.peak_speed = short_move_speed(d, L);
    ph = accel_phase(p.peak_speed, L);
  }
  p.peak_acceleration = ph.ap;
  const double j = std::isinf(L.jerk) ? 0.0 : L.jerk;
  const bool trapezoid = std::isinf(L.jerk);
  // Seven pieces: jerk up, constant acceleration, jerk down, cruise, and the mirror image.
  p.piece_time = {ph.Tj, ph.Ta, ph.Tj, cruise, ph.Tj, ph.Ta, ph.Tj};
  p.piece_jerk = {j, 0.0, -j, 0.0, -j, 0.0, j};
  if (trapezoid) {
    p.piece_accel = {0.0, ph.ap, 0.0, 0.0, 0.0, -ph.ap, 0.0};
  } else {
    p.piece_accel = {0.0, ph.ap, ph.ap, 0.0, 0.0, -ph.ap, -ph.ap};
  }
  p.duration = 0.0;
  for (double t : p.piece_time) p.duration += t;
  return p;
}

MoveState MoveProfile::at(double t) const {
  MoveState s;
  if (distance == 0.0) return s;
  t = std::clamp(t, 0.0, duration);
  for (std::size_t k = 0; k < piece_time.size(); ++k) {
    const double tau = piece_time[k];
    if (tau <= 0.0) continue;
    // A velocity step (unlimited acceleration) reaches the cruise speed at once.
    if (k == 3) s.v = peak_speed;
    if (t <= tau) {
      MoveState r = advance(s, piece_accel[k], piece_jerk[k], t);
      if (k == 3) r.a = 0.0;
      return r;
    }
    s = advance(s, piece_accel[k], piece_jerk[k], tau);
    t -= tau;
  }
  s.s = distance;
  s.v = 0.0;
  s.a = 0.0;
  return s;
}

double move_time(double distance, const MoveLimits& lim) { return plan_move(distance, lim).duration; }

}  // namespace tdk::kinematics
