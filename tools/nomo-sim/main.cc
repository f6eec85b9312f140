// nomo-sim: the embedded rcssserver3d-compatible simulator.
//   nomo-sim [--agent-port 3100] [--sync] ...       serve agents (see --help)
//   nomo-sim replay EXPERIMENT.jsonl --out RESULT.jsonl
//   nomo-sim demo [--seconds 15]                     a walking robot, end to end over TCP

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "nomo/core/angles.h"
#include "nomo/core/robot_model.h"
#include "nomo/simserver/agent_server.h"
#include "nomo/simserver/experiment.h"
#include "soak/soak.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/tcp_connection.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

void PrintLog(nomo::sim::LogLevel level, const std::string& message) {
  const char* tag = level == nomo::sim::LogLevel::kInfo ? "info" : level == nomo::sim::LogLevel::kWarning ? "warning" : "error";
  std::fprintf(stderr, "nomo-sim: %s: %s\n", tag, message.c_str());
}

int RunServer(const nomo::sim::AgentServerOptions& options, long max_cycles) {
  auto server = nomo::sim::AgentServer::Create(options, PrintLog);
  if (!server) {
    std::fprintf(stderr, "nomo-sim: %s\n", server.error().message.c_str());
    return 1;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "nomo-sim: agents on %s:%d, monitors on %d, %s mode%s\n", options.host.c_str(), (*server)->port(),
               (*server)->monitor_port(),
               options.sync_mode ? "sync" : "real-time", options.sync_mode && !options.real_time ? " (as fast as possible)" : "");
  (*server)->Run([&] { return g_stop.load() || (max_cycles > 0 && (*server)->cycles() >= max_cycles); });
  std::fprintf(stderr, "nomo-sim: stopped after %lld cycles\n", static_cast<long long>((*server)->cycles()));
  return 0;
}

// The demo robot's cycles: stands, is beamed on its second cycle, walks forward, stops, turns on the
// spot, stops, for `seconds` of perceptions.
void RunDemoScript(nomo::wire::AgentLink& link, nomo::loco::CpgWalk& walk, nomo::AttitudeFilter& imu,
                   nomo::loco::PdController& pd, double seconds, std::atomic<bool>& agent_failed) {
  using namespace std::chrono_literals;
  nomo::PerJoint<double> targets, velocities;
  const int cycles = static_cast<int>(seconds / 0.02);
  for (int n = 0; n < cycles && !agent_failed; ++n) {
    auto p = link.ReceivePerception(5000ms);
    if (!p.ok()) {
      std::fprintf(stderr, "nomo-sim demo: agent: %s\n", p.error().message.c_str());
      agent_failed = true;
      break;
    }
    const double t = n * 0.02;
    nomo::loco::WalkRequest request;
    if (t > 1.0 && t < 7.0) request.forward_m_s = 0.4;          // walk, stop,
    if (t >= 9.5 && t < 12.5) request.turn_rad_s = 0.8;         // turn on the spot, stop
    walk.Sense(imu.Update(**p, 0.02));
    walk.Step(request, 0.02, targets);
    pd.Command(targets, (*p)->joint_angle_rad, 0.02, velocities);
    nomo::Actions act;
    if (n == 1) act.beam = nomo::BeamRequest{-8.0, 0.0, 0.0};
    act.joint_velocity_rad_s = velocities;
    if (!link.SendActions(act).ok()) agent_failed = true;
  }
}

// The demo's agent (on its own thread): connects to the server on `port`, creates its robot, loads the
// walk and runs the script; any failure sets `agent_failed`.
void RunDemoAgent(const std::string& config_dir, int port, double seconds, std::atomic<bool>& agent_failed) {
  nomo::wire::ConnectOptions co;
  co.port = port;
  auto conn = nomo::wire::TcpConnection::Connect(co);
  auto model = nomo::LoadRobotModel(config_dir, 0);
  auto params = model ? nomo::loco::LoadWalkParameters(config_dir, 0, *model)
                      : nomo::Result<nomo::loco::WalkParameters>(nomo::Error{"no model"});
  if (!conn || !model || !params) {
    if (!params) std::fprintf(stderr, "nomo-sim demo: %s\n", params.error().message.c_str());
    agent_failed = true;
    return;
  }
  nomo::wire::AgentLink link(std::move(conn).value(), *model, nomo::wire::ServerMode::kSync);
  if (!link.CreateRobot(1, "NomoFC", std::chrono::seconds(5)).ok()) agent_failed = true;
  auto steering = nomo::loco::LoadWalkSteering(config_dir + "/locomotion.toml");
  if (!steering) {
    std::fprintf(stderr, "nomo-sim demo: %s\n", steering.error().message.c_str());
    agent_failed = true;
    return;
  }
  auto attitude = nomo::LoadAttitudeConfig(config_dir + "/imu.toml");
  if (!attitude) {
    std::fprintf(stderr, "nomo-sim demo: %s\n", attitude.error().message.c_str());
    agent_failed = true;
    return;
  }
  nomo::loco::CpgWalk walk(*model, *params, *steering);
  nomo::AttitudeFilter imu(*attitude);
  auto pd = nomo::loco::PdController::ForWalk(*model, *params);
  RunDemoScript(link, walk, imu, pd, seconds, agent_failed);
}

