// nomo-view: the browser viewer's server. `open FILE` replays a monitor log (ours or the real server's
// sparkmonitor.log) or a tactics-lab log; `live` follows a running game's monitor stream and the agents'
// RoboViz drawings; `dump` prints what a file holds as the browser would get it.

#include <signal.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "match/match_recorder.h"
#include "match/match_report.h"
#include "nomo/simserver_client/roboviz_draw.h"
#include "view/beliefs.h"
#include "view/drawings.h"
#include "view/frames.h"
#include "view/server.h"
#include "view/sources.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

std::string DefaultWebDir(const char* argv0) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path beside = exe.parent_path().parent_path() / "viewer";
    if (std::filesystem::exists(beside / "index.html")) return beside.string();
  }
  (void)argv0;
  return NOMO_VIEWER_DIR;
}

bool SplitHostPort(const std::string& s, std::string& host, int& port) {
  const std::size_t colon = s.rfind(':');
  if (colon == std::string::npos) return false;
  host = s.substr(0, colon);
  try {
    std::size_t used = 0;
    port = std::stoi(s.substr(colon + 1), &used);
    return used == s.size() - colon - 1 && port > 0 && port < 65536 && !host.empty();
  } catch (...) {
    return false;
  }
}

int Serve(nomo::view::FrameStore& store, nomo::view::DrawingBoard* drawings, const nomo::view::ServerOptions& so) {
  auto server = nomo::view::ViewServer::Start(so, store, drawings);
  if (!server) {
    std::fprintf(stderr, "nomo-view: %s\n", server.error().message.c_str());
    return 1;
  }
  std::printf("nomo-view: http://%s:%d/  (%s; Ctrl-C stops)\n", so.host.c_str(), (*server)->port(),
              store.status().source.c_str());
  std::fflush(stdout);
  (*server)->Run(g_stop);
  return 0;
}

// A match record from `file`: the JSON record itself, or the monitor log run through the recorder.
nomo::Result<nlohmann::json> LoadRecord(const std::string& file, const std::string& config_dir) {
  std::ifstream in(file);
  const int first = in.peek();
  if (first == '{') {
    try {
      nlohmann::json j = nlohmann::json::parse(in);
      if (!j.is_object() || !j.contains("score") || !j.contains("teams")) return nomo::Error{file + ": a JSON file but not a match record (no \"score\" and \"teams\")"};
      return j;
    } catch (const nlohmann::json::exception& e) {
      return nomo::Error{file + ": not valid JSON: " + e.what()};
    }
  }
  auto settings = nomo::match::LoadRecorderSettings(config_dir + "/match.toml");
  if (!settings) return settings.error();
  nomo::wire::MonitorScene scene;
  nomo::match::MatchRecorder recorder(*settings);
  std::string line;
  std::int64_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (auto st = scene.Apply(line); !st) return nomo::Error{file + ":" + std::to_string(n) + ": " + st.error().message};
    recorder.Observe(scene);
  }
  if (!scene.has_scene()) return nomo::Error{file + ": no monitor message in it"};
  const nomo::wire::MonitorHeader& h = scene.header();
  nlohmann::json record = recorder.Events({h.team_left.empty() ? "Left" : h.team_left, h.team_right.empty() ? "Right" : h.team_right});
  record["monitor_log"] = file;
  return record;
}

