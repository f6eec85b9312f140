#pragma once
// Rigid transform in space. Pose3 T_a_b maps points in frame b into frame a: p_a = T_a_b * p_b.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nomo {

class Pose2;

class Pose3 {
 public:
  Pose3() = default;
  Pose3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation_m);
  Pose3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_m);

  static Pose3 FromTranslation(const Eigen::Vector3d& translation_m);
  // Rotation about an axis (need not be unit length, must not be zero).
  static Pose3 FromAxisAngle(const Eigen::Vector3d& axis, double angle_rad);
  // A 4x4 homogeneous matrix given as 16 numbers in column-major order (the monitor's SLT layout).
  static Pose3 FromColumnMajor(const double (&m)[16]);

  const Eigen::Quaterniond& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation() const { return translation_; }
  Eigen::Matrix3d RotationMatrix() const { return rotation_.toRotationMatrix(); }
  Eigen::Matrix4d Matrix() const;

  Pose3 operator*(const Pose3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const;
  Pose3 Inverse() const;
  Eigen::Vector3d Rotate(const Eigen::Vector3d& direction) const { return rotation_ * direction; }

  // Projection onto the ground plane: (x, y) and the heading of the frame's `forward_axis` about z.
  Pose2 ToPose2(const Eigen::Vector3d& forward_axis = Eigen::Vector3d::UnitX()) const;

  bool IsApprox(const Pose3& other, double tolerance = 1e-9) const;

 private:
  Eigen::Quaterniond rotation_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
};

}  // namespace nomo
