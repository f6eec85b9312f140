// Replays every real-server experiment of ../shared/traces/physics/ in the embedded simulator and
// bounds the differences. The bounds are set just above what the simulator achieves (figures in the
// README); they fail if the physics drifts from the real server's.

#include <gtest/gtest.h>

#include <cmath>

#include "nomo/simserver/experiment.h"

namespace nomo::sim {
namespace {

struct Comparison {
  double joint_rms_deg = 0.0;
  double torso_z_rms_m = 0.0;
  double torso_max_m = 0.0;
  double ball_max_m = 0.0;
  std::vector<ExperimentRecord> ref, sim;
};

Comparison RunExperiment(const std::string& name, const ReplayOptions& options = {}, int last_record = -1) {
  Comparison c;
  auto ref = LoadExperiment(std::string(NOMO_SHARED_DIR) + "/traces/physics/" + name + ".jsonl");
  if (!ref) {
    ADD_FAILURE() << ref.error().message;
    return c;
  }
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto sim = ReplayExperiment(*ref, *model, options);
  if (!sim) {
    ADD_FAILURE() << sim.error().message;
    return c;
  }
  c.ref = *ref;
  c.sim = *sim;
  const std::size_t n = last_record < 0 ? c.ref.size() : static_cast<std::size_t>(last_record + 1);
  double joint_sq = 0.0, z_sq = 0.0;
  int joint_count = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const auto& r = c.ref[i];
    const auto& s = c.sim[i];
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (!r.joint_deg.present[j]) continue;
      const double d = r.joint_deg.value[j] - s.joint_deg.value[j];
      joint_sq += d * d;
      ++joint_count;
    }
    const double dz = r.torso_m.z() - s.torso_m.z();
    z_sq += dz * dz;
    c.torso_max_m = std::max(c.torso_max_m, (r.torso_m - s.torso_m).norm());
    if (r.ball_m && s.ball_m) c.ball_max_m = std::max(c.ball_max_m, (*r.ball_m - *s.ball_m).norm());
  }
  c.joint_rms_deg = std::sqrt(joint_sq / std::max(1, joint_count));
  c.torso_z_rms_m = std::sqrt(z_sq / static_cast<double>(n - 1));
  return c;
}

int FirstBelow(const std::vector<ExperimentRecord>& records, double z) {
  for (const auto& r : records) {
    if (r.torso_m.z() < z) return r.cycle;
  }
  return -1;
}

TEST(PhysicsValidationTest, E1StandDropAndSettle) {
  const Comparison c = RunExperiment("E1_stand");
  EXPECT_LE(c.joint_rms_deg, 0.01);
  EXPECT_LE(c.torso_z_rms_m, 1e-5);
  EXPECT_LE(c.torso_max_m, 5e-5);
  // Landing impulse and rest load, as on the wire.
  ASSERT_TRUE(c.sim[4].frp[0].has_value());
  EXPECT_NEAR(c.sim[4].frp[0]->force_in_foot_n.z(), 106.88, 0.05);
  EXPECT_NEAR(c.sim[5].accel_m_s2->z(), 46.37, 0.05);
  EXPECT_NEAR(c.sim[250].frp[0]->force_in_foot_n.z(), 22.59, 0.01);
  EXPECT_NEAR(c.sim[250].frp[0]->centre_in_foot_m.z(), -0.01, 0.005);
  EXPECT_NEAR(c.sim[250].torso_m.z(), 0.383872, 2e-6);
}

TEST(PhysicsValidationTest, E2SquatJointAnglesAndHeight) {
  const Comparison c = RunExperiment("E2_squat");
  EXPECT_LE(c.joint_rms_deg, 0.01);
  EXPECT_LE(c.torso_z_rms_m, 1e-5);
  EXPECT_NEAR(c.sim[105].torso_m.z(), 0.352483, 1e-5);
}

TEST(PhysicsValidationTest, E3FallSameTimeSameSide) {
  const Comparison c = RunExperiment("E3_fall");
  EXPECT_LE(c.joint_rms_deg, 0.01);
  EXPECT_LE(c.torso_z_rms_m, 1e-4);
  EXPECT_EQ(FirstBelow(c.sim, 0.25), FirstBelow(c.ref, 0.25));  // record 123, t = 2.46 s
  const Eigen::Vector3d forward_sim = c.sim.back().torso_rotation.col(1);
  const Eigen::Vector3d forward_ref = c.ref.back().torso_rotation.col(1);
  EXPECT_LT(forward_sim.z(), -0.9);  // face down, like the real robot
  EXPECT_LT((forward_sim - forward_ref).norm(), 1e-3);
  EXPECT_LE(c.torso_max_m, 1e-3);
}

TEST(PhysicsValidationTest, E4ArmSwingReactionLeavesTheRobotStanding) {
  const Comparison c = RunExperiment("E4_arm_swing");
  EXPECT_LE(c.joint_rms_deg, 0.01);
  EXPECT_LE(c.torso_max_m, 5e-5);
  EXPECT_NEAR(c.sim[266].joint_deg[JointId::kRShoulderPitch], 105.40, 0.01);
}

TEST(PhysicsValidationTest, E5BallRollDistance) {
  ReplayOptions o;
  o.ball_velocity_m_s = Eigen::Vector3d(3.0, 0.0, 0.0);  // the trainer command of this experiment
  const Comparison c = RunExperiment("E5_ball_roll", o);
  const double ref_roll = c.ref.back().ball_m->x();
  const double sim_roll = c.sim.back().ball_m->x();
  EXPECT_NEAR(sim_roll, ref_roll, 0.001 * ref_roll);
  EXPECT_LE(c.ball_max_m, 1e-4);
}

TEST(PhysicsValidationTest, E5BallDropBounceHeights) {
  const Comparison c = RunExperiment("E5_ball_drop");
  auto apexes = [](const std::vector<ExperimentRecord>& rs) {
    std::vector<double> a;
    for (std::size_t i = 1; i + 1 < rs.size(); ++i) {
      const double z = rs[i].ball_m->z();
      if (z > rs[i - 1].ball_m->z() && z >= rs[i + 1].ball_m->z() && z > 0.05) a.push_back(z);
    }
    return a;
  };
  const auto ref = apexes(c.ref);
  const auto sim = apexes(c.sim);
  ASSERT_GE(ref.size(), 4u);
  ASSERT_GE(sim.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(sim[i], ref[i], 0.001 * ref[i]) << "apex " << i;
}

TEST(PhysicsValidationTest, E6KickBallPath) {
  const Comparison c = RunExperiment("E6_kick");
  EXPECT_LE(c.joint_rms_deg, 0.01);
  EXPECT_LE(c.ball_max_m, 1e-3);
  EXPECT_LT((*c.sim.back().ball_m - *c.ref.back().ball_m).norm(), 1e-3);
  EXPECT_FALSE(c.sim.back().frp[1].has_value());  // standing on the left foot only
}

TEST(PhysicsValidationTest, E7SteppingUntilChaosSetsIn) {
  // The rocking gait is chaotic: the real server's float rounding of the placement (a 1.5e-8 m lateral
  // offset) grows through the foot impacts after about 4.5 s. Before that the runs agree to 0.1 mm.
  const Comparison early = RunExperiment("E7_stepping", {}, 220);
  EXPECT_LE(early.torso_max_m, 1e-4);
  const Comparison c = RunExperiment("E7_stepping");
  EXPECT_LE(c.joint_rms_deg, 0.01);
  EXPECT_LE(c.torso_z_rms_m, 5e-3);
  EXPECT_LE(c.torso_max_m, 0.15);
}

}  // namespace
}  // namespace nomo::sim
