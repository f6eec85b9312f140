#include "match/match_recorder.h"

#include <cmath>
#include <filesystem>

#include "nomo/core/config.h"
#include "nomo/core/field.h"

namespace nomo::match {
namespace {

const char* SideName(Side s) { return s == Side::kLeft ? "left" : "right"; }

}  // namespace

Result<RecorderSettings> LoadRecorderSettings(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  RecorderSettings s;
  ConfigTable r = (*doc)->Root().Table("recorder");
  s.touch_radius_m = r.Double("touch_radius_m", 0.01, 2.0, s.touch_radius_m);
  s.touch_parts = r.StringArray("touch_parts", s.touch_parts);
  s.pass_min_m = r.Double("pass_min_m", 0.0, 50.0, s.pass_min_m);
  s.shot_range_m = r.Double("shot_range_m", 0.0, 50.0, s.shot_range_m);
  s.shot_min_speed_m_s = r.Double("shot_min_speed_m_s", 0.0, 50.0, s.shot_min_speed_m_s);
  s.shot_post_margin_m = r.Double("shot_post_margin_m", 0.0, 5.0, s.shot_post_margin_m);
  s.shot_free_m = r.Double("shot_free_m", 0.0, 10.0, s.shot_free_m);
  s.contact_distance_m = r.Double("contact_distance_m", 0.01, 2.0, s.contact_distance_m);
  s.fallen_torso_m = r.Double("fallen_torso_m", 0.01, 1.0, s.fallen_torso_m);
  s.fall_after_contact_s = r.Double("fall_after_contact_s", 0.0, 60.0, s.fall_after_contact_s);
  s.ball_sample_s = r.Double("ball_sample_s", 0.02, 60.0, s.ball_sample_s);
  s.referee_move_m = r.Double("referee_move_m", 0.05, 30.0, s.referee_move_m);
  if (auto st = (*doc)->Finish(); !st) return st.error();
  const std::string dir = std::filesystem::path(file).parent_path().string();
  auto field = LoadFieldGeometry((dir.empty() ? std::string(".") : dir) + "/field.toml");
  if (!field) return field.error();
  s.goal_line_x_m = field->HalfLength();
  s.goal_half_width_m = field->goal_width_m / 2.0;
  return s;
}

MatchRecorder::MatchRecorder(RecorderSettings settings) : settings_(std::move(settings)) {}

void MatchRecorder::Observe(const wire::MonitorScene& scene) {
  const wire::MonitorHeader& h = scene.header();
  game_time_s_ = h.game_time_s;
  if (h.play_mode != mode_) {
    modes_.emplace_back(h.game_time_s, h.play_mode);
    mode_ = h.play_mode;
  }
  half_ = h.half;
  const wire::GroundTruth truth = scene.Truth();
  // Each robot's ground truth in the first half from its kick-off on: where it was, where it went and
  // how far (the walk challenge reads its speed from this).
  if (mode_ != PlayMode::kBeforeKickOff && h.half == 1) {
    for (const wire::RobotTruth& r : truth.robots) {
      auto torso = r.parts.find("torso");
      if (!r.side || torso == r.parts.end()) continue;
      const Eigen::Vector2d xy = torso->second.translation().head<2>();
      auto [it, fresh] = tracks_.try_emplace({*r.side, r.unum}, RobotTrack{r.robot_type, xy, xy, h.game_time_s, h.game_time_s, 0.0});
      if (!fresh) {
        it->second.path_m += (xy - it->second.last_m).norm();
        it->second.last_m = xy;
        it->second.last_s = h.game_time_s;
      }
    }
  }
  // Each player's walk in play (both halves), for the report.
  for (const wire::RobotTruth& r : truth.robots) {
    auto torso = r.parts.find("torso");
    if (!r.side || torso == r.parts.end()) continue;
    Player& p = players_[{*r.side, r.unum}];
    p.type = r.robot_type;
    const Eigen::Vector2d xy = torso->second.translation().head<2>();
    if (mode_ == PlayMode::kPlayOn && p.last_m) {
      const double step = (xy - *p.last_m).norm();
      if (step < settings_.referee_move_m) p.walked_m += step;
    }
    p.last_m = xy;
  }
  ObserveBall(truth, mode_, h.game_time_s);
  if (mode_ == PlayMode::kPlayOn) ObserveContacts(truth, h.game_time_s);
  if (h.score_left != score_[0] || h.score_right != score_[1]) {
    goals_.push_back(Goal{h.game_time_s, h.score_left != score_[0] ? Side::kLeft : Side::kRight, last_toucher_});
    score_ = {h.score_left, h.score_right};
  }
  // One foul per incident: a removal is recorded in every cycle it lasts (26 records).
  for (; fouls_seen_ < h.fouls.size(); ++fouls_seen_) fouls_.Add(h.fouls[fouls_seen_], h.game_time_s);
}

void MatchRecorder::ObserveBall(const wire::GroundTruth& truth, PlayMode mode, double t) {
  if (!truth.ball_in_world_m) return;
  if (last_ball_ && mode == PlayMode::kPlayOn) ball_travel_m_ += (*truth.ball_in_world_m - *last_ball_).head<2>().norm();
  if (mode == PlayMode::kPlayOn && (ball_track_.empty() || t - ball_track_.back()[0] >= settings_.ball_sample_s - 1e-9 || t < ball_track_.back()[0])) {
    ball_track_.push_back({t, truth.ball_in_world_m->x(), truth.ball_in_world_m->y()});
  }
  // A shot by the last toucher's team: its velocity since the last observation takes it into the
  // other team's goal (the left team shoots at x = +15).
  const double dt = t - last_ball_s_;
  if (last_ball_ && last_toucher_ && !shot_counted_ && mode == PlayMode::kPlayOn && dt > 1e-6 && dt < 0.5) {
    const Eigen::Vector2d p = truth.ball_in_world_m->head<2>();
    const Eigen::Vector2d v = (p - last_ball_->head<2>()) / dt;
    const double line = last_toucher_->first == Side::kLeft ? settings_.goal_line_x_m : -settings_.goal_line_x_m;
    const double towards = (line - p.x()) * v.x();  // > 0: moving towards that line (from the field's side)
    const bool in_field = std::abs(p.x()) < settings_.goal_line_x_m;
    const bool free = (p - last_touch_ball_m_).norm() >= settings_.shot_free_m;
    if (free && in_field && towards > 0.0 && std::abs(line - p.x()) < settings_.shot_range_m && v.norm() >= settings_.shot_min_speed_m_s) {
      const double y_at_line = p.y() + v.y() * (line - p.x()) / v.x();
      if (std::abs(y_at_line) < settings_.goal_half_width_m + settings_.shot_post_margin_m) {
        ++shots_[last_toucher_->first == Side::kLeft ? 0 : 1];
        shot_counted_ = true;
        shot_log_.push_back(Touch{t, *last_toucher_, last_touch_ball_m_});
      }
    }
  }
  last_ball_ = truth.ball_in_world_m;
  last_ball_s_ = t;
  for (const wire::RobotTruth& r : truth.robots) {
    if (!r.side) continue;
    for (const std::string& part : settings_.touch_parts) {
      auto it = r.parts.find(part);
      if (it == r.parts.end() || (it->second.translation() - *truth.ball_in_world_m).norm() >= settings_.touch_radius_m) continue;
      const std::pair<Side, int> toucher{*r.side, r.unum};
      const Eigen::Vector2d ball = truth.ball_in_world_m->head<2>();
      shot_counted_ = false;  // a new touch may make a new shot
      if (!last_toucher_ || *last_toucher_ != toucher) {
        ++touches_;
        touch_log_.push_back(Touch{t, toucher, ball});
        // A pass: the next player on the ball is a team-mate of the last, and the ball went some way
        // between them (in a scrum team-mates touch it in turn without passing).
        if (last_toucher_ && last_toucher_->first == *r.side && mode == PlayMode::kPlayOn &&
            (ball - last_touch_ball_m_).norm() >= settings_.pass_min_m) {
          ++passes_[*r.side == Side::kLeft ? 0 : 1];
          pass_log_.push_back(Pass{t, *r.side, last_toucher_->second, r.unum, last_touch_ball_m_, ball});
        }
      }
      last_toucher_ = toucher;
      last_touch_ball_m_ = ball;
    }
  }
}

void MatchRecorder::ObserveContacts(const wire::GroundTruth& truth, double t) {
  std::vector<std::pair<RobotKey, Eigen::Vector3d>> torsos;
  for (const wire::RobotTruth& r : truth.robots) {
    auto torso = r.parts.find("torso");
    if (r.side && torso != r.parts.end()) torsos.emplace_back(RobotKey{*r.side, r.unum}, torso->second.translation());
  }
  std::set<std::pair<RobotKey, RobotKey>> now;
  for (std::size_t i = 0; i < torsos.size(); ++i) {
    for (std::size_t j = i + 1; j < torsos.size(); ++j) {
      if ((torsos[i].second - torsos[j].second).head<2>().norm() >= settings_.contact_distance_m) continue;
      const auto pair = std::minmax(torsos[i].first, torsos[j].first);
      now.insert(pair);
      if (in_contact_.count(pair)) continue;
      robot_contacts_ += 2;
      last_contact_s_[pair.first] = last_contact_s_[pair.second] = t;
    }
  }
  in_contact_ = std::move(now);
  for (const auto& [key, p] : torsos) {
    const bool down = p.z() < settings_.fallen_torso_m;
    bool& was = down_[key];
    if (down && !was) {
      ++falls_;
      Player& player = players_[key];
      ++player.falls;
      auto c = last_contact_s_.find(key);
      if (c != last_contact_s_.end() && t - c->second <= settings_.fall_after_contact_s) {
        ++falls_after_contact_;
        ++player.falls_after_contact;
      }
    }
    was = down;
  }
}

nlohmann::json MatchRecorder::Events(const std::array<std::string, 2>& team_names) const {
  nlohmann::json e;
  e["teams"] = {{"left", team_names[0]}, {"right", team_names[1]}};
  e["score"] = {{"left", score_[0]}, {"right", score_[1]}};
  nlohmann::json goals = nlohmann::json::array();
  for (const Goal& g : goals_) {
    nlohmann::json j = {{"time", g.game_time_s}, {"team", team_names[g.side == Side::kLeft ? 0 : 1]}, {"side", SideName(g.side)}};
    if (g.last_touch) {
      j["last_touch"] = {{"side", SideName(g.last_touch->first)}, {"unum", g.last_touch->second}};
      j["own_goal"] = g.last_touch->first != g.side;
    }
    goals.push_back(j);
  }
  e["goals"] = goals;
  nlohmann::json fouls = nlohmann::json::array();
  for (const wire::FoulIncident& f : fouls_.incidents()) {
    fouls.push_back({{"time", f.game_time_s}, {"type", std::string(wire::FoulTypeName(f.type))},
                     {"side", f.side ? SideName(*f.side) : ""}, {"unum", f.unum}, {"records", f.records}});
  }
  e["fouls"] = fouls;
  const auto counts = fouls_.Counts();
  for (int side = 0; side < 2; ++side) {
    nlohmann::json by_type = nlohmann::json::object();
    for (int t = 0; t < kFoulTypeCount; ++t) {
      by_type[std::string(wire::FoulTypeName(t))] = counts[static_cast<std::size_t>(side)][static_cast<std::size_t>(t)];
    }
    e["foul_counts"][side == 0 ? "left" : "right"] = by_type;
  }
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& [t, m] : modes_) modes.push_back({{"time", t}, {"mode", std::string(ToWireString(m))}});
  e["play_modes"] = modes;
  e["ball"] = {{"touches", touches_}, {"travelled_in_play_m", ball_travel_m_}};
  e["passes"] = {{"left", passes_[0]}, {"right", passes_[1]}};
  e["shots"] = {{"left", shots_[0]}, {"right", shots_[1]}};
  e["contacts"] = {{"robot_contacts", robot_contacts_}, {"falls_after_contact", falls_after_contact_}, {"falls", falls_}};
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& [key, t] : tracks_) {
    // Forward is towards the opponents' goal: +x for the left team, -x for the right.
    const double forward = (t.last_m.x() - t.first_m.x()) * (key.first == Side::kLeft ? 1.0 : -1.0);
    const double dt = t.last_s - t.first_s;
    robots.push_back({{"side", SideName(key.first)}, {"unum", key.second}, {"type", t.type}, {"from", {t.first_m.x(), t.first_m.y()}},
                      {"to", {t.last_m.x(), t.last_m.y()}}, {"game_s", dt}, {"path_m", t.path_m}, {"forward_m", forward},
                      {"forward_m_s", dt > 0 ? forward / dt : 0.0}});
  }
  e["robots"] = robots;
  const auto round = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  nlohmann::json touches = nlohmann::json::array(), shots = nlohmann::json::array(), passes = nlohmann::json::array();
  for (const Touch& x : touch_log_) touches.push_back({round(x.t), SideName(x.who.first), x.who.second, round(x.at.x()), round(x.at.y())});
  for (const Touch& x : shot_log_) shots.push_back({round(x.t), SideName(x.who.first), x.who.second, round(x.at.x()), round(x.at.y())});
  for (const Pass& x : pass_log_) {
    passes.push_back({round(x.t), SideName(x.side), x.from, x.to, round(x.from_m.x()), round(x.from_m.y()), round(x.to_m.x()), round(x.to_m.y())});
  }
  e["touch_log"] = touches;
  e["shot_log"] = shots;
  e["pass_log"] = passes;
  nlohmann::json track = nlohmann::json::array();
  for (const auto& b : ball_track_) track.push_back({round(b[0]), round(b[1]), round(b[2])});
  e["ball_track"] = track;
  nlohmann::json players = nlohmann::json::array();
  for (const auto& [key, p] : players_) {
    players.push_back({{"side", SideName(key.first)}, {"unum", key.second}, {"type", p.type}, {"walked_m", round(p.walked_m)},
                       {"falls", p.falls}, {"falls_after_contact", p.falls_after_contact}});
  }
  e["players"] = players;
  e["game_time_s"] = game_time_s_;
  return e;
}

std::string MatchRecorder::FoulSummary(const std::array<std::string, 2>& team_names) const {
  const auto counts = fouls_.Counts();
  std::string out;
  for (int side = 0; side < 2; ++side) {
    std::string line;
    for (int t = 0; t < kFoulTypeCount; ++t) {
      const int n = counts[static_cast<std::size_t>(side)][static_cast<std::size_t>(t)];
      if (n > 0) line += (line.empty() ? "" : ", ") + std::string(wire::FoulTypeName(t)) + " " + std::to_string(n);
    }
    out += (side == 0 ? "" : "; ") + team_names[static_cast<std::size_t>(side)] + ": " + (line.empty() ? "none" : line);
  }
  return out;
}

}  // namespace nomo::match
