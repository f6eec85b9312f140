// The team strategy on hand-made 2D states: one ball player, the same assignment from every
// team-mate's view of the same state, the set plays and legal distances, markers, the goalie; and the
// ball decisions: shots when the goal is open, no kick under pressure, a dribble away from it, a pass
// that reaches a team-mate.

#include "nomo/strategy/team_play.h"

#include <set>

#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "nomo/field2d/world_state.h"
#include "nomo/strategy/ball_decision.h"

namespace nomo::strategy {
namespace {

class TeamPlayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = NOMO_CONFIG_DIR;
    field_ = *LoadFieldGeometry(dir + "/field.toml");
    team_ = *LoadTeamConfig(dir + "/team.toml");
    auto f = LoadFormationSet(dir + "/formations", field_);
    ASSERT_TRUE(f) << f.error().message;
    formations_ = *f;
    auto s = LoadSetPlays(dir + "/setplays.toml");
    ASSERT_TRUE(s) << s.error().message;
    set_plays_ = *s;
    auto m = field2d::LoadField2dModel(dir + "/field2d.toml");
    ASSERT_TRUE(m) << m.error().message;
    model_ = *m;
    limits_.max_forward_m_s = 0.6;
    limits_.max_turn_rad_s = 1.5;
  }

  // Our team (left) in its kick-off positions shifted by `shift`, and `opponents` of the right team.
  field2d::State2d Team(const Eigen::Vector2d& ball, const std::vector<Eigen::Vector2d>& opponents = {}) const {
    field2d::State2d s;
    s.ball.position_m = ball;
    for (int u = 1; u <= kMaxUniformNumber; ++u) {
      const PlayerSlot& p = team_.players[static_cast<std::size_t>(u)];
      s.robots.push_back({Side::kLeft, u, p.robot_type, Pose2(p.home_m, 0.0)});
    }
    int unum = 2;
    for (const Eigen::Vector2d& o : opponents) s.robots.push_back({Side::kRight, unum++, 0, Pose2(o, kPi)});
    return s;
  }

  Intent Decide(const field2d::State2d& s, std::size_t index, PlayMode mode, TeamPicture* pic = nullptr, TeamMemory* memory = nullptr) const {
    GameState game;
    game.play_mode = mode;
    const WorldState w = field2d::ToWorldState(s, index, game);
    const DecisionContext d{field_, team_, limits_, StrategyKind::kPlay};
    const TeamContext c{d, formations_, set_plays_, model_, s.robots[index].type};
    TeamMemory fresh;
    return TeamDecide(w, c, memory ? *memory : fresh, pic);
  }

  std::vector<BallAction> Actions(const field2d::State2d& s, std::size_t index) const {
    GameState game;
    game.play_mode = PlayMode::kPlayOn;
    return ScoreBallActions(field2d::ToWorldState(s, index, game), field_, team_, model_, s.robots[index].type);
  }

  FieldGeometry field_;
  TeamConfig team_;
  FormationSet formations_;
  SetPlays set_plays_;
  field2d::Field2dModel model_;
  LocomotionLimits limits_;
};

TEST_F(TeamPlayTest, EveryTeamMateComputesTheSameAssignmentWithOneBallPlayer) {
  const field2d::State2d s = Team({-3.0, 2.0}, {{2.0, 0.0}, {4.0, 3.0}});
  std::vector<TeamPicture> pictures;
  int ball_players = 0;
  for (std::size_t i = 1; i < 11; ++i) {  // the field players
    TeamPicture pic;
    const Intent intent = Decide(s, i, PlayMode::kPlayOn, &pic);
    pictures.push_back(pic);
    ball_players += intent.plays_ball;
    EXPECT_EQ(intent.plays_ball, pic.my_target == 0);
  }
  EXPECT_EQ(ball_players, 1);
  for (const TeamPicture& p : pictures) {
    EXPECT_EQ(p.target_of, pictures.front().target_of);
    std::set<int> targets(p.target_of.begin(), p.target_of.end());
    EXPECT_EQ(targets.size(), 10u);  // a permutation
  }
  // The ball player is the one who reaches the ball first: number 7 at (-5, 0).
  EXPECT_EQ(pictures.front().target_of[7 - 2], 0);
}

