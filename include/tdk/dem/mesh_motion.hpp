#pragma once
// Prescribed rigid motion of a wall (mesh or plane) and the load the particles put on it.
// A pose maps the body frame to the world: x_world = rotation * (x_body - pivot) + pivot + translation,
// so `pivot` (body frame) is the point the rotation turns about and `translation` moves it.
// Two ways to say how a wall moves:
//   - a time table: (t, translation, angle about a fixed axis), linearly interpolated, held after
//     the last row (a needle pushed in and pulled out, a plate pressed down);
//   - a programme: segments of constant velocity and angular velocity, integrated exactly (a disc
//     turning at a fixed speed, a plate moving down at 5 mm/s for 2 s).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace tdk::dem {

/// A rigid pose and its rate at one instant.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< m, displacement of the pivot
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();     ///< m/s, of the pivot
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();        ///< rad/s, world frame
};

/// One row of a motion table.
struct MotionRow {
  double t = 0.0;                                         ///< s, strictly increasing
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< m
  double angle = 0.0;                                     ///< rad, about MotionTable::axis
};

/// One segment of a motion programme.
struct MotionSegment {
  double duration = 0.0;                               ///< s, > 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();     ///< rad/s, world frame
};

/// A prescribed motion: none (fixed), a table or a programme. Immutable once built.
class PrescribedMotion {
 public:
  PrescribedMotion() = default;
  /// Rows sorted by t (checked by `validate`); axis (unit after normalising) fixed in the world.
  static PrescribedMotion table(std::vector<MotionRow> rows, Eigen::Vector3d axis, Eigen::Vector3d pivot);
  /// Segments run one after the other from t = 0; after the last the wall stays where it is.
  static PrescribedMotion programme(std::vector<MotionSegment> segments, Eigen::Vector3d pivot);

  /// Problems with the definition (empty when valid): unsorted times, zero axis, bad durations.
  std::vector<std::string> validate() const;
  /// The pose at time t (s).
  Pose at(double t) const;
  const Eigen::Vector3d& pivot() const { return pivot_; }
  /// True for the default motion (the wall never moves).
  bool fixed() const { return kind_ == Kind::kFixed; }
  /// Maps a body-frame point to the world with pose `p`.
  Eigen::Vector3d to_world(const Pose& p, const Eigen::Vector3d& x_body) const {
    return p.rotation * (x_body - pivot_) + pivot_ + p.translation;
  }
  /// Maps a world point into the body frame.
  Eigen::Vector3d to_body(const Pose& p, const Eigen::Vector3d& x_world) const {
    return p.rotation.transpose() * (x_world - pivot_ - p.translation) + pivot_;
  }
  /// Velocity of the wall's material point now at world position x (m/s).
  Eigen::Vector3d point_velocity(const Pose& p, const Eigen::Vector3d& x_world) const {
    return p.velocity + p.omega.cross(x_world - (pivot_ + p.translation));
  }

 private:
  enum class Kind { kFixed, kTable, kProgramme } kind_ = Kind::kFixed;
  std::vector<MotionRow> rows_;
  std::vector<MotionSegment> segments_;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d pivot_ = Eigen::Vector3d::Zero();
};

/// Force and torque the particles put on one wall, summed over contacts (fixed order: the caller
/// adds contacts in a deterministic order). Torque is about `reference` (world, m).
struct WallLoad {
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< N
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< N m
  /// Adds the force on the wall `f` (N) acting at world point `x` (m).
  void add(const Eigen::Vector3d& x, const Eigen::Vector3d& f) {
    force += f;
    torque += (x - reference).cross(f);
  }
  void clear() {
    force.setZero();
    torque.setZero();
  }
};

}  // namespace tdk::dem
