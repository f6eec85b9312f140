#include "scenario/frames.h"

namespace nomo::scenario {

nlohmann::json FrameJson(const Frame& f) {
  nlohmann::json j = {{"t_s", f.t_s}, {"mode", std::string(ToWireString(f.mode))}, {"score", {f.score[0], f.score[1]}}};
  if (f.ball_m) j["ball"] = {f.ball_m->x(), f.ball_m->y()};
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotFrame& r : f.robots) {
    robots.push_back({{"side", SideWord(r.side)}, {"unum", r.unum}, {"at", {r.position_m.x(), r.position_m.y()}}, {"down", r.down}});
  }
  j["robots"] = robots;
  return j;
}

void FrameBuilder::Touch(Frame& f, const std::optional<std::pair<Side, int>>& toucher, int touches) {
  if (touches_ >= 0 && toucher && (touches != touches_ || toucher != last_toucher_)) f.touches.push_back(*toucher);
  touches_ = touches;
  if (toucher) last_toucher_ = toucher;
}

Frame FrameBuilder::FromMonitor(const wire::MonitorScene& scene, const match::MatchRecorder& recorder, double t_s) {
  Frame f;
  const wire::MonitorHeader& h = scene.header();
  f.t_s = t_s;
  f.mode = h.play_mode;
  f.score = {h.score_left, h.score_right};
  const wire::GroundTruth truth = scene.Truth();
  if (truth.ball_in_world_m) f.ball_m = truth.ball_in_world_m->head<2>();
  for (const wire::RobotTruth& r : truth.robots) {
    const auto torso = r.parts.find("torso");
    if (!r.side || torso == r.parts.end()) continue;
    const Eigen::Vector3d p = torso->second.translation();
    f.robots.push_back({*r.side, r.unum, p.head<2>(), p.z() < fallen_torso_m_});
  }
  const std::optional<std::pair<Side, int>> before = last_toucher_;
  Touch(f, recorder.last_toucher(), recorder.touches());
  for (int s = 0; s < 2; ++s) {
    const int n = recorder.passes(s);
    if (passes_[static_cast<std::size_t>(s)] >= 0 && n > passes_[static_cast<std::size_t>(s)] && recorder.last_toucher()) {
      f.passes.push_back({s == 0 ? Side::kLeft : Side::kRight, before ? before->second : 0, recorder.last_toucher()->second});
    }
    passes_[static_cast<std::size_t>(s)] = n;
  }
  const auto& incidents = recorder.fouls().incidents();
  for (; fouls_ < incidents.size(); ++fouls_) {
    const wire::FoulIncident& x = incidents[fouls_];
    f.fouls.push_back({x.type, x.side.value_or(Side::kLeft), x.unum});
  }
  return f;
}

Frame FrameBuilder::From2d(const field2d::Match2d& match, double t_s) {
  Frame f;
  const GameState& g = match.game();
  const field2d::MatchResult& r = match.result();
  const field2d::State2d s = match.state();
  f.t_s = t_s;
  f.mode = g.play_mode;
  f.score = {g.score_left, g.score_right};
  f.ball_m = s.ball.position_m;
  for (const field2d::Robot2d& robot : s.robots) f.robots.push_back({robot.side, robot.unum, robot.pose.translation(), robot.fallen_s > 0.0});
  const std::optional<std::pair<Side, int>> before = last_toucher_;
  const std::optional<std::pair<Side, int>> toucher = match.last_toucher();
  Touch(f, toucher, r.touches[0] + r.touches[1]);
  // field2d counts a touch every step a robot touches: a new touch is a new player on the ball.
  if (!f.touches.empty() && before && toucher && *before == *toucher) f.touches.clear();
  for (int k = 0; k < 2; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    const Side side = k == 0 ? Side::kLeft : Side::kRight;
    if (passes_[i] >= 0 && r.passes[i] > passes_[i]) f.passes.push_back({side, before ? before->second : 0, toucher ? toucher->second : 0});
    passes_[i] = r.passes[i];
    if (r.touching_fouls[i] > touching_[i]) f.fouls.push_back({1, side, 0});
    if (r.illegal_defence[i] > illegal_defence_[i]) f.fouls.push_back({2, side, 0});
    touching_[i] = r.touching_fouls[i];
    illegal_defence_[i] = r.illegal_defence[i];
  }
  return f;
}

}  // namespace nomo::scenario
