// nomo-match: plays a match. Starts nomo-sim (or uses a given server), starts both teams' agents one
// after another, drives the kick-offs through the trainer port, follows the game on the monitor port
// (progress line, goals, fouls, play modes), writes the monitor log and a JSON match record, and
// always cleans up its processes, also on Ctrl-C. Exit code: 0 for a complete game without agent
// crashes or disconnects, 1 otherwise, 2 for bad arguments, 130 when interrupted.
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "nomo/bus/bus.h"
#include "nomo/bus/recording.h"
#include <nlohmann/json.hpp>

#include "nomo/core/play_mode.h"
#include "match/match_recorder.h"
#include "match/match_report.h"
#include "match/monitor_link.h"
#include "match/process_supervisor.h"
#include "nomo/simserver_client/monitor_scene.h"
#include "nomo/simserver_client/tcp_connection.h"

namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> g_interrupted{false};
void OnSignal(int) { g_interrupted = true; }

std::string Name(nomo::PlayMode m) { return std::string(nomo::ToWireString(m)); }

// The kick-off is given this many monitor messages (2 cycles each) into BeforeKickOff: the players
// have beamed and stand.
constexpr int kKickOffAfterMessages = 50;

// --from-log: the match record again, offline, from a monitor log (one message a line).
// OUT/report.html from the record, when asked for.
void WriteReport(const nlohmann::json& record, const std::string& out) {
  const std::string file = out + "/report.html";
  std::string html;
  try {
    html = nomo::match::MatchReportHtml(record);
  } catch (const std::exception& e) {
    std::printf("nomo-match: no report: %s\n", e.what());
    return;
  }
  std::ofstream f(file);
  f << html;
  std::printf("nomo-match: report %s%s\n", file.c_str(), f ? "" : " (could not be written)");
}

int RecordFromLog(const std::string& log, const std::string& out, const nomo::match::RecorderSettings& settings, bool report) {
  std::ifstream in(log);
  if (!in) {
    std::fprintf(stderr, "nomo-match: %s: cannot open the monitor log\n", log.c_str());
    return 1;
  }
  nomo::wire::MonitorScene scene;
  nomo::match::MatchRecorder recorder(settings);
  std::string line;
  std::int64_t n = 0, bad = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    if (auto st = scene.Apply(line); !st) {
      if (++bad <= 5) std::fprintf(stderr, "nomo-match: %s:%lld: %s\n", log.c_str(), static_cast<long long>(n), st.error().message.c_str());
      continue;
    }
    recorder.Observe(scene);
  }
  const nomo::wire::MonitorHeader& h = scene.header();
  const std::array<std::string, 2> names{h.team_left.empty() ? "Left" : h.team_left, h.team_right.empty() ? "Right" : h.team_right};
  nlohmann::json record = recorder.Events(names);
  record["monitor_log"] = log;
  record["monitor_messages"] = n;
  record["bad_messages"] = bad;
  std::filesystem::create_directories(out);
  std::ofstream(out + "/match.json") << record.dump(2) << '\n';
  if (report) WriteReport(record, out);
  std::printf("nomo-match: %s: %lld messages (%lld bad), %s %d:%d %s at %.1f s; fouls (incidents) %s; record %s/match.json\n", log.c_str(),
              static_cast<long long>(n), static_cast<long long>(bad), names[0].c_str(), recorder.score_left(), recorder.score_right(),
              names[1].c_str(), recorder.game_time_s(), recorder.FoulSummary(names).c_str(), out.c_str());
  return bad == 0 ? 0 : 1;
}

struct TeamSpec {
  std::string kind = "nomo";  // nomo | simple | chase | cmd
  std::string name;
  std::string command;        // kind == cmd: run as `sh -c "CMD HOST PORT NAME"`
  std::string bus;            // the team's bus endpoint ("": none)
  bool coach = false;         // a nomo-coach on it
};

struct MatchOptions {
  int players = 11;
  double duration_s = 600.0;
  std::string out = "match-out";
  std::string bin_dir;
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR;
  std::string server_hostport, server_cmd;
  int external_monitor_port = 3200;
  std::string left = "nomo", right = "chase", left_cmd, right_cmd;
  std::string left_name, right_name;
  std::uint64_t seed = 1;
  int physics_threads = 1;
  bool real_time = false;
  double connect_timeout_s = 20.0;
  std::vector<std::string> agent_args;
  std::string from_log;
  bool coach = false;      // a coach for every NomoFC team ...
  std::string coach_only;  // ... or for this side's only
  bool record_bus = false;
  bool report = false;
};

