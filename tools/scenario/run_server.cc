// A scenario on nomo-sim or a running rcssserver3d: the agents are started one after another and
// waited for on the field, then one trainer message sets the play mode, places every robot and the
// ball; from there the monitor stream is judged until every predicate is decided or the time is up.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "match/monitor_link.h"
#include "match/process_supervisor.h"
#include "nomo/bus/bus.h"
#include "nomo/core/angles.h"
#include "scenario/frames.h"
#include "scenario/run.h"

namespace nomo::scenario {
namespace {

using Clock = std::chrono::steady_clock;

// The robots have beamed and stand this many monitor messages (2 cycles each) after the last one
// came onto the field.
constexpr int kSettleMessages = 25;
// The last monitor message of a run is awaited this long (wall) before the server counts as gone.
constexpr int kMonitorTimeoutMs = 5000;
constexpr int kServerAttempts = 4;
// The set-up has landed when the game clock, set back to 0 with it, shows less than this.
constexpr double kSetUpClockS = 1.0;

std::string ChildName(Side side, int unum) { return SideWord(side) + " " + std::to_string(unum); }
std::string CoachName(Side side) { return SideWord(side) + " coach"; }

bool Interrupted(const RunOptions& o) { return o.interrupted && o.interrupted->load(); }

// The bus endpoint of a coached team in this run: in /tmp, named by the process and the run.
std::string BusEndpoint(Side side) {
  static std::atomic<int> counter{0};
  return "ipc:///tmp/nomo-scenario-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + "-" + SideWord(side);
}

}  // namespace

RunResult RunOnServer(const Scenario& sc, const RunOptions& o, const match::RecorderSettings& recorder_settings) {
  const auto wall0 = Clock::now();
  RunResult out;
  out.scenario = sc.name;
  out.seed = o.seed;
  out.out_dir = o.out_dir;
  std::filesystem::create_directories(o.out_dir + "/logs");
  const auto fail = [&](std::string why) {
    out.error = std::move(why);
    out.passed = false;
    out.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
    WriteResult(out);
    return out;
  };

  match::ProcessSupervisor processes(std::chrono::seconds(2));
  std::string host = o.server_host;
  int agent_port = o.agent_port, monitor_port = o.monitor_port;
  const bool embedded = o.agent_port <= 0;
  // nomo-sim on free ports; another run may take a port between the choice and the bind, so a
  // server that could not listen is started again on others.
  Result<std::unique_ptr<match::MonitorLink>> link = Error{"no server"};
  for (int attempt = 0; attempt < (embedded ? kServerAttempts : 1); ++attempt) {
    if (embedded) {
      host = "127.0.0.1";
      agent_port = match::FreePort();
      monitor_port = match::FreePort();
      if (agent_port == 0 || monitor_port == 0 || agent_port == monitor_port) continue;
      std::vector<std::string> cmd = {o.bin_dir + "/nomo-sim", "--agent-port", std::to_string(agent_port), "--monitor-port",
                                      std::to_string(monitor_port), "--seed", std::to_string(o.seed), "--config-dir", o.config_dir, "--sync"};
      if (sc.half_time_s) {
        std::ostringstream h;
        h << *sc.half_time_s;
        cmd.insert(cmd.end(), {"--half-time", h.str()});
      }
      match::Child sim;
      sim.name = "sim";
      sim.server = true;
      processes.Spawn(cmd, o.out_dir + "/logs/sim.log", sim);
    }
    link = match::MonitorLink::Connect(host, monitor_port, o.out_dir + "/monitor.log", embedded ? 10 : 40);
    if (link) break;
    processes.StopAll();
  }
  if (!link) return fail(link.error().message);
  match::MonitorLink& monitor = **link;

  // Coaches on their team's bus.
  std::array<std::string, 2> bus;
  std::vector<std::unique_ptr<bus::Proxy>> proxies;
  for (int s = 0; s < 2; ++s) {
    if (!sc.coach[static_cast<std::size_t>(s)]) continue;
    const Side side = s == 0 ? Side::kLeft : Side::kRight;
    bus[static_cast<std::size_t>(s)] = BusEndpoint(side);
    auto proxy = bus::Proxy::Start(bus[static_cast<std::size_t>(s)]);
    if (!proxy) return fail(proxy.error().message);
    proxies.push_back(std::move(proxy).value());
    match::Child coach;
    coach.name = CoachName(side);
    coach.side = SideWord(side);
    processes.Spawn({o.bin_dir + "/nomo-coach", "--team", sc.team_names[static_cast<std::size_t>(s)], "--bus", bus[static_cast<std::size_t>(s)],
                     "--config", o.config_dir},
                    o.out_dir + "/logs/" + SideWord(side) + "_coach.log", coach);
  }

  // The players, one after the other.
  for (const PlayerSetup& p : sc.players) {
    const std::size_t s = p.side == Side::kLeft ? 0 : 1;
    const std::string file = o.out_dir + "/logs/" + SideWord(p.side) + "_" + std::to_string(p.unum);
    std::vector<std::string> cmd = {o.bin_dir + "/nomo-agent", "--host", host, "--port", std::to_string(agent_port), "--team",
                                    sc.team_names[s], "--unum", std::to_string(p.unum), "--config", o.config_dir, "--stats-file",
                                    file + ".json", "--strategy", p.strategy.empty() ? sc.team_strategy[s] : p.strategy, "--behavior", p.behavior};
    // On nomo-sim a seed repeats exactly: sync mode, and paths planned by iterations, not time.
    if (embedded) cmd.insert(cmd.end(), {"--sync", "--deterministic"});
    if (p.robot_type) cmd.insert(cmd.end(), {"--type", std::to_string(*p.robot_type)});
    if (p.lying) cmd.push_back("--start-lying");
    if (!bus[s].empty()) cmd.insert(cmd.end(), {"--bus", bus[s]});
    cmd.insert(cmd.end(), o.agent_args.begin(), o.agent_args.end());
    match::Child agent;
    agent.name = ChildName(p.side, p.unum);
    agent.side = SideWord(p.side);
    agent.unum = p.unum;
    processes.Spawn(cmd, file + ".log", agent);
    const auto deadline = Clock::now() + std::chrono::duration<double>(o.connect_timeout_s);
    while (!monitor.OnField(p.side, p.unum) && Clock::now() < deadline && !Interrupted(o)) {
      if (!monitor.Poll(100)) return fail("the server closed the monitor connection while the players came on");
      processes.Reap(0.0);
    }
    if (!monitor.OnField(p.side, p.unum)) {
      return fail(ChildName(p.side, p.unum) + " did not appear on the field within " + std::to_string(static_cast<int>(o.connect_timeout_s)) +
                  " s (its log: " + file + ".log)");
    }
  }
  for (int k = 0; k < kSettleMessages && !Interrupted(o); ++k) {
    if (!monitor.Poll(kMonitorTimeoutMs)) return fail("the server closed the monitor connection before the set-up");
  }

  // The set-up, in one trainer message:
  // - the game clock back to 0 (a running server's clock has gone on from its earlier runs, and its
  //   half would end in the middle of one);
  // - the ball put and dropped: rcssserver3d holds a set piece's ball at the spot its referee last
  //   moved the ball to, not where a trainer put it, and a drop ball is such a move (it also clears
  //   the robots within 2 m of the ball and starts play, so no beam is taken after it);
  // - the robots, each at its standing torso height (the heading in the trainer's convention: 0 faces
  //   +y), and the ball again with its velocity (the drop stopped it);
  // - the play mode last, with everything in place (a kick-off's taker may touch the ball at once).
  std::string setup = wire::trainer::SetTime(0.0) + wire::trainer::BallPos(sc.ball_m) + wire::trainer::DropBall();
  const wire::GroundTruth truth0 = monitor.scene().Truth();
  for (const PlayerSetup& p : sc.players) {
    double z = 0.35;
    if (const wire::RobotTruth* r = truth0.Find(p.side, p.unum)) {
      if (auto it = r->parts.find("torso"); it != r->parts.end()) z = it->second.translation().z();
    }
    setup += wire::trainer::AgentMove(p.side, p.unum, Eigen::Vector3d(p.pose.x(), p.pose.y(), z), NormalizeAngle(p.pose.z() - kPi / 2.0));
  }
  setup += wire::trainer::BallPosVel(sc.ball_m, sc.ball_vel_m_s) + wire::trainer::SetPlayMode(sc.play_mode);
  if (!monitor.Send(setup)) return fail("the trainer command could not be sent");

  // Until the set-up shows: the clock back near 0 and the play mode set (or already moved on from it:
  // a kick-off's first touch ends it within a cycle). The first message may predate the command.
  double t0 = -1.0;
  if (!monitor.Poll(kMonitorTimeoutMs)) return fail("the server closed the monitor connection at the set-up");
  for (int k = 0; k < 50 && t0 < 0.0; ++k) {
    if (!monitor.Poll(kMonitorTimeoutMs)) return fail("the server closed the monitor connection at the set-up");
    const wire::MonitorHeader& h = monitor.scene().header();
    if (h.game_time_s < kSetUpClockS && (h.play_mode == sc.play_mode || h.play_mode != PlayMode::kBeforeKickOff)) t0 = h.game_time_s;
  }
  if (t0 < 0.0) return fail("the server did not take the play mode " + std::string(ToWireString(sc.play_mode)));

  match::MatchRecorder recorder(recorder_settings);
  FrameBuilder frames(recorder_settings.fallen_torso_m);
  EngineAbilities abilities;
  Judge judge(sc, abilities, recorder_settings.contact_distance_m);
  std::vector<bool> done(sc.events.size(), false);
  std::map<std::string, double> killed_at;
  double t = 0.0;
  bool server_gone = false;
  Frame last;
  while (!Interrupted(o)) {
    recorder.Observe(monitor.scene());
    t = monitor.scene().header().game_time_s - t0;
    last = frames.FromMonitor(monitor.scene(), recorder, t);
    judge.Observe(last);
    processes.Reap(t);
    for (std::size_t e = 0; e < sc.events.size(); ++e) {
      if (done[e] || t + 1e-9 < sc.events[e].at_s) continue;
      done[e] = true;
      const TimedEvent& ev = sc.events[e];
      const std::string name = ev.kind == TimedEvent::Kind::kKillCoach ? CoachName(ev.side) : ChildName(ev.side, ev.unum);
      if (processes.Signal(name, SIGKILL)) killed_at[name] = t;
    }
    if (judge.AllDecided() || t >= sc.duration_s) break;
    if (!monitor.Poll(kMonitorTimeoutMs)) {
      server_gone = true;
      break;
    }
  }
  processes.Reap(t);
  std::vector<ExitRecord> exits;
  nlohmann::json agents = nlohmann::json::array();
  for (const match::Child& c : processes.children()) {
    if (c.server) continue;
    nlohmann::json a = {{"name", c.name}, {"running", c.running}};
    if (!c.running) {
      ExitRecord x;
      x.side = c.side == "left" ? Side::kLeft : Side::kRight;
      x.unum = c.unum;
      x.at_s = c.exited_at_game_s;
      x.problem = c.signal ? "crashed" : "disconnected";
      exits.push_back(x);
      a.update({{"exited_at_s", c.exited_at_game_s}, {"exit_code", c.exit_code}, {"signal", c.signal}, {"problem", x.problem}});
    }
    if (auto k = killed_at.find(c.name); k != killed_at.end()) a["killed_by_scenario_at_s"] = k->second;
    agents.push_back(a);
  }
  judge.Finish(t, exits);
  processes.StopAll();
  out.results = judge.results();
  out.lines = judge.Lines();
  out.passed = judge.Passed() && !Interrupted(o);
  out.scenario_s = t;
  out.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  const wire::MonitorHeader& h = monitor.scene().header();
  out.record = recorder.Events({h.team_left.empty() ? sc.team_names[0] : h.team_left, h.team_right.empty() ? sc.team_names[1] : h.team_right});
  out.record["agents"] = agents;
  out.record["end"] = FrameJson(last);
  out.record["server_gone"] = server_gone;
  out.record["monitor_messages"] = monitor.messages();
  out.record["bad_monitor_messages"] = monitor.bad_messages();
  if (server_gone) out.error = "the server closed the monitor connection at " + std::to_string(t) + " s";
  WriteResult(out);
  return out;
}

void WriteResult(RunResult& r) {
  nlohmann::json j = r.record.is_null() ? nlohmann::json::object() : r.record;
  j["scenario"] = r.scenario;
  j["seed"] = r.seed;
  j["passed"] = r.passed;
  if (!r.error.empty()) j["error"] = r.error;
  j["scenario_s"] = r.scenario_s;
  j["wall_s"] = r.wall_s;
  nlohmann::json preds = nlohmann::json::array();
  for (std::size_t i = 0; i < r.results.size(); ++i) {
    preds.push_back({{"predicate", i < r.lines.size() ? r.lines[i] : ""}, {"verdict", VerdictWord(r.results[i].verdict)}, {"detail", r.results[i].detail}});
  }
  j["predicates"] = preds;
  r.record = j;
  std::ofstream(r.out_dir + "/result.json") << j.dump(2) << '\n';
}

}  // namespace nomo::scenario
