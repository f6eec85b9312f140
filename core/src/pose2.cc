#include "nomo/core/pose2.h"

#include <cmath>

#include "nomo/core/angles.h"

namespace nomo {

Pose2::Pose2(double x_m, double y_m, double heading_rad)
    : translation_(x_m, y_m), heading_rad_(NormalizeAngle(heading_rad)) {}

Pose2::Pose2(const Eigen::Vector2d& translation_m, double heading_rad)
    : translation_(translation_m), heading_rad_(NormalizeAngle(heading_rad)) {}

Eigen::Vector2d Pose2::Rotate(const Eigen::Vector2d& direction) const {
  const double c = std::cos(heading_rad_);
  const double s = std::sin(heading_rad_);
  return {c * direction.x() - s * direction.y(), s * direction.x() + c * direction.y()};
}

Pose2 Pose2::operator*(const Pose2& other) const {
  return Pose2(translation_ + Rotate(other.translation_), heading_rad_ + other.heading_rad_);
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& point) const { return translation_ + Rotate(point); }

Pose2 Pose2::Inverse() const {
  const Pose2 rotation_only(0.0, 0.0, -heading_rad_);
  return Pose2(-rotation_only.Rotate(translation_), -heading_rad_);
}

bool Pose2::IsApprox(const Pose2& other, double tolerance) const {
  return (translation_ - other.translation_).norm() <= tolerance &&
         std::abs(AngleDifference(heading_rad_, other.heading_rad_)) <= tolerance;
}

}  // namespace nomo
