#include "soak/soak.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>
#include <vector>

#include "nomo/core/rng.h"
#include "nomo/simserver/agent_server.h"
#include "nomo/simserver/referee.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/tcp_connection.h"

namespace nomo::sim {
namespace {

using namespace std::chrono_literals;

long RssKb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      in >> kb;
      return kb;
    }
    std::string rest;
    std::getline(in, rest);
  }
  return 0;
}

void RandomAgent(int port, int index, const std::string& config_dir, std::uint64_t seed, std::atomic<bool>& stop,
                 std::atomic<int>& ready) {
  wire::ConnectOptions o;
  o.port = port;
  auto conn = wire::TcpConnection::Connect(o);
  // Types per team: 3 x type 0, 2 x each of types 1-4 = 11, within the composition rules.
  static const int kTypes[11] = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4};
  auto model = LoadRobotModel(config_dir, kTypes[index % 11]);
  if (!conn || !model) return;
  wire::AgentLink link(std::move(conn).value(), *model, wire::ServerMode::kSync);
  if (!link.CreateRobot(index % 11 + 1, index < 11 ? "SoakLeft" : "SoakRight", 5000ms).ok()) return;
  Rng rng(seed * 1000 + static_cast<std::uint64_t>(index));
  bool counted = false;
  for (int n = 0; !stop.load(std::memory_order_relaxed); ++n) {
    auto p = link.ReceivePerception(5000ms);
    if (!p.ok()) return;
    if (!counted) {
      ++ready;
      counted = true;
    }
    Actions a;
    if (n == 1) a.beam = BeamRequest{-2.0 - 1.2 * (index % 11), -6.0 + 1.2 * (index % 11), 0.0};
    for (const auto& j : model->joints) a.joint_velocity_rad_s.Set(j.id, rng.Uniform(-j.max_speed_rad_s, j.max_speed_rad_s));
    if (n % 50 == index % 50) {
      std::string say = std::to_string(n % 1000);
      say.insert(say.begin(), 's');  // (operator+ here trips GCC 12's -Wrestrict false positive)
      a.say = say;
    }
    if (!link.SendActions(a).ok()) return;
  }
}

}  // namespace

SoakResult RunSoak(const SoakOptions& options) {
  SoakResult result;
  AgentServerOptions so;
  so.port = 0;
  so.monitor_port = -1;
  so.sync_mode = true;
  so.real_time = false;
  so.config_dir = options.config_dir;
  so.physics_threads = options.physics_threads;
  so.seed = options.seed;
  so.sync_timeout = 5000ms;
  auto server = AgentServer::Create(so);
  if (!server) {
    result.error = server.error().message;
    return result;
  }
  std::atomic<bool> stop{false};
  std::atomic<int> ready{0};
  std::vector<std::thread> agents;
  for (int i = 0; i < options.robots; ++i) {
    agents.emplace_back(RandomAgent, (*server)->port(), i, options.config_dir, options.seed, std::ref(stop), std::ref(ready));
    // One after another, as start scripts do for the real server. Bounded by time, not by cycles: with
    // the others in lock step a cycle takes a millisecond, and a busy machine can take longer than
    // hundreds of them to start a thread that loads its robot model and connects.
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (ready.load() <= i && std::chrono::steady_clock::now() < deadline) (*server)->RunCycle();
  }
  result.robots_connected = static_cast<int>((*server)->agent_count());
  for (int i = 0; i < 10; ++i) (*server)->RunCycle();
  (void)(*server)->TrainerCommand("(kickOff Left)");
  result.rss_start_kb = RssKb();
  const auto start = std::chrono::steady_clock::now();
  const auto cycles = static_cast<std::int64_t>(options.game_seconds / kCycleSeconds);
  double total_ms = 0.0;
  for (std::int64_t c = 0; c < cycles; ++c) {
    const auto t0 = std::chrono::steady_clock::now();
    (*server)->RunCycle();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    total_ms += ms;
    result.max_cycle_ms = std::max(result.max_cycle_ms, ms);
    ++result.cycles;
    if (result.cycles == cycles / 10) result.rss_warm_kb = RssKb();
    for (const auto& [id, robot] : (*server)->simulation().robots()) {
      for (std::size_t b = 0; b < robot->model().bodies.size(); ++b) {
        const Eigen::Vector3d p = robot->BodyPose(static_cast<int>(b)).translation();
        if (!p.allFinite()) result.finite = false;
        const auto where = [&] {
          return "robot " + std::to_string(id) + " " + robot->model().bodies[b].name + " at (" + std::to_string(p.x()) + ", " +
                 std::to_string(p.y()) + ", " + std::to_string(p.z()) + ") m in cycle " + std::to_string(result.cycles);
        };
        if (p.z() < result.deepest_z_m) {
          result.deepest_z_m = p.z();
          result.deepest = where();
        }
        if (std::abs(p.x()) > 25.5 || std::abs(p.y()) > 25.5 || p.z() < -0.5 || p.z() > 20.0) {
          if (result.inside_walls) {
            result.first_escape = where() + ", " + std::to_string((*server)->simulation().recoveries()) + " recoveries so far";
          }
          result.inside_walls = false;
        }
      }
    }
    const Eigen::Vector3d ball = (*server)->simulation().ball().Position();
    if (!ball.allFinite()) result.finite = false;
    if ((*server)->game().play_mode == PlayMode::kGameOver) break;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.cycles_per_s = static_cast<double>(result.cycles) / std::max(1e-9, wall);
  result.mean_cycle_ms = total_ms / static_cast<double>(std::max<std::int64_t>(1, result.cycles));
  result.rss_end_kb = RssKb();
  result.recoveries = (*server)->simulation().recoveries();
  result.robots_at_end = static_cast<int>((*server)->agent_count());
  result.sync_stalls = (*server)->sync_stalls();
  stop = true;
  for (int i = 0; i < 5; ++i) (*server)->RunCycle();
  server.value().reset();
  for (auto& t : agents) t.join();
  return result;
}

}  // namespace nomo::sim
