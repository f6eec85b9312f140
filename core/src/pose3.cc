#include "nomo/core/pose3.h"

#include <cmath>

#include "nomo/core/check.h"
#include "nomo/core/pose2.h"

namespace nomo {

Pose3::Pose3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation_m)
    : rotation_(rotation.normalized()), translation_(translation_m) {}

Pose3::Pose3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_m)
    : rotation_(Eigen::Quaterniond(rotation).normalized()), translation_(translation_m) {}

Pose3 Pose3::FromTranslation(const Eigen::Vector3d& translation_m) {
  return Pose3(Eigen::Quaterniond::Identity(), translation_m);
}

Pose3 Pose3::FromAxisAngle(const Eigen::Vector3d& axis, double angle_rad) {
  NOMO_CHECK(axis.norm() > 0.0);
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized())), Eigen::Vector3d::Zero());
}

Pose3 Pose3::FromColumnMajor(const double (&m)[16]) {
  Eigen::Matrix3d r;
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) r(row, col) = m[col * 4 + row];
  }
  // Re-orthonormalise: printed matrices carry rounding; a quaternion from a non-orthogonal matrix drifts.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d ortho = svd.matrixU() * svd.matrixV().transpose();
  if (ortho.determinant() < 0.0) ortho = -ortho;
  return Pose3(ortho, Eigen::Vector3d(m[12], m[13], m[14]));
}

Eigen::Matrix4d Pose3::Matrix() const {
  Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
  out.topLeftCorner<3, 3>() = RotationMatrix();
  out.topRightCorner<3, 1>() = translation_;
  return out;
}

Pose3 Pose3::operator*(const Pose3& other) const {
  return Pose3(rotation_ * other.rotation_, translation_ + rotation_ * other.translation_);
}

Eigen::Vector3d Pose3::operator*(const Eigen::Vector3d& point) const { return translation_ + rotation_ * point; }

Pose3 Pose3::Inverse() const {
  const Eigen::Quaterniond inv = rotation_.conjugate();
  return Pose3(inv, -(inv * translation_));
}

Pose2 Pose3::ToPose2(const Eigen::Vector3d& forward_axis) const {
  const Eigen::Vector3d forward = rotation_ * forward_axis;
  return Pose2(translation_.x(), translation_.y(), std::atan2(forward.y(), forward.x()));
}

bool Pose3::IsApprox(const Pose3& other, double tolerance) const {
  // Angle of the relative rotation; atan2 stays accurate near zero where acos does not.
  const Eigen::Quaterniond delta = rotation_.conjugate() * other.rotation_;
  const double angle = 2.0 * std::atan2(delta.vec().norm(), std::abs(delta.w()));
  return (translation_ - other.translation_).norm() <= tolerance && angle <= tolerance;
}

}  // namespace nomo