TEST_F(TeamPlayTest, TheAssignmentKeepsItsRolesWhenNothingChanges) {
  field2d::State2d s = Team({-3.0, 2.0});
  TeamMemory memory;
  TeamPicture first, later;
  (void)Decide(s, 6, PlayMode::kPlayOn, &first, &memory);
  // A team-mate a little nearer to a spot than the one holding it does not take it over.
  s.robots[4].pose = Pose2(s.robots[4].pose.translation() + Eigen::Vector2d(0.1, 0.05), 0.0);
  (void)Decide(s, 6, PlayMode::kPlayOn, &later, &memory);
  EXPECT_EQ(first.target_of, later.target_of);
}

TEST_F(TeamPlayTest, AtTheirSetPiecesEveryoneKeepsTheDistance) {
  const field2d::State2d s = Team({-6.0, 4.0}, {{-5.5, 4.0}});
  for (std::size_t i = 1; i < 11; ++i) {
    TeamPicture pic;
    const Intent intent = Decide(s, i, PlayMode::kKickInRight, &pic);
    EXPECT_FALSE(intent.plays_ball);
    ASSERT_EQ(intent.kind, Intent::Kind::kGoTo);
    EXPECT_GE((intent.target_in_team.translation() - s.ball.position_m).norm(), set_plays_.their_distance_m - 1e-9) << "player " << i + 1;
  }
}

TEST_F(TeamPlayTest, OurKickInIsASetPlayToAReceiver) {
  const field2d::State2d s = Team({-2.0, 10.0});
  int takers = 0, receivers = 0;
  for (std::size_t i = 1; i < 11; ++i) {
    TeamPicture pic;
    const Intent intent = Decide(s, i, PlayMode::kKickInLeft, &pic);
    if (intent.plays_ball) {
      ++takers;
      EXPECT_EQ(intent.kind, Intent::Kind::kKick);
      EXPECT_LT((intent.ball_target_in_team_m - (s.ball.position_m + set_plays_.kick_in.kick_to_m)).norm(), 1e-9);
    }
    if (pic.my_target == 1) {
      ++receivers;
      EXPECT_STREQ(pic.role_names[1], "receiver");
      EXPECT_LT((intent.target_in_team.translation() - (s.ball.position_m + set_plays_.kick_in.receiver_at_m)).norm(), 1e-9);
    }
  }
  EXPECT_EQ(takers, 1);
  EXPECT_EQ(receivers, 1);
}

TEST_F(TeamPlayTest, AtOurKickOffTheTakerPlaysTheBallAndPassesIt) {
  field2d::State2d s = Team({0.0, 0.0});
  s.robots[team_.kickoff_taker - 1].pose = Pose2(-0.5, 0.0, 0.0);
  const Intent taker = Decide(s, team_.kickoff_taker - 1, PlayMode::kKickOffLeft);
  EXPECT_TRUE(taker.plays_ball);
  EXPECT_EQ(taker.kind, Intent::Kind::kKick);
  EXPECT_LT((taker.ball_target_in_team_m - set_plays_.kick_off.kick_to_m).norm(), 1e-9);
  // Nobody else goes to the ball; everyone stays in the own half.
  for (std::size_t i = 1; i < 11; ++i) {
    if (static_cast<int>(i) + 1 == team_.kickoff_taker) continue;
    const Intent other = Decide(s, i, PlayMode::kKickOffLeft);
    EXPECT_FALSE(other.plays_ball);
    EXPECT_LE(other.target_in_team.x(), 0.0);
  }
}

TEST_F(TeamPlayTest, InDefenceMarkersCoverTheOpponentsNearestOurGoal) {
  // They have the ball at midfield; two of theirs wait near our area.
  const field2d::State2d s = Team({-1.0, 0.0}, {{-0.6, 0.0}, {-10.0, 3.0}, {-9.0, -4.0}, {-4.0, 6.0}});
  TeamPicture pic;
  (void)Decide(s, 3, PlayMode::kPlayOn, &pic);
  EXPECT_EQ(pic.situation, Situation::kDefence);
  int markers = 0;
  for (int t = 0; t < kFormationSpots; ++t) {
    if (std::string(pic.role_names[static_cast<std::size_t>(t)]) != "marker") continue;
    ++markers;
    const Eigen::Vector2d m = pic.targets[static_cast<std::size_t>(t)];
    const double to_a = (m - Eigen::Vector2d(-10.0, 3.0)).norm(), to_b = (m - Eigen::Vector2d(-9.0, -4.0)).norm();
    EXPECT_NEAR(std::min(to_a, to_b), team_.play.marker_gap_m, 1e-9);
    EXPECT_LT(m.x(), std::min(-9.0, -10.0) + 1.0);  // goal side of its opponent
  }
  EXPECT_EQ(markers, 2);
}

