// nomo-match: plays a match. Starts nomo-sim (or uses a given server), starts both teams' agents one
// after another, drives the kick-offs through the trainer port, follows the game on the monitor port
// (progress line, goals, fouls, play modes), writes the monitor log and a JSON match record, and
// always cleans up its processes, also on Ctrl-C. Exit code: 0 for a complete game without agent
// crashes or disconnects, 1 otherwise, 2 for bad arguments, 130 when interrupted.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "nomo/core/play_mode.h"
#include "match/match_recorder.h"
#include "match/process_supervisor.h"
#include "nomo/simserver_client/monitor_scene.h"
#include "nomo/simserver_client/tcp_connection.h"

namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> g_interrupted{false};
void OnSignal(int) { g_interrupted = true; }

int FreePort() {
  // Bind to port 0 and read the number back; the small race is acceptable for a local tool.
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  int port = 0;
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 && getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  close(s);
  return port;
}

std::string Name(nomo::PlayMode m) { return std::string(nomo::ToWireString(m)); }

// The kick-off is given this many monitor messages (2 cycles each) into BeforeKickOff: the players
// have beamed and stand.
constexpr int kKickOffAfterMessages = 50;

// --from-log: the match record again, offline, from a monitor log (one message a line).
int RecordFromLog(const std::string& log, const std::string& out, const nomo::match::RecorderSettings& settings) {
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
  std::printf("nomo-match: %s: %lld messages (%lld bad), %s %d:%d %s at %.1f s; fouls (incidents) %s; record %s/match.json\n", log.c_str(),
              static_cast<long long>(n), static_cast<long long>(bad), names[0].c_str(), recorder.score_left(), recorder.score_right(),
              names[1].c_str(), recorder.game_time_s(), recorder.FoulSummary(names).c_str(), out.c_str());
  return bad == 0 ? 0 : 1;
}

struct TeamSpec {
  std::string kind = "nomo";  // nomo | chase | cmd
  std::string name;
  std::string command;        // kind == cmd: run as `sh -c "CMD HOST PORT NAME"`
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nomo-match: a match between two teams on nomo-sim (or a given rcssserver3d)"};
  int players = 11;
  double duration_s = 600.0;
  std::string out = "match-out";
  std::string bin_dir;
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR;
  std::string server_hostport, server_cmd;
  std::string left = "nomo", right = "chase", left_cmd, right_cmd;
  std::string left_name, right_name;
  std::uint64_t seed = 1;
  int physics_threads = 1;
  bool real_time = false;
  double connect_timeout_s = 20.0;
  std::vector<std::string> agent_args;
  app.add_option("--players", players, "players per team")->check(CLI::Range(1, 11));
  app.add_option("--duration", duration_s, "game seconds, both halves together (default 600 = 2 x 300)")->check(CLI::Range(2.0, 7200.0));
  app.add_option("--out", out, "folder for the match record, the monitor log and every process's log");
  app.add_option("--left", left, "left team: nomo | chase")->check(CLI::IsMember({"nomo", "chase"}));
  app.add_option("--right", right, "right team: nomo | chase")->check(CLI::IsMember({"nomo", "chase"}));
  app.add_option("--left-cmd", left_cmd, "left team start command, run as CMD HOST PORT TEAM (like start.sh)");
  app.add_option("--right-cmd", right_cmd, "right team start command");
  app.add_option("--left-name", left_name, "left team name");
  app.add_option("--right-name", right_name, "right team name");
  int external_monitor_port = 3200;
  app.add_option("--server", server_hostport, "use a running server at HOST:PORT (its agent port)");
  app.add_option("--monitor-port", external_monitor_port, "monitor/trainer port of --server or --server-cmd (default 3200)")
      ->check(CLI::Range(1, 65535));
  app.add_option("--server-cmd", server_cmd, "start this server command instead of nomo-sim (agent port 3100, monitor 3200)");
  app.add_option("--bin-dir", bin_dir, "where nomo-sim and nomo-agent are (default: next to nomo-match)");
  app.add_option("--config", config_dir, "config folder for the agents and nomo-sim")->check(CLI::ExistingDirectory);
  app.add_option("--seed", seed, "nomo-sim seed");
  app.add_option("--physics-threads", physics_threads, "nomo-sim physics threads")->check(CLI::Range(1, 64));
  app.add_flag("--real-time", real_time, "run nomo-sim at 50 Hz instead of sync mode (as fast as the agents allow)");
  app.add_option("--agent-arg", agent_args, "an extra argument for every nomo-agent (repeatable)")->allow_extra_args(false);
  app.add_option("--connect-timeout", connect_timeout_s, "seconds to wait for each agent to appear")->check(CLI::Range(1.0, 600.0));
  std::string from_log;
  app.add_option("--from-log", from_log, "no game: write the match record of a recorded monitor log (nomo-sim's or rcssserver3d's) to --out")
      ->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  auto recorder_settings = nomo::match::LoadRecorderSettings(config_dir + "/match.toml");
  if (!recorder_settings) {
    std::fprintf(stderr, "nomo-match: %s\n", recorder_settings.error().message.c_str());
    return 2;
  }
  if (!from_log.empty()) return RecordFromLog(from_log, out, *recorder_settings);
  if (bin_dir.empty()) bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
  std::filesystem::create_directories(out + "/logs");
  TeamSpec teams[2];
  teams[0] = {left_cmd.empty() ? left : "cmd", left_name, left_cmd};
  teams[1] = {right_cmd.empty() ? right : "cmd", right_name, right_cmd};
  for (int s = 0; s < 2; ++s) {
    if (teams[s].name.empty()) teams[s].name = teams[s].kind == "chase" ? "NomoChase" : teams[s].kind == "cmd" ? "Guest" : "NomoFC";
  }
  if (teams[0].name == teams[1].name) teams[1].name += "2";

