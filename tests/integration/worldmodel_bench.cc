// nomo-bench-worldmodel: one localisation solve (median and p99 over random views, as counters) and a
// full world-model update per cycle (vision every third cycle, as on the server).
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "nomo/agent/world_model.h"
#include "nomo/core/angles.h"
#include "synthetic_view.h"

namespace nomo::agent {
namespace {

struct Setup {
  FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  WorldModelConfig config = *LoadWorldModelConfig(std::string(NOMO_CONFIG_DIR) + "/worldmodel.toml");
};

struct View {
  Perception perception;
  testing::TruthPose truth;
  Pose3 T_torso_head;
};

std::vector<View> RandomViews(const Setup& s, int n) {
  testing::SyntheticCamera camera(s.field, s.model, 1);
  Rng rng(2);
  std::vector<View> out;
  while (static_cast<int>(out.size()) < n) {
    testing::TruthPose t;
    t.x = rng.Uniform(-14, 14);
    t.y = rng.Uniform(-9.5, 9.5);
    t.heading = rng.Uniform(-kPi, kPi);
    t.head_yaw = rng.Uniform(-1.5, 1.5);
    t.head_pitch = rng.Uniform(-0.6, 0.1);
    View v{camera.See(t), t, {}};
    int landmarks = 0;
    for (const auto& l : v.perception.vision->landmarks) landmarks += l ? 1 : 0;
    if (landmarks == 0) continue;
    v.T_torso_head = loco::ForwardKinematics(s.model, v.perception.joint_angle_rad)[static_cast<std::size_t>(s.model.BodyIndex("head"))];
    out.push_back(std::move(v));
  }
  return out;
}

void BM_LocalisationSolve(benchmark::State& state) {
  const Setup s;
  const Localizer localizer(s.field, s.config.localizer);
  const std::vector<View> views = RandomViews(s, 500);
  std::vector<double> us;
  std::size_t i = 0;
  for (auto _ : state) {
    const View& v = views[i++ % views.size()];
    PosePrior prior;
    testing::TruthPose p = v.truth;
    p.x += 0.1;
    p.heading += 0.05;
    prior.T_world_torso = testing::TorsoPose(s.model, p);
    prior.covariance_xy_yaw = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();
    const auto t0 = std::chrono::steady_clock::now();
    auto fix = localizer.Solve(*v.perception.vision, v.T_torso_head, prior);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(fix);
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
}
BENCHMARK(BM_LocalisationSolve)->Iterations(3000);

void BM_WorldModelUpdatePerCycle(benchmark::State& state) {
  const Setup s;
  const std::vector<View> views = RandomViews(s, 300);
  WorldModel wm(s.field, s.model, s.config, "NomoFC");
  AttitudeFilter imu;
  std::size_t i = 0;
  double time = 0.0;
  std::vector<double> us;
  for (auto _ : state) {
    const std::size_t k = i / 3;
    Perception p = views[k % views.size()].perception;
    if (i % 3 != 0) p.vision.reset();
    if (i % 3 == 0) wm.OnBeam(Pose2(views[k % views.size()].truth.x, views[k % views.size()].truth.y, views[k % views.size()].truth.heading));
    p.server_time_s = time;
    time += 0.02;
    ++i;
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(wm.Update(p, imu.Update(p, 0.02), Odometry{0.3, 0.0}));
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
}
BENCHMARK(BM_WorldModelUpdatePerCycle)->Iterations(3000);

}  // namespace
}  // namespace nomo::agent

BENCHMARK_MAIN();