// Runs the server's cycles until the demo's agent is done (or SIGINT/SIGTERM), printing the robot's
// ground truth once a simulated second. Returns the torso's last position while the agent ran.
Eigen::Vector3d WatchDemo(nomo::sim::AgentServer& server, const std::atomic<bool>& done) {
  long last_print = -1;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  while (!done && !g_stop) {
    server.RunCycle();
    const auto& robots = server.simulation().robots();
    if (!robots.empty() && server.cycles() > 2 && !done) last = robots.begin()->second->TorsoPose().translation();
    const long second = static_cast<long>(server.cycles() / 50);
    if (!robots.empty() && second != last_print) {
      last_print = second;
      const auto torso = robots.begin()->second->TorsoPose();
      const double heading = nomo::RadToDeg(torso.ToPose2(Eigen::Vector3d::UnitY()).heading());
      const double speed = second > 1 ? (torso.translation() - previous).head<2>().norm() : 0.0;
      previous = torso.translation();
      std::printf("t=%5.2f s  torso (%6.2f, %5.2f, %.3f) m  heading %6.1f deg  speed %.2f m/s\n",
                  server.simulation().clock().seconds(), torso.translation().x(), torso.translation().y(),
                  torso.translation().z(), heading, speed);
    }
  }
  return last;
}

// A scripted robot over TCP against an in-process server: it connects, is beamed, stands, then walks
// with the CPG walk (forward, a turn on the spot, forward again), while ground truth is printed.
int RunDemo(nomo::sim::AgentServerOptions options, double seconds) {
  options.port = 0;
  options.monitor_port = 0;
  options.sync_mode = true;
  options.real_time = false;
  auto server = nomo::sim::AgentServer::Create(options, PrintLog);
  if (!server) {
    std::fprintf(stderr, "nomo-sim demo: %s\n", server.error().message.c_str());
    return 1;
  }
  const int port = (*server)->port();
  std::atomic<bool> agent_failed{false};
  std::atomic<bool> done{false};
  std::thread agent([&] {
    RunDemoAgent(options.config_dir, port, seconds, agent_failed);
    done = true;
  });
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Vector3d last = WatchDemo(**server, done);
  for (int i = 0; i < 5; ++i) (*server)->RunCycle();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double walked = (last.head<2>() - Eigen::Vector2d(-8.0, 0.0)).norm();
  const bool standing = last.z() > 0.25;
  server.value().reset();
  agent.join();
  std::printf("nomo-sim demo: %lld cycles in %.2f s wall (%.0f cycles/s, %.1fx real time); ended %.2f m from the "
              "beam spot, %s%s\n",
              static_cast<long long>(seconds / 0.02), wall, seconds / 0.02 / wall, seconds / wall, walked,
              standing ? "standing" : "FALLEN", agent_failed ? "; the agent FAILED" : "");
  return agent_failed ? 1 : 0;
}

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

// The stability run: 22 random robots on the server's physics, the result printed; exit code 0 when
// everything stayed finite, inside the walls, in sync and connected.
int RunSoak(const std::string& config_dir, double seconds, const nomo::sim::AgentServerOptions& server) {
  nomo::sim::SoakOptions o;
  o.config_dir = config_dir;
  o.game_seconds = seconds;
  o.physics_threads = server.physics_threads;
  o.seed = server.seed;  // the random agents' too
  const auto r = nomo::sim::RunSoak(o);
  if (!r.error.empty()) {
    std::fprintf(stderr, "nomo-sim soak: %s\n", r.error.c_str());
    return 1;
  }
  std::printf("nomo-sim soak: %d robots, %lld cycles, %.1f cycles/s, cycle mean %.2f ms max %.1f ms, finite %s, inside walls %s, "
              "%lld recoveries, %lld sync stalls, %d robots at the end, RSS %ld / %ld / %ld kB (start / warm / end)\n",
              r.robots_connected, static_cast<long long>(r.cycles), r.cycles_per_s, r.mean_cycle_ms, r.max_cycle_ms,
              r.finite ? "yes" : "NO", r.inside_walls ? "yes" : "NO", static_cast<long long>(r.recoveries),
              static_cast<long long>(r.sync_stalls), r.robots_at_end, r.rss_start_kb,
              r.rss_warm_kb, r.rss_end_kb);
  std::printf("nomo-sim soak: deepest body %s\n", r.deepest.empty() ? "none below the ground plane" : r.deepest.c_str());
  if (!r.inside_walls) std::printf("nomo-sim soak: first escape %s\n", r.first_escape.c_str());
  return r.finite && r.inside_walls && r.sync_stalls == 0 && r.robots_at_end == r.robots_connected ? 0 : 1;
}