TEST_F(TeamPlayTest, TheGoalieKeepsToTheLineFromTheGoalToTheBall) {
  for (const Eigen::Vector2d& ball : {Eigen::Vector2d(-8.0, 6.0), Eigen::Vector2d(-13.0, -4.0), Eigen::Vector2d(0.0, 0.0)}) {
    const field2d::State2d s = Team(ball);
    const Intent g = Decide(s, 0, PlayMode::kPlayOn);
    ASSERT_EQ(g.kind, Intent::Kind::kGoTo);
    const Eigen::Vector2d goal(-15.0, 0.0), spot = g.target_in_team.translation();
    // On its line in front of the goal (never back in the goal mouth), towards the ball, inside the posts.
    EXPECT_NEAR(spot.x(), goal.x() + team_.goalie_line_offset_m, 1e-9);
    const Eigen::Vector2d a = (spot - goal).normalized(), b = (s.ball.position_m - goal).normalized();
    EXPECT_GT(a.dot(b), std::abs(spot.y()) < field_.goal_width_m * team_.goalie_max_fraction - 1e-6 ? 0.999 : 0.5);
    EXPECT_LT(std::abs(spot.y()), field_.goal_width_m / 2.0);
  }
}

TEST_F(TeamPlayTest, AnOpenGoalIsShotAt) {
  field2d::State2d s;
  s.ball.position_m = Eigen::Vector2d(13.2, 0.3);  // within the kick's reach of the goal
  s.robots.push_back({Side::kLeft, 9, 0, Pose2(12.9, 0.3, 0.0)});
  s.robots.push_back({Side::kRight, 5, 0, Pose2(-5.0, 0.0, kPi)});
  const std::vector<BallAction> a = Actions(s, 0);
  EXPECT_EQ(a.front().kind, BallAction::Kind::kShot) << BallActionName(a.front().kind);
  EXPECT_GT(a.front().value, 0.5);
  EXPECT_EQ(a.front().target_m.x(), field_.HalfLength());
}

TEST_F(TeamPlayTest, UnderPressureThereIsNoKickAndTheDribbleGoesAwayFromIt) {
  field2d::State2d s;
  s.ball.position_m = Eigen::Vector2d(0.0, 0.0);
  s.robots.push_back({Side::kLeft, 9, 0, Pose2(-0.3, 0.0, 0.0)});
  s.robots.push_back({Side::kRight, 5, 0, Pose2(1.2, 1.2, -kPi / 2)});  // ahead, to the left
  const std::vector<BallAction> a = Actions(s, 0);
  for (const BallAction& x : a) EXPECT_EQ(x.kind, BallAction::Kind::kDribble) << BallActionName(x.kind);
  EXPECT_LT(a.front().target_m.y(), 0.0);  // to the right, away from it
  EXPECT_GT(a.front().target_m.x(), 0.0);  // still forward
}

TEST_F(TeamPlayTest, AFreeTeamMateWithinTheKicksReachIsPassedTo) {
  field2d::State2d s;
  const double reach = field2d::TypeOf(model_, 0).kick_distance_m;
  s.ball.position_m = Eigen::Vector2d(-6.0, 0.0);
  s.robots.push_back({Side::kLeft, 9, 0, Pose2(-6.3, 0.0, 0.0)});
  s.robots.push_back({Side::kLeft, 10, 0, Pose2(-6.0 + reach, 0.5, kPi)});
  s.robots.push_back({Side::kRight, 5, 0, Pose2(6.0, 5.0, kPi)});
  const std::vector<BallAction> a = Actions(s, 0);
  bool pass = false;
  for (const BallAction& x : a) {
    if (x.kind != BallAction::Kind::kPass) continue;
    pass = true;
    EXPECT_EQ(x.receiver_unum, 10);
    EXPECT_TRUE(x.safe);
  }
  EXPECT_TRUE(pass);
  // With an opponent standing between them the pass is not safe.
  s.robots.push_back({Side::kRight, 6, 0, Pose2(-6.0 + 0.6 * reach, 0.3, kPi)});
  for (const BallAction& x : Actions(s, 0)) {
    if (x.kind == BallAction::Kind::kPass) {
      EXPECT_NE(x.receiver_unum, 10) << "a pass through an opponent";
    }
  }
}

