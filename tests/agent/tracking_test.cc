// Ball filter and player tracker on synthetic measurements.
#include <cmath>

#include <gtest/gtest.h>

#include "nomo/agent/ball_filter.h"
#include "nomo/agent/player_tracker.h"
#include "nomo/core/rng.h"

namespace nomo::agent {
namespace {

TEST(BallFilter, FollowsARollingBallThroughNoiseAndPredictsWhereItStops) {
  BallFilter f;
  Rng rng(3);
  const double k = f.config().rolling_decay_per_s;
  const Eigen::Vector2d p0(1.0, 2.0), v0(2.0, -1.0);
  auto truth = [&](double t) { return Eigen::Vector2d(p0 + v0 * (1.0 - std::exp(-k * t)) / k); };
  double worst_late = 0.0;
  for (int n = 0; n <= 150; ++n) {
    const double t = n * 0.02;
    if (n > 0) f.Predict(0.02);
    if (n % 3 == 0) {
      const Eigen::Vector2d z = truth(t) + Eigen::Vector2d(rng.Normal(0, 0.03), rng.Normal(0, 0.03));
      f.Update(z, Eigen::Matrix2d::Identity() * 0.03 * 0.03);
    }
    if (t > 1.0) worst_late = std::max(worst_late, (f.position() - truth(t)).norm());
  }
  EXPECT_LT(worst_late, 0.06);
  const Eigen::Vector2d rest = p0 + v0 / k;
  EXPECT_LT((f.RestPosition() - rest).norm(), 0.1);
  // Unseen: the prediction carries on with the model.
  for (int n = 0; n < 50; ++n) f.Predict(0.02);
  EXPECT_LT((f.position() - truth(4.0)).norm(), 0.1);
}

TEST(BallFilter, AJumpRestartsTheTrackAndResetPutsTheBallAtRest) {
  BallFilter f;
  f.Update({0, 0}, Eigen::Matrix2d::Identity() * 1e-4);
  f.Update({5, 5}, Eigen::Matrix2d::Identity() * 1e-4);  // moved by the trainer
  EXPECT_LT((f.position() - Eigen::Vector2d(5, 5)).norm(), 1e-9);
  EXPECT_LT(f.velocity().norm(), 1e-9);
  f.Reset({0, 0}, 0.05);
  EXPECT_TRUE(f.known());
  f.Predict(1.0);
  EXPECT_LT(f.position().norm(), 1e-9);
}

TEST(PlayerTracker, PositionHeadingFallenAndAge) {
  PlayerTracker t;
  std::array<std::optional<Eigen::Vector3d>, kSeenBodyPartCount> parts;
  // Facing +y: the left arm is at -x, the right arm at +x.
  parts[0] = Eigen::Vector3d(2.0, 3.0, 0.55);
  parts[1] = Eigen::Vector3d(2.1, 3.0, 0.35);
  parts[2] = Eigen::Vector3d(1.9, 3.0, 0.35);
  t.Observe(false, 7, parts, 1.0);
  const TrackedPlayer& p = t.tracks().at({false, 7});
  EXPECT_LT((p.position_m - Eigen::Vector2d(2.0, 3.0)).norm(), 1e-9);
  ASSERT_TRUE(p.heading_rad);
  EXPECT_NEAR(*p.heading_rad, 1.5707963, 1e-6);
  EXPECT_FALSE(p.fallen);
  parts[0] = Eigen::Vector3d(2.2, 3.0, 0.1);
  parts[1].reset();
  parts[2].reset();
  t.Observe(false, 7, parts, 1.06);
  EXPECT_TRUE(t.tracks().at({false, 7}).fallen);
  EXPECT_GT(t.tracks().at({false, 7}).velocity_m_s.x(), 0.5);
  t.Age(20.0);
  EXPECT_TRUE(t.tracks().empty());
}

}  // namespace
}  // namespace nomo::agent