  struct sigaction sa{};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  nomo::match::ProcessSupervisor processes;

  // The server.
  std::string host = "127.0.0.1";
  int agent_port = 3100, monitor_port = 3200;
  const bool embedded = server_hostport.empty() && server_cmd.empty();
  if (!server_hostport.empty()) {
    const auto colon = server_hostport.rfind(':');
    try {
      host = server_hostport.substr(0, colon);
      agent_port = std::stoi(server_hostport.substr(colon + 1));
      monitor_port = external_monitor_port;
    } catch (...) {
      std::fprintf(stderr, "nomo-match: --server wants HOST:PORT, got \"%s\"\n", server_hostport.c_str());
      return 2;
    }
  } else if (!server_cmd.empty()) {
    monitor_port = external_monitor_port;
    nomo::match::Child server;
    server.name = "server";
    server.server = true;
    processes.Spawn({"/bin/sh", "-c", server_cmd}, out + "/logs/server.log", server);
  } else {
    agent_port = FreePort();
    monitor_port = FreePort();
    std::vector<std::string> cmd = {bin_dir + "/nomo-sim", "--agent-port", std::to_string(agent_port), "--monitor-port",
                                    std::to_string(monitor_port), "--seed", std::to_string(seed), "--config-dir", config_dir,
                                    "--physics-threads", std::to_string(physics_threads)};
    if (!real_time) cmd.push_back("--sync");
    if (duration_s != 600.0) {
      std::ostringstream h;
      h << duration_s / 2.0;
      cmd.insert(cmd.end(), {"--half-time", h.str()});
    }
    nomo::match::Child sim;
    sim.name = "sim";
    sim.server = true;
    processes.Spawn(cmd, out + "/logs/sim.log", sim);
  }