TEST_F(TeamPlayTest, AKickIsNeverChosenBeyondTheRobotsReach) {
  field2d::State2d s;
  s.ball.position_m = Eigen::Vector2d(-8.0, 0.0);
  s.robots.push_back({Side::kLeft, 9, 0, Pose2(-8.3, 0.0, 0.0)});
  s.robots.push_back({Side::kLeft, 10, 0, Pose2(4.0, 0.0, kPi)});  // 12 m away: no kick reaches it
  for (const BallAction& x : Actions(s, 0)) {
    if (x.kind == BallAction::Kind::kPass) ADD_FAILURE() << "a 12 m pass with a kick of " << field2d::TypeOf(model_, 0).kick_distance_m << " m";
    if (x.kind == BallAction::Kind::kShot) {
      EXPECT_LE(x.value, 0.5) << "a shot from 23 m";
    }
  }
}

// A team-mate nobody knows of takes what is left, and does not freeze the others' roles: a player
// moved next to another spot takes it over.
TEST_F(TeamPlayTest, AnUnknownTeamMateDoesNotFreezeTheRoles) {
  field2d::State2d s = Team({-3.0, 2.0});
  s.robots.erase(s.robots.begin() + 4);  // number 5 is unknown to everyone
  TeamMemory memory;
  TeamPicture first, later;
  (void)Decide(s, 5, PlayMode::kPlayOn, &first, &memory);  // number 7's view (index 5 after the erase)
  EXPECT_EQ(first.target_of[7 - 2], 0);                    // it plays the ball
  // Number 11 walks far over to number 8's spot; the two swap.
  const int spot8 = first.target_of[8 - 2];
  const Eigen::Vector2d to = first.targets[static_cast<std::size_t>(spot8)];
  for (auto& r : s.robots) {
    if (r.unum == 11) r.pose = Pose2(to + Eigen::Vector2d(0.1, 0.0), 0.0);
  }
  (void)Decide(s, 5, PlayMode::kPlayOn, &later, &memory);
  EXPECT_EQ(later.target_of[11 - 2], spot8);
}

TEST_F(TeamPlayTest, ManyMarkersAndOpponentsDoNotOverrunTheTargets) {
  TeamConfig team = team_;
  team.play.markers = 8;
  std::vector<Eigen::Vector2d> opponents = {{-0.6, 0.0}};
  for (int k = 0; k < 9; ++k) opponents.emplace_back(-12.0 + k, -4.0 + k);
  const field2d::State2d s = Team({-1.0, 0.0}, opponents);
  GameState game;
  game.play_mode = PlayMode::kPlayOn;
  const WorldState w = field2d::ToWorldState(s, 3, game);
  const DecisionContext d{field_, team, limits_, StrategyKind::kPlay};
  const TeamContext c{d, formations_, set_plays_, model_, 2};
  TeamMemory memory;
  const TeamPicture pic = Picture(w, c, memory);
  std::set<int> targets(pic.target_of.begin(), pic.target_of.end());
  EXPECT_EQ(targets.size(), 10u);
  for (const Eigen::Vector2d& t : pic.targets) EXPECT_TRUE(t.allFinite());
}

TEST_F(TeamPlayTest, AnAbsentKickOffTakerIsReplaced) {
  field2d::State2d s = Team({0.0, 0.0});
  s.robots.erase(s.robots.begin() + (team_.kickoff_taker - 1));  // the taker is gone
  int ball_players = 0;
  for (std::size_t i = 1; i < s.robots.size(); ++i) ball_players += Decide(s, i, PlayMode::kKickOffLeft).plays_ball;
  EXPECT_EQ(ball_players, 1);
}

// The ball in our area next to the goalie: the goalie clears it, and no field player goes for it too.
TEST_F(TeamPlayTest, TheGoalieClearsAloneInItsArea) {
  field2d::State2d s = Team({-14.0, 1.0});
  s.robots[0].pose = Pose2(-14.2, 0.2, 0.0);  // the goalie, 0.8 m from the ball
  int field_players = 0;
  for (std::size_t i = 1; i < 11; ++i) field_players += Decide(s, i, PlayMode::kPlayOn).plays_ball;
  EXPECT_EQ(field_players, 0);
  const Intent g = Decide(s, 0, PlayMode::kPlayOn);
  EXPECT_TRUE(g.plays_ball);
  EXPECT_EQ(g.kind, Intent::Kind::kKick);
}

