#include "view/sources.h"

#include <cmath>
#include <fstream>
#include <string_view>

#include "match/monitor_link.h"

namespace nomo::view {

namespace {

// A 2D log has positions on the ground only; the viewer puts them at these heights (m): the ball's
// centre at its radius, a torso standing or lying.
constexpr float kBallCentreM = 0.042f, kStandingTorsoM = 0.36f, kLyingTorsoM = 0.1f;

}  // namespace

bool FrameSampler::Keep(const Frame& f) {
  const bool changed = first_ || f.mode != last_mode_ || f.score != last_score_ || f.half != last_half_ || f.t_s < last_t_s_;
  const bool clock_stands = std::abs(f.t_s - last_t_s_) < 1e-9;
  bool keep = changed || f.t_s - last_t_s_ >= min_dt_s_ - 1e-9;
  if (!keep && clock_stands) keep = ++skipped_ >= kStandingClockEvery;
  if (!keep) return false;
  if (!clock_stands || changed) last_t_s_ = f.t_s;
  first_ = false;
  last_mode_ = f.mode;
  last_score_ = f.score;
  last_half_ = f.half;
  skipped_ = 0;
  return true;
}

namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

void HeaderToStore(const wire::MonitorScene& scene, FrameStore& store) {
  const wire::MonitorHeader& h = scene.header();
  store.SetTeams({h.team_left, h.team_right});
  const auto constant = [&](const char* name, double fallback) {
    const auto it = h.constants.find(name);
    return it == h.constants.end() ? fallback : it->second;
  };
  store.SetField(constant("FieldLength", 30.0), constant("FieldWidth", 20.0), constant("GoalWidth", 2.1));
}

// The monitor-log lines from the first one on; returns the reason it stopped early, or "".
// `first` is line `first_n` of the file.
std::string ReadMonitorLines(std::istream& in, std::string first, std::int64_t first_n, FrameStore& store, const SourceOptions& o,
                             const std::atomic<bool>& stop) {
  wire::MonitorScene scene;
  FrameSampler sampler(o.max_rate_hz);
  std::string line = std::move(first);
  std::int64_t n = first_n;
  std::size_t teams_seen = 0;
  bool have_line = true;
  while (have_line && !stop) {
    const std::string_view msg = Trim(line);
    if (!msg.empty()) {
      if (Status st = scene.Apply(msg); !st) return "line " + std::to_string(n) + ": " + st.error().message;
      if (scene.has_scene()) {
        const std::size_t teams = scene.header().team_left.size() + scene.header().team_right.size();
        if (teams != teams_seen || scene.full_states() == 1) {
          HeaderToStore(scene, store);
          teams_seen = teams;
        }
        Frame f = FrameFromScene(scene, o.fallen_torso_m);
        if (sampler.Keep(f)) store.Append(std::move(f));
      }
    }
    if (n % 256 == 0) store.SetLines(n);
    have_line = static_cast<bool>(std::getline(in, line));
    if (have_line) ++n;
  }
  store.SetLines(n);
  return "";
}

// One tactics-lab log line as a frame (docs/tactics_lab.md, "The log").
Result<Frame> Frame2d(const nlohmann::json& j) {
  Frame f;
  if (!j.is_object() || !j.contains("t") || !j.contains("robots") || !j["robots"].is_array()) {
    return Error{"not a frame (needs \"t\" and \"robots\")"};
  }
  try {
    f.t_s = j["t"].get<double>();
    f.mode = j.value("mode", std::string("PlayOn"));
    if (j.contains("score")) {
      const nlohmann::json& sc = j["score"];
      if (!sc.is_array() || sc.size() < 2) return Error{"\"score\" is not [left, right]"};
      f.score = {sc.at(0).get<int>(), sc.at(1).get<int>()};
    }
    f.half = j.value("half", 1);
    if (j.contains("ball") && j["ball"].is_array() && j["ball"].size() >= 2) {
      f.ball_m = std::array<float, 3>{j["ball"].at(0).get<float>(), j["ball"].at(1).get<float>(), kBallCentreM};
    }
    for (const auto& r : j["robots"]) {
      if (!r.is_array() || r.size() < 7) return Error{"a robot is not [side, unum, type, x, y, heading, fallen]"};
      RobotFrame rf;
      rf.side = r.at(0).get<int>();
      rf.unum = r.at(1).get<int>();
      rf.type = r.at(2).get<int>();
      const double heading = r.at(5).get<double>();
      rf.fallen = r.at(6).is_boolean() ? r.at(6).get<bool>() : r.at(6).get<int>() != 0;
      PartPose torso;
      torso.p_m = {r.at(3).get<float>(), r.at(4).get<float>(), rf.fallen ? kLyingTorsoM : kStandingTorsoM};
      // The 2D heading is the x axis' direction; a robot body's forward axis is its y axis (the NAO
      // models), so the torso turns by heading - 90 deg about z.
      const double turn = heading - M_PI / 2.0;
      torso.q = {static_cast<float>(std::cos(turn / 2)), 0.f, 0.f, static_cast<float>(std::sin(turn / 2))};
      rf.parts.push_back(torso);
      f.robots.push_back(std::move(rf));
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{std::string("a value of the wrong kind: ") + e.what()};
  }
  return f;
}

std::string Read2dLines(std::istream& in, const std::string& first, std::int64_t first_n, FrameStore& store,
                        const std::atomic<bool>& stop) {
  std::int64_t n = first_n;
  try {
    const nlohmann::json h = nlohmann::json::parse(first);
    if (h.value("format", std::string()) != "nomo-tactics-log") {
      return "line " + std::to_string(n) + ": not a tactics-lab log header (\"format\": \"nomo-tactics-log\")";
    }
    if (h.contains("field")) {
      store.SetField(h["field"].value("length", 30.0), h["field"].value("width", 20.0), h["field"].value("goal_width", 2.1));
    }
    store.SetTeams({h.value("left", std::string()), h.value("right", std::string())});
  } catch (const nlohmann::json::exception& e) {
    return "line " + std::to_string(n) + ": " + std::string(e.what());
  }
  std::string line;
  while (!stop && std::getline(in, line)) {
    ++n;
    if (Trim(line).empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      store.SetLines(n);
      return "line " + std::to_string(n) + ": not JSON (" + e.what() + ")";
    }
    Result<Frame> f = Frame2d(j);
    if (!f) {
      store.SetLines(n);
      return "line " + std::to_string(n) + ": " + f.error().message;
    }
    store.Append(std::move(f).value());
    if (n % 256 == 0) store.SetLines(n);
  }
  store.SetLines(n);
  return "";
}

}  // namespace

void ReadLogFile(const std::string& path, FrameStore& store, const SourceOptions& options, const std::atomic<bool>& stop) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    store.Finish(path + ": cannot be opened");
    return;
  }
  std::string first;
  std::int64_t first_n = 1;  // empty leading lines are counted, so errors name lines as the file has them
  while (std::getline(in, first) && Trim(first).empty()) ++first_n;
  const std::string_view head = Trim(first);
  if (head.empty()) {
    store.Finish("line 1: the file is empty");
    return;
  }
  std::string stopped;
  if (head.front() == '{') {
    stopped = Read2dLines(in, first, first_n, store, stop);
  } else if (head.front() == '(') {
    stopped = ReadMonitorLines(in, first, first_n, store, options, stop);
  } else {
    stopped = "line " + std::to_string(first_n) + ": neither a monitor log (S-expressions) nor a tactics-lab log (JSON lines)";
  }
  store.Finish(stopped);
}