// The exit code when the program ends here (--help, bad arguments), nullopt to go on.
std::optional<int> ParseOptions(int argc, char** argv, MatchOptions& o) {
  CLI::App app{"nomo-match: a match between two teams on nomo-sim (or a given rcssserver3d)"};
  app.add_option("--players", o.players, "players per team")->check(CLI::Range(1, 11));
  app.add_option("--duration", o.duration_s, "game seconds, both halves together (default 600 = 2 x 300)")
      ->check(CLI::Range(2.0, 7200.0));
  app.add_option("--out", o.out, "folder for the match record, the monitor log and every process's log");
  app.add_option("--left", o.left, "left team: nomo | simple (the fixed-formation strategy) | chase")->check(CLI::IsMember({"nomo", "simple", "chase"}));
  app.add_option("--right", o.right, "right team: nomo | simple | chase")->check(CLI::IsMember({"nomo", "simple", "chase"}));
  app.add_option("--left-cmd", o.left_cmd, "left team start command, run as CMD HOST PORT TEAM (like start.sh)");
  app.add_option("--right-cmd", o.right_cmd, "right team start command");
  app.add_option("--left-name", o.left_name, "left team name");
  app.add_option("--right-name", o.right_name, "right team name");
  app.add_option("--server", o.server_hostport, "use a running server at HOST:PORT (its agent port)");
  app.add_option("--monitor-port", o.external_monitor_port, "monitor/trainer port of --server or --server-cmd (default 3200)")
      ->check(CLI::Range(1, 65535));
  app.add_option("--server-cmd", o.server_cmd, "start this server command instead of nomo-sim (agent port 3100, monitor 3200)");
  app.add_option("--bin-dir", o.bin_dir, "where nomo-sim and nomo-agent are (default: next to nomo-match)");
  app.add_option("--config", o.config_dir, "config folder for the agents and nomo-sim")->check(CLI::ExistingDirectory);
  app.add_option("--seed", o.seed, "nomo-sim seed");
  app.add_option("--physics-threads", o.physics_threads, "nomo-sim physics threads")->check(CLI::Range(1, 64));
  app.add_flag("--real-time", o.real_time, "run nomo-sim at 50 Hz instead of sync mode (as fast as the agents allow)");
  app.add_flag("--coach", o.coach, "run a nomo-coach for every NomoFC team (its agents follow the plan on their team's bus)");
  app.add_option("--coach-only", o.coach_only, "a coach for this side only")->check(CLI::IsMember({"left", "right"}));
  app.add_flag("--report", o.report, "also write OUT/report.html: score, goals, possession, heat map, pass networks, shots, players (one self-contained page)");
  app.add_flag("--record-bus", o.record_bus, "record every NomoFC team's bus to OUT/bus.mcap (MCAP, Protobuf schemas embedded)");
  app.add_option("--agent-arg", o.agent_args, "an extra argument for every nomo-agent (repeatable)")->allow_extra_args(false);
  app.add_option("--connect-timeout", o.connect_timeout_s, "seconds to wait for each agent to appear")
      ->check(CLI::Range(1.0, 600.0));
  app.add_option("--from-log", o.from_log,
                 "no game: write the match record of a recorded monitor log (nomo-sim's or rcssserver3d's) to --out")
      ->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

// The teams by --left/--right (or their start commands), named by kind unless named, never both alike.
std::array<TeamSpec, 2> MakeTeams(const MatchOptions& o) {
  std::array<TeamSpec, 2> teams;
  teams[0] = {o.left_cmd.empty() ? o.left : "cmd", o.left_name, o.left_cmd, "", false};
  teams[1] = {o.right_cmd.empty() ? o.right : "cmd", o.right_name, o.right_cmd, "", false};
  for (TeamSpec& t : teams) {
    if (t.name.empty()) t.name = t.kind == "chase" ? "NomoChase" : t.kind == "simple" ? "NomoSimple" : t.kind == "cmd" ? "Guest" : "NomoFC";
  }
  if (teams[0].name == teams[1].name) teams[1].name += "2";
  // A bus for a NomoFC team with a coach or a recorder: in /tmp, named by this process (two matches
  // on one machine never share one).
  for (int s = 0; s < 2; ++s) {
    TeamSpec& t = teams[static_cast<std::size_t>(s)];
    if (t.kind != "nomo") continue;
    const char* side = s == 0 ? "left" : "right";
    t.coach = o.coach || o.coach_only == side;
    if (t.coach || o.record_bus) t.bus = "ipc:///tmp/nomo-bus-" + std::to_string(getpid()) + "-" + side;
  }
  return teams;
}

// --record-bus: every message of the teams' buses into one MCAP file, on its own thread.
class BusRecorder {
 public:
  static nomo::Result<std::unique_ptr<BusRecorder>> Start(const std::array<TeamSpec, 2>& teams, const std::string& path) {
    std::unique_ptr<BusRecorder> r(new BusRecorder());
    for (const TeamSpec& t : teams) {
      if (t.bus.empty()) continue;
      nomo::bus::SubscriberOptions so;
      so.check_time = false;
      so.high_water_mark = nomo::bus::kRecorderHighWaterMark;
      auto sub = nomo::bus::Subscriber::Connect(t.bus, so);
      if (!sub) return sub.error();
      r->subscribers_.push_back(std::move(sub).value());
    }
    auto rec = nomo::bus::Recorder::Open(path);
    if (!rec) return rec.error();
    r->recorder_ = std::move(rec).value();
    r->path_ = path;
    r->thread_ = std::thread([p = r.get()] { p->Run(); });
    return r;
  }
  ~BusRecorder() { Stop(); }

  // Stops, closes the file; what was recorded, for the match record.
  nlohmann::json Stop() {
    if (thread_.joinable()) {
      // What is still on its way arrives within moments.
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      stop_ = true;
      thread_.join();
      if (auto st = recorder_->Close(); !st && error_.empty()) error_ = st.error().message;
    }
    nlohmann::json j = {{"file", path_}, {"messages", recorder_ ? recorder_->messages() : 0}};
    std::uint64_t dropped = 0;
    for (const auto& s : subscribers_) dropped += s->counters().dropped();
    j["dropped"] = dropped;
    if (!error_.empty()) j["error"] = error_;
    return j;
  }

 private:
  BusRecorder() = default;
  void Run() {
    while (!stop_) {
      bool any = false;
      for (auto& s : subscribers_) {
        while (std::optional<nomo::bus::Received> m = s->Receive(0)) {
          any = true;
          if (m->kind == nomo::bus::Kind::kBelief) {
            const auto& b = static_cast<const nomo::bus::AgentBelief&>(*m->message);
            server_minus_game_s_ = m->header.sim_time_s() - b.game_time_s();
          }
          // The truth goes out on every team's bus: recorded from the first one only.
          if (m->kind == nomo::bus::Kind::kTruth && &s != &subscribers_.front()) continue;
          if (auto st = recorder_->Record(*m); !st && error_.empty()) error_ = st.error().message;
        }
      }
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  std::vector<std::unique_ptr<nomo::bus::Subscriber>> subscribers_;
  std::unique_ptr<nomo::bus::Recorder> recorder_;
  std::string path_, error_;
  std::atomic<bool> stop_{false};
  std::thread thread_;

 public:
  // The agents' clock (the server's time) less the game time, from their latest belief: the ground
  // truth, read from the monitor's game time, is stamped on the agents' clock with it.
  std::atomic<double> server_minus_game_s_{std::nan("")};  // NaN until a belief has come
};

// --record-bus: the simulator's truth (ball, every robot's torso) from the monitor stream on each
// team's bus, every monitor message, stamped on the agents' clock.
class TruthPublisher {
 public:
  TruthPublisher(const std::array<TeamSpec, 2>& teams, const BusRecorder* clock) : clock_(clock) {
    for (const TeamSpec& t : teams) {
      if (t.bus.empty()) continue;
      if (auto p = nomo::bus::Publisher::Connect(t.bus, "match")) publishers_.push_back(std::move(p).value());
    }
  }
  void Publish(const nomo::wire::MonitorScene& scene) {
    if (publishers_.empty() || !scene.has_scene()) return;
    const double offset = clock_ ? clock_->server_minus_game_s_.load() : std::nan("");
    if (std::isnan(offset)) return;  // no agent has told the clock yet
    const nomo::wire::MonitorHeader& h = scene.header();
    nomo::bus::GroundTruth m;
    m.set_game_time_s(h.game_time_s);
    m.set_play_mode(std::string(nomo::ToWireString(h.play_mode)));
    m.set_team_left(h.team_left);
    m.set_team_right(h.team_right);
    m.set_score_left(static_cast<std::uint32_t>(h.score_left));
    m.set_score_right(static_cast<std::uint32_t>(h.score_right));
    const nomo::wire::GroundTruth truth = scene.Truth();
    if (truth.ball_in_world_m) {
      m.mutable_ball_m()->set_x(truth.ball_in_world_m->x());
      m.mutable_ball_m()->set_y(truth.ball_in_world_m->y());
      m.mutable_ball_m()->set_z(truth.ball_in_world_m->z());
    }
    for (const nomo::wire::RobotTruth& r : truth.robots) {
      const auto torso = r.parts.find("torso");
      if (!r.side || torso == r.parts.end()) continue;
      nomo::bus::RobotTruth* out = m.add_robots();
      out->set_side(std::string(nomo::ToWireString(*r.side)));
      out->set_team(*r.side == nomo::Side::kLeft ? h.team_left : h.team_right);
      out->set_unum(static_cast<std::uint32_t>(r.unum));
      out->set_robot_type(static_cast<std::uint32_t>(r.robot_type));
      const Eigen::Vector3d p = torso->second.translation();
      out->mutable_torso_m()->set_x(p.x());
      out->mutable_torso_m()->set_y(p.y());
      out->mutable_torso_m()->set_z(p.z());
      const Eigen::Matrix3d rot = torso->second.rotation().toRotationMatrix();
      out->set_heading_rad(std::atan2(rot(1, 1), rot(0, 1)));  // the model's forward axis is its y
      out->set_fallen(rot(2, 2) < 0.5);  // the torso's up axis more than 60 degrees from the vertical
    }
    const double t = h.game_time_s + offset;
    for (auto& p : publishers_) p->Publish(nomo::bus::TruthTopic(), m, t);
  }

 private:
  const BusRecorder* clock_;
  std::vector<std::unique_ptr<nomo::bus::Publisher>> publishers_;
};

void InstallSignalHandlers() {
  struct sigaction sa{};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

struct Server {
  std::string host = "127.0.0.1";
  int agent_port = 3100, monitor_port = 3200;
  bool embedded = false;  // our own nomo-sim (sync mode unless --real-time, ends the game itself)
};

// Starts nomo-sim or --server-cmd, or takes --server HOST:PORT; nullopt for a bad --server (reported).
std::optional<Server> StartServer(const MatchOptions& o, nomo::match::ProcessSupervisor& processes) {
  Server server;
  server.embedded = o.server_hostport.empty() && o.server_cmd.empty();
  if (!o.server_hostport.empty()) {
    const auto colon = o.server_hostport.rfind(':');
    try {
      server.host = o.server_hostport.substr(0, colon);
      server.agent_port = std::stoi(o.server_hostport.substr(colon + 1));
      server.monitor_port = o.external_monitor_port;
    } catch (...) {
      std::fprintf(stderr, "nomo-match: --server wants HOST:PORT, got \"%s\"\n", o.server_hostport.c_str());
      return std::nullopt;
    }
  } else if (!o.server_cmd.empty()) {
    server.monitor_port = o.external_monitor_port;
    nomo::match::Child child;
    child.name = "server";
    child.server = true;
    processes.Spawn({"/bin/sh", "-c", o.server_cmd}, o.out + "/logs/server.log", child);
  } else {
    server.agent_port = nomo::match::FreePort();
    server.monitor_port = nomo::match::FreePort();
    std::vector<std::string> cmd = {o.bin_dir + "/nomo-sim", "--agent-port", std::to_string(server.agent_port),
                                    "--monitor-port", std::to_string(server.monitor_port), "--seed",
                                    std::to_string(o.seed), "--config-dir", o.config_dir, "--physics-threads",
                                    std::to_string(o.physics_threads)};
    if (!o.real_time) cmd.push_back("--sync");
    if (o.duration_s != 600.0) {
      std::ostringstream h;
      h << o.duration_s / 2.0;
      cmd.insert(cmd.end(), {"--half-time", h.str()});
    }
    nomo::match::Child sim;
    sim.name = "sim";
    sim.server = true;
    processes.Spawn(cmd, o.out + "/logs/sim.log", sim);
    std::printf("nomo-match: nomo-sim on 127.0.0.1:%d (agents), 127.0.0.1:%d (monitors; to watch: nomo-view live --monitor 127.0.0.1:%d)\n",
                server.agent_port, server.monitor_port, server.monitor_port);
    std::fflush(stdout);
  }
  return server;
}

// The monitor link, with its read errors on stderr as they come.
class MonitorLink {
 public:
  static std::unique_ptr<MonitorLink> Connect(const Server& server, const std::string& log_file) {
    auto link = nomo::match::MonitorLink::Connect(server.host, server.monitor_port, log_file);
    if (!link) {
      std::fprintf(stderr, "nomo-match: %s\n", link.error().message.c_str());
      return nullptr;
    }
    return std::unique_ptr<MonitorLink>(new MonitorLink(std::move(link).value()));
  }
  bool Poll(int timeout_ms) {
    const std::int64_t bad = link_->bad_messages();
    const bool ok = link_->Poll(timeout_ms);
    if (link_->bad_messages() != bad) std::fprintf(stderr, "nomo-match: monitor: %s\n", link_->last_error().c_str());
    return ok;
  }
  void Send(const std::string& command) { (void)link_->Send(command); }
  bool OnField(nomo::Side side, int unum) const { return link_->OnField(side, unum); }
  const nomo::wire::MonitorScene& scene() const { return link_->scene(); }
  std::int64_t messages() const { return link_->messages(); }

 private:
  explicit MonitorLink(std::unique_ptr<nomo::match::MonitorLink> link) : link_(std::move(link)) {}
  std::unique_ptr<nomo::match::MonitorLink> link_;
};

void SpawnAgent(const MatchOptions& o, const TeamSpec& team, const std::string& side_name, int unum,
                const Server& server, nomo::match::ProcessSupervisor& processes) {
  const std::string file = o.out + "/logs/" + side_name + "_" + std::to_string(unum);
  std::vector<std::string> cmd = {o.bin_dir + "/nomo-agent", "--host", server.host, "--port",
                                  std::to_string(server.agent_port), "--team", team.name, "--unum",
                                  std::to_string(unum), "--config", o.config_dir, "--stats-file", file + ".json"};
  if (!o.real_time && server.embedded) cmd.push_back("--sync");
  if (team.kind == "chase" || team.kind == "simple") cmd.insert(cmd.end(), {"--strategy", team.kind});
  if (!team.bus.empty()) cmd.insert(cmd.end(), {"--bus", team.bus});
  cmd.insert(cmd.end(), o.agent_args.begin(), o.agent_args.end());
  nomo::match::Child agent;
  agent.name = side_name + " " + std::to_string(unum);
  agent.side = side_name;
  agent.unum = unum;
  processes.Spawn(cmd, file + ".log", agent);
}

// One team, one player after the other, each waited for on the field; false when one did not appear
// in time (reported).
bool StartTeam(const MatchOptions& o, const TeamSpec& team, nomo::Side side, const Server& server,
               nomo::match::ProcessSupervisor& processes, MonitorLink& monitor) {
  const std::string side_name = side == nomo::Side::kLeft ? "left" : "right";
  if (team.kind == "cmd") {
    nomo::match::Child child;
    child.name = side_name + " team";
    child.side = side_name;
    const std::string command = team.command + " " + server.host + " " + std::to_string(server.agent_port) + " " + team.name;
    processes.Spawn({"/bin/sh", "-c", command}, o.out + "/logs/" + side_name + "_team.log", child);
  }
  if (team.coach) {
    nomo::match::Child coach;
    coach.name = side_name + " coach";
    coach.side = side_name;
    processes.Spawn({o.bin_dir + "/nomo-coach", "--team", team.name, "--bus", team.bus, "--config", o.config_dir},
                    o.out + "/logs/" + side_name + "_coach.log", coach);
  }
  // A smaller team fields the goalie and the forwards first.
  static const int kOrder[] = {1, 10, 11, 7, 9, 8, 4, 2, 3, 5, 6};
  for (int k = 0; k < o.players && !g_interrupted; ++k) {
    const int u = kOrder[k];
    if (team.kind != "cmd") SpawnAgent(o, team, side_name, u, server, processes);
    const auto deadline = Clock::now() + std::chrono::duration<double>(o.connect_timeout_s);
    while (!monitor.OnField(side, u) && Clock::now() < deadline && !g_interrupted) {
      if (!monitor.Poll(100)) break;
      processes.Reap(0.0);
    }
    if (!monitor.OnField(side, u)) {
      std::fprintf(stderr, "nomo-match: %s player %d did not appear on the field within %.0f s\n", side_name.c_str(), u,
                   o.connect_timeout_s);
      return false;
    }
  }
  return true;
}

// The teams, one agent after the other (the real server needs that); true when the start failed.
bool StartTeams(const MatchOptions& o, const std::array<TeamSpec, 2>& teams, const Server& server,
                nomo::match::ProcessSupervisor& processes, MonitorLink& monitor) {
  bool failed_start = false;
  for (int s = 0; s < 2 && !g_interrupted && !failed_start; ++s) {
    failed_start = !StartTeam(o, teams[s], s == 0 ? nomo::Side::kLeft : nomo::Side::kRight, server, processes, monitor);
  }
  std::printf("nomo-match: %s (left) vs %s (right), %d players each, %s; logs in %s\n", teams[0].name.c_str(),
              teams[1].name.c_str(), o.players, server.embedded ? "nomo-sim" : "external server", o.out.c_str());
  std::fflush(stdout);
  return failed_start;
}

// The progress line, every 2 s of wall time and at the game's end, with the cycles per second since the last.
class ProgressLine {
 public:
  explicit ProgressLine(const std::array<TeamSpec, 2>& teams) : names_{teams[0].name, teams[1].name} {}

  void Update(const nomo::wire::MonitorHeader& h, nomo::PlayMode mode, bool game_over) {
    const auto now = Clock::now();
    if (now - last_wall_ <= std::chrono::seconds(2) && !game_over) return;
    const double dw = std::chrono::duration<double>(now - last_wall_).count();
    if (dw > 0 && h.game_time_s > last_game_t_) {
      cycles_per_s_ = (h.game_time_s - last_game_t_) / 0.02 / dw;
      cps_sum_ += cycles_per_s_;
      ++cps_samples_;
    }
    last_game_t_ = h.game_time_s;
    last_wall_ = now;
    std::printf("t=%6.1f s  %s %d:%d %s  %-16s %5.0f cycles/s\n", h.game_time_s, names_[0].c_str(), h.score_left,
                h.score_right, names_[1].c_str(), Name(mode).c_str(), cycles_per_s_);
    std::fflush(stdout);
  }
  double average_cycles_per_s() const { return cps_samples_ ? cps_sum_ / cps_samples_ : 0.0; }

 private:
  std::array<std::string, 2> names_;
  Clock::time_point last_wall_ = Clock::now();
  double last_game_t_ = 0.0;
  double cycles_per_s_ = 0.0, cps_sum_ = 0.0;
  int cps_samples_ = 0;
};

struct GameResult {
  bool game_over = false;
  double cycles_per_s = 0.0;  // the average of the progress lines'
};

// The game: follows the monitor, gives the kick-offs, prints the progress, until game over (or an
// interrupt, or the server goes away).
GameResult PlayGame(const MatchOptions& o, const std::array<TeamSpec, 2>& teams, bool embedded,
                    nomo::match::ProcessSupervisor& processes, MonitorLink& monitor,
                    nomo::match::MatchRecorder& recorder, TruthPublisher* truth) {
  nomo::PlayMode mode = nomo::PlayMode::kUnknown;
  bool kicked_off_half[3] = {false, false, false};
  std::int64_t messages_in_bko = 0;
  bool game_over = false;
  ProgressLine progress(teams);
  while (!g_interrupted && !game_over) {
    if (!monitor.Poll(2000)) {
      std::fprintf(stderr, "nomo-match: the server closed the monitor connection\n");
      break;
    }
    const nomo::wire::MonitorHeader& h = monitor.scene().header();
    processes.Reap(h.game_time_s);
    recorder.Observe(monitor.scene());
    if (truth) truth->Publish(monitor.scene());
    if (h.play_mode != mode) {
      mode = h.play_mode;
      messages_in_bko = 0;
    }
    // Kick-offs: the left team in the first half, the right in the second, once the players stood a moment.
    const int half = h.half;
    if (mode == nomo::PlayMode::kBeforeKickOff && half >= 1 && half <= 2 && !kicked_off_half[half]) {
      if (++messages_in_bko > kKickOffAfterMessages) {
        monitor.Send(nomo::wire::trainer::KickOff(half == 1 ? nomo::Side::kLeft : nomo::Side::kRight));
        kicked_off_half[half] = true;
      }
    }
    if (mode == nomo::PlayMode::kGameOver || (!embedded && h.game_time_s >= o.duration_s)) game_over = true;
    progress.Update(h, mode, game_over);
  }
  return {game_over, progress.average_cycles_per_s()};
}

struct AgentsReport {
  nlohmann::json agents = nlohmann::json::array();
  nlohmann::json server_exit;  // null unless the server left before the game's end
  int problems = 0;
};

// The agents' part of the record; stops every process. Agents still running at the end are fine; any
// that left before is a crash or a disconnect.
AgentsReport CollectAgents(nomo::match::ProcessSupervisor& processes, bool game_over, const std::string& out) {
  AgentsReport report;
  for (const nomo::match::Child& c : processes.children()) {
    if (c.server) {
      if (!c.running && !game_over) {
        ++report.problems;
        report.server_exit = {{"code", c.exit_code}, {"signal", c.signal}};
      }
      continue;
    }
    nlohmann::json a = {{"name", c.name}, {"side", c.side}, {"unum", c.unum}};
    if (!c.running) {
      a["exited_at_game_s"] = c.exited_at_game_s;
      a["exit_code"] = c.exit_code;
      a["signal"] = c.signal;
      const bool ok = c.name.find("team") != std::string::npos && c.exit_code == 0;  // start scripts exit by design
      if (!ok) {
        a["problem"] = c.signal ? "crashed" : "disconnected";
        ++report.problems;
      }
    }
    report.agents.push_back(a);
  }
  processes.StopAll();
  // Agent statistics are written at their exit.
  for (auto& a : report.agents) {
    std::ifstream stats(out + "/logs/" + a["side"].get<std::string>() + "_" + std::to_string(a["unum"].get<int>()) + ".json");
    if (stats) {
      try {
        a["stats"] = nlohmann::json::parse(stats);
      } catch (const std::exception&) {
      }
    }
  }
  return report;
}

// Per team, from the agents' statistics: the PlayOn cycles (any of its agents in PlayOn) and those in
// which two or more of its agents held the ball role at once.
nlohmann::json BallRoleAgreement(const std::vector<nlohmann::json>& agents) {
  nlohmann::json out = nlohmann::json::object();
  for (const char* side : {"left", "right"}) {
    std::map<std::int64_t, int> holders;
    std::set<std::int64_t> play_on;
    for (const auto& a : agents) {
      if (a["side"] != side || !a.contains("stats")) continue;
      const auto& st = a["stats"];
      if (!st.contains("play_on_cycles") || !st.contains("ball_role_cycles")) continue;
      for (const auto& run : st["play_on_cycles"]) {
        for (std::int64_t c = run[0].get<std::int64_t>(); c <= run[1].get<std::int64_t>(); ++c) play_on.insert(c);
      }
      for (const auto& run : st["ball_role_cycles"]) {
        for (std::int64_t c = run[0].get<std::int64_t>(); c <= run[1].get<std::int64_t>(); ++c) ++holders[c];
      }
    }
    int two = 0, none = 0;
    for (const std::int64_t c : play_on) {
      const auto it = holders.find(c);
      const int n = it == holders.end() ? 0 : it->second;
      two += n >= 2;
      none += n == 0;
    }
    const double n = static_cast<double>(play_on.size());
    out[side] = {{"play_on_cycles", play_on.size()}, {"two_or_more", two}, {"nobody", none},
                 {"two_or_more_fraction", n > 0 ? two / n : 0.0}};
  }
  return out;
}

// Writes match.json and prints the final score and the fouls.
void WriteRecord(const MatchOptions& o, const std::array<TeamSpec, 2>& teams, const nomo::match::MatchRecorder& recorder,
                 const GameResult& game, const AgentsReport& report, const MonitorLink& monitor,
                 Clock::time_point wall_start, const nlohmann::json& bus_record) {
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  const double game_time = monitor.scene().header().game_time_s;
  const std::array<std::string, 2> names{teams[0].name, teams[1].name};
  nlohmann::json record;
  if (!report.server_exit.is_null()) record["server_exit"] = report.server_exit;
  record.update(recorder.Events(names));
  record["players_per_team"] = o.players;
  record["agents"] = report.agents;
  record["ball_role"] = BallRoleAgreement(report.agents);
  record["problems"] = report.problems;
  record["complete"] = game.game_over;
  record["interrupted"] = g_interrupted.load();
  record["wall_time_s"] = wall_s;
  record["cycles_per_s"] = game.cycles_per_s;
  record["monitor_log"] = o.out + "/monitor.log";
  record["monitor_messages"] = monitor.messages();
  if (!bus_record.is_null()) record["bus"] = bus_record;
  for (const TeamSpec& t : teams) {
    if (t.coach) record["coached"].push_back(t.name);
  }
  std::ofstream(o.out + "/match.json") << record.dump(2) << '\n';
  if (o.report) WriteReport(record, o.out);
  std::printf("nomo-match: final score %s %d:%d %s (%s, %.0f s game time in %.0f s wall, %.0f cycles/s, %d problem%s); record %s/match.json\n",
              names[0].c_str(), recorder.score_left(), recorder.score_right(), names[1].c_str(),
              game.game_over ? "complete" : "INCOMPLETE", game_time, wall_s, game.cycles_per_s, report.problems,
              report.problems == 1 ? "" : "s", o.out.c_str());
  std::printf("nomo-match: fouls (incidents) %s\n", recorder.FoulSummary(names).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  MatchOptions options;
  if (const std::optional<int> exit_code = ParseOptions(argc, argv, options)) return *exit_code;
  auto recorder_settings = nomo::match::LoadRecorderSettings(options.config_dir + "/match.toml");
  if (!recorder_settings) {
    std::fprintf(stderr, "nomo-match: %s\n", recorder_settings.error().message.c_str());
    return 2;
  }
  if (!options.from_log.empty()) return RecordFromLog(options.from_log, options.out, *recorder_settings, options.report);
  if (options.bin_dir.empty()) options.bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
  std::filesystem::create_directories(options.out + "/logs");
  const std::array<TeamSpec, 2> teams = MakeTeams(options);
  InstallSignalHandlers();

  // The teams' buses: their proxies here, and the recorder of them all.
  std::vector<std::unique_ptr<nomo::bus::Proxy>> proxies;
  for (const TeamSpec& t : teams) {
    if (t.bus.empty()) continue;
    auto proxy = nomo::bus::Proxy::Start(t.bus);
    if (!proxy) {
      std::fprintf(stderr, "nomo-match: %s\n", proxy.error().message.c_str());
      return 2;
    }
    proxies.push_back(std::move(proxy).value());
  }
  std::unique_ptr<BusRecorder> bus_recorder;
  if (options.record_bus) {
    auto r = BusRecorder::Start(teams, options.out + "/bus.mcap");
    if (!r) {
      std::fprintf(stderr, "nomo-match: %s\n", r.error().message.c_str());
      return 2;
    }
    bus_recorder = std::move(r).value();
  }

  nomo::match::ProcessSupervisor processes;
  const std::optional<Server> server = StartServer(options, processes);
  if (!server) return 2;
  const std::unique_ptr<MonitorLink> monitor = MonitorLink::Connect(*server, options.out + "/monitor.log");
  if (!monitor) return 1;
  const auto wall_start = Clock::now();
  const bool failed_start = StartTeams(options, teams, *server, processes, *monitor);

  nomo::match::MatchRecorder recorder(*recorder_settings);
  GameResult game;
  std::unique_ptr<TruthPublisher> truth;
  if (bus_recorder) truth = std::make_unique<TruthPublisher>(teams, bus_recorder.get());
  if (!failed_start) game = PlayGame(options, teams, server->embedded, processes, *monitor, recorder, truth.get());
  processes.Reap(monitor->scene().header().game_time_s);
  const AgentsReport report = CollectAgents(processes, game.game_over, options.out);
  nlohmann::json bus_record;
  if (bus_recorder) bus_record = bus_recorder->Stop();
  WriteRecord(options, teams, recorder, game, report, *monitor, wall_start, bus_record);
  if (g_interrupted) return 130;
  return game.game_over && report.problems == 0 && !failed_start ? 0 : 1;
}
