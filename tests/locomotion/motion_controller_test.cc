// The motion controller: the envelope, kicks and get-ups started on request, limits published.
#include "nomo/locomotion/motion_controller.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace nomo::loco {
namespace {

Perception Lying(const RobotModel& model, const Eigen::Vector3d& up_in_torso, double t) {
  Perception p;
  p.server_time_s = t;
  for (const auto& j : model.joints) p.joint_angle_rad.Set(j.id, 0.0);
  p.accel_in_torso_m_s2 = 9.81 * up_in_torso;
  p.gyro_in_torso_rad_s = Eigen::Vector3d::Zero();
  return p;
}

// One cycle with the attitude the agent estimates from the same perception.
MotionStatus StepWith(MotionController& mc, AttitudeFilter& imu, const LocomotionRequest& r, const Perception& p, PerJoint<double>& v) {
  return mc.Step(r, p, imu.Update(p, 0.02), 0.02, v);
}

// The sprint set is optional per type; a broken one is refused naming its file, not ignored.
TEST(MotionController, LoadsASprintSetWhereThereIsOneAndRefusesABrokenOne) {
  auto type1 = std::move(MotionController::Create(*LoadRobotModel(NOMO_CONFIG_DIR, 1), NOMO_CONFIG_DIR)).value();
  EXPECT_TRUE(type1->has_sprint());
  // Published for behaviour: the gear's turn tolerance, and a stopping run longer than the plain walk's top speed for 1 s.
  EXPECT_TRUE(type1->Limits().has_sprint);
  EXPECT_GT(type1->Limits().sprint_max_turn_rad_s, 0.0);
  EXPECT_GT(type1->Limits().sprint_stop_m, type1->Limits().max_forward_m_s);
  auto type3 = std::move(MotionController::Create(*LoadRobotModel(NOMO_CONFIG_DIR, 3), NOMO_CONFIG_DIR)).value();
  EXPECT_FALSE(type3->has_sprint());
  EXPECT_FALSE(type3->Limits().has_sprint);
  EXPECT_EQ(type3->Limits().sprint_stop_m, 0.0);
  EXPECT_FALSE(type3->sprinting());
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "mc_broken_sprint";
  std::filesystem::remove_all(dir);
  std::filesystem::copy(NOMO_CONFIG_DIR, dir, std::filesystem::copy_options::recursive);
  std::ofstream(dir / "walk" / "sprint_type1.toml") << "robot_type = 1\n[walk]\nomega_rad_s = 11\n";
  auto broken = MotionController::Create(*LoadRobotModel(dir.string(), 1), dir.string());
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().message.find("sprint_type1.toml"), std::string::npos) << broken.error().message;
  std::filesystem::remove_all(dir);
}

TEST(MotionController, PublishesTheEnvelopeAndClampsRequestsToIt) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto mc = std::move(MotionController::Create(model, NOMO_CONFIG_DIR)).value();
  const LocomotionLimits l = mc->Limits();
  EXPECT_GT(l.max_forward_m_s, 0.1);
  EXPECT_LE(l.max_turn_rad_s, 0.5 + 1e-12);
  EXPECT_GT(l.kick_spot_forward_m, 0.1);
  EXPECT_GT(l.kick_distance_m, 2.0);
  EXPECT_TRUE(l.can_get_up);  // config/motions/getup_{front,back}_type0.toml
  // Without get-up files for the type, it says it cannot get up.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "mc_no_getups";
  std::filesystem::remove_all(dir);
  std::filesystem::copy(NOMO_CONFIG_DIR, dir, std::filesystem::copy_options::recursive);
  std::filesystem::remove(dir / "motions" / "getup_front_type2.toml");
  std::filesystem::remove(dir / "motions" / "getup_back_type2.toml");
  const RobotModel type2 = *LoadRobotModel(dir.string(), 2);
  EXPECT_FALSE(std::move(MotionController::Create(type2, dir.string())).value()->Limits().can_get_up);
  std::filesystem::remove_all(dir);
}

// Lying (and no get-up asked for), the arms roll out of the thighs' way: at the referee's self-collision
// check, arms along the body overlap the thighs by nearly its tolerance. Standing, they hang as the walk has them.
TEST(MotionController, ALyingRobotRollsItsArmsOutOfTheThighsWay) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto mc = std::move(MotionController::Create(model, NOMO_CONFIG_DIR)).value();
  LocomotionRequest stand;
  PerJoint<double> v;
  {
    AttitudeFilter imu;
    for (int n = 0; n < 100; ++n) StepWith(*mc, imu, stand, Lying(model, {0, -1, 0}, n * 0.02), v);
  }
  EXPECT_GT(v[JointId::kLShoulderRoll], 0.5);  // from 0 towards +12 deg: left is positive outwards
  EXPECT_LT(v[JointId::kRShoulderRoll], -0.5);
  auto upright = std::move(MotionController::Create(model, NOMO_CONFIG_DIR)).value();
  {
    AttitudeFilter imu;
    for (int n = 0; n < 100; ++n) StepWith(*upright, imu, stand, Lying(model, {0, 0, 1}, n * 0.02), v);
  }
  EXPECT_NEAR(v[JointId::kLShoulderRoll], 0.0, 1e-9);  // type 0's set keeps its arms hanging straight
}

TEST(MotionController, StartsAGetUpWhenLyingAndOneIsConfigured) {
  // A config folder like the real one with a (trivial) front get-up for type 0 and none from the back.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "mc_config";
  std::filesystem::remove_all(dir);
  std::filesystem::copy(NOMO_CONFIG_DIR, dir, std::filesystem::copy_options::recursive);
  std::filesystem::remove(dir / "motions" / "getup_front_type0.toml");
  std::filesystem::remove(dir / "motions" / "getup_back_type0.toml");
  std::ofstream(dir / "motions" / "getup_front_type0.toml")
      << "name = \"getup_front\"\np_gain = 0.9\n[[frame]]\nduration_s = 0.5\n[frame.joints_deg]\nllj3 = 90\nrlj3 = 90\n";
  const RobotModel model = *LoadRobotModel(dir.string(), 0);
  auto created = MotionController::Create(model, dir.string());
  ASSERT_TRUE(created) << created.error().message;
  auto& mc = *created;
  EXPECT_TRUE(mc->Limits().can_get_up);
  LocomotionRequest getup;
  getup.motion = LocomotionRequest::Motion::kGetUp;
  PerJoint<double> v;
  // Face down: the torso's forward axis points at the ground, so "up" is its -y.
  {
    AttitudeFilter imu;
    for (int n = 0; n < 100 && !mc->busy(); ++n) StepWith(*mc, imu, getup, Lying(model, {0, -1, 0}, n * 0.02), v);
  }
  EXPECT_TRUE(mc->getting_up());
  EXPECT_EQ(mc->getups_started(), 1);
  EXPECT_GT(v[JointId::kLHipPitch], 0.0);  // driving the hips towards 90 deg
  // On the back there is no motion for this type: nothing starts.
  auto other = std::move(MotionController::Create(model, dir.string())).value();
  {
    AttitudeFilter imu;
    for (int n = 0; n < 100; ++n) StepWith(*other, imu, getup, Lying(model, {0, 1, 0}, n * 0.02), v);
  }
  EXPECT_FALSE(other->busy());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace nomo::loco
