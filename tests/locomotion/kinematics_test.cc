#include "nomo/locomotion/kinematics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"

namespace nomo::loco {
namespace {

RobotModel Model(int type) { return *LoadRobotModel(NOMO_CONFIG_DIR, type); }

TEST(KinematicsTest, ZeroPoseIsTheModel) {
  const RobotModel m = Model(0);
  const auto poses = ForwardKinematics(m, PerJoint<double>{});
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    EXPECT_LT((poses[i].translation() - m.bodies[i].centre_in_torso_m).norm(), 1e-12) << m.bodies[i].name;
  }
}

TEST(KinematicsTest, SoleDepthIsTheModelsHeightStraightAndLessCrouched) {
  for (int type = 0; type < 5; ++type) {
    const RobotModel m = Model(type);
    EXPECT_NEAR(SoleDepthBelowTorsoM(m, PerJoint<double>{}), m.LowestPointBelowTorsoM(), 1e-9) << "type " << type;
    // A symmetric crouch with the feet kept parallel to the torso: hip + knee + ankle = 0.
    PerJoint<double> crouch;
    for (auto [hip, knee, ankle] : {std::tuple{JointId::kLHipPitch, JointId::kLKneePitch, JointId::kLAnklePitch},
                                    std::tuple{JointId::kRHipPitch, JointId::kRKneePitch, JointId::kRAnklePitch}}) {
      crouch.Set(hip, DegToRad(30.0));
      crouch.Set(knee, DegToRad(-60.0));
      crouch.Set(ankle, DegToRad(30.0));
    }
    const LegLengths legs = m.Legs();
    // Thigh and shank each tilted 30 deg lose (1 - cos 30) of their length in height; the knee sits a
    // few mm ahead of the hip, and the thigh's tilt lowers that offset by sin 30 of it.
    const double knee_ahead = m.Joint(JointId::kLKneePitch)->anchor_in_torso_m.y() - m.Joint(JointId::kLHipPitch)->anchor_in_torso_m.y();
    const double drop = (legs.thigh_m + legs.shank_m) * (1.0 - std::cos(DegToRad(30.0))) + knee_ahead * std::sin(DegToRad(30.0));
    EXPECT_NEAR(m.LowestPointBelowTorsoM() - SoleDepthBelowTorsoM(m, crouch), drop, 1e-6) << "type " << type;
  }
}

TEST(KinematicsTest, ForwardKinematicsMatchesTheRealServer) {
  // E2 squat and E6 kick on rcssserver3d: recorded joint angles and body positions (ground truth).
  const RobotModel m = Model(0);
  for (const char* name : {"E2_squat", "E6_kick", "E4_arm_swing"}) {
    std::ifstream in(std::string(NOMO_SHARED_DIR) + "/traces/physics/" + name + ".jsonl");
    ASSERT_TRUE(in) << name;
    std::string line;
    int checked = 0;
    double worst = 0.0;
    std::vector<double> errors;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line);
      if (!j.contains("parts") || j["cycle"].get<int>() % 10 != 0) continue;
      PerJoint<double> q;
      for (const auto& [k, v] : j["hj"].items()) q.Set(*JointFromPerceptorName(k), DegToRad(v.get<double>()));
      const auto& tp = j["torso"]["p"];
      const auto& tr = j["torso"]["R"];
      Eigen::Matrix3d R;
      for (int k = 0; k < 9; ++k) R(k / 3, k % 3) = tr[static_cast<std::size_t>(k)].get<double>();
      const Pose3 T_world_torso(R, Eigen::Vector3d(tp[0].get<double>(), tp[1].get<double>(), tp[2].get<double>()));
      const auto poses = ForwardKinematics(m, q);
      for (const auto& [part, pos] : j["parts"].items()) {
        const int b = m.BodyIndex(part);
        ASSERT_GE(b, 0) << part;
        const Eigen::Vector3d real(pos[0].get<double>(), pos[1].get<double>(), pos[2].get<double>());
        const double err = ((T_world_torso * poses[static_cast<std::size_t>(b)].translation()) - real).norm();
        worst = std::max(worst, err);
        errors.push_back(err);
      }
      ++checked;
    }
    EXPECT_GT(checked, 10);
    // Joint angles arrive rounded to 0.01 deg and ODE's joints give a little under load (most in the
    // fast kick swing): typically a fraction of a millimetre, at worst about a centimetre.
    std::sort(errors.begin(), errors.end());
    EXPECT_LT(errors[errors.size() / 2], 0.0005) << name;
    EXPECT_LT(worst, 0.015) << name;
  }
}

