// nomo-sim: the embedded rcssserver3d-compatible simulator.
//   nomo-sim [--agent-port 3100] [--sync] ...       serve agents (see --help)
//   nomo-sim replay EXPERIMENT.jsonl --out RESULT.jsonl

#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "nomo/core/robot_model.h"
#include "nomo/simserver/experiment.h"

namespace {

int RunReplay(const std::string& input, const std::string& output, const std::string& config_dir, int robot_type,
              const std::vector<double>& ball_vel) {
  auto records = nomo::sim::LoadExperiment(input);
  if (!records) {
    std::fprintf(stderr, "nomo-sim replay: %s\n", records.error().message.c_str());
    return 1;
  }
  auto model = nomo::LoadRobotModel(config_dir, robot_type);
  if (!model) {
    std::fprintf(stderr, "nomo-sim replay: %s\n", model.error().message.c_str());
    return 1;
  }
  nomo::sim::ReplayOptions options;
  if (ball_vel.size() == 3) options.ball_velocity_m_s = Eigen::Vector3d(ball_vel[0], ball_vel[1], ball_vel[2]);
  auto result = nomo::sim::ReplayExperiment(*records, *model, options);
  if (!result) {
    std::fprintf(stderr, "nomo-sim replay: %s: %s\n", input.c_str(), result.error().message.c_str());
    return 1;
  }
  std::ofstream out(output);
  if (!out) {
    std::fprintf(stderr, "nomo-sim replay: %s: cannot write\n", output.c_str());
    return 1;
  }
  for (const auto& r : *result) out << nomo::sim::ToJsonLine(r) << '\n';
  if (!out) {
    std::fprintf(stderr, "nomo-sim replay: %s: write failed\n", output.c_str());
    return 1;
  }
  std::printf("nomo-sim replay: %zu records -> %s\n", result->size(), output.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nomo-sim: embedded RoboCup 3D simulator speaking the rcssserver3d protocol"};
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR;
  app.add_option("--config-dir", config_dir, "folder with field.toml and robots/")->check(CLI::ExistingDirectory);

  auto* replay = app.add_subcommand("replay", "re-run a physics experiment (.jsonl) and write the simulator's record");
  std::string input, output;
  int robot_type = 0;
  std::vector<double> ball_vel;
  replay->add_option("experiment", input, "experiment file in the ../shared/traces/physics format")->required()->check(CLI::ExistingFile);
  replay->add_option("--out", output, "where to write the simulated records")->required();
  replay->add_option("--robot-type", robot_type, "robot type 0-4")->check(CLI::Range(0, 4));
  replay->add_option("--ball-vel", ball_vel, "ball velocity set with the placement, m/s (3 numbers)")->expected(3);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (*replay) return RunReplay(input, output, config_dir, robot_type, ball_vel);
  std::fprintf(stderr, "nomo-sim: no command given; see --help\n");
  return 1;
}
