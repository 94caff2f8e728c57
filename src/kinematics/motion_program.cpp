// Motion programmes: segments of normalised laws laid end to end, with joint continuity.
#include "tdk/kinematics/motion_program.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tdk/core/error.hpp"

namespace tdk::kinematics {

const char* to_string(SegmentKind k) {
  switch (k) {
    case SegmentKind::kRise: return "rise";
    case SegmentKind::kFall: return "fall";
    case SegmentKind::kDwell: return "dwell";
  }
  return "?";
}

std::string Joint::text() const {
  if (continuity < 0) return fmt::format("x = {:.6g}: position jumps by {:+.6g}", x, ds);
  if (continuity == 0) return fmt::format("x = {:.6g}: velocity jumps by {:+.6g}", x, dv);
  if (continuity == 1) return fmt::format("x = {:.6g}: acceleration jumps by {:+.6g}", x, da);
  return fmt::format("x = {:.6g}: continuous to acceleration", x);
}

MotionProgram& MotionProgram::add(Segment seg) {
  TDK_ASSERT(seg.duration > 0.0);
  TDK_ASSERT(seg.lift >= 0.0);
  TDK_ASSERT(seg.u_begin >= 0.0 && seg.u_begin < seg.u_end && seg.u_end <= 1.0);
  const double x0 = length();
  const double s_start = position_at_joint(segs_.size());
  segs_.push_back(std::move(seg));
  x_.push_back(x0 + segs_.back().duration);
  s_end_.push_back(s_start);  // provisional, so eval() has the segment's start position
  s_end_.back() = eval(segs_.size() - 1, x_.back()).s;
  return *this;
}

MotionProgram& MotionProgram::rise(double lift, double duration, MotionLaw law, std::string label) {
  return add({SegmentKind::kRise, law, lift, duration, 0.0, 1.0, std::move(label)});
}

MotionProgram& MotionProgram::fall(double lift, double duration, MotionLaw law, std::string label) {
  return add({SegmentKind::kFall, law, lift, duration, 0.0, 1.0, std::move(label)});
}

MotionProgram& MotionProgram::dwell(double duration, std::string label) {
  return add({SegmentKind::kDwell, MotionLaw::kUniform, 0.0, duration, 0.0, 1.0, std::move(label)});
}

ProgramPoint MotionProgram::eval(std::size_t k, double x) const {
  const Segment& g = segs_[k];
  const double xs = segment_start(k);
  const double s_start = position_at_joint(k);
  ProgramPoint p;
  p.x = x;
  p.segment = k;
  if (g.kind == SegmentKind::kDwell) {
    p.s = s_start;
    return p;
  }
  // Chain rule from u to x: u = u_begin + (x − xs)/T, T the span of the whole law.
  const double T = g.law_span();
  const double u = std::clamp(g.u_begin + (x - xs) / T, g.u_begin, g.u_end);
  const LawPoint q = evaluate(g.law, u);
  const double s_begin = evaluate(g.law, g.u_begin).s;
  const double sign = g.kind == SegmentKind::kRise ? 1.0 : -1.0;
  p.s = s_start + sign * g.lift * (q.s - s_begin);
  p.v = sign * g.lift / T * q.v;
  p.a = sign * g.lift / (T * T) * q.a;
  p.j = sign * g.lift / (T * T * T) * q.j;
  return p;
}

ProgramPoint MotionProgram::at(double x) const {
  TDK_ASSERT(!segs_.empty());
  x = std::clamp(x, 0.0, length());
  // First segment whose end lies beyond x; the last one holds the end point.
  auto it = std::upper_bound(x_.begin(), x_.end(), x);
  std::size_t k = static_cast<std::size_t>(it - x_.begin());
  if (k >= segs_.size()) k = segs_.size() - 1;
  return eval(k, x);
}

std::vector<Joint> MotionProgram::joints(Boundary b, double tol) const {
  std::vector<Joint> out;
  if (segs_.empty()) return out;
  const std::size_t n = segs_.size();
  const ProgramPoint pk = peaks();
  double s_scale = std::abs(s0_);
  for (double e : s_end_) s_scale = std::max(s_scale, std::abs(e));
  // The state just before joint k and just after it; the ends join rest or each other.
  auto before = [&](std::size_t k) -> ProgramPoint {
    if (k > 0) return eval(k - 1, x_[k - 1]);
    if (b == Boundary::kCyclic) return eval(n - 1, x_[n - 1]);
    ProgramPoint r;
    r.s = s0_;
    return r;
  };
  for (std::size_t k = 0; k <= n; ++k) {
    if (k == n && b == Boundary::kCyclic) break;  // the end is joint 0 again
    ProgramPoint pre = before(k);
    ProgramPoint post;
    if (k < n) {
      post = eval(k, segment_start(k));
    } else {
      post.s = s_end_.back();  // at rest after the end
    }
    Joint j;
    j.index = k;
    j.x = segment_start(k);
    j.ds = post.s - pre.s;
    j.dv = post.v - pre.v;
    j.da = post.a - pre.a;
    // Jumps are judged relative to the programme's own scale of each quantity (its largest
    // position, its peak velocity and acceleration), never against an absolute number in the
    // units of s and x: a rounding-level |Δv| of a few 1e-12 m/s is no jump.
    const double scale_s = std::max(s_scale, std::abs(pre.s) + std::abs(post.s));
    const double scale_v = std::max(pk.v, std::abs(pre.v) + std::abs(post.v));
    const double scale_a = std::max(pk.a, std::abs(pre.a) + std::abs(post.a));
    if (std::abs(j.ds) > tol * scale_s)
      j.continuity = -1;
    else if (std::abs(j.dv) > tol * scale_v)
      j.continuity = 0;
    else if (std::abs(j.da) > tol * scale_a)
      j.continuity = 1;
    else
      j.continuity = 2;
    out.push_back(j);
  }
  return out;
}

ProgramSamples MotionProgram::sample(std::size_t n) const {
  TDK_ASSERT(n >= 2);
  ProgramSamples r;
  const double L = length();
  for (std::size_t i = 0; i < n; ++i) {
    const double x = L * static_cast<double>(i) / static_cast<double>(n - 1);
    const ProgramPoint p = at(x);
    r.x.push_back(x);
    r.s.push_back(p.s);
    r.v.push_back(p.v);
    r.a.push_back(p.a);
    r.j.push_back(p.j);
  }
  return r;
}

ProgramPoint MotionProgram::peaks() const {
  ProgramPoint m;
  for (std::size_t k = 0; k < segs_.size(); ++k) {
    const Segment& g = segs_[k];
    if (g.kind == SegmentKind::kDwell) continue;
    const double T = g.law_span();
    if (g.u_begin == 0.0 && g.u_end == 1.0) {
      // Full law: the closed-form coefficients.
      const LawPeaks c = kinematics::peaks(g.law);
      m.v = std::max(m.v, g.lift / T * c.v);
      m.a = std::max(m.a, g.lift / (T * T) * c.a);
      m.j = std::max(m.j, g.lift / (T * T * T) * c.j);
      continue;
    }
    // A window: dense samples, ends included (relative error of the peak below ~1e-6 for the
    // smooth laws: a 4096-interval grid around an interior extremum).
    constexpr int kN = 4096;
    const double xs = segment_start(k);
    for (int i = 0; i <= kN; ++i) {
      const ProgramPoint p = eval(k, xs + g.duration * i / kN);
      m.v = std::max(m.v, std::abs(p.v));
      m.a = std::max(m.a, std::abs(p.a));
      m.j = std::max(m.j, std::abs(p.j));
    }
  }
  return m;
}

}  // namespace tdk::kinematics