TEST(KinematicsTest, InverseOfForwardOverTheWorkspaceForEveryType) {
  Rng rng(11);
  for (int type = 0; type < kRobotTypeCount; ++type) {
    const RobotModel m = Model(type);
    int solved = 0;
    long iterations = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const Side leg = trial % 2 ? Side::kLeft : Side::kRight;
      const auto ids = LegJoints(leg);
      // A random leg pose inside the limits, away from the straight-leg singularity.
      std::array<double, 6> q{};
      PerJoint<double> angles;
      for (std::size_t i = 0; i < 6; ++i) {
        const JointModel* j = m.Joint(ids[i]);
        double lo = j->min_rad, hi = j->max_rad;
        if (i == 0) lo = std::max(lo, DegToRad(-40.0));
        if (i == 3) hi = std::min(hi, DegToRad(-10.0));  // knee bent
        if (i == 2) hi = std::min(hi, DegToRad(70.0));
        q[i] = rng.Uniform(lo, hi);
        angles.Set(ids[i], q[i]);
      }
      const auto poses = ForwardKinematics(m, angles);
      const Pose3 foot_pose = poses[static_cast<std::size_t>(m.BodyIndex(leg == Side::kLeft ? "lfoot" : "rfoot"))];
      LegTarget t;
      t.ankle_in_hip_m = AnkleInHip(m, leg, q);
      t.foot_in_torso = foot_pose.RotationMatrix();
      const LegSolution s = SolveLegIk(m, leg, t);
      ASSERT_TRUE(s.reachable);
      for (double a : s.angles_rad) ASSERT_TRUE(std::isfinite(a));
      if (!s.within_limits) continue;  // another branch would need a joint past its stop
      ++solved;
      EXPECT_LT((AnkleInHip(m, leg, s.angles_rad) - t.ankle_in_hip_m).norm(), 1e-6) << "type " << type;
      EXPECT_LT(s.orientation_error_rad, 1e-6);
      iterations += s.iterations;
      for (std::size_t i = 0; i < 6; ++i) {
        const JointModel* j = m.Joint(ids[i]);
        EXPECT_GE(s.angles_rad[i], j->min_rad);
        EXPECT_LE(s.angles_rad[i], j->max_rad);
      }
    }
    EXPECT_GT(solved, 300) << "type " << type;
    // An algorithmic bound: a handful of Levenberg-Marquardt steps on average (near-singular poses,
    // with the roll axes nearly aligned, take a few hundred).
    EXPECT_LT(static_cast<double>(iterations) / solved, 15.0) << "type " << type;
  }
}

TEST(KinematicsTest, WalkingTargetsAreExactAndFootFlat) {
  const RobotModel m = Model(0);
  for (double dz : {-0.17, -0.19, -0.21}) {
    for (double dy : {-0.05, 0.0, 0.06}) {
      LegTarget t;
      t.ankle_in_hip_m = Eigen::Vector3d(0.01, dy, dz);
      const LegSolution s = SolveLegIk(m, Side::kLeft, t);
      ASSERT_TRUE(s.reachable && s.within_limits);
      EXPECT_LT(s.position_error_m, 1e-9);
      EXPECT_LT(s.orientation_error_rad, 1e-9);
      // The paper's constraint (eq. 6): hip + knee + ankle pitch = 0 keeps the sole parallel.
      EXPECT_NEAR(s.angles_rad[2] + s.angles_rad[3] + s.angles_rad[4], 0.0, 1e-6);
    }
  }
}

TEST(KinematicsTest, UnreachableTargetIsReportedNeverNaN) {
  const RobotModel m = Model(1);
  LegTarget t;
  t.ankle_in_hip_m = Eigen::Vector3d(0, 0, -1.0);
  LegSolution s = SolveLegIk(m, Side::kRight, t);
  EXPECT_FALSE(s.reachable);
  EXPECT_GT(s.position_error_m, 0.5);
  for (double a : s.angles_rad) EXPECT_TRUE(std::isfinite(a));
  t.ankle_in_hip_m = Eigen::Vector3d(std::nan(""), 0, 0);
  s = SolveLegIk(m, Side::kRight, t);
  for (double a : s.angles_rad) EXPECT_TRUE(std::isfinite(a));
  t.ankle_in_hip_m = Eigen::Vector3d(0, 0.3, 0.0);  // at the hip's height, in front
  s = SolveLegIk(m, Side::kRight, t);
  for (double a : s.angles_rad) EXPECT_TRUE(std::isfinite(a));
}

}  // namespace
}  // namespace nomo::loco
