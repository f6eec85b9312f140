#pragma once
// A scenario's predicates judged over a stream of frames, the same for every engine: nomo-sim or a
// real server (frames from the monitor stream and the match recorder) and field2d (frames from the
// 2D match). Each predicate is decided as soon as it can be (a goal passes when it falls, a "never"
// fails when it happens); what is still open when the run ends is decided then. A predicate the
// engine cannot judge is "not judged", never a pass.

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/game_state.h"
#include "nomo/core/play_mode.h"
#include "scenario/scenario.h"

namespace nomo::scenario {

struct RobotFrame {
  Side side = Side::kLeft;
  int unum = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // the torso's, world frame
  bool down = false;  // on the ground (the torso centre below config/match.toml's fallen_torso_m)
};

struct PassEvent {
  Side side = Side::kLeft;
  int from = 0, to = 0;  // 0: not known
};
struct FoulEvent {
  int type = 0;  // FoulType index
  Side side = Side::kLeft;
  int unum = 0;  // 0: not known
};

// What the engine saw at one moment, and what happened since the frame before.
struct Frame {
  double t_s = 0.0;  // scenario time: game seconds since the set-up
  PlayMode mode = PlayMode::kPlayOn;
  std::array<int, 2> score{};  // left, right
  std::optional<Eigen::Vector2d> ball_m;
  std::vector<RobotFrame> robots;
  std::vector<std::pair<Side, int>> touches;  // a player newly on the ball
  std::vector<PassEvent> passes;
  std::vector<FoulEvent> fouls;
};

// A killed or exited process as the run's record reports it.
struct ExitRecord {
  Side side = Side::kLeft;
  int unum = 0;  // 0: the team's coach
  double at_s = 0.0;
  std::string problem;  // "crashed" / "disconnected"
};

// What an engine can judge.
struct EngineAbilities {
  bool foul_kinds[8] = {true, true, true, true, true, true, true, true};
  bool pass_players = true;  // from/to known
  bool processes = true;     // kills and exit records
};

enum class Verdict { kOpen, kPass, kFail, kNotJudged };
const char* VerdictWord(Verdict v);

struct PredicateResult {
  Verdict verdict = Verdict::kOpen;
  std::string detail;  // why, with the time
};

class Judge {
 public:
  // `contact_m`: the default contact distance (config/match.toml).
  Judge(const Scenario& scenario, const EngineAbilities& abilities, double contact_m);

  void Observe(const Frame& frame);
  // Every predicate decided: the run can stop.
  bool AllDecided() const;
  // At the end of the run (the last frame's time, and the process record): decides what is open.
  void Finish(double end_s, const std::vector<ExitRecord>& exits);

  const std::vector<PredicateResult>& results() const { return results_; }
  // Passed: no predicate failed or open (not-judged ones are neither).
  bool Passed() const;
  // A line per predicate: "goal left within 15 s: pass (at 6.3 s)".
  std::vector<std::string> Lines() const;

 private:
  struct State {
    bool seen = false;        // kStandsAgain: down seen; others: condition seen
    double since_s = -1.0;    // kStandsAgain: up since
    std::array<int, 2> score0{};
  };
  void Decide(std::size_t i, Verdict v, std::string detail);

  const Scenario& scenario_;
  EngineAbilities abilities_;
  double contact_m_;
  std::vector<PredicateResult> results_;
  std::vector<State> state_;
  bool first_ = true;
  double last_t_ = 0.0;
  std::vector<RobotFrame> last_robots_;  // the frame before's, for kNotMoved
};

std::string Describe(const Predicate& p);

}  // namespace nomo::scenario
