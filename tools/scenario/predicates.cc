#include "scenario/predicates.h"

#include <algorithm>
#include <cstdio>
#include <string_view>

#include "nomo/core/foul_type.h"

namespace nomo::scenario {
namespace {

std::string Seconds(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f s", t);
  return b;
}

std::string Player(Side side, int unum) { return SideWord(side) + " " + std::to_string(unum); }

std::string At(const Eigen::Vector2d& p) {
  char b[48];
  std::snprintf(b, sizeof b, "(%.2f, %.2f)", p.x(), p.y());
  return b;
}

// Frames further apart than this are not compared for jumps (a walk covers a few centimetres between
// monitor messages, 0.04 s apart; a referee's move a metre or more).
constexpr double kMaxJumpGapS = 0.1;

std::string Fixed2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

bool Within(const Predicate& p, double t) { return !p.within_s || t <= *p.within_s + 1e-9; }

}  // namespace

const char* VerdictWord(Verdict v) {
  switch (v) {
    case Verdict::kOpen: return "open";
    case Verdict::kPass: return "pass";
    case Verdict::kFail: return "FAIL";
    case Verdict::kNotJudged: return "not judged";
  }
  return "?";
}

std::string Describe(const Predicate& p) {
  std::string s = p.name;
  const auto add = [&s](std::string_view a, const std::string& b) {
    s.append(a);
    s.append(b);
  };
  if (p.side) add(" ", SideWord(*p.side));
  if (p.unum) add(" ", *p.unum ? std::to_string(*p.unum) : std::string("coach"));
  if (p.from) add(" from ", std::to_string(*p.from));
  if (p.to) add(" to ", std::to_string(*p.to));
  for (std::size_t i = 0; i < p.foul_kinds.size(); ++i) add(i ? ", " : " (", std::string(kFoulTypeNames[static_cast<std::size_t>(p.foul_kinds[i])]));
  if (!p.foul_kinds.empty()) s.append(")");
  if (p.area) add(" in ", p.area->text);
  for (std::size_t i = 0; i < p.except.size(); ++i) add(i ? " " : " but ", std::to_string(p.except[i]));
  for (std::size_t i = 0; i < p.modes.size(); ++i) add(i ? " " : " while ", std::string(ToWireString(p.modes[i])));
  if (p.within_s) add(" within ", Seconds(*p.within_s));
  if (p.kind == PredicateKind::kGameRunning) add(" until ", Seconds(p.until_s));
  return s;
}

Judge::Judge(const Scenario& scenario, const EngineAbilities& abilities, double contact_m)
    : scenario_(scenario), abilities_(abilities), contact_m_(contact_m), results_(scenario.expect.size()), state_(scenario.expect.size()) {
  for (std::size_t i = 0; i < scenario_.expect.size(); ++i) {
    const Predicate& p = scenario_.expect[i];
    if (p.kind == PredicateKind::kExitReported && !abilities_.processes) {
      Decide(i, Verdict::kNotJudged, "this engine runs no processes");
    } else if (p.kind == PredicateKind::kPass && (p.from || p.to) && !abilities_.pass_players) {
      Decide(i, Verdict::kNotJudged, "this engine does not know who passed to whom");
    } else if (p.kind == PredicateKind::kNoFoul) {
      std::vector<int> kinds = p.foul_kinds;
      if (kinds.empty()) {
        for (int k = 0; k < kFoulTypeCount; ++k) kinds.push_back(k);
      }
      for (int k : kinds) {
        if (!abilities_.foul_kinds[k]) {
          Decide(i, Verdict::kNotJudged, "this engine does not judge " + std::string(kFoulTypeNames[static_cast<std::size_t>(k)]));
          break;
        }
      }
    }
  }
}

void Judge::Decide(std::size_t i, Verdict v, std::string detail) {
  if (results_[i].verdict != Verdict::kOpen) return;
  results_[i] = {v, std::move(detail)};
}

void Judge::Observe(const Frame& f) {
  if (first_) {
    for (State& s : state_) s.score0 = f.score;
    first_ = false;
  }
  for (std::size_t i = 0; i < scenario_.expect.size(); ++i) {
    if (results_[i].verdict != Verdict::kOpen) continue;
    const Predicate& p = scenario_.expect[i];
    State& st = state_[i];
    const std::size_t side = p.side && *p.side == Side::kRight ? 1 : 0;
    const bool in_time = Within(p, f.t_s);
    const auto late = [&] { Decide(i, Verdict::kFail, "not by " + Seconds(*p.within_s)); };
    const auto is_player = [&](const RobotFrame& r) { return p.side && r.side == *p.side && (!p.unum || r.unum == *p.unum); };
    switch (p.kind) {
      case PredicateKind::kGoal:
        if (f.score[side] > st.score0[side] && in_time) {
          Decide(i, Verdict::kPass, "at " + Seconds(f.t_s));
        } else if (!in_time) {
          late();
        }
        break;
      case PredicateKind::kNoGoal:
        if (f.score[side] > st.score0[side]) {
          Decide(i, in_time ? Verdict::kFail : Verdict::kPass, in_time ? "a goal at " + Seconds(f.t_s) : "none by " + Seconds(*p.within_s));
        } else if (!in_time) {
          Decide(i, Verdict::kPass, "none by " + Seconds(*p.within_s));
        }
        break;
      case PredicateKind::kBallIn:
        if (f.ball_m && p.area->Contains(*f.ball_m) && in_time) {
          Decide(i, Verdict::kPass, "at " + Seconds(f.t_s) + ", ball " + At(*f.ball_m));
        } else if (!in_time) {
          late();
        }
        break;
      case PredicateKind::kBallNeverIn:
        if (f.ball_m && p.area->Contains(*f.ball_m) && in_time) Decide(i, Verdict::kFail, "ball " + At(*f.ball_m) + " at " + Seconds(f.t_s));
        if (!in_time) Decide(i, Verdict::kPass, "not by " + Seconds(*p.within_s));
        break;
      case PredicateKind::kNoFoul:
        for (const FoulEvent& e : f.fouls) {
          if (p.side && e.side != *p.side) continue;
          if (!p.foul_kinds.empty() && std::find(p.foul_kinds.begin(), p.foul_kinds.end(), e.type) == p.foul_kinds.end()) continue;
          if (!in_time) continue;
          Decide(i, Verdict::kFail,
                 std::string(kFoulTypeNames[static_cast<std::size_t>(e.type)]) + " by " + (e.unum ? Player(e.side, e.unum) : SideWord(e.side)) + " at " + Seconds(f.t_s));
        }
        if (!in_time) Decide(i, Verdict::kPass, "none by " + Seconds(*p.within_s));
        break;
      case PredicateKind::kTouchesBall:
        for (const auto& [s, u] : f.touches) {
          if (s == *p.side && (!p.unum || u == *p.unum) && in_time) Decide(i, Verdict::kPass, Player(s, u) + " at " + Seconds(f.t_s));
        }
        if (!in_time) late();
        break;
      case PredicateKind::kPass:
        for (const PassEvent& e : f.passes) {
          if (e.side != *p.side || (p.from && e.from != *p.from) || (p.to && e.to != *p.to) || !in_time) continue;
          Decide(i, Verdict::kPass, (e.from ? std::to_string(e.from) + " to " + std::to_string(e.to) + " " : std::string()) + "at " + Seconds(f.t_s));
        }
        if (!in_time) late();
        break;
      case PredicateKind::kStandsAgain:
        for (const RobotFrame& r : f.robots) {
          if (!is_player(r)) continue;
          if (r.down) {
            st.seen = true;
            st.since_s = -1.0;
          } else if (st.seen) {
            if (st.since_s < 0.0) st.since_s = f.t_s;
            if (f.t_s - st.since_s >= p.hold_s && in_time) Decide(i, Verdict::kPass, "up from " + Seconds(st.since_s));
          }
        }
        if (!in_time) Decide(i, Verdict::kFail, st.seen ? "still down at " + Seconds(*p.within_s) : "never down");
        break;
      case PredicateKind::kReaches:
        for (const RobotFrame& r : f.robots) {
          if (is_player(r) && p.area->Contains(r.position_m) && in_time) Decide(i, Verdict::kPass, Player(r.side, r.unum) + " at " + Seconds(f.t_s));
        }
        if (!in_time) late();
        break;
      case PredicateKind::kKeepsOut:
        if (!in_time) {
          Decide(i, Verdict::kPass, "kept out until " + Seconds(*p.within_s));
          break;
        }
        if (!p.modes.empty() && std::find(p.modes.begin(), p.modes.end(), f.mode) == p.modes.end()) break;
        for (const RobotFrame& r : f.robots) {
          if (r.side != *p.side || std::find(p.except.begin(), p.except.end(), r.unum) != p.except.end()) continue;
          if (p.area->Contains(r.position_m)) {
            Decide(i, Verdict::kFail, Player(r.side, r.unum) + " at " + At(r.position_m) + " at " + Seconds(f.t_s) + " (" + std::string(ToWireString(f.mode)) + ")");
          }
        }
        break;
      case PredicateKind::kNoContact: {
        if (!in_time) {
          Decide(i, Verdict::kPass, "none by " + Seconds(*p.within_s));
          break;
        }
        const double d = p.contact_m.value_or(contact_m_);
        for (const RobotFrame& a : f.robots) {
          if (!is_player(a)) continue;
          for (const RobotFrame& b : f.robots) {
            if (b.side == a.side || (a.position_m - b.position_m).norm() >= d) continue;
            Decide(i, Verdict::kFail, Player(a.side, a.unum) + " and " + Player(b.side, b.unum) + " at " + Seconds(f.t_s));
          }
        }
        break;
      }
      case PredicateKind::kGameRunning:
        if (f.t_s >= p.until_s - 1e-9) Decide(i, Verdict::kPass, "at " + Seconds(f.t_s));
        break;
      case PredicateKind::kExitReported:
        break;  // at Finish
      case PredicateKind::kNotMoved: {
        if (!in_time) {
          Decide(i, Verdict::kPass, "none by " + Seconds(*p.within_s));
          break;
        }
        if (f.t_s - last_t_ > kMaxJumpGapS) break;
        for (const RobotFrame& r : f.robots) {
          if (!is_player(r)) continue;
          for (const RobotFrame& b : last_robots_) {
            if (b.side != r.side || b.unum != r.unum) continue;
            const double d = (r.position_m - b.position_m).norm();
            if (d > p.jump_m) Decide(i, Verdict::kFail, Player(r.side, r.unum) + " moved " + Fixed2(d) + " m at " + Seconds(f.t_s) + " (" + std::string(ToWireString(f.mode)) + ")");
          }
        }
        break;
      }
    }
  }
  last_t_ = f.t_s;
  last_robots_ = f.robots;
}

bool Judge::AllDecided() const {
  for (std::size_t i = 0; i < results_.size(); ++i) {
    const PredicateKind k = scenario_.expect[i].kind;
    if (k == PredicateKind::kExitReported && results_[i].verdict == Verdict::kOpen) return false;
    if (results_[i].verdict == Verdict::kOpen) return false;
  }
  return true;
}

void Judge::Finish(double end_s, const std::vector<ExitRecord>& exits) {
  for (std::size_t i = 0; i < scenario_.expect.size(); ++i) {
    if (results_[i].verdict != Verdict::kOpen) continue;
    const Predicate& p = scenario_.expect[i];
    switch (p.kind) {
      case PredicateKind::kNoGoal:
      case PredicateKind::kBallNeverIn:
      case PredicateKind::kNoFoul:
      case PredicateKind::kKeepsOut:
      case PredicateKind::kNoContact:
      case PredicateKind::kNotMoved:
        // A "never" holds if the run lasted as long as it asks.
        if (p.within_s && end_s + 1e-9 < *p.within_s) {
          Decide(i, Verdict::kFail, "the run ended at " + Seconds(end_s) + ", before " + Seconds(*p.within_s));
        } else {
          Decide(i, Verdict::kPass, "none in " + Seconds(end_s));
        }
        break;
      case PredicateKind::kGameRunning:
        Decide(i, Verdict::kFail, "the game stopped at " + Seconds(end_s));
        break;
      case PredicateKind::kExitReported: {
        const auto it = std::find_if(exits.begin(), exits.end(), [&](const ExitRecord& e) { return e.side == *p.side && e.unum == *p.unum; });
        if (it != exits.end() && !it->problem.empty()) {
          Decide(i, Verdict::kPass, "reported " + it->problem + " at " + Seconds(it->at_s));
        } else {
          Decide(i, Verdict::kFail, "the record reports no exit of " + (*p.unum ? Player(*p.side, *p.unum) : SideWord(*p.side) + " coach"));
        }
        break;
      }
      default:
        Decide(i, Verdict::kFail, "not by the end of the run at " + Seconds(end_s));
        break;
    }
  }
}

bool Judge::Passed() const {
  return std::none_of(results_.begin(), results_.end(), [](const PredicateResult& r) { return r.verdict == Verdict::kFail || r.verdict == Verdict::kOpen; });
}

std::vector<std::string> Judge::Lines() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < results_.size(); ++i) {
    out.push_back(Describe(scenario_.expect[i]) + ": " + VerdictWord(results_[i].verdict) + (results_[i].detail.empty() ? "" : " (" + results_[i].detail + ")"));
  }
  return out;
}

}  // namespace nomo::scenario
