#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "nomo/core/pose2.h"
#include "nomo/core/pose3.h"
#include "nomo/core/rng.h"

namespace nomo {
namespace {

Pose2 RandomPose2(Rng& rng) { return Pose2(rng.Uniform(-15, 15), rng.Uniform(-10, 10), rng.Uniform(-4, 4)); }

Pose3 RandomPose3(Rng& rng) {
  const Eigen::Vector3d axis(rng.Normal(0, 1), rng.Normal(0, 1), rng.Normal(0, 1) + 1e-3);
  const Pose3 r = Pose3::FromAxisAngle(axis, rng.Uniform(-kPi, kPi));
  return Pose3::FromTranslation(Eigen::Vector3d(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-5, 5))) * r;
}

TEST(Pose2Test, TransformsPoints) {
  const Pose2 T_world_robot(1.0, 2.0, kPi / 2.0);
  const Eigen::Vector2d p = T_world_robot * Eigen::Vector2d(1.0, 0.0);  // 1 m ahead of the robot
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
}

TEST(Pose2Test, ComposeAndInverse) {
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const Pose2 a = RandomPose2(rng), b = RandomPose2(rng), c = RandomPose2(rng);
    EXPECT_TRUE((a * a.Inverse()).IsApprox(Pose2()));
    EXPECT_TRUE(((a * b) * c).IsApprox(a * (b * c)));
    const Eigen::Vector2d p(rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-9);
    EXPECT_LT((a.Inverse() * (a * p) - p).norm(), 1e-9);
    EXPECT_GT(a.heading(), -kPi);
    EXPECT_LE(a.heading(), kPi);
  }
}

TEST(Pose3Test, ComposeAndInverse) {
  Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    const Pose3 a = RandomPose3(rng), b = RandomPose3(rng), c = RandomPose3(rng);
    EXPECT_TRUE((a * a.Inverse()).IsApprox(Pose3()));
    EXPECT_TRUE(((a * b) * c).IsApprox(a * (b * c)));
    const Eigen::Vector3d p(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-9);
    EXPECT_LT((a.Matrix() * p.homogeneous() - (a * p).homogeneous()).norm(), 1e-9);
  }
}

TEST(Pose3Test, FromColumnMajorReadsTranslationFromTheLastColumn) {
  // RotZ(90 deg), translation (1, 2, 3), as the monitor prints SLT.
  const double m[16] = {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1};
  const Pose3 p = Pose3::FromColumnMajor(m);
  EXPECT_LT((p.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((p * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 3)).norm(), 1e-12);
  EXPECT_NEAR(p.ToPose2().heading(), kPi / 2.0, 1e-12);
}

TEST(Pose3Test, IsApproxDetectsSmallRotations) {
  const Pose3 a;
  const Pose3 b = Pose3::FromAxisAngle(Eigen::Vector3d::UnitZ(), 1e-6);
  EXPECT_FALSE(a.IsApprox(b, 1e-7));
  EXPECT_TRUE(a.IsApprox(b, 1e-5));
}

}  // namespace
}  // namespace nomo
