// nomo-bench-locomotion: one control cycle of the walk (oscillators, trajectories, both legs' IK,
// PD tracking), one cycle of the motion controller through the sprint gear's blends, one leg IK alone, and the kinematic analysis of one full-speed stride (what
// `nomo-gait-tune stride` runs for every grid point). Target: <= 50 us per cycle on one core.

#include <benchmark/benchmark.h>

#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/gait_kinematics.h"
#include "nomo/locomotion/kinematics.h"
#include "nomo/locomotion/motion_controller.h"

namespace nomo::loco {
namespace {

void WalkCycle(benchmark::State& state) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, static_cast<int>(state.range(0)));
  const WalkParameters params = *LoadWalkParameters(NOMO_CONFIG_DIR, model.type, model);
  CpgWalk walk(model, params);
  auto pd = PdController::ForWalk(model, params);
  PerJoint<double> targets, measured, velocities;
  for (const auto& j : model.joints) measured.Set(j.id, 0.0);
  const WalkRequest request{0.3, 0.05, 0.3};
  for (auto _ : state) {
    walk.Step(request, 0.02, targets);
    pd.Command(targets, measured, 0.02, velocities);
    measured = targets;
    benchmark::DoNotOptimize(velocities.value[0]);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(WalkCycle)->Arg(0)->Arg(4)->Unit(benchmark::kMicrosecond);

// One cycle of the motion controller while it blends into type 0's sprint set and back (a straight
// full-speed request for 4 s, then a turn for 2 s, repeated): the gear's parameter blend on top of the
// walk cycle.
void SprintGearCycle(benchmark::State& state) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto mc = std::move(MotionController::Create(model, NOMO_CONFIG_DIR)).value();
  Perception p;
  for (const auto& j : model.joints) p.joint_angle_rad.Set(j.id, 0.0);
  p.accel_in_torso_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.81);
  p.gyro_in_torso_rad_s = Eigen::Vector3d::Zero();
  LocomotionRequest straight;
  straight.motion = LocomotionRequest::Motion::kWalk;
  straight.forward_m_s = mc->Limits().max_forward_m_s;
  LocomotionRequest turn = straight;
  turn.turn_rad_s = 0.3;
  AttitudeFilter imu;
  PerJoint<double> velocities;
  long cycle = 0;
  for (auto _ : state) {
    mc->Step(cycle++ % 300 < 200 ? straight : turn, p, imu.Update(p, 0.02), 0.02, velocities);
    benchmark::DoNotOptimize(velocities.value[0]);
  }
  state.counters["sprints"] = mc->sprints_started();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(SprintGearCycle)->Unit(benchmark::kMicrosecond);

void LegIk(benchmark::State& state) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  LegTarget t;
  double phase = 0.0;
  for (auto _ : state) {
    phase += 0.1;
    t.ankle_in_hip_m = Eigen::Vector3d(0.01, 0.04 * std::cos(phase), -0.19 + 0.02 * std::max(0.0, std::sin(phase)));
    const LegSolution s = SolveLegIk(model, Side::kLeft, t);
    benchmark::DoNotOptimize(s.angles_rad[0]);
  }
}
BENCHMARK(LegIk)->Unit(benchmark::kMicrosecond);

void StrideKinematics(benchmark::State& state) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const WalkParameters params = *LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  for (auto _ : state) {
    const GaitKinematics g = AnalyseGaitKinematics(model, params);
    benchmark::DoNotOptimize(g.trackable_speed_m_s);
  }
}
BENCHMARK(StrideKinematics)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace nomo::loco

BENCHMARK_MAIN();
