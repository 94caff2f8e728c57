// Normalised motion laws: closed forms (Rothbart 2004; Norton 2009). The modified trapezoid and
// modified sine are built from their acceleration pieces, integrated in closed form once.
#include "tdk/kinematics/motion_law.hpp"
#include "tdk/core/units.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace tdk::kinematics {
namespace {

using tdk::units::kPi;

// One piece of a piecewise acceleration law on [u0, u1]:
//   S''(u) = c + amp·sin(w·(u − u0) + psi),
// with S' and S at u0 carried from the previous piece (v0, s0), so that
//   S'(u) = v0 + c·du − amp/w·(cos(w·du + psi) − cos psi)
//   S(u)  = s0 + v0·du + c·du²/2 − amp/w·((sin(w·du + psi) − sin psi)/w − cos psi·du),  du = u − u0.
struct Piece {
  double u0, u1, c, amp, w, psi;
  double v0 = 0.0, s0 = 0.0;
};

LawPoint eval_piece(const Piece& p, double u) {
  const double du = u - p.u0;
  const double arg = p.w * du + p.psi;
  LawPoint r;
  r.j = p.amp * p.w * std::cos(arg);
  r.a = p.c + p.amp * std::sin(arg);
  r.v = p.v0 + p.c * du - p.amp / p.w * (std::cos(arg) - std::cos(p.psi));
  r.s = p.s0 + p.v0 * du + 0.5 * p.c * du * du -
        p.amp / p.w * ((std::sin(arg) - std::sin(p.psi)) / p.w - std::cos(p.psi) * du);
  return r;
}

// Chains the pieces (v, s continuous) and scales the amplitude so that S(1) = 1.
template <std::size_t N>
std::array<Piece, N> normalise(std::array<Piece, N> ps) {
  double v = 0.0, s = 0.0;
  for (auto& p : ps) {
    p.v0 = v;
    p.s0 = s;
    const LawPoint e = eval_piece(p, p.u1);
    v = e.v;
    s = e.s;
  }
  // S is linear in the common amplitude (all pieces scale together).
  for (auto& p : ps) {
    p.c /= s;
    p.amp /= s;
    p.v0 /= s;
    p.s0 /= s;
  }
  return ps;
}

// Modified trapezoid: sine ramps of 1/8, plateaus of 1/4 (Norton 2009, §3.6).
const std::array<Piece, 5>& modified_trapezoid() {
  static const std::array<Piece, 5> ps = normalise(std::array<Piece, 5>{{
      {0.0, 0.125, 0.0, 1.0, 4.0 * kPi, 0.0},
      {0.125, 0.375, 1.0, 0.0, 1.0, 0.0},
      {0.375, 0.625, 0.0, 1.0, 4.0 * kPi, kPi / 2.0},
      {0.625, 0.875, -1.0, 0.0, 1.0, 0.0},
      {0.875, 1.0, 0.0, 1.0, 4.0 * kPi, -kPi / 2.0},
  }});
  return ps;
}

// Modified sine: quarter sines of period 1/2 over the first and last 1/8, a cosine of period 3/2
// in between (Norton 2009, §3.6).
const std::array<Piece, 3>& modified_sine() {
  static const std::array<Piece, 3> ps = normalise(std::array<Piece, 3>{{
      {0.0, 0.125, 0.0, 1.0, 4.0 * kPi, 0.0},
      {0.125, 0.875, 0.0, 1.0, 4.0 * kPi / 3.0, kPi / 2.0},
      {0.875, 1.0, 0.0, 1.0, 4.0 * kPi, -kPi / 2.0},
  }});
  return ps;
}

template <std::size_t N>
LawPoint eval_pieces(const std::array<Piece, N>& ps, double u) {
  for (const auto& p : ps)
    if (u < p.u1) return eval_piece(p, u);
  return eval_piece(ps.back(), u);
}

}  // namespace