void FollowMonitor(const std::string& host, int port, const std::string& record_file, FrameStore& store,
                   const SourceOptions& options, const std::atomic<bool>& stop) {
  auto link = match::MonitorLink::Connect(host, port, record_file, 10);
  if (!link) {
    store.Finish(link.error().message);
    return;
  }
  FrameSampler sampler(options.max_rate_hz);
  std::int64_t seen = 0, bad_seen = 0;
  std::string teams;
  std::string stopped;
  while (!stop) {
    if (!(*link)->Poll(100)) {
      stopped = "the monitor connection to " + host + ":" + std::to_string(port) + " ended";
      break;
    }
    const wire::MonitorScene& scene = (*link)->scene();
    if ((*link)->bad_messages() != bad_seen) {
      bad_seen = (*link)->bad_messages();
      std::fprintf(stderr, "nomo-view: message %lld unreadable: %s\n", static_cast<long long>((*link)->messages()),
                   (*link)->last_error().c_str());
    }
    if ((*link)->messages() == seen || !scene.has_scene()) continue;
    seen = (*link)->messages();
    store.SetLines(seen);
    if (const std::string t = scene.header().team_left + "\n" + scene.header().team_right; t != teams) {
      teams = t;
      HeaderToStore(scene, store);
    }
    Frame f = FrameFromScene(scene, options.fallen_torso_m);
    if (sampler.Keep(f)) store.Append(std::move(f));
  }
  store.Finish(stop ? "" : stopped);
}

}  // namespace nomo::view
