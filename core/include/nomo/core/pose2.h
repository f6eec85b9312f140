#pragma once
// Rigid transform in the plane. Pose2 T_a_b maps points expressed in frame b into frame a:
// p_a = T_a_b * p_b, and T_a_c = T_a_b * T_b_c.

#include <Eigen/Core>

namespace nomo {

class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x_m, double y_m, double heading_rad);
  Pose2(const Eigen::Vector2d& translation_m, double heading_rad);

  const Eigen::Vector2d& translation() const { return translation_; }
  double x() const { return translation_.x(); }
  double y() const { return translation_.y(); }
  // Always normalised to (-pi, pi].
  double heading() const { return heading_rad_; }

  Pose2 operator*(const Pose2& other) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const;
  Pose2 Inverse() const;
  // Rotates a direction without translating it.
  Eigen::Vector2d Rotate(const Eigen::Vector2d& direction) const;

  bool IsApprox(const Pose2& other, double tolerance = 1e-9) const;

 private:
  Eigen::Vector2d translation_ = Eigen::Vector2d::Zero();
  double heading_rad_ = 0.0;
};

}  // namespace nomo
