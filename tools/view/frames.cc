#include "view/frames.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "nomo/core/play_mode.h"
#include "nomo/core/robot_model.h"

namespace nomo::view {

const std::vector<std::string>& PartNames() {
  static const std::vector<std::string> names = {"torso",     "head",     "lupperarm", "rupperarm", "llowerarm",
                                                 "rlowerarm", "lthigh",   "rthigh",    "lshank",    "rshank",
                                                 "lfoot",     "rfoot",    "ltoe",      "rtoe"};
  return names;
}

namespace {

int PartIndex(const std::string& name) {
  const auto& names = PartNames();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// For the timeline: v to a multiple of step (divided, so that 2.28 stays 2.28 and not 2.2800000000000002).
double Round(double v, double step) {
  const double per_unit = std::round(1.0 / step);
  return std::round(v * per_unit) / per_unit;
}

}  // namespace

Frame FrameFromScene(const wire::MonitorScene& scene, double fallen_torso_m) {
  const wire::MonitorHeader& h = scene.header();
  Frame f;
  f.t_s = h.game_time_s;
  f.half = h.half;
  f.mode = std::string(ToWireString(h.play_mode));
  f.score = {h.score_left, h.score_right};
  const wire::GroundTruth truth = scene.Truth();
  if (truth.ball_in_world_m) {
    const Eigen::Vector3d& b = *truth.ball_in_world_m;
    f.ball_m = std::array<float, 3>{static_cast<float>(b.x()), static_cast<float>(b.y()), static_cast<float>(b.z())};
  }
  for (const wire::RobotTruth& r : truth.robots) {
    RobotFrame rf;
    rf.side = r.side == Side::kRight ? 1 : 0;
    rf.unum = r.unum;
    rf.type = r.robot_type;
    for (const auto& [name, pose] : r.parts) {
      const int index = PartIndex(name);
      if (index < 0) continue;
      PartPose pp;
      pp.part = static_cast<std::uint8_t>(index);
      const Eigen::Vector3d& t = pose.translation();
      const Eigen::Quaterniond& q = pose.rotation();
      pp.p_m = {static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z())};
      pp.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
      if (name == "torso") rf.fallen = t.z() < fallen_torso_m;
      rf.parts.push_back(pp);
    }
    f.robots.push_back(std::move(rf));
  }
  return f;
}

nlohmann::json BodyShapes(const std::string& config_dir) {
  nlohmann::json types = nlohmann::json::array();
  for (int t = 0; t < kRobotTypeCount; ++t) {
    Result<RobotModel> m = LoadRobotModel(config_dir, t);
    if (!m) {
      types.push_back(nullptr);
      continue;
    }
    nlohmann::json parts = nlohmann::json::object();
    for (const BodyPart& b : m->bodies) {
      switch (b.shape) {
        case Shape::kBox: parts[b.name] = {"box", b.box_size_m.x(), b.box_size_m.y(), b.box_size_m.z()}; break;
        case Shape::kSphere: parts[b.name] = {"sphere", b.radius_m}; break;
        case Shape::kCapsule: parts[b.name] = {"capsule", b.radius_m, b.length_m}; break;
      }
    }
    types.push_back(std::move(parts));
  }
  return types;
}

namespace {

void Number(std::string& out, double v, const char* format) {
  if (!std::isfinite(v)) v = 0.0;
  v = std::clamp(v, -1e9, 1e9);  // nothing on a field is farther; and "%.3f" of it fits the buffer
  char text[32];
  const int n = std::snprintf(text, sizeof text, format, v);
  // "-0.000" and trailing zeros cost bytes and say nothing.
  std::string_view s(text, static_cast<std::size_t>(n));
  if (s.find('.') != std::string_view::npos) {
    while (s.back() == '0') s.remove_suffix(1);
    if (s.back() == '.') s.remove_suffix(1);
  }
  if (s == "-0") s = "0";
  out += s;
}

// A play-mode name from the log; bytes that are not UTF-8 become U+FFFD rather than an exception.
void JsonString(std::string& out, const std::string& s) {
  out += nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

void AppendFrameJson(std::string& out, const Frame& f) {
  out += "{\"t\":";
  Number(out, f.t_s, "%.3f");
  out += ",\"half\":" + std::to_string(f.half) + ",\"mode\":";
  JsonString(out, f.mode);
  out += ",\"score\":[" + std::to_string(f.score[0]) + "," + std::to_string(f.score[1]) + "],\"ball\":";
  if (f.ball_m) {
    out += '[';
    for (int i = 0; i < 3; ++i) {
      if (i) out += ',';
      Number(out, (*f.ball_m)[i], "%.3f");
    }
    out += ']';
  } else {
    out += "null";
  }
  out += ",\"robots\":[";
  for (std::size_t r = 0; r < f.robots.size(); ++r) {
    const RobotFrame& rf = f.robots[r];
    if (r) out += ',';
    out += '[' + std::to_string(rf.side) + ',' + std::to_string(rf.unum) + ',' + std::to_string(rf.type) + ',' + (rf.fallen ? "1" : "0") + ",[";
    for (std::size_t k = 0; k < rf.parts.size(); ++k) {
      const PartPose& p = rf.parts[k];
      if (k) out += ',';
      out += '[' + std::to_string(p.part);
      for (float v : p.p_m) {
        out += ',';
        Number(out, v, "%.3f");
      }
      for (float v : p.q) {
        out += ',';
        Number(out, v, "%.4f");
      }
      out += ']';
    }
    out += "]]";
  }
  out += "]}";
}

std::string FramesJson(const std::vector<Frame>& frames) {
  std::string out = "[";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i) out += ',';
    AppendFrameJson(out, frames[i]);
  }
  return out + "]";
}

void FrameStore::Append(Frame f) {
  std::lock_guard lock(mutex_);
  const bool changed = frames_.empty() || frames_.back().mode != f.mode || frames_.back().score != f.score ||
                       frames_.back().half != f.half;
  if (changed) {
    timeline_.push_back({status_.first + static_cast<std::int64_t>(frames_.size()), Round(f.t_s, 1e-3), f.mode, f.score[0], f.score[1]});
  }
  frames_.push_back(std::move(f));
  if (status_.max_frames > 0 && static_cast<std::int64_t>(frames_.size()) > status_.max_frames) {
    frames_.pop_front();
    ++status_.first;
  }
  status_.frames = status_.first + static_cast<std::int64_t>(frames_.size());
}

void FrameStore::SetTeams(const std::array<std::string, 2>& teams) {
  std::lock_guard lock(mutex_);
  status_.teams = teams;
}

void FrameStore::SetField(double length_m, double width_m, double goal_width_m) {
  std::lock_guard lock(mutex_);
  status_.field_length_m = length_m;
  status_.field_width_m = width_m;
  status_.goal_width_m = goal_width_m;
}

void FrameStore::SetLines(std::int64_t lines) {
  std::lock_guard lock(mutex_);
  status_.lines = lines;
}

void FrameStore::Finish(std::string stopped) {
  std::lock_guard lock(mutex_);
  status_.done = true;
  status_.stopped = std::move(stopped);
}

FrameStore::Status FrameStore::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

std::int64_t FrameStore::size() const {
  std::lock_guard lock(mutex_);
  return status_.first + static_cast<std::int64_t>(frames_.size());
}

std::vector<Frame> FrameStore::Range(std::int64_t from, std::int64_t count, std::int64_t* at) const {
  std::lock_guard lock(mutex_);
  const std::int64_t n = static_cast<std::int64_t>(frames_.size());
  const std::int64_t begin = std::clamp<std::int64_t>(from - status_.first, 0, n);
  const std::int64_t want = std::clamp<std::int64_t>(count, 0, 1 << 20);
  const std::int64_t end = std::clamp<std::int64_t>(from - status_.first + want, begin, n);
  if (at) *at = status_.first + begin;
  return {frames_.begin() + begin, frames_.begin() + end};
}

nlohmann::json FrameStore::Timeline() const {
  std::lock_guard lock(mutex_);
  return timeline_;
}

nlohmann::json FrameStore::StatusJson() const {
  const Status s = status();
  nlohmann::json j = {{"source", s.source}, {"kind", s.kind},   {"live", s.live},   {"done", s.done},
                      {"teams", s.teams},   {"frames", s.frames}, {"first", s.first}, {"lines", s.lines}, {"beliefs", s.beliefs},
                      {"field", {{"length", s.field_length_m}, {"width", s.field_width_m}, {"goal_width", s.goal_width_m}}},
                      {"parts", PartNames()}, {"bodies", s.bodies}};
  j["stopped"] = s.stopped.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.stopped);
  return j;
}

}  // namespace nomo::view
