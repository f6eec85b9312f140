// nomo-bench-locomotion: one control cycle of the walk (oscillators, trajectories, both legs' IK,
// PD tracking), one leg IK alone, and the kinematic analysis of one full-speed stride (what
// `nomo-gait-tune stride` runs for every grid point). Target: <= 50 us per cycle on one core.

#include <benchmark/benchmark.h>

#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/gait_kinematics.h"
#include "nomo/locomotion/kinematics.h"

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