LawPoint evaluate(MotionLaw law, double u) {
  u = std::clamp(u, 0.0, 1.0);
  LawPoint r;
  switch (law) {
    case MotionLaw::kUniform: r = {u, 1.0, 0.0, 0.0}; break;
    case MotionLaw::kConstantAcceleration:
      if (u < 0.5)
        r = {2.0 * u * u, 4.0 * u, 4.0, 0.0};
      else
        r = {1.0 - 2.0 * (1.0 - u) * (1.0 - u), 4.0 * (1.0 - u), -4.0, 0.0};
      break;
    case MotionLaw::kHarmonic: {  // seed 001, eq. (1) in normalised form
      const double c = std::cos(kPi * u), s = std::sin(kPi * u);
      r = {0.5 * (1.0 - c), 0.5 * kPi * s, 0.5 * kPi * kPi * c, -0.5 * kPi * kPi * kPi * s};
      break;
    }
    case MotionLaw::kCycloidal: {
      const double c = std::cos(2.0 * kPi * u), s = std::sin(2.0 * kPi * u);
      r = {u - s / (2.0 * kPi), 1.0 - c, 2.0 * kPi * s, 4.0 * kPi * kPi * c};
      break;
    }
    case MotionLaw::kPoly345: {
      const double u2 = u * u, u3 = u2 * u;
      r = {u3 * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - u) * (1.0 - u), 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
           60.0 * (1.0 - 6.0 * u + 6.0 * u2)};
      break;
    }
    case MotionLaw::kPoly4567: {
      const double w = u * (1.0 - u);
      const double u4 = u * u * u * u;
      r = {u4 * (35.0 - 84.0 * u + 70.0 * u * u - 20.0 * u * u * u), 140.0 * w * w * w, 420.0 * w * w * (1.0 - 2.0 * u),
           840.0 * w * (1.0 - 5.0 * w)};
      break;
    }
    case MotionLaw::kModifiedTrapezoid: r = eval_pieces(modified_trapezoid(), u); break;
    case MotionLaw::kModifiedSine: r = eval_pieces(modified_sine(), u); break;
  }
  return r;
}

LawPeaks peaks(MotionLaw law) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (law) {
    case MotionLaw::kUniform: return {1.0, 0.0, 0.0};
    case MotionLaw::kConstantAcceleration: return {2.0, 4.0, kInf};  // S'' jumps from +4 to −4 at u = 1/2
    case MotionLaw::kHarmonic: return {kPi / 2.0, kPi * kPi / 2.0, kPi * kPi * kPi / 2.0};
    case MotionLaw::kCycloidal: return {2.0, 2.0 * kPi, 4.0 * kPi * kPi};
    case MotionLaw::kPoly345:
      // S' peaks at u = 1/2; S'' at u = 1/2 ± √3/6; |S'''| at the ends (60) and 30 at u = 1/2.
      return {15.0 / 8.0, 10.0 / std::sqrt(3.0), 60.0};
    case MotionLaw::kPoly4567:
      // S' = 140 w³ (w = u(1−u)) peaks at w = 1/4; S'' at 1 − 2u = 1/√5; S''' = 840 w(1 − 5w) at w = 1/4.
      return {140.0 / 64.0, 84.0 * std::sqrt(5.0) / 25.0, 52.5};
    case MotionLaw::kModifiedTrapezoid: {
      const auto& ps = modified_trapezoid();
      const double amp = ps[0].amp;  // the plateau value equals the ramp amplitude
      return {eval_pieces(ps, 0.5).v, amp, amp * 4.0 * kPi};
    }
    case MotionLaw::kModifiedSine: {
      const auto& ps = modified_sine();
      const double amp = ps[0].amp;
      return {eval_pieces(ps, 0.5).v, amp, amp * 4.0 * kPi};
    }
  }
  return {};
}

const char* to_string(MotionLaw law) {
  switch (law) {
    case MotionLaw::kUniform: return "uniform";
    case MotionLaw::kConstantAcceleration: return "constant_acceleration";
    case MotionLaw::kHarmonic: return "harmonic";
    case MotionLaw::kCycloidal: return "cycloidal";
    case MotionLaw::kPoly345: return "poly345";
    case MotionLaw::kPoly4567: return "poly4567";
    case MotionLaw::kModifiedTrapezoid: return "modified_trapezoid";
    case MotionLaw::kModifiedSine: return "modified_sine";
  }
  return "?";
}

const std::vector<MotionLaw>& all_motion_laws() {
  static const std::vector<MotionLaw> v = {MotionLaw::kUniform,           MotionLaw::kConstantAcceleration,
                                           MotionLaw::kHarmonic,          MotionLaw::kCycloidal,
                                           MotionLaw::kPoly345,           MotionLaw::kPoly4567,
                                           MotionLaw::kModifiedTrapezoid, MotionLaw::kModifiedSine};
  return v;
}

std::optional<MotionLaw> motion_law_from_string(std::string_view name) {
  for (MotionLaw l : all_motion_laws())
    if (name == to_string(l)) return l;
  return std::nullopt;
}

std::vector<std::string> motion_law_names() {
  std::vector<std::string> n;
  for (MotionLaw l : all_motion_laws()) n.emplace_back(to_string(l));
  return n;
}

}  // namespace tdk::kinematics
