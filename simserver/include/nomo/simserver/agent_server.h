#pragma once
// The agent side of the embedded simulator: TCP on 127.0.0.1:3100 by default, the rcssserver3d
// protocol and connection life cycle (scene -> robot, init -> team and uniform, beam, perceptions
// every cycle, actions with the real server's latency, robot removed on disconnect), in sync mode
// (the world waits for every agent's (syn)) or real-time mode (50 Hz).
//
// Better than the real server at the edges, where the real one hangs: simultaneous connects do not
// hang the world (robots are created one per cycle, at distinct spots), an agent that does not sync
// within the timeout is warned about and then dropped, and a bogus length prefix closes that
// connection with a log line. Everywhere else it refuses what the real server refuses, the same way
// (an init before the robot exists, a beam without a team or in play, joint arguments read as atof
// reads them), and says so in its log. docs/simulator.md lists every difference that remains.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nomo/core/error.h"
#include "nomo/core/game_state.h"
#include "nomo/core/robot_model.h"
#include "nomo/simserver/simulation.h"

namespace nomo::sim {

struct AgentServerOptions {
  std::string host = "127.0.0.1";
  int port = 3100;  // 0 = pick a free port (tests)
  int monitor_port = 3200;  // monitors and trainers; 0 = pick a free port, -1 = no monitor port
  int monitor_step_cycles = 2;  // a monitor message every 2nd cycle (25 Hz), as the real server
  bool vision_noise = true;     // the real server's noise and calibration error; off for tests
  bool sync_mode = false;
  bool real_time = true;  // pace cycles at 50 Hz of wall time
  // Sync mode: an agent silent this long is warned about; twice this long, it is dropped.
  std::chrono::milliseconds sync_timeout{2000};
  std::uint64_t seed = 1;  // beam noise and every other random draw
  std::size_t max_frame_bytes = 1u << 20;
  std::string config_dir;  // robots/typeT.toml
  int physics_threads = 1;  // > 1: ODE islands stepped in parallel; faster, not bit-reproducible
  std::optional<double> half_time_s;  // overrides rules.toml (short games for tests and demos)
};

enum class LogLevel { kInfo, kWarning, kError };
using LogSink = std::function<void(LogLevel, const std::string&)>;

class AgentServer {
 public:
  // Binds and listens; an error if the port is taken or the models cannot be loaded.
  static Result<std::unique_ptr<AgentServer>> Create(const AgentServerOptions& options, LogSink log = {});
  ~AgentServer();

  int port() const;
  // Runs one cycle: read and realise actions (waiting for every agent in sync mode), send the
  // perceptions built last cycle, step the world, build the next perceptions.
  void RunCycle();
  // Cycles until `stop` returns true (checked once per cycle).
  void Run(const std::function<bool()>& stop);

  int monitor_port() const;  // -1 without a monitor port
  Simulation& simulation();
  const GameState& game() const;
  class Referee& referee();
  // Handles one trainer command as the monitor port would (tests, tools); errors name the problem.
  Status TrainerCommand(std::string_view command);
  bool kill_requested() const;  // (killsim) was received
  std::size_t agent_count() const;     // connections that created a robot
  std::size_t connection_count() const;
  std::int64_t cycles() const;
  // Sync mode: how often an agent stayed silent past sync_timeout in a cycle (the warnings logged).
  std::int64_t sync_stalls() const;

 private:
  struct Impl;
  explicit AgentServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace nomo::sim
