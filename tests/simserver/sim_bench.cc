// nomo-bench-sim: simulated cycles per wall second in sync mode (no real-time pacing) with 1, 11 and
// 22 robots, with vision, hearing and the referee on (the game is kicked off). Each robot is driven by a lightweight in-process agent thread over TCP (loopback) that
// answers every perception with 22 joint velocity commands and (syn), as a real agent would.
// Reference (rcssserver3d on a 2-core machine, 12 commands per agent, separate Python agents):
// 2821, 238 and 77.5 cycles/s.

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "nomo/simserver/agent_server.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/tcp_connection.h"

namespace nomo::sim {
namespace {

using namespace std::chrono_literals;

void Agent(int port, int index, std::atomic<bool>& stop, std::atomic<int>& ready) {
  wire::ConnectOptions o;
  o.port = port;
  auto conn = wire::TcpConnection::Connect(o);
  if (!conn) return;
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, index % 3);  // a legal mix of types
  wire::AgentLink link(std::move(conn).value(), *model, wire::ServerMode::kSync);
  if (!link.CreateRobot(index % 11 + 1, index < 11 ? "Left" : "Right", 2000ms).ok()) return;
  bool counted = false;
  for (int n = 0; !stop.load(std::memory_order_relaxed); ++n) {
    auto p = link.ReceivePerception(2000ms);
    if (!p.ok()) return;
    if (!counted) {
      ++ready;
      counted = true;
    }
    Actions a;
    for (const auto& j : model->joints) {
      // Small arm and head motions keep the robot awake (no auto-disable) without toppling it.
      const bool moving = Index(j.id) < Index(JointId::kLHipYawPitch);
      a.joint_velocity_rad_s.Set(j.id, moving ? 0.5 * std::sin(0.05 * n + static_cast<double>(Index(j.id))) : 0.0);
    }
    if (!link.SendActions(a).ok()) return;
  }
}

void SyncCycles(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  AgentServerOptions options;
  options.physics_threads = static_cast<int>(state.range(1));
  options.port = 0;
  options.monitor_port = -1;
  options.sync_mode = true;
  options.real_time = false;
  options.config_dir = NOMO_CONFIG_DIR;
  auto server = AgentServer::Create(options);
  if (!server) {
    state.SkipWithError(server.error().message.c_str());
    return;
  }
  std::atomic<bool> stop{false};
  std::atomic<int> ready{0};
  std::vector<std::thread> agents;
  for (int i = 0; i < robots; ++i) {
    agents.emplace_back(Agent, (*server)->port(), i, std::ref(stop), std::ref(ready));
    // One after another, as start scripts do for the real server.
    while (ready.load() <= i) (*server)->RunCycle();
  }
  // Vision and hearing are always on; kick off so the referee runs its full PlayOn rules and fouls.
  (void)(*server)->TrainerCommand("(kickOff Left)");
  for (int i = 0; i < 100; ++i) (*server)->RunCycle();  // warm-up
  for (auto _ : state) (*server)->RunCycle();
  state.counters["cycles_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["robots"] = static_cast<double>((*server)->agent_count());
  stop = true;
  for (int i = 0; i < 5; ++i) (*server)->RunCycle();
  server.value().reset();  // closes the sockets: the agents see EOF
  for (auto& t : agents) t.join();
}
// Args: robots, physics threads.
BENCHMARK(SyncCycles)->Args({1, 1})->Args({11, 1})->Args({22, 1})->Args({11, 2})->Args({22, 2})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace nomo::sim

BENCHMARK_MAIN();
