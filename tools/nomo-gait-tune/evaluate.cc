// nomo-gait-tune evaluate: a parameter file's walk over K trials, one JSON object.
#include <cmath>
#include <cstdio>
#include <string>

#include "gait_tune/walk_fitness.h"
#include "nomo-gait-tune/subcommands.h"
#include "nomo/core/robot_model.h"
#include "nomo/locomotion/gait_kinematics.h"

namespace nomo::gait_tune_cli {

CLI::App* AddEvaluate(CLI::App& app, EvaluateArgs& a) {
  auto& [params_file, trials, robust, window, type, combined, circle, eval_fall_penalty, speed, trace, trace_every] = a;
  CLI::App* evaluate = app.add_subcommand("evaluate", "evaluate a parameter file; prints one JSON object");
  evaluate->add_option("--params", params_file, "walk parameter TOML")->required()->check(CLI::ExistingFile);
  evaluate->add_option("--robot-type", type, "robot type 0-4")->check(CLI::Range(0, 4));
  evaluate->add_option("--trials", trials, "trials")->check(CLI::Range(1, 10000));
  evaluate->add_option("--window", window, "walking window in seconds")->check(CLI::Range(0.5, 600.0));
  evaluate->add_flag("--robust", robust, "start-pose and sensor noise in every trial");
  evaluate->add_flag("--combined", combined, "also stop and turn on the spot after the window");
  evaluate->add_flag("--circle", circle, "walk a 1 m-radius circle instead (prints arc length, laps, radial error)");
  evaluate->add_option("--fall-penalty", eval_fall_penalty, "a fall within the window costs this many metres more in the printed fitness")
      ->check(CLI::Range(0.0, 1000.0));
  evaluate->add_flag("--trace", trace, "straight walk: print the torso, feet and step amplitude every 0.1 s (then the JSON)");
  evaluate->add_option("--trace-every", trace_every, "with --trace: a line every N 20-ms cycles")->check(CLI::Range(1, 100000));
  evaluate->add_option("--speed", speed, "forward request in m/s (default: the parameter set's maximum)");

  return evaluate;
}

int RunEvaluate(const EvaluateArgs& a, const nomo::tune::TunerOptions& o) {
  const auto& [params_file, trials, robust, window, type, combined, circle, eval_fall_penalty, speed, trace, trace_every] = a;
  auto model = nomo::LoadRobotModel(o.config_dir, type);
  if (!model) {
    std::fprintf(stderr, "nomo-gait-tune evaluate: %s\n", model.error().message.c_str());
    return 1;
  }
  auto params = nomo::loco::LoadWalkParameters(params_file, *model);
  if (!params) {
    std::fprintf(stderr, "nomo-gait-tune evaluate: %s\n", params.error().message.c_str());
    return 1;
  }
  auto steering = nomo::loco::LoadWalkSteering(o.config_dir + "/locomotion.toml");
  if (!steering) {
    std::fprintf(stderr, "nomo-gait-tune evaluate: %s\n", steering.error().message.c_str());
    return 1;
  }
  auto attitude = nomo::LoadAttitudeConfig(o.config_dir + "/imu.toml");
  if (!attitude) {
    std::fprintf(stderr, "nomo-gait-tune evaluate: %s\n", attitude.error().message.c_str());
    return 1;
  }
  double fitness = 0, mean_speed = 0, lateral = 0, laps = 0, radial = 0, stride_hz = 0;
  int falls = 0, self_collisions = 0, collided = 0;
  std::string fall_times;  // JSON array items: when each fall happened, seconds since the walk started
  for (int k = 0; k < trials; ++k) {
    nomo::tune::WalkTrialOptions t;
    t.window_s = window;
    t.noisy = robust;
    t.speed_m_s = speed;
    t.steering = *steering;
    t.attitude = *attitude;
    t.circle = circle;
    t.combined = combined;
    t.window_fall_penalty_m = eval_fall_penalty >= 0.0 ? eval_fall_penalty : o.fall_penalty_m;
    t.self_collision_rule = o.self_collision_rule;
    t.seed = static_cast<std::uint64_t>(k + 1);
    if (trace) t.trace = stdout;
    t.trace_every_cycles = trace_every;
    const auto r = nomo::tune::EvaluateWalk(*model, *params, t);
    fitness += r.fitness;
    mean_speed += r.speed_m_s;
    lateral += std::abs(r.lateral_m);
    laps += r.laps;
    radial += r.radial_error_m;
    stride_hz += r.stride_hz;
    falls += (r.fell || r.fell_stopping || r.fell_turning) ? 1 : 0;
    if (r.fell) {  // within the window (a combined trial's falls stopping or turning have no time)
      char item[32];
      std::snprintf(item, sizeof item, "%s%.2f", fall_times.empty() ? "" : ", ", r.fall_time_s);
      fall_times += item;
    }
    self_collisions += r.self_collision_fouls;
    collided += r.self_collision_fouls > 0 ? 1 : 0;
  }
  if (circle) {
    std::printf("{\"fitness\": %.4f, \"speed_along_circle_m_s\": %.4f, \"laps\": %.3f, \"radial_error_m\": %.4f, \"falls\": %d, "
                "\"fall_times_s\": [%s], \"self_collision_fouls\": %d, \"trials_with_self_collisions\": %d, \"trials\": %d}\n",
                fitness / trials, mean_speed / trials, laps / trials, radial / trials, falls, fall_times.c_str(), self_collisions,
                collided, trials);
  } else {
    // What the set's full-speed stride asks of the joints (kinematics, see `stride`).
    const nomo::loco::GaitKinematics g = nomo::loco::AnalyseGaitKinematics(*model, *params);
    std::printf("{\"fitness\": %.4f, \"forward_speed_m_s\": %.4f, \"lateral_drift_m\": %.4f, \"falls\": %d, \"fall_times_s\": [%s], \"self_collision_fouls\": %d, "
                "\"trials_with_self_collisions\": %d, \"trials\": %d, \"stride_hz\": %.4f, \"sweep_speed_m_s\": %.4f, \"trackable_speed_m_s\": %.4f, \"peak_joint\": \"%s\", \"peak_joint_rate_rad_s\": %.3f}\n",
                fitness / trials, mean_speed / trials, lateral / trials, falls, fall_times.c_str(), self_collisions, collided, trials, stride_hz / trials, g.sweep_speed_m_s, g.trackable_speed_m_s,
                std::string(nomo::EffectorName(g.peak_joint)).c_str(), g.peak_joint_rate_rad_s);
  }
  return 0;
}

}  // namespace nomo::gait_tune_cli
