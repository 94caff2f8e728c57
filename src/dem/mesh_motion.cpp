// Prescribed wall motion (see mesh_motion.hpp).
#include "tdk/dem/mesh_motion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tdk::dem {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
// exp of a rotation vector (Rodrigues).
Matrix3d rotation_of(const Vector3d& rv) {
  const double a = rv.norm();
  if (a == 0.0) return Matrix3d::Identity();
  return AngleAxisd(a, rv / a).toRotationMatrix();
}
}  // namespace

PrescribedMotion PrescribedMotion::table(std::vector<MotionRow> rows, Vector3d axis, Vector3d pivot) {
  PrescribedMotion m;
  m.kind_ = Kind::kTable;
  m.rows_ = std::move(rows);
  m.axis_ = axis.norm() > 0.0 ? Vector3d(axis.normalized()) : axis;
  m.pivot_ = pivot;
  return m;
}

PrescribedMotion PrescribedMotion::programme(std::vector<MotionSegment> segments, Vector3d pivot) {
  PrescribedMotion m;
  m.kind_ = Kind::kProgramme;
  m.segments_ = std::move(segments);
  m.pivot_ = pivot;
  return m;
}

std::vector<std::string> PrescribedMotion::validate() const {
  std::vector<std::string> out;
  if (kind_ == Kind::kTable) {
    if (rows_.empty()) out.push_back("the motion table has no rows");
    for (std::size_t i = 1; i < rows_.size(); ++i)
      if (!(rows_[i].t > rows_[i - 1].t))
        out.push_back(fmt::format("motion table row {}: time {} s does not follow {} s (times must increase)", i + 1,
                                  rows_[i].t, rows_[i - 1].t));
    if (axis_.norm() == 0.0) out.push_back("the rotation axis is zero");
  }
  if (kind_ == Kind::kProgramme)
    for (std::size_t i = 0; i < segments_.size(); ++i)
      if (!(segments_[i].duration > 0.0))
        out.push_back(fmt::format("motion segment {}: duration {} s must be > 0", i + 1, segments_[i].duration));
  return out;
}

Pose PrescribedMotion::at(double t) const {
  Pose p;
  if (kind_ == Kind::kTable && !rows_.empty()) {
    // Piecewise linear in translation and angle; constant rates inside a row interval.
    if (t <= rows_.front().t) {
      p.translation = rows_.front().translation;
      p.rotation = AngleAxisd(rows_.front().angle, axis_).toRotationMatrix();
      return p;
    }
    if (t >= rows_.back().t) {
      p.translation = rows_.back().translation;
      p.rotation = AngleAxisd(rows_.back().angle, axis_).toRotationMatrix();
      return p;
    }
    const auto it =
        std::upper_bound(rows_.begin(), rows_.end(), t, [](double v, const MotionRow& r) { return v < r.t; });
    const MotionRow& b = *it;
    const MotionRow& a = *(it - 1);
    const double h = b.t - a.t, s = (t - a.t) / h;
    p.translation = a.translation + s * (b.translation - a.translation);
    p.velocity = (b.translation - a.translation) / h;
    const double angle = a.angle + s * (b.angle - a.angle);
    p.rotation = AngleAxisd(angle, axis_).toRotationMatrix();
    p.omega = axis_ * ((b.angle - a.angle) / h);
    return p;
  }
  if (kind_ == Kind::kProgramme) {
    // Compose the segments that have run: constant world-frame rates rotate about the moving pivot.
    double t0 = 0.0;
    for (const auto& s : segments_) {
      const double tau = std::clamp(t - t0, 0.0, s.duration);
      p.translation += s.velocity * tau;
      p.rotation = rotation_of(s.omega * tau) * p.rotation;
      if (t >= t0 && t < t0 + s.duration) {
        p.velocity = s.velocity;
        p.omega = s.omega;
      }
      t0 += s.duration;
      if (t < t0) break;
    }
  }
  return p;
}

}  // namespace tdk::dem