int WriteReport(const std::string& file, std::string out, const std::string& config_dir) {
  auto record = LoadRecord(file, config_dir);
  if (!record) {
    std::fprintf(stderr, "nomo-view: %s\n", record.error().message.c_str());
    return 1;
  }
  if (out.empty()) out = (std::filesystem::path(file).parent_path() / "report.html").string();
  std::string html;
  try {
    html = nomo::match::MatchReportHtml(*record);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nomo-view: %s: the record could not be reported: %s\n", file.c_str(), e.what());
    return 1;
  }
  std::ofstream f(out);
  f << html;
  if (!f) {
    std::fprintf(stderr, "nomo-view: %s: cannot be written\n", out.c_str());
    return 1;
  }
  std::printf("nomo-view: report %s\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nomo-view: watch live games and replays (3D monitor logs, the real server's sparkmonitor.log, 2D tactics logs) in a browser"};
  app.require_subcommand(1);
  nomo::view::ServerOptions so;
  so.web_dir = DefaultWebDir(argv[0]);
  nomo::view::SourceOptions src;
  std::string file, monitor = "127.0.0.1:3200", record, draw_host = "127.0.0.1";
  int draw_port = nomo::wire::roboviz::kDefaultPort;
  std::int64_t from = 0, count = 1;
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR;

  CLI::App* open = app.add_subcommand("open", "replay a file in the browser");
  open->add_option("file", file, "monitor log, sparkmonitor.log or tactics-lab log (JSON lines)")->required()->check(CLI::ExistingFile);
  std::string bus_file;
  open->add_option("--bus", bus_file, "a bus recording of the same game (nomo-match --record-bus): each agent's belief beside the truth")->check(CLI::ExistingFile);
  CLI::App* live = app.add_subcommand("live", "follow a running game (nomo-sim or rcssserver3d) and the agents' drawings");
  live->add_option("--monitor", monitor, "the server's monitor port HOST:PORT (default 127.0.0.1:3200)");
  live->add_option("--record", record, "also write the monitor stream here (a monitor log that `open` replays)");
  live->add_option("--draw-port", draw_port, "UDP port for RoboViz drawings (default 32769; 0: none)")->check(CLI::Range(0, 65535));
  live->add_option("--draw-host", draw_host, "address the drawing port binds (default 127.0.0.1)");
  std::int64_t keep_frames = 45000;
  live->add_option("--keep-frames", keep_frames, "frames kept to scrub back through, the oldest dropped (default 45000: 30 min at 25 a second; 0: all)")
      ->check(CLI::NonNegativeNumber);
  for (CLI::App* c : {open, live}) {
    c->add_option("--host", so.host, "address the web server binds (default 127.0.0.1)");
    c->add_option("--port", so.port, "web server port (default 8300; 0: any free port)")->check(CLI::Range(0, 65535));
    c->add_option("--web", so.web_dir, "the viewer's built web folder (default: beside the binary)");
  }
  CLI::App* dump = app.add_subcommand("dump", "print a file's status and frames as the browser gets them (JSON)");
  dump->add_option("file", file, "monitor log, sparkmonitor.log or tactics-lab log")->required()->check(CLI::ExistingFile);
  dump->add_option("--from", from, "first frame")->check(CLI::NonNegativeNumber);
  dump->add_option("--count", count, "frames to print (default 1)")->check(CLI::NonNegativeNumber);
  for (CLI::App* c : {open, live, dump}) {
    c->add_option("--config", config_dir, "config folder (robots/ for the body shapes)")->check(CLI::ExistingDirectory);
    c->add_option("--rate", src.max_rate_hz, "frames kept per second of game time (default 25)")->check(CLI::Range(0.5, 1000.0));
  }
  CLI::App* report = app.add_subcommand("report", "write a match report (one self-contained HTML page) from a match record or a monitor log");
  std::string report_out;
  report->add_option("file", file, "match.json (nomo-match's record) or a monitor log / sparkmonitor.log")->required()->check(CLI::ExistingFile);
  report->add_option("--out", report_out, "the page to write (default: report.html beside FILE)");
  report->add_option("--config", config_dir, "config folder (match.toml's [recorder] for a monitor log)")->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);
  if (*report) return WriteReport(file, report_out, config_dir);

  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  signal(SIGPIPE, SIG_IGN);

  if (*dump) {
    nomo::view::FrameStore::Status st;
    st.source = file;
    st.bodies = nomo::view::BodyShapes(config_dir);
    nomo::view::FrameStore store(st);
    std::atomic<bool> never{false};
    nomo::view::ReadLogFile(file, store, src, never);
    nlohmann::json out = {{"status", store.StatusJson()}, {"timeline", store.Timeline()}};
    out["frames"] = nlohmann::json::parse(nomo::view::FramesJson(store.Range(from, count)));
    std::cout << out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    const std::string stopped = store.status().stopped;
    if (!stopped.empty()) std::fprintf(stderr, "nomo-view: %s: %s\n", file.c_str(), stopped.c_str());
    return stopped.empty() ? 0 : 2;
  }

  if (*open) {
    nomo::view::FrameStore::Status st;
    st.source = file;
    st.bodies = nomo::view::BodyShapes(config_dir);
    std::optional<nomo::view::BeliefLog> beliefs;
    if (!bus_file.empty()) {
      auto b = nomo::view::BeliefLog::Read(bus_file);
      if (!b) {
        std::fprintf(stderr, "nomo-view: --bus %s\n", b.error().message.c_str());
        return 1;
      }
      beliefs = std::move(b).value();
      st.beliefs = static_cast<std::int64_t>(beliefs->size());
      so.beliefs = &*beliefs;
    }
    nomo::view::FrameStore store(st);
    std::thread reader([&] {
      nomo::view::ReadLogFile(file, store, src, g_stop);
      const std::string stopped = store.status().stopped;
      if (!stopped.empty()) std::fprintf(stderr, "nomo-view: %s: %s\n", file.c_str(), stopped.c_str());
    });
    const int rc = Serve(store, nullptr, so);
    g_stop = true;
    reader.join();
    return rc;
  }

  std::string host;
  int port = 0;
  if (!SplitHostPort(monitor, host, port)) {
    std::fprintf(stderr, "nomo-view: --monitor %s: expected HOST:PORT\n", monitor.c_str());
    return 1;
  }
  nomo::view::FrameStore::Status st;
  st.source = monitor;
  st.live = true;
  st.max_frames = keep_frames;
  st.bodies = nomo::view::BodyShapes(config_dir);
  nomo::view::FrameStore store(st);
  nomo::view::DrawingBoard board;
  std::thread follower([&] {
    nomo::view::FollowMonitor(host, port, record, store, src, g_stop);
    const std::string stopped = store.status().stopped;
    if (!stopped.empty()) std::fprintf(stderr, "nomo-view: %s\n", stopped.c_str());
  });
  std::thread drawer;
  if (draw_port > 0) {
    drawer = std::thread([&] { nomo::view::ReceiveDrawings(draw_host, draw_port, board, g_stop); });
  }
  const int rc = Serve(store, draw_port > 0 ? &board : nullptr, so);
  g_stop = true;
  follower.join();
  if (drawer.joinable()) drawer.join();
  return rc;
}
