#pragma once
// A match recorder: the monitor stream in (a live one or a recorded monitor log), the game's events
// out, as the JSON of a match record. It knows nothing of processes or sockets, so the same code
// records a game live in nomo-match and again, offline, from its monitor log.
//
// Events: play-mode changes, goals with the last toucher, ball touches, passes (a touch followed by a
// team-mate's next touch at least pass_min_m away, in play), shots (RecorderSettings) and the ball's travel in play, fouls counted per incident (wire::FoulIncidents), each robot's ground-truth travel in the
// first half from its kick-off on, and contacts between robots in play with the falls that followed.

#include <array>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "nomo/core/error.h"
#include "nomo/core/game_state.h"
#include "nomo/core/play_mode.h"
#include "nomo/simserver_client/foul_incidents.h"
#include "nomo/simserver_client/monitor_scene.h"

namespace nomo::match {

// config/match.toml [recorder].
struct RecorderSettings {
  double touch_radius_m = 0.16;  // a body part's centre this close to the ball's is a touch
  std::vector<std::string> touch_parts = {"lfoot", "rfoot", "torso", "lshank", "rshank"};
  double pass_min_m = 1.0;           // a pass: the ball this far from the passer's touch to the receiver's
  // A shot: after a touch, in play, the ball within shot_range_m of the other team's goal line rolls
  // towards it at shot_min_speed_m_s or more on a line that crosses it between the posts (widened by
  // shot_post_margin_m); one per touch.
  double shot_range_m = 8.0;
  double shot_min_speed_m_s = 0.5;
  double shot_post_margin_m = 0.3;
  double shot_free_m = 0.5;   // and it has rolled this far from the touch (not a dribbler's push)
  // The goals, from config/field.toml beside match.toml.
  double goal_line_x_m = 15.0;
  double goal_half_width_m = 1.05;
  double contact_distance_m = 0.3;   // two robots' torso centres this close: a contact (in play)
  double fallen_torso_m = 0.25;      // a torso centre this low: the robot is on the ground
  double fall_after_contact_s = 2.0; // a fall this soon after a contact counts as the contact's
  double ball_sample_s = 0.2;        // the ball track's spacing (game time, in play)
  double referee_move_m = 1.0;       // a torso this far from where it was a message before was moved, not walked
};
// `file`'s [recorder] table, and the goals from field.toml in the same folder.
Result<RecorderSettings> LoadRecorderSettings(const std::string& file);

class MatchRecorder {
 public:
  explicit MatchRecorder(RecorderSettings settings = {});

  // After each monitor message has been applied to `scene`.
  void Observe(const wire::MonitorScene& scene);
  // The touches, passes, shots and the ball's travel of one ground truth at game time `t` in play
  // mode `mode` (Observe calls it).
  void ObserveBall(const wire::GroundTruth& truth, PlayMode mode, double t);
  // The contact and fall counting of one ground truth at game time `t` (Observe calls it in play).
  void ObserveContacts(const wire::GroundTruth& truth, double t);

  PlayMode play_mode() const { return mode_; }
  int half() const { return half_; }
  double game_time_s() const { return game_time_s_; }
  int score_left() const { return score_[0]; }
  int score_right() const { return score_[1]; }
  const wire::FoulIncidents& fouls() const { return fouls_; }
  // The player on the ball last (since the recording began), the touches counted (a touch: another
  // player on the ball than the last) and the passes of a side (0 left, 1 right).
  const std::optional<std::pair<Side, int>>& last_toucher() const { return last_toucher_; }
  int touches() const { return touches_; }
  int passes(int side) const { return passes_[static_cast<std::size_t>(side)]; }
  const RecorderSettings& settings() const { return settings_; }

  // teams, score, goals, fouls, foul_counts, play_modes, ball, robots, and for a match report:
  // touch_log [[t, side, unum, x, y]] (each new player on the ball), pass_log [[t, side, from, to, x0,
  // y0, x1, y1]], shot_log [[t seen, side, unum, x, y of the touch]], ball_track [[t, x, y]] (in play, every
  // ball_sample_s), players [{side, unum, type, walked_m (in play, both halves), falls,
  // falls_after_contact}]; team names as given.
  nlohmann::json Events(const std::array<std::string, 2>& team_names) const;
  // "NAME: charging 2, touching 1; NAME: none"
  std::string FoulSummary(const std::array<std::string, 2>& team_names) const;

 private:
  struct Goal {
    double game_time_s = 0.0;
    Side side = Side::kLeft;
    std::optional<std::pair<Side, int>> last_touch;
  };
  using RobotKey = std::pair<Side, int>;
  struct Player {
    int type = 0;
    std::optional<Eigen::Vector2d> last_m;
    double walked_m = 0.0;
    int falls = 0, falls_after_contact = 0;
  };
  struct Touch {
    double t = 0.0;
    RobotKey who;
    Eigen::Vector2d at = Eigen::Vector2d::Zero();
  };
  struct Pass {
    double t = 0.0;
    Side side = Side::kLeft;
    int from = 0, to = 0;
    Eigen::Vector2d from_m = Eigen::Vector2d::Zero(), to_m = Eigen::Vector2d::Zero();
  };
  struct RobotTrack {
    int type = 0;
    Eigen::Vector2d first_m = Eigen::Vector2d::Zero(), last_m = Eigen::Vector2d::Zero();
    double first_s = 0.0, last_s = 0.0;
    double path_m = 0.0;
  };

  RecorderSettings settings_;
  PlayMode mode_ = PlayMode::kUnknown;
  int half_ = 0;
  double game_time_s_ = 0.0;
  std::array<int, 2> score_{0, 0};
  std::vector<std::pair<double, PlayMode>> modes_;
  std::vector<Goal> goals_;
  std::optional<std::pair<Side, int>> last_toucher_;
  int touches_ = 0;
  std::array<int, 2> passes_{0, 0};  // a touch followed by a team-mate's, in play: left, right
  std::array<int, 2> shots_{0, 0};
  bool shot_counted_ = false;        // for the last touch
  double last_ball_s_ = -1.0;        // the game time of last_ball_
  Eigen::Vector2d last_touch_ball_m_ = Eigen::Vector2d::Zero();  // where the ball was at the last touch
  double ball_travel_m_ = 0.0;
  std::optional<Eigen::Vector3d> last_ball_;
  std::size_t fouls_seen_ = 0;
  wire::FoulIncidents fouls_;
  std::map<std::pair<Side, int>, RobotTrack> tracks_;
  std::map<RobotKey, Player> players_;
  std::vector<Touch> touch_log_, shot_log_;
  std::vector<Pass> pass_log_;
  std::vector<std::array<double, 3>> ball_track_;
  std::set<std::pair<RobotKey, RobotKey>> in_contact_;
  std::map<RobotKey, double> last_contact_s_;
  std::map<RobotKey, bool> down_;
  int robot_contacts_ = 0;  // each robot of each new contact
  int falls_ = 0, falls_after_contact_ = 0;
};

}  // namespace nomo::match