// Which mode the command line asked for; the first given of replay, demo and soak, else serving agents.
enum class Command { kServe, kReplay, kDemo, kSoak };

// The command line.
struct Options {
  Command command = Command::kServe;
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR;
  // replay
  std::string input, output;
  int robot_type = 0;
  std::vector<double> ball_vel;
  // serving agents (and the demo's and the soak's server)
  nomo::sim::AgentServerOptions server;
  long cycles = 0;
  double demo_seconds = 15.0;
  double soak_seconds = 600.0;
};

// The exit code when the program ends here (--help, bad arguments), nullopt to go on.
std::optional<int> ParseOptions(int argc, char** argv, Options& o) {
  CLI::App app{"nomo-sim: embedded RoboCup 3D simulator speaking the rcssserver3d protocol"};
  app.add_option("--config-dir", o.config_dir, "folder with field.toml and robots/")->check(CLI::ExistingDirectory);

  auto* replay = app.add_subcommand("replay", "re-run a physics experiment (.jsonl) and write the simulator's record");
  replay->add_option("experiment", o.input, "experiment file in the ../shared/traces/physics format")->required()->check(CLI::ExistingFile);
  replay->add_option("--out", o.output, "where to write the simulated records")->required();
  replay->add_option("--robot-type", o.robot_type, "robot type 0-4")->check(CLI::Range(0, 4));
  replay->add_option("--ball-vel", o.ball_vel, "ball velocity set with the placement, m/s (3 numbers)")->expected(3);

  nomo::sim::AgentServerOptions& server = o.server;
  server.physics_threads = 1;  // more steps robots in parallel, faster but not bit-reproducible
  bool sync = false;
  bool real_time = false;
  bool no_real_time = false;
  long sync_timeout_ms = 2000;
  app.add_option("--host", server.host, "address to bind (default 127.0.0.1)");
  app.add_option("--agent-port", server.port, "agent port")->check(CLI::Range(0, 65535));
  app.add_option("--monitor-port", server.monitor_port, "monitor/trainer port (-1: none)")->check(CLI::Range(-1, 65535));
  bool no_noise = false;
  app.add_flag("--no-vision-noise", no_noise, "exact vision (no noise, no calibration error), for tests");
  app.add_flag("--sync", sync, "sync mode: the world waits for every agent's (syn); as fast as possible unless --real-time");
  app.add_flag("--real-time", real_time, "pace cycles at 50 Hz (the default without --sync)");
  app.add_flag("--no-real-time", no_real_time, "do not pace cycles");
  app.add_option("--sync-timeout-ms", sync_timeout_ms, "warn about an agent silent this long; drop it after twice")->check(CLI::Range(10L, 3600000L));
  app.add_option("--physics-threads", server.physics_threads,
                 "threads stepping independent robots in parallel (faster with many robots; runs are then not "
                 "bit-reproducible)")->check(CLI::Range(1, 64));
  app.add_option("--seed", server.seed, "seed for beam noise and every other random draw");
  app.add_option("--half-time", server.half_time_s, "length of a half in game seconds (default: rules.toml, 300)")
      ->check(CLI::Range(1.0, 3600.0));
  app.add_option("--cycles", o.cycles, "stop after this many cycles (0 = run until SIGINT)")->check(CLI::NonNegativeNumber);

  auto* demo = app.add_subcommand("demo", "one robot over TCP: beam, stand, walk, turn, walk; prints ground truth");
  demo->add_option("--seconds", o.demo_seconds, "simulated seconds")->check(CLI::Range(0.1, 3600.0));

  auto* soak = app.add_subcommand("soak", "stability run: 22 robots with random joint commands for a whole game");
  soak->add_option("--seconds", o.soak_seconds, "game seconds")->check(CLI::Range(1.0, 3600.0));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  server.config_dir = o.config_dir;
  server.vision_noise = !no_noise;
  server.sync_mode = sync;
  server.real_time = no_real_time ? false : (sync ? real_time : true);
  server.sync_timeout = std::chrono::milliseconds(sync_timeout_ms);
  o.command = *replay ? Command::kReplay : *demo ? Command::kDemo : *soak ? Command::kSoak : Command::kServe;
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const std::optional<int> exit_code = ParseOptions(argc, argv, o)) return *exit_code;
  switch (o.command) {
    case Command::kReplay:
      return RunReplay(o.input, o.output, o.config_dir, o.robot_type, o.ball_vel);
    case Command::kDemo:
      return RunDemo(o.server, o.demo_seconds);
    case Command::kSoak:
      return RunSoak(o.config_dir, o.soak_seconds, o.server);
    case Command::kServe:
      break;
  }
  return RunServer(o.server, o.cycles);
}
