#include "nomo/simserver/sim_robot.h"

#include <gtest/gtest.h>

#include <thread>

#include "nomo/core/angles.h"
#include "nomo/simserver/lockstep_world.h"
#include "nomo/simserver/simulation.h"

namespace nomo::sim {
namespace {

RobotModel Model(int type) { return *LoadRobotModel(NOMO_CONFIG_DIR, type); }

Pose3 StandingAt(double x, double y) {
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(-kPi / 2.0, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(x, y, 0.4));
}

TEST(SimRobotTest, EveryTypeStandsOnItsFeetWithItsWeight) {
  for (int type = 0; type < kRobotTypeCount; ++type) {
    Simulation sim;
    const RobotModel model = Model(type);
    SimRobot& robot = sim.AddRobot(model);
    robot.Place(Pose3(StandingAt(-5.0, 0.0).rotation(),
                      Eigen::Vector3d(-5.0, 0.0, model.LowestPointBelowTorsoM() + 0.015)));
    for (int i = 0; i < 100; ++i) sim.Step();
    Perception p;
    robot.Sense(p);
    double fz = 0.0;
    for (const auto& f : p.force_resistance) fz += f ? f->force_in_foot_n.z() : 0.0;
    EXPECT_NEAR(fz, model.TotalMassKg() * 9.81, 0.5) << "type " << type;
    EXPECT_NEAR(robot.TorsoPose().translation().z(), model.LowestPointBelowTorsoM() - 0.0011, 0.002) << "type " << type;
    EXPECT_NEAR(p.accel_in_torso_m_s2->z(), 9.81, 0.01);
    EXPECT_EQ(p.joint_angle_rad.Count(), model.joints.size());
    if (type == 4) {
      // On the wire a standing type 4 carries 16.50 N on the foot and 6.10 N on the toe, per foot.
      ASSERT_TRUE(p.force_resistance[static_cast<std::size_t>(FootSensorId::kLeftToe)].has_value());
      EXPECT_NEAR(p.force_resistance[static_cast<std::size_t>(FootSensorId::kLeftToe)]->force_in_foot_n.z(), 6.10, 0.3);
      EXPECT_NEAR(p.force_resistance[static_cast<std::size_t>(FootSensorId::kLeftFoot)]->force_in_foot_n.z(), 16.50, 0.3);
    }
  }
}

TEST(SimRobotTest, VelocityCommandsClampPersistAndRespectLimits) {
  Simulation sim;
  SimRobot& robot = sim.AddRobot(Model(2));
  robot.Place(StandingAt(0.0, 0.0));
  robot.SetJointVelocity(JointId::kHeadYaw, 100.0);  // clamped to 6.1395 rad/s = 7.03 deg/cycle
  sim.Step();
  EXPECT_NEAR(RadToDeg(robot.JointAngle(JointId::kHeadYaw)), 7.03, 0.02);
  for (int i = 0; i < 5; ++i) sim.Step();  // persists without resending
  EXPECT_NEAR(RadToDeg(robot.JointAngle(JointId::kHeadYaw)), 6 * 7.03, 0.1);
  robot.SetJointVelocity(JointId::kLAnklePitch, 100.0);  // type 2: fast ankle pitch
  EXPECT_DOUBLE_EQ(robot.CommandedVelocity(JointId::kLAnklePitch), 8.80667);
  robot.SetJointVelocity(JointId::kLAnkleRoll, -100.0);  // type 2: slow ankle roll
  EXPECT_DOUBLE_EQ(robot.CommandedVelocity(JointId::kLAnkleRoll), -3.47234);
  // Run the head into its +120 deg stop. The motor keeps pushing, so with stop ERP 0.8 the joint sits
  // a few degrees past the stop (ODE's soft limit); there a new command is not written (hingeeffector:
  // only strictly inside the limits), the old one stays.
  for (int i = 0; i < 30; ++i) sim.Step();
  const double at_stop = RadToDeg(robot.JointAngle(JointId::kHeadYaw));
  EXPECT_GT(at_stop, 119.0);
  EXPECT_LT(at_stop, 130.0);
  robot.SetJointVelocity(JointId::kHeadYaw, -1.0);
  EXPECT_DOUBLE_EQ(robot.CommandedVelocity(JointId::kHeadYaw), 6.1395);
  robot.SetJointVelocity(JointId::kLToePitch, 1.0);  // no toes on type 2: ignored
  EXPECT_EQ(robot.CommandedVelocity(JointId::kLToePitch), 0.0);
}

// Runs a fixed script in its own world and returns the final torso position.
Eigen::Vector3d Script(int seed) {
  Simulation sim;
  SimRobot& robot = sim.AddRobot(Model(seed % 5));
  robot.Place(StandingAt(-5.0, 0.0));
  for (int n = 0; n < 300; ++n) {
    robot.SetJointVelocity(JointId::kLHipPitch, 2.0 * std::sin(0.05 * n + seed));
    robot.SetJointVelocity(JointId::kRKneePitch, -1.5 * std::cos(0.07 * n));
    sim.Step();
  }
  return robot.TorsoPose().translation();
}

TEST(SimRobotTest, WorldsStepInParallelThreadsWithSameResults) {
  // Debian's ODE has no thread-local storage: each world has its own threading implementation.
  std::vector<Eigen::Vector3d> sequential, parallel(4);
  for (int i = 0; i < 4; ++i) sequential.push_back(Script(i));
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) threads.emplace_back([i, &parallel] { parallel[static_cast<std::size_t>(i)] = Script(i); });
  for (auto& t : threads) t.join();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(sequential[static_cast<std::size_t>(i)], parallel[static_cast<std::size_t>(i)]);
}

}  // namespace
}  // namespace nomo::sim