  nomo::wire::ConnectOptions mo;
  mo.host = host;
  mo.port = monitor_port;
  mo.attempts = 40;
  auto monitor = nomo::wire::TcpConnection::Connect(mo);
  if (!monitor) {
    std::fprintf(stderr, "nomo-match: no monitor port: %s\n", monitor.error().message.c_str());
    return 1;
  }
  std::ofstream monitor_log(out + "/monitor.log");
  nomo::wire::MonitorScene scene;
  const auto wall_start = Clock::now();
  std::int64_t monitor_messages = 0;
  auto poll = [&](int timeout_ms) -> bool {
    const nomo::wire::Received r = (*monitor)->Receive(std::chrono::milliseconds(timeout_ms));
    if (r.status == nomo::wire::ReceiveStatus::kMessage) {
      monitor_log << r.payload << '\n';
      ++monitor_messages;
      if (auto st = scene.Apply(r.payload); !st) std::fprintf(stderr, "nomo-match: monitor: %s\n", st.error().message.c_str());
      if (scene.needs_full_state()) (void)(*monitor)->Send(nomo::wire::trainer::RequestFullState());
      return true;
    }
    return r.status == nomo::wire::ReceiveStatus::kTimeout;
  };
  auto reap = [&](double game_time) { processes.Reap(game_time); };
  auto on_field = [&](nomo::Side side, int unum) { return scene.Truth().Find(side, unum) != nullptr; };

  // The teams, one agent after the other (the real server needs that).
  bool failed_start = false;
  for (int s = 0; s < 2 && !g_interrupted && !failed_start; ++s) {
    const nomo::Side side = s == 0 ? nomo::Side::kLeft : nomo::Side::kRight;
    const std::string side_name = s == 0 ? "left" : "right";
    if (teams[s].kind == "cmd") {
      nomo::match::Child team;
      team.name = side_name + " team";
      team.side = side_name;
      processes.Spawn({"/bin/sh", "-c", teams[s].command + " " + host + " " + std::to_string(agent_port) + " " + teams[s].name},
                      out + "/logs/" + side_name + "_team.log", team);
    }
    // A smaller team fields the goalie and the forwards first.
    static const int kOrder[] = {1, 10, 11, 7, 9, 8, 4, 2, 3, 5, 6};
    for (int k = 0; k < players && !g_interrupted; ++k) {
      const int u = kOrder[k];
      if (teams[s].kind != "cmd") {
        std::vector<std::string> cmd = {bin_dir + "/nomo-agent", "--host", host, "--port", std::to_string(agent_port), "--team",
                                        teams[s].name, "--unum", std::to_string(u), "--config", config_dir, "--stats-file",
                                        out + "/logs/" + side_name + "_" + std::to_string(u) + ".json"};
        if (!real_time && embedded) cmd.push_back("--sync");
        if (teams[s].kind == "chase") cmd.insert(cmd.end(), {"--strategy", "chase"});
        cmd.insert(cmd.end(), agent_args.begin(), agent_args.end());
        nomo::match::Child agent;
        agent.name = side_name + " " + std::to_string(u);
        agent.side = side_name;
        agent.unum = u;
        processes.Spawn(cmd, out + "/logs/" + side_name + "_" + std::to_string(u) + ".log", agent);
      }
      const auto deadline = Clock::now() + std::chrono::duration<double>(connect_timeout_s);
      while (!on_field(side, u) && Clock::now() < deadline && !g_interrupted) {
        if (!poll(100)) break;
        reap(0.0);
      }
      if (!on_field(side, u)) {
        std::fprintf(stderr, "nomo-match: %s player %d did not appear on the field within %.0f s\n", side_name.c_str(), u, connect_timeout_s);
        failed_start = true;
        break;
      }
    }
  }
  std::printf("nomo-match: %s (left) vs %s (right), %d players each, %s; logs in %s\n", teams[0].name.c_str(), teams[1].name.c_str(),
              players, embedded ? "nomo-sim" : "external server", out.c_str());
  std::fflush(stdout);