// A coach's plan that makes a field player the ball player while the goalie is about to clear the
// ball from our area: the field player leaves it to the goalie (its own view wins), and with the
// ball in midfield it follows the plan and plays it.
TEST_F(TeamPlayTest, APlansBallPlayerLeavesTheBallToTheGoalieAboutToClear) {
  field2d::State2d s = Team({-14.0, 1.0});
  s.robots[0].pose = Pose2(-14.2, 0.2, 0.0);  // the goalie, 0.8 m from the ball
  const std::size_t me = 4;                      // number 5
  CoachPlan plan;
  plan.situation = "defence";
  plan.ball_player = s.robots[me].unum;
  plan.role[static_cast<std::size_t>(plan.ball_player)] = "ball";
  plan.target_m[static_cast<std::size_t>(plan.ball_player)] = s.ball.position_m;
  GameState game;
  game.play_mode = PlayMode::kPlayOn;
  const DecisionContext d{field_, team_, limits_, StrategyKind::kPlay};
  const TeamContext c{d, formations_, set_plays_, model_, s.robots[me].type};
  TeamMemory memory;
  const Intent near_goalie = TeamDecide(field2d::ToWorldState(s, me, game), c, memory, nullptr, &plan);
  EXPECT_FALSE(near_goalie.plays_ball);
  EXPECT_TRUE(memory.followed_plan);
  EXPECT_EQ(memory.role, "support");
  s.ball.position_m = Eigen::Vector2d(0.0, 1.0);
  plan.target_m[static_cast<std::size_t>(plan.ball_player)] = s.ball.position_m;
  const Intent midfield = TeamDecide(field2d::ToWorldState(s, me, game), c, memory, nullptr, &plan);
  EXPECT_TRUE(midfield.plays_ball);
  EXPECT_EQ(memory.role, "ball");
}

// Pass then shot: out of shooting range, with a free team-mate within a kick of the ball and in range
// of an open goal, the pass (for the shot it sets up) beats every dribble.
TEST_F(TeamPlayTest, APassThatSetsUpAShotIsChosen) {
  field2d::State2d s;
  const double reach = field2d::TypeOf(model_, 0).kick_distance_m;
  // The ball a kick and a half from the goal, off to the side; the team-mate a kick away, within a
  // kick of the goal mouth.
  s.ball.position_m = Eigen::Vector2d(15.0 - 1.6 * reach, 1.5);
  s.robots.push_back({Side::kLeft, 9, 0, Pose2(s.ball.position_m - Eigen::Vector2d(0.3, 0.0), 0.0)});
  s.robots.push_back({Side::kLeft, 10, 0, Pose2(15.0 - 0.75 * reach, 0.3, kPi)});
  s.robots.push_back({Side::kRight, 5, 0, Pose2(-10.0, 0.0, kPi)});
  const std::vector<BallAction> a = Actions(s, 0);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a.front().kind, BallAction::Kind::kPass) << BallActionName(a.front().kind) << " " << a.front().value;
  EXPECT_EQ(a.front().receiver_unum, 10);
  EXPECT_GT(a.front().value, 0.5);
  // Without the chain the same pass is worth only where it ends, less than the shot it sets up.
  TeamConfig no_chain = team_;
  no_chain.ball.chain_discount = 0.0;
  GameState game;
  game.play_mode = PlayMode::kPlayOn;
  const std::vector<BallAction> b = ScoreBallActions(field2d::ToWorldState(s, 0, game), field_, no_chain, model_, 0);
  double best_pass = -1e9;
  for (const BallAction& x : b) {
    if (x.kind == BallAction::Kind::kPass) best_pass = std::max(best_pass, x.value);
  }
  EXPECT_LT(best_pass, a.front().value - 0.005);
}

// A ball between the goalie and its goal line: the goalie does not kick it from there (walking round
// it would push it in) but goes between it and the goal first.
TEST_F(TeamPlayTest, TheGoalieGetsBetweenTheBallAndTheGoalBeforeClearing) {
  field2d::State2d s = Team({-14.5, 0.3});
  s.robots[0].pose = Pose2(-13.6, 0.3, kPi);  // out in front of the ball
  const Intent g = Decide(s, 0, PlayMode::kPlayOn);
  ASSERT_EQ(g.kind, Intent::Kind::kGoTo);
  EXPECT_LT(g.target_in_team.x(), -14.5);  // nearer the goal line than the ball
  EXPECT_GT(g.target_in_team.x(), -15.0);
}

}  // namespace
}  // namespace nomo::strategy