namespace nomo::sim {
namespace {

TEST(SimulationTest, ANonFiniteRobotIsRebuiltInsteadOfAbortingInOde) {
  Simulation sim;
  SimRobot& robot = sim.AddRobot(Model(0));
  robot.Place(StandingAt(-4.0, 1.0));
  for (int i = 0; i < 10; ++i) sim.Step();
  const int id = robot.id();
  // Corrupt the state as a failed LCP would; ODE would abort on it in the next step.
  EXPECT_TRUE(sim.Robot(id)->Healthy());
  sim.Robot(id)->SetJointVelocity(JointId::kHeadYaw, 1.0);
  sim.Robot(id)->Place(Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(std::nan(""), 0.0, 0.4)));
  EXPECT_TRUE(sim.Robot(id)->Healthy());  // a non-finite placement is ignored
  dBodySetLinearVel(sim.Robot(id)->body(3), std::nan(""), 0.0, 0.0);
  EXPECT_FALSE(sim.Robot(id)->Healthy());
  sim.Step();  // must not abort
  ASSERT_NE(sim.Robot(id), nullptr);
  EXPECT_TRUE(sim.Robot(id)->Healthy());
  ASSERT_EQ(sim.recovered().size(), 1u);
  EXPECT_EQ(sim.recovered()[0], id);
  const Eigen::Vector3d p = sim.Robot(id)->TorsoPose().translation();
  EXPECT_NEAR(p.x(), -4.0, 0.05);  // rebuilt where it last was good
  EXPECT_NEAR(p.y(), 1.0, 0.05);
  for (int i = 0; i < 50; ++i) sim.Step();
  EXPECT_TRUE(sim.Robot(id)->Healthy());
}

}  // namespace
}  // namespace nomo::sim
namespace nomo::sim {
namespace {

// Hip rolls driven towards each other: the legs cross and their boxes overlap (within 0.4 s).
PerJoint<double> CrossLegs() {
  PerJoint<double> v;
  v.Set(JointId::kLHipRoll, -2.0);
  v.Set(JointId::kRHipRoll, 2.0);
  v.Set(JointId::kLShoulderPitch, 1.0);  // an arm keeps moving: not part of the collision
  return v;
}

// The referee's self-collision rule in the lockstep world (as on the server): the crossing legs freeze
// for 1 s while the arm moves on, the robot cannot be frozen again for 2 s after that, then it can.
TEST(LockstepWorldTest, CrossingLegsFreezeForASecondThenThawAsOnTheServer) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  LockstepWorld w(model, 0, 0, 0);
  EXPECT_TRUE(w.robot().SelfCollisionJoints(0.04).empty());  // standing: nothing overlaps
  int first = -1;
  for (int n = 0; n < 50 && first < 0; ++n) {
    w.Act(CrossLegs());
    w.Step();
    if (w.self_collision_fouls() > 0) first = n;
  }
  ASSERT_GE(first, 0) << "the legs never collided";
  const double hip = w.perception().joint_angle_rad[JointId::kLHipRoll];
  const double arm = w.perception().joint_angle_rad[JointId::kLShoulderPitch];
  for (int n = 0; n < 45; ++n) {  // 0.9 s: still frozen
    w.Act(CrossLegs());
    w.Step();
  }
  EXPECT_NEAR(w.perception().joint_angle_rad[JointId::kLHipRoll], hip, DegToRad(2.0));
  EXPECT_GT(w.perception().joint_angle_rad[JointId::kLShoulderPitch], arm + 0.5);
  EXPECT_EQ(w.self_collision_fouls(), 1);
  // Thawed: the legs move again, and colliding during the 2 s that follow is no foul ...
  for (int n = 0; n < 100; ++n) {
    w.Act(CrossLegs());
    w.Step();
  }
  EXPECT_EQ(w.self_collision_fouls(), 1);
  // ... after them, it is.
  for (int n = 0; n < 50; ++n) {
    w.Act(CrossLegs());
    w.Step();
  }
  EXPECT_EQ(w.self_collision_fouls(), 2);

  LockstepWorld off(model, 0, 0, 0);
  off.SetSelfCollisionRule(false);
  for (int n = 0; n < 100; ++n) {
    off.Act(CrossLegs());
    off.Step();
  }
  EXPECT_EQ(off.self_collision_fouls(), 0);
  EXPECT_FALSE(off.robot().SelfCollisionJoints(0.04).empty());  // they overlap, and nothing froze them
}

}  // namespace
}  // namespace nomo::sim