  // The game.
  nlohmann::json record;
  nomo::match::MatchRecorder recorder(*recorder_settings);
  nomo::PlayMode mode = nomo::PlayMode::kUnknown;
  int half_seen = 0;
  bool kicked_off_half[3] = {false, false, false};
  std::int64_t messages_in_bko = 0;
  bool game_over = false;
  auto last_progress = Clock::now();
  double progress_game_t = 0.0;
  auto progress_wall = Clock::now();
  double cycles_per_s = 0.0, cps_sum = 0.0;
  int cps_samples = 0;
  while (!failed_start && !g_interrupted && !game_over) {
    if (!poll(2000)) {
      std::fprintf(stderr, "nomo-match: the server closed the monitor connection\n");
      break;
    }
    const nomo::wire::MonitorHeader& h = scene.header();
    reap(h.game_time_s);
    recorder.Observe(scene);
    if (h.play_mode != mode) {
      mode = h.play_mode;
      messages_in_bko = 0;
    }
    if (h.half != half_seen) half_seen = h.half;
    // Kick-offs: the left team in the first half, the right in the second, once the players stood a moment.
    if (mode == nomo::PlayMode::kBeforeKickOff && half_seen >= 1 && half_seen <= 2 && !kicked_off_half[half_seen]) {
      if (++messages_in_bko > kKickOffAfterMessages) {
        (void)(*monitor)->Send(nomo::wire::trainer::KickOff(half_seen == 1 ? nomo::Side::kLeft : nomo::Side::kRight));
        kicked_off_half[half_seen] = true;
      }
    }
    if (mode == nomo::PlayMode::kGameOver || (!embedded && h.game_time_s >= duration_s)) game_over = true;
    const auto now = Clock::now();
    if (now - last_progress > std::chrono::seconds(2) || game_over) {
      const double dw = std::chrono::duration<double>(now - progress_wall).count();
      if (dw > 0 && h.game_time_s > progress_game_t) {
        cycles_per_s = (h.game_time_s - progress_game_t) / 0.02 / dw;
        cps_sum += cycles_per_s;
        ++cps_samples;
      }
      progress_game_t = h.game_time_s;
      progress_wall = now;
      std::printf("t=%6.1f s  %s %d:%d %s  %-16s %5.0f cycles/s\n", h.game_time_s, teams[0].name.c_str(), h.score_left,
                  h.score_right, teams[1].name.c_str(), Name(mode).c_str(), cycles_per_s);
      std::fflush(stdout);
      last_progress = now;
    }
  }
  const double game_time = scene.header().game_time_s;
  reap(game_time);
  // Agents still running at the end are fine; any that left before is a crash or a disconnect.
  nlohmann::json agents = nlohmann::json::array();
  int problems = 0;
  for (const nomo::match::Child& c : processes.children()) {
    if (c.server) {
      if (!c.running && !game_over) {
        ++problems;
        record["server_exit"] = {{"code", c.exit_code}, {"signal", c.signal}};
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
        ++problems;
      }
    }
    agents.push_back(a);
  }
  processes.StopAll();
  // Agent statistics are written at their exit.
  for (auto& a : agents) {
    std::ifstream stats(out + "/logs/" + a["side"].get<std::string>() + "_" + std::to_string(a["unum"].get<int>()) + ".json");
    if (stats) {
      try {
        a["stats"] = nlohmann::json::parse(stats);
      } catch (const std::exception&) {
      }
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  const std::array<std::string, 2> names{teams[0].name, teams[1].name};
  record.update(recorder.Events(names));
  record["players_per_team"] = players;
  record["agents"] = agents;
  record["problems"] = problems;
  record["complete"] = game_over;
  record["interrupted"] = g_interrupted.load();
  record["wall_time_s"] = wall_s;
  record["cycles_per_s"] = cps_samples ? cps_sum / cps_samples : 0.0;
  record["monitor_log"] = out + "/monitor.log";
  record["monitor_messages"] = monitor_messages;
  std::ofstream(out + "/match.json") << record.dump(2) << '\n';
  std::printf("nomo-match: final score %s %d:%d %s (%s, %.0f s game time in %.0f s wall, %.0f cycles/s, %d problem%s); record %s/match.json\n",
              teams[0].name.c_str(), recorder.score_left(), recorder.score_right(), teams[1].name.c_str(), game_over ? "complete" : "INCOMPLETE", game_time, wall_s,
              cps_samples ? cps_sum / cps_samples : 0.0, problems, problems == 1 ? "" : "s", out.c_str());
  std::printf("nomo-match: fouls (incidents) %s\n", recorder.FoulSummary(names).c_str());
  if (g_interrupted) return 130;
  return game_over && problems == 0 && !failed_start ? 0 : 1;
}
