// nomo-bench-gait-tune: what one gait-tuning evaluation costs, on one core and spread over worker
// threads: evaluations per second per core.
//   WalkEvaluation/<type>/<robust>: one eq. 8 trial (1 s standing, a 10 s window) of the type's sprint
//     set, which walks the whole window without falling: the cost of a working candidate. robust = 1
//     adds the start-pose and sensor noise of a robust trial.
//   FallingCandidate: the unit-box centre, which falls within the first seconds: most of an early
//     generation's candidates cost about this.
//   Generation/<workers>: one CMA-ES generation of 8 working candidates (the sprint set, sigma0 0.01)
//     through the tuner, on 1 or 2 worker threads (real time: the speed-up of --workers).

#include <benchmark/benchmark.h>

#include <array>
#include <filesystem>
#include <string>

#include "gait_tune/gait_tuner.h"
#include "gait_tune/walk_fitness.h"

namespace nomo::tune {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kRobustSeed = 7;  // any seed: a robust trial costs the same on every one
constexpr int kGenerationLambda = 8;      // candidates of the benchmarked generation (mu = half of them)
constexpr double kGenerationSigma0 = 0.01;  // small, so the candidates walk like the sprint set

std::string SprintSet(int type) { return std::string(NOMO_CONFIG_DIR) + "/walk/sprint_type" + std::to_string(type) + ".toml"; }

WalkTrialOptions TunerTrial(bool robust) {
  WalkTrialOptions o;
  o.steering = *loco::LoadWalkSteering(std::string(NOMO_CONFIG_DIR) + "/locomotion.toml");
  o.noisy = robust;
  o.seed = kRobustSeed;
  return o;
}

void WalkEvaluation(benchmark::State& state) {
  const int type = static_cast<int>(state.range(0));
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
  auto params = loco::LoadWalkParameters(SprintSet(type), model);
  if (!params.ok()) {
    state.SkipWithError(params.error().message.c_str());
    return;
  }
  const WalkTrialOptions o = TunerTrial(state.range(1) != 0);
  WalkTrial t;
  for (auto _ : state) {
    t = EvaluateWalk(model, *params, o);
    benchmark::DoNotOptimize(t.fitness);
  }
  // A fall would make this the cost of a shorter trial.
  if (t.fell) state.SkipWithError("the sprint set fell: not a full-window evaluation");
  state.counters["metres"] = t.distance_m;
  state.counters["sim_s_per_s"] = benchmark::Counter((o.stand_s + o.window_s) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(WalkEvaluation)->Args({0, 0})->Args({0, 1})->Args({4, 0})->Unit(benchmark::kMillisecond);

void FallingCandidate(benchmark::State& state) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  std::array<double, loco::WalkParameters::kCount> centre;
  centre.fill(0.5);
  const loco::WalkParameters params = loco::WalkParameterRanges(model.Legs()).Decode(centre);
  const WalkTrialOptions o = TunerTrial(false);
  WalkTrial t;
  for (auto _ : state) {
    t = EvaluateWalk(model, params, o);
    benchmark::DoNotOptimize(t.fitness);
  }
  state.counters["fell_after_s"] = t.fell ? t.fall_time_s : o.window_s;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(FallingCandidate)->Unit(benchmark::kMillisecond);

void Generation(benchmark::State& state) {
  TunerOptions o;
  o.config_dir = NOMO_CONFIG_DIR;
  o.out_dir = (fs::temp_directory_path() / ("nomo_bench_gait_tune_" + std::to_string(state.range(0)))).string();
  o.robot_type = 0;
  o.start_file = SprintSet(0);
  o.ranges = loco::WalkRanges::kExtended;
  o.mu = kGenerationLambda / 2;
  o.lambda = kGenerationLambda;
  o.sigma0 = kGenerationSigma0;
  o.generations = 1;
  o.workers = static_cast<int>(state.range(0));
  for (auto _ : state) {
    fs::remove_all(o.out_dir);
    auto r = RunTuner(o, [](const GenerationReport&) {});
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(r->best_fitness);
  }
  fs::remove_all(o.out_dir);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * o.lambda);
}
BENCHMARK(Generation)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace nomo::tune

BENCHMARK_MAIN();
