#pragma once
// A motion programme: rises, returns and dwells laid end to end over one independent variable x
// (a cam angle in rad, or a time in s). Each segment runs a normalised motion law (motion_law.hpp),
// or a window [u_begin, u_end] of one (a drive that starts and stops part-way through a law, as the
// seed 001 end-effector does). The programme evaluates displacement and its first three
// derivatives with respect to x, and reports continuity at every joint with the size of each jump.
//
//   using namespace tdk::kinematics;
//   MotionProgram p;                                   // starts at s = 0
//   p.rise(0.0125, kPi, MotionLaw::kHarmonic)          // 12.5 mm over 180° of cam angle
//    .dwell(0.5)
//    .fall(0.0125, kPi, MotionLaw::kHarmonic);
//   ProgramPoint q = p.at(1.0);                        // q.s (m), q.v (m/rad), ...
//   for (const Joint& j : p.joints(Boundary::kCyclic)) ...  // j.dv, j.da, j.continuity
#include <cstddef>
#include <string>
#include <vector>

#include "tdk/kinematics/motion_law.hpp"

namespace tdk::kinematics {

enum class SegmentKind { kRise, kFall, kDwell };
const char* to_string(SegmentKind k);

/// One segment. Its displacement over the window is lift·(S(u_end) − S(u_begin)) for a rise and
/// −lift·(S(u_end) − S(u_begin)) for a fall; a dwell holds position.
struct Segment {
  SegmentKind kind = SegmentKind::kDwell;
  MotionLaw law = MotionLaw::kHarmonic;
  double lift = 0.0;      ///< lift of the whole law (u from 0 to 1), in the unit of s (m); ≥ 0
  double duration = 0.0;  ///< span of x this segment occupies (rad or s); > 0
  double u_begin = 0.0;   ///< window of the law that is run, 0 ≤ u_begin < u_end ≤ 1
  double u_end = 1.0;
  std::string label;  ///< optional, e.g. "128 → 72"

  /// Span of x the whole law (u from 0 to 1) would take: duration/(u_end − u_begin).
  double law_span() const { return duration / (u_end - u_begin); }
};

/// Displacement and derivatives with respect to x at one point of the programme.
struct ProgramPoint {
  double x = 0.0;
  double s = 0.0;           ///< displacement (m)
  double v = 0.0;           ///< ds/dx (m/rad or m/s)
  double a = 0.0;           ///< d²s/dx²
  double j = 0.0;           ///< d³s/dx³
  std::size_t segment = 0;  ///< index of the segment that holds x
};

/// How the ends of the programme are joined: to rest (the follower stands still before x = 0 and
/// after the end) or cyclically (the end joins the start, as on a full cam revolution).
enum class Boundary { kRest, kCyclic };

/// Continuity at one joint: the value just after minus the value just before.
struct Joint {
  std::size_t index = 0;                ///< joint k lies between segment k−1 and segment k (0: the start)
  double x = 0.0;                       ///< where, in x
  double ds = 0.0, dv = 0.0, da = 0.0;  ///< jumps of s, ds/dx, d²s/dx²
  /// Highest derivative that is continuous: −1 (position jumps), 0 (C0: velocity jumps),
  /// 1 (C1: acceleration jumps), 2 (C2).
  int continuity = 2;
  std::string text() const;  ///< "x = 0.9273: velocity jumps by +0.00785"
};

/// Uniformly sampled programme, for CSV and plots.
struct ProgramSamples {
  std::vector<double> x, s, v, a, j;
};

class MotionProgram {
 public:
  /// `s0`: displacement at x = 0 (m).
  explicit MotionProgram(double s0 = 0.0) : s0_(s0) {}

  /// Appends a segment. Preconditions (TDK_ASSERT): duration > 0, lift ≥ 0,
  /// 0 ≤ u_begin < u_end ≤ 1.
  MotionProgram& add(Segment seg);
  /// A full rise of `lift` over `duration`.
  MotionProgram& rise(double lift, double duration, MotionLaw law, std::string label = {});
  /// A full return (fall) of `lift` over `duration`.
  MotionProgram& fall(double lift, double duration, MotionLaw law, std::string label = {});
  MotionProgram& dwell(double duration, std::string label = {});

  const std::vector<Segment>& segments() const { return segs_; }
  double start_position() const { return s0_; }
  /// Total span of x.
  double length() const { return x_.empty() ? 0.0 : x_.back(); }
  /// x at the start of segment k (k == size: the end).
  double segment_start(std::size_t k) const { return k == 0 ? 0.0 : x_[k - 1]; }
  /// Displacement at the start of segment k (k == size: the end position).
  double position_at_joint(std::size_t k) const { return k == 0 ? s0_ : s_end_[k - 1]; }

  /// Evaluates at x, clamped to [0, length()]. At a joint the segment after it is used (the
  /// programme's end belongs to the last segment).
  ProgramPoint at(double x) const;
  /// Continuity at every joint, the start and the end included (joined as `b` says). A jump counts
  /// when it exceeds `tol` times the programme's scale of that quantity (largest |s|, peak |v|,
  /// peak |a|), so the verdict is the same in any units.
  std::vector<Joint> joints(Boundary b = Boundary::kRest, double tol = 1e-12) const;
  /// `n` ≥ 2 points from 0 to length(), ends included.
  ProgramSamples sample(std::size_t n) const;
  /// Largest |ds/dx|, |d²s/dx²| and |d³s/dx³| over the programme, from the segments' closed-form
  /// peaks restricted to their windows (sampled inside a window when it is not the full law).
  ProgramPoint peaks() const;

 private:
  ProgramPoint eval(std::size_t k, double x) const;  // in segment k, x from the programme start
  double s0_ = 0.0;
  std::vector<Segment> segs_;
  std::vector<double> x_;      // end of each segment in x
  std::vector<double> s_end_;  // displacement at the end of each segment
};

}  // namespace tdk::kinematics
