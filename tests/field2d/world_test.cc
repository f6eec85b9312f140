#include "nomo/field2d/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"

namespace nomo::field2d {
namespace {

class World2dTest : public ::testing::Test {
 protected:
  World2dTest()
      : field_(*LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml")),
        model_(*LoadField2dModel(std::string(NOMO_CONFIG_DIR) + "/field2d.toml")),
        world_(field_, model_) {}

  // Steps until the ball rests (or `max_s`), with idle robots; the events of every step.
  std::vector<StepEvents> Run(double max_s) {
    std::vector<StepEvents> all;
    for (int n = 0; n < static_cast<int>(max_s / kDt); ++n) {
      auto e = world_.Step(kDt, std::vector<Command2d>(world_.state().robots.size()));
      EXPECT_TRUE(e.ok());
      all.push_back(*e);
      if (world_.state().ball.velocity_m_s.norm() == 0.0) break;
    }
    return all;
  }
  static constexpr double kDt = 0.02;
  FieldGeometry field_;
  Field2dModel model_;
  World2d world_;
};

// The 2D ball rolls as far as the 3D one did at each launch speed of the calibration (5 %).
TEST_F(World2dTest, BallRollsStopWhereTheSimulatorsDid) {
  for (const auto& [v, d3] : model_.ball.measured_stop_m) {
    State2d s;
    s.ball.position_m = Eigen::Vector2d(-14.0, -8.0);
    s.ball.velocity_m_s = Eigen::Vector2d(v, 0.0);
    world_.Reset(s);
    Run(60.0);
    const double d2 = (world_.state().ball.position_m - s.ball.position_m).norm();
    EXPECT_NEAR(d2, d3, 0.05 * d3) << v << " m/s";
  }
}

TEST_F(World2dTest, RobotsWalkWithinTheirTypesLimits) {
  for (int type = 0; type < kRobotTypeCount; ++type) {
    State2d s;
    s.ball.position_m = Eigen::Vector2d(10.0, 8.0);
    s.robots.push_back(Robot2d{Side::kLeft, 5, type, Pose2(-5.0, 0.0, 0.0)});
    world_.Reset(s);
    Command2d c;
    c.forward_m_s = 10.0;  // far above the limit: clamped
    for (int n = 0; n < 250; ++n) ASSERT_TRUE(world_.Step(kDt, {c}).ok());
    const State2d after = world_.state();
    const double walked = after.robots[0].pose.x() + 5.0;
    const double vmax = model_.types[static_cast<std::size_t>(type)].max_forward_m_s;
    EXPECT_LE(after.robots[0].velocity_m_s.norm(), vmax + 1e-6);
    EXPECT_GT(walked, 0.7 * vmax * 5.0);  // 5 s, after its acceleration
    EXPECT_LT(walked, vmax * 5.0 + 1e-6);
  }
}

TEST_F(World2dTest, WithoutCommandsEnergyNeverGrows) {
  Rng rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    State2d s;
    s.ball.position_m = Eigen::Vector2d(rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    s.ball.velocity_m_s = Eigen::Vector2d(rng.Uniform(-8, 8), rng.Uniform(-8, 8));
    for (int k = 0; k < 10; ++k) {
      s.robots.push_back(Robot2d{k % 2 ? Side::kRight : Side::kLeft, k + 1, k % 5, Pose2(rng.Uniform(-6, 6), rng.Uniform(-6, 6), 0.0)});
    }
    world_.Reset(s);
    double e = world_.KineticEnergy();
    for (int n = 0; n < 500; ++n) {
      ASSERT_TRUE(world_.Step(kDt, std::vector<Command2d>(10)).ok());
      const double now = world_.KineticEnergy();
      EXPECT_LE(now, e * (1.0 + 1e-6) + 1e-12) << "trial " << trial << " step " << n;
      e = now;
    }
  }
}

TEST_F(World2dTest, NothingLeavesTheWalls) {
  for (double angle = 0.0; angle < 6.28; angle += 0.5) {
    State2d s;
    s.ball.velocity_m_s = 10.0 * Eigen::Vector2d(std::cos(angle), std::sin(angle));  // the fastest launch, at the walls
    s.ball.position_m = Eigen::Vector2d(0.0, 5.0);
    world_.Reset(s);
    for (int n = 0; n < 1500; ++n) {
      ASSERT_TRUE(world_.Step(kDt, {}).ok());
      const Eigen::Vector2d b = world_.state().ball.position_m;
      ASSERT_LT(std::abs(b.x()), field_.wall_x_m) << angle;
      ASSERT_LT(std::abs(b.y()), field_.wall_y_m) << angle;
    }
  }
}

TEST_F(World2dTest, ABallBetweenThePostsIsAGoalExactlyOnceOutsideThemItIsOut) {
  State2d s;
  s.ball.position_m = Eigen::Vector2d(12.0, 0.3);
  s.ball.velocity_m_s = Eigen::Vector2d(6.0, 0.0);
  world_.Reset(s);
  int goals = 0, outs = 0;
  for (const StepEvents& e : Run(20.0)) {
    goals += e.goal_for == Side::kLeft ? 1 : 0;
    outs += e.ball_out ? 1 : 0;
  }
  EXPECT_EQ(goals, 1);
  EXPECT_EQ(outs, 0);
  s.ball.position_m = Eigen::Vector2d(-12.0, 2.0);  // wide of the left goal's post
  s.ball.velocity_m_s = Eigen::Vector2d(-6.0, 0.0);
  world_.Reset(s);
  goals = outs = 0;
  for (const StepEvents& e : Run(20.0)) {
    goals += e.goal_for ? 1 : 0;
    outs += e.ball_out ? 1 : 0;
  }
  EXPECT_EQ(goals, 0);
  EXPECT_EQ(outs, 1);
}

TEST_F(World2dTest, AKickWithinItsTypesReachSetsTheBallGoingAndCountsAsATouch) {
  const double reach = model_.types[0].kick_reach_m;
  Command2d kick;
  kick.kick_velocity_m_s = Eigen::Vector2d(5.0, 1.0);
  for (const double at : {reach - 0.005, reach + 0.05}) {
    State2d s;
    s.ball.position_m = Eigen::Vector2d(at, 0.0);
    s.robots.push_back(Robot2d{Side::kLeft, 9, 0, Pose2(0.0, 0.0, 0.0)});
    world_.Reset(s);
    auto e = world_.Step(kDt, {kick});
    ASSERT_TRUE(e.ok());
    const bool within = at < reach;
    EXPECT_EQ(e->ball_touched_by.size(), within ? 1u : 0u) << at;
    EXPECT_EQ(world_.state().ball.velocity_m_s.x() > 4.0, within) << at;
  }
}

TEST_F(World2dTest, NonFiniteCommandsAndWrongCountsAreRefusedNotStepped) {
  State2d s;
  s.robots.push_back(Robot2d{Side::kLeft, 2, 0, Pose2(-3.0, 0.0, 0.0)});
  world_.Reset(s);
  Command2d bad;
  bad.forward_m_s = std::numeric_limits<double>::quiet_NaN();
  auto e = world_.Step(kDt, {bad});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("robot 0"), std::string::npos) << e.error().message;
  EXPECT_DOUBLE_EQ(world_.state().time_s, 0.0);
  EXPECT_FALSE(world_.Step(kDt, {}).ok());
  EXPECT_FALSE(world_.Step(-1.0, {Command2d{}}).ok());
}

// Each type's 2D robot walks 5 m and turns 180 deg from standing as its 3D robot did in nomo-sim
// (the calibration's measurements: the walk through the motion controller, sprint gear included), within 10 %.
TEST_F(World2dTest, WalksFiveMetresAndTurnsHalfATurnAsTheSimulatorsRobotsDid) {
  for (int type = 0; type < kRobotTypeCount; ++type) {
    const RobotTypeModel& t = TypeOf(model_, type);
    for (bool turning : {false, true}) {
      const double measured = turning ? t.measured_turn_180_s : t.measured_walk_5m_s;
      if (measured <= 0.0) continue;  // not reached in the 3D trial (type 3 falls walking at its limit)
      State2d s;
      s.robots.push_back(Robot2d{Side::kLeft, 1, type, Pose2(-8.0, 0.0, 0.0)});
      s.ball.position_m = Eigen::Vector2d(0.0, 8.0);
      world_.Reset(s);
      Command2d c;
      (turning ? c.turn_rad_s : c.forward_m_s) = 100.0;  // clamped to the type's top
      double turned = 0.0, time = -1.0;
      for (int n = 1; n <= 3000 && time < 0; ++n) {
        const double before = world_.state().robots[0].pose.heading();
        ASSERT_TRUE(world_.Step(kDt, {c}).ok());
        const Robot2d r = world_.state().robots[0];
        turned += AngleDifference(r.pose.heading(), before);
        const bool done = turning ? turned >= kPi : (r.pose.translation() - Eigen::Vector2d(-8.0, 0.0)).norm() >= 5.0;
        if (done) time = n * kDt;
      }
      EXPECT_NEAR(time, measured, 0.1 * measured) << "type " << type << (turning ? " turning" : " walking");
    }
  }
}

// Two robots walking into each other: with a fall rate of 1 both go down for their type's get-up time
// and do nothing meanwhile; with 0 neither does; the same seed, the same falls.
TEST_F(World2dTest, ANewContactFellsRobotsAtTheMeasuredRate) {
  const auto run = [&](double rate, std::uint64_t seed) {
    Field2dModel m = model_;
    m.contacts.fall_rate = rate;
    World2d w(field_, m);
    w.Seed(seed);
    State2d s;
    s.robots.push_back(Robot2d{Side::kLeft, 1, 0, Pose2(-1.0, 0.0, 0.0)});
    s.robots.push_back(Robot2d{Side::kRight, 1, 0, Pose2(1.0, 0.0, kPi)});
    s.ball.position_m = Eigen::Vector2d(0.0, 5.0);
    w.Reset(s);
    std::vector<int> fell;
    std::vector<Command2d> walk(2);
    for (auto& c : walk) c.forward_m_s = 1.0;
    for (int n = 0; n < 300; ++n) {
      auto e = w.Step(kDt, walk);
      EXPECT_TRUE(e.ok());
      fell.insert(fell.end(), e->fell.begin(), e->fell.end());
    }
    return std::pair{fell, w.state()};
  };
  const auto [none, apart] = run(0.0, 1);
  EXPECT_TRUE(none.empty());
  const auto [both, down] = run(1.0, 1);
  ASSERT_EQ(both.size(), 2u);
  for (const Robot2d& r : down.robots) {
    EXPECT_GT(r.fallen_s, 0.0);
    EXPECT_LE(r.fallen_s, TypeOf(model_, 0).getup_s);
    EXPECT_LT(r.velocity_m_s.norm(), 0.05);  // on the ground: not walking
  }
  EXPECT_EQ(run(0.5, 9).first, run(0.5, 9).first);
}

TEST_F(World2dTest, TheSameStateAndCommandsGiveTheSameWorld) {
  State2d s;
  s.ball.position_m = Eigen::Vector2d(1.0, 1.0);
  s.ball.velocity_m_s = Eigen::Vector2d(-3.0, 0.5);
  for (int k = 0; k < 6; ++k) s.robots.push_back(Robot2d{k % 2 ? Side::kRight : Side::kLeft, k + 1, k % 5, Pose2(-2.0 + k, 0.2 * k, 0.3 * k)});
  World2d other(field_, model_);
  world_.Reset(s);
  other.Reset(s);
  Command2d c;
  c.forward_m_s = 0.5;
  c.turn_rad_s = 0.3;
  for (int n = 0; n < 300; ++n) {
    ASSERT_TRUE(world_.Step(kDt, std::vector<Command2d>(6, c)).ok());
    ASSERT_TRUE(other.Step(kDt, std::vector<Command2d>(6, c)).ok());
  }
  const State2d a = world_.state(), b = other.state();
  EXPECT_EQ(a.ball.position_m, b.ball.position_m);
  for (std::size_t i = 0; i < a.robots.size(); ++i) EXPECT_EQ(a.robots[i].pose.translation(), b.robots[i].pose.translation());
}

}  // namespace
}  // namespace nomo::field2d
