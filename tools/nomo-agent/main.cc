// nomo-agent: one NomoFC player. Connects to rcssserver3d (or nomo-sim), creates its robot, and runs
// the per-cycle pipeline until the server closes the connection or SIGINT/SIGTERM.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "nomo-agent/debug_drawing.h"
#include "nomo/agent/agent.h"
#include "nomo/bus/bus.h"
#include "nomo/bus/convert.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/tcp_connection.h"
#include "nomo/strategy/team_config.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

double Percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// The command line.
struct Options {
  std::string host = "127.0.0.1";
  int port = 3100;
  nomo::agent::AgentOptions agent;
  bool sync = false;
  std::string strategy, behavior = "play", stats_file;  // strategy "": the team file's
  int connect_attempts = 20;
  int trace_every = 0;
  std::string draw;
  std::string bus;  // the team's bus endpoint ("": no bus, the team plays on `say` alone)
  bool start_lying = false;
};

// The exit code when the program ends here (--help, bad arguments), nullopt to go on.
std::optional<int> ParseOptions(int argc, char** argv, Options& o) {
  CLI::App app{"nomo-agent: one NomoFC player for rcssserver3d 0.7.x or nomo-sim"};
  o.agent.config_dir = NOMO_DEFAULT_CONFIG_DIR;
  app.add_option("--host", o.host, "server address");
  app.add_option("--port", o.port, "server agent port")->check(CLI::Range(1, 65535));
  app.add_option("--team", o.agent.team_name, "team name");
  app.add_option("--unum", o.agent.unum, "uniform number 1-11")->check(CLI::Range(1, 11));
  app.add_option("--type", o.agent.robot_type, "robot type 0-4 (default: config team.toml for the uniform number)")
      ->check(CLI::Range(0, 4));
  app.add_option("--config", o.agent.config_dir, "config folder (team.toml, robots/, walk/, motions/)")->check(CLI::ExistingDirectory);
  app.add_flag("--sync", o.sync, "the server runs in sync mode: end every reply with (syn)");
  app.add_option("--strategy", o.strategy, "play (the team strategy) | simple (a fixed formation, the fastest to the ball) | chase (the baseline: everyone at the ball); default: CONFIG/team.toml's strategy_kind");
  app.add_option("--behavior", o.behavior, "play | stand | walk-forward | kick (single-skill challenges)");
  app.add_option("--connect-attempts", o.connect_attempts, "connection tries before giving up")->check(CLI::Range(1, 1000));
  app.add_option("--trace-every", o.trace_every, "print the belief and the decision every N cycles (0: never)")->check(CLI::NonNegativeNumber);
  app.add_option("--stats-file", o.stats_file, "write the think-time statistics (JSON) here at exit");
  app.add_flag("--deterministic", o.agent.deterministic, "plan paths by iterations only (no time budget): a sync-mode run repeats exactly under any load");
  app.add_flag("--start-lying", o.start_lying, "scenarios: at the first cycle of play the robot lets itself fall (hips bent hard), then plays on (gets up)");
  app.add_option("--draw", o.draw, "send the belief, target and planned path as RoboViz drawings (UDP) to HOST:PORT, e.g. 127.0.0.1:32769 (nomo-view live or RoboViz)");
  app.add_option("--bus", o.bus, "the team's bus (tcp://127.0.0.1:PORT, ipc://PATH, or \"config\": the team's in CONFIG/bus.toml): publish beliefs, follow the coach's plan");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

// The player by --strategy, --behavior and the config; nullptr (the reason on stderr) when one is bad.
std::unique_ptr<nomo::agent::Agent> CreateAgent(const Options& o, const std::string& who) {
  std::string name = o.strategy;
  if (name.empty()) {
    auto team = nomo::strategy::LoadTeamConfig(o.agent.config_dir + "/team.toml");
    if (!team) {
      std::fprintf(stderr, "nomo-agent %s: %s\n", who.c_str(), team.error().message.c_str());
      return nullptr;
    }
    name = team->strategy;
  }
  auto s = nomo::agent::ParseStrategy(name);
  auto b = nomo::agent::ParseBehavior(o.behavior);
  if (!s || !b) {
    std::fprintf(stderr, "nomo-agent: %s\n", (!s ? s.error() : b.error()).message.c_str());
    return nullptr;
  }
  nomo::agent::AgentOptions options = o.agent;
  options.strategy = *s;
  options.behavior = *b;
  auto agent = nomo::agent::Agent::Create(options);
  if (!agent) {
    std::fprintf(stderr, "nomo-agent %s: %s\n", who.c_str(), agent.error().message.c_str());
    return nullptr;
  }
  return std::move(agent).value();
}

// Connects to the server and creates the robot; nullptr (the reason on stderr) when either fails.
std::unique_ptr<nomo::wire::AgentLink> Connect(const Options& o, const nomo::RobotModel& model,
                                               const std::string& who) {
  nomo::wire::ConnectOptions co;
  co.host = o.host;
  co.port = o.port;
  co.attempts = o.connect_attempts;
  auto connection = nomo::wire::TcpConnection::Connect(co);
  if (!connection) {
    std::fprintf(stderr, "nomo-agent %s: %s\n", who.c_str(), connection.error().message.c_str());
    return nullptr;
  }
  const nomo::wire::ServerMode mode = o.sync ? nomo::wire::ServerMode::kSync : nomo::wire::ServerMode::kRealTime;
  auto link = std::make_unique<nomo::wire::AgentLink>(std::move(connection).value(), model, mode);
  if (auto st = link->CreateRobot(o.agent.unum, o.agent.team_name, std::chrono::seconds(30)); !st) {
    std::fprintf(stderr, "nomo-agent %s: %s\n", who.c_str(), st.error().message.c_str());
    return nullptr;
  }
  return link;
}

// --trace-every: the belief and the decision of this cycle.
void TraceCycle(const nomo::agent::Agent& agent, const nomo::Perception& p) {
  const nomo::WorldState& w = agent.world();
  const nomo::LocomotionRequest& r = agent.request();
  std::fprintf(stderr, "t=%.2f %s self (%.2f %.2f %.0f deg)%s%s ball %s(%.2f %.2f) age %.1f intent %d -> motion %d v (%.2f %.2f %.2f)\n",
               p.game.game_time_s, std::string(nomo::ToWireString(w.game.play_mode)).c_str(), w.self.pose_in_team.x(),
               w.self.pose_in_team.y(), w.self.pose_in_team.heading() * 57.29578, w.self.lost ? " LOST" : "",
               w.self.fallen ? " FALLEN" : "", w.ball.known ? "" : "unknown ", w.ball.position_in_team_m.x(),
               w.ball.position_in_team_m.y(), w.ball.age_s, static_cast<int>(agent.intent().kind),
               static_cast<int>(r.motion), r.forward_m_s, r.side_m_s, r.turn_rad_s);
  const nomo::strategy::PlannedPath& path = agent.skills().path();
  if (!path.waypoints.empty()) {
    std::fprintf(stderr, "  path %s round %d, %zu points to (%.2f %.2f), %.2f m\n", nomo::strategy::PlanStatusName(path.status),
                 agent.skills().path_obstacles(), path.waypoints.size(), path.waypoints.back().x(), path.waypoints.back().y(), path.length_m);
  }
}

// The agent on its team's bus: its belief out every cycle, the coach's latest plan in (latest value
// only). Off without --bus.
struct BusLink {
  std::unique_ptr<nomo::bus::Publisher> publisher;
  std::unique_ptr<nomo::bus::Subscriber> plans;
  std::string topic;
  nomo::bus::AgentBelief belief;  // kept: each cycle's belief reuses its storage
};

std::optional<BusLink> ConnectBus(Options o, const std::string& who) {
  BusLink link;
  if (o.bus == "config") {
    auto e = nomo::bus::TeamEndpoint(o.agent.config_dir + "/bus.toml", o.agent.team_name);
    if (!e) {
      std::fprintf(stderr, "nomo-agent %s: %s\n", who.c_str(), e.error().message.c_str());
      return std::nullopt;
    }
    o.bus = *e;
  }
  auto pub = nomo::bus::Publisher::Connect(o.bus, o.agent.team_name + "/" + std::to_string(o.agent.unum));
  if (!pub) {
    std::fprintf(stderr, "nomo-agent %s: %s\n", who.c_str(), pub.error().message.c_str());
    return std::nullopt;
  }
  nomo::bus::SubscriberOptions so;
  so.prefixes = {nomo::bus::PlanTopic(o.agent.team_name)};
  so.conflate = true;
  auto sub = nomo::bus::Subscriber::Connect(o.bus, so);
  if (!sub) {
    std::fprintf(stderr, "nomo-agent %s: %s\n", who.c_str(), sub.error().message.c_str());
    return std::nullopt;
  }
  link.publisher = std::move(pub).value();
  link.plans = std::move(sub).value();
  link.topic = nomo::bus::BeliefTopic(o.agent.team_name, o.agent.unum);
  return link;
}

// --start-lying: from the first cycle out of BeforeKickOff the hips are driven to a hard bend and the
// knees straight, which topples the robot; once the agent has seen itself fallen for kLyingCycles in a
// row (a trainer's move shakes the IMU for a cycle or two) it plays as ever, its get-up first. A
// scenario's way to start a robot on the ground on any server.
class LetFall {
 public:
  explicit LetFall(bool on) : active_(on) {}
  // The cycle's actions: the agent's own, or, while it lets itself fall, a copy with the legs' commands.
  const nomo::Actions& Apply(const nomo::Perception& p, const nomo::agent::Agent& agent, const nomo::Actions& stepped) {
    if (!active_ || p.game.play_mode == nomo::PlayMode::kBeforeKickOff) return stepped;
    fallen_cycles_ = agent.world().self.fallen ? fallen_cycles_ + 1 : 0;
    if (fallen_cycles_ >= kLyingCycles) {
      active_ = false;
      return stepped;
    }
    actions_ = stepped;
    nomo::Actions& actions = actions_;
    using nomo::JointId;
    const auto drive = [&](JointId j, double target_rad) {
      if (!p.joint_angle_rad.Has(j)) return;
      actions.joint_velocity_rad_s.Set(j, std::clamp(kGain * (target_rad - p.joint_angle_rad[j]), -kMaxRadS, kMaxRadS));
    };
    drive(JointId::kLHipPitch, kHipRad);
    drive(JointId::kRHipPitch, kHipRad);
    drive(JointId::kLKneePitch, 0.0);
    drive(JointId::kRKneePitch, 0.0);
    return actions_;
  }

 private:
  static constexpr double kHipRad = 1.5;   // the hip bend that topples the robot
  static constexpr double kGain = 8.0;     // 1/s
  static constexpr double kMaxRadS = 6.0;
  static constexpr int kLyingCycles = 25;
  bool active_;
  int fallen_cycles_ = 0;
  nomo::Actions actions_;
};

// How a run ended, and the agent's think time of every cycle.
struct RunResult {
  std::vector<double> think_ms;
  int exit_code = 0;
  std::string reason = "stopped by signal";
};

// The per-cycle pipeline until SIGINT/SIGTERM, the server closes the connection, or a receive or send fails.
RunResult Play(nomo::agent::Agent& agent, nomo::wire::AgentLink& link, int trace_every, const std::string& who, BusLink* bus,
               const std::string& team, LetFall& let_fall, nomo::agent_tool::DrawSender* draw) {
  RunResult run;
  run.think_ms.reserve(40000);
  std::string drawing;  // --draw: this cycle's datagram
  bool was_lost = false;
  while (!g_stop) {
    const nomo::wire::AgentLink::Received got = link.Receive(std::chrono::seconds(30));
    using Event = nomo::wire::AgentLink::Event;
    if (got.event == Event::kBadMessage) {
      // A malformed message: say so, keep the robot's last commands, and answer so a sync server steps.
      std::fprintf(stderr, "nomo-agent %s: skipping a bad message: %s\n", who.c_str(), got.error.c_str());
      if (auto st = link.SendActions(nomo::Actions{}); !st) break;
      continue;
    }
    if (got.event != Event::kPerception) {
      const bool closed = got.event == Event::kClosed;
      run.reason = (closed ? "server closed the connection: " : got.event == Event::kTimeout ? "no perception: " : "receive failed: ") + got.error;
      run.exit_code = closed ? 0 : 1;
      break;
    }
    const nomo::Perception* p = got.perception;
    const auto t0 = std::chrono::steady_clock::now();
    if (bus) {
      while (std::optional<nomo::bus::Received> r = bus->plans->Receive(0, p->server_time_s)) {
        agent.SetCoachPlan(nomo::bus::PlanFromMessage(static_cast<const nomo::bus::TeamPlan&>(*r->message)));
      }
    }
    const nomo::Actions& actions = let_fall.Apply(*p, agent, agent.Step(*p));
    if (bus) {
      nomo::bus::FillBelief(agent.world(), agent.intent(), team, agent.robot_type(), agent.role(), agent.follows_plan(), bus->belief);
      bus->publisher->Publish(bus->topic, bus->belief, p->server_time_s);
    }
    run.think_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const bool lost = agent.world().self.lost;
    if (lost != was_lost && agent.cycles() > 50) {
      std::fprintf(stderr, "nomo-agent %s: t=%.2f %s\n", who.c_str(), p->game.game_time_s, lost ? "lost: relocalising" : "localised again");
    }
    was_lost = lost;
    if (trace_every > 0 && agent.cycles() % trace_every == 0) TraceCycle(agent, *p);
    if (draw) {
      nomo::agent_tool::DebugDrawing(agent, team, drawing);
      draw->Send(drawing);
    }
    if (auto st = link.SendActions(actions); !st) {
      run.reason = "send failed: " + st.error().message;
      run.exit_code = 1;
      break;
    }
  }
  return run;
}

// Cycle runs as a JSON array of [first, last].
std::string Runs(const nomo::agent::Agent::CycleRuns& runs) {
  std::string s = "[";
  for (const auto& [a, b] : runs) s += (s.size() > 1 ? ", [" : "[") + std::to_string(a) + ", " + std::to_string(b) + "]";
  return s + "]";
}

// The run's summary on stderr and, with --stats-file, as JSON.
void Report(const nomo::agent::Agent& agent, const Options& o, const std::string& who, RunResult& run) {
  const double p50 = Percentile(run.think_ms, 0.5), p99 = Percentile(run.think_ms, 0.99);
  const double max = run.think_ms.empty() ? 0.0 : *std::max_element(run.think_ms.begin(), run.think_ms.end());
  std::fprintf(stderr, "nomo-agent %s (type %d): %s; %lld cycles, think p50 %.3f ms p99 %.3f ms max %.2f ms, %lld kicks, %lld sprints, %lld beams\n",
               who.c_str(), agent.robot_type(), run.reason.c_str(), static_cast<long long>(agent.cycles()), p50, p99,
               max, static_cast<long long>(agent.motion().kicks_started()),
               static_cast<long long>(agent.motion().sprints_started()), static_cast<long long>(agent.beams()));
  if (o.stats_file.empty()) return;
  if (std::FILE* f = std::fopen(o.stats_file.c_str(), "w")) {
    std::fprintf(f, "{\"team\": \"%s\", \"unum\": %d, \"type\": %d, \"cycles\": %lld, \"think_ms\": {\"p50\": %.4f, \"p99\": %.4f, \"max\": %.4f}, "
                    "\"kicks\": %d, \"sprints\": %d, \"team_messages\": {\"heard\": %d, \"bad\": %d}, \"exit\": \"%s\", "
                    "\"play_on_cycles\": %s, \"ball_role_cycles\": %s}\n",
                 o.agent.team_name.c_str(), o.agent.unum, agent.robot_type(), static_cast<long long>(agent.cycles()), p50,
                 p99, max, agent.motion().kicks_started(), agent.motion().sprints_started(), agent.world_model().team_messages_heard(),
                 agent.world_model().bad_team_messages(), run.exit_code == 0 ? "ok" : "error", Runs(agent.play_on_cycles()).c_str(),
                 Runs(agent.ball_role_cycles()).c_str());
    std::fclose(f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (const std::optional<int> exit_code = ParseOptions(argc, argv, options)) return *exit_code;
  const std::string who = options.agent.team_name + " #" + std::to_string(options.agent.unum);
  const std::unique_ptr<nomo::agent::Agent> agent = CreateAgent(options, who);
  if (!agent) return 2;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGPIPE, SIG_IGN);
  const std::unique_ptr<nomo::wire::AgentLink> link = Connect(options, agent->model(), who);
  if (!link) return 1;
  std::optional<BusLink> bus;
  if (!options.bus.empty()) {
    bus = ConnectBus(options, who);
    if (!bus) return 2;
  }
  std::unique_ptr<nomo::agent_tool::DrawSender> draw;
  if (!options.draw.empty()) {
    auto d = nomo::agent_tool::DrawSender::Open(options.draw);
    if (!d) {
      std::fprintf(stderr, "nomo-agent %s: %s\n", who.c_str(), d.error().message.c_str());
      return 2;
    }
    draw = std::move(d).value();
  }
  LetFall let_fall(options.start_lying);
  RunResult run = Play(*agent, *link, options.trace_every, who, bus ? &*bus : nullptr, options.agent.team_name, let_fall, draw.get());
  if (bus) {
    std::fprintf(stderr, "nomo-agent %s: bus: %s; plans: %s\n", who.c_str(), nomo::bus::CountersText(bus->publisher->counters()).c_str(),
                 nomo::bus::CountersText(bus->plans->counters()).c_str());
  }
  Report(*agent, options, who, run);
  return run.exit_code;
}
