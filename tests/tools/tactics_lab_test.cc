// The tactics lab: teams as data with errors that name the key, whole 2D games of the real strategy
// deterministic for their seed whatever the number of workers, the tournament's statistics, and the
// tuner's edits of a team file.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "lab/game2d.h"
#include "lab/team_spec.h"
#include "lab/tournament.h"
#include "lab/tuning.h"

namespace nomo::tactics {
namespace {

namespace fs = std::filesystem;
const std::string kConfig = NOMO_CONFIG_DIR;

std::string Read(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class TacticsLabTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto w = LoadLabWorld(kConfig);
    ASSERT_TRUE(w) << w.error().message;
    world_ = *w;
    dir_ = fs::temp_directory_path() / ("nomo_tactics_lab_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  TeamSpec Team(const std::string& name) {
    auto t = LoadTeam(name, kConfig, world_.field);
    EXPECT_TRUE(t) << t.error().message;
    return t ? *t : TeamSpec{};
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  LabWorld world_;
  fs::path dir_;
};

TEST_F(TacticsLabTest, BuiltInTeamsFoldersAndFilesLoadWithTheirStrategy) {
  EXPECT_EQ(Team("nomo").kind, strategy::StrategyKind::kPlay);
  EXPECT_EQ(Team("simple").kind, strategy::StrategyKind::kSimple);
  EXPECT_EQ(Team("chase").kind, strategy::StrategyKind::kChase);
  // A folder whose team file says simple, with a changed threshold: read as it says.
  std::string text = Read(kConfig + "/team.toml");
  text.replace(text.find("strategy_kind = \"play\""), 22, "strategy_kind = \"simple\"");
  Write("mine/team.toml", text);
  const TeamSpec folder = Team((dir_ / "mine").string());
  EXPECT_EQ(folder.kind, strategy::StrategyKind::kSimple);
  EXPECT_EQ(folder.team_file, (dir_ / "mine" / "team.toml").string());
  // The file itself names the same team.
  EXPECT_EQ(Team((dir_ / "mine" / "team.toml").string()).kind, strategy::StrategyKind::kSimple);
}

TEST_F(TacticsLabTest, TheShippedTunedDefenceLoadsAsTheTeamWithItsFiveKeysChanged) {
  const TeamSpec defence = Team(kConfig + "/../docs/tuning/tactics/defence");
  const TeamSpec nomo = Team("nomo");
  EXPECT_EQ(defence.kind, strategy::StrategyKind::kPlay);
  EXPECT_EQ(defence.team.play.markers, 6);
  EXPECT_NEAR(defence.team.play.mark_max_x_m, -9.95, 0.01);
  EXPECT_NE(defence.team.play.support_behind_m, nomo.team.play.support_behind_m);
  EXPECT_EQ(defence.team.play.goalie_out_m, nomo.team.play.goalie_out_m);  // the rest is the team's
  EXPECT_EQ(defence.team.kickoff_taker, nomo.team.kickoff_taker);
}

TEST_F(TacticsLabTest, ABadTeamIsRefusedNamingTheKeyOrThePlace) {
  std::string text = Read(kConfig + "/team.toml");
  std::string bad = text;
  bad.replace(bad.find("lurk_ahead_m = 2.0"), 18, "lurk_ahead_m = 99.0");
  auto t = LoadTeam(Write("bad/team.toml", bad), kConfig, world_.field);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("team_play.lurk_ahead_m"), std::string::npos) << t.error().message;
  bad = text;
  bad.replace(bad.find("strategy_kind = \"play\""), 22, "strategy_kind = \"rush\"");
  t = LoadTeam(Write("kind/team.toml", bad), kConfig, world_.field);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("strategy_kind"), std::string::npos) << t.error().message;
  bad = text + "\n[team_play_typo]\nx = 1\n";
  t = LoadTeam(Write("typo/team.toml", bad), kConfig, world_.field);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("team_play_typo"), std::string::npos) << t.error().message;
  t = LoadTeam((dir_ / "nowhere").string(), kConfig, world_.field);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("nowhere"), std::string::npos);
  fs::create_directories(dir_ / "empty");
  t = LoadTeam((dir_ / "empty").string(), kConfig, world_.field);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("team.toml"), std::string::npos);
}

TEST_F(TacticsLabTest, AGameIsAWholeGameDeterministicForItsSeed) {
  const TeamSpec nomo = Team("nomo"), chase = Team("chase");
  LabOptions o;
  auto a = PlayGame(world_, nomo, chase, 7, o);
  auto b = PlayGame(world_, nomo, chase, 7, o);
  auto c = PlayGame(world_, nomo, chase, 8, o);
  ASSERT_TRUE(a && b && c);
  EXPECT_NEAR(a->match.game_time_s, 2.0 * world_.rules.half_time_s, 0.021);
  EXPECT_EQ(a->match.steps, b->match.steps);
  EXPECT_EQ(a->match.score_left, b->match.score_left);
  EXPECT_EQ(a->match.score_right, b->match.score_right);
  EXPECT_EQ(a->match.touches, b->match.touches);
  EXPECT_EQ(a->match.falls, b->match.falls);
  EXPECT_EQ(a->kicks, b->kicks);
  // Another seed is another game (the views' noise, the kicks and the falls are drawn from it).
  EXPECT_TRUE(a->match.touches != c->match.touches || a->match.falls != c->match.falls);
  // Our kick-off's taker kicks (its line-up waited out on the ball), and the game is played: the ball
  // is touched by both teams, the chase team piles in and is moved off by the touching rule.
  EXPECT_GE(a->kicks[0], 1);
  EXPECT_GT(a->match.touches[0], 100);
  EXPECT_GT(a->match.touches[1], 100);
  EXPECT_GT(a->match.touching_fouls[1], a->match.touching_fouls[0]);
}

TEST_F(TacticsLabTest, WithoutNoiseTheViewIsExactAndTheGameDiffers) {
  const TeamSpec nomo = Team("nomo");
  LabOptions noisy, exact;
  exact.noise = false;
  auto a = PlayGame(world_, nomo, nomo, 3, noisy);
  auto b = PlayGame(world_, nomo, nomo, 3, exact);
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->match.touches, b->match.touches);
}

TEST_F(TacticsLabTest, ATournamentsGamesDoNotDependOnTheWorkers) {
  const TeamSpec simple = Team("simple"), chase = Team("chase");
  TournamentOptions o;
  o.games = 4;
  o.first_seed = 11;
  o.workers = 1;
  int calls = 0;
  o.progress = [&](int done, int total) {
    ++calls;
    EXPECT_LE(done, total);
  };
  auto one = RunTournament(world_, simple, chase, o);
  o.workers = 3;
  o.progress = nullptr;
  auto three = RunTournament(world_, simple, chase, o);
  ASSERT_TRUE(one && three);
  EXPECT_EQ(calls, 4);
  ASSERT_EQ(one->size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ((*one)[i].seed, 11 + i);
    EXPECT_EQ((*one)[i].seed, (*three)[i].seed);
    EXPECT_EQ((*one)[i].match.score_left, (*three)[i].match.score_left);
    EXPECT_EQ((*one)[i].match.score_right, (*three)[i].match.score_right);
    EXPECT_EQ((*one)[i].match.touches, (*three)[i].match.touches);
  }
  o.games = 0;
  EXPECT_FALSE(RunTournament(world_, simple, chase, o));
}

TEST(TournamentSummaryTest, CountsAndIntervalsAreTheTextbooksOnes) {
  // Goal differences +2, 0, -1, +1, +1, 0, +3, -1 (mean 0.625).
  const int scores[][2] = {{2, 0}, {1, 1}, {0, 1}, {1, 0}, {2, 1}, {0, 0}, {3, 0}, {1, 2}};
  std::vector<GameResult> games;
  for (const auto& s : scores) {
    GameResult g;
    g.match.score_left = s[0];
    g.match.score_right = s[1];
    games.push_back(g);
  }
  const TournamentSummary s = Summarise(games);
  EXPECT_EQ(s.games, 8);
  EXPECT_EQ(s.wins, 4);
  EXPECT_EQ(s.draws, 2);
  EXPECT_EQ(s.losses, 2);
  EXPECT_EQ(s.goals_for, 10);
  EXPECT_EQ(s.goals_against, 5);
  EXPECT_DOUBLE_EQ(s.mean_goal_difference, 0.625);
  // Sample sd of {2, 0, -1, 1, 1, 0, 3, -1}: sqrt(13.875 / 7).
  EXPECT_NEAR(s.sd_goal_difference, std::sqrt(13.875 / 7.0), 1e-12);
  const double half = 2.365 * s.sd_goal_difference / std::sqrt(8.0);
  EXPECT_NEAR(s.t_low, 0.625 - half, 1e-9);
  EXPECT_NEAR(s.t_high, 0.625 + half, 1e-9);
  // The bootstrap interval holds the mean, lies within the data's range and is narrower than the
  // t interval's tails allow for so few games.
  EXPECT_LT(s.bootstrap_low, 0.625);
  EXPECT_GT(s.bootstrap_high, 0.625);
  EXPECT_GE(s.bootstrap_low, -1.0);
  EXPECT_LE(s.bootstrap_high, 3.0);
  // n = ((1.96 + 0.84) sd / mean)^2
  const double k = (1.959964 + 0.841621) * s.sd_goal_difference / 0.625;
  EXPECT_EQ(s.games_needed, static_cast<long>(std::ceil(k * k)));
  // All draws: no spread, no games to need.
  std::vector<GameResult> draws(5);
  EXPECT_EQ(Summarise(draws).games_needed, 0);
  EXPECT_DOUBLE_EQ(Summarise(draws).bootstrap_low, 0.0);
  EXPECT_NEAR(StudentT975(1000), 1.962, 1e-3);
}

TEST(TournamentSummaryTest, ThePairedDifferenceIsSeedBySeed) {
  std::vector<GameResult> a(4), b(4);
  const int gd_a[] = {-1, 0, -2, 0}, gd_b[] = {0, 0, -1, 1};  // b better by 1, 0, 1, 1
  for (std::size_t i = 0; i < 4; ++i) {
    a[i].seed = b[i].seed = i + 1;
    a[i].match.score_right = -gd_a[i];
    b[i].match.score_left = std::max(gd_b[i], 0);
    b[i].match.score_right = std::max(-gd_b[i], 0);
  }
  auto d = Paired(a, b);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->games, 4);
  EXPECT_DOUBLE_EQ(d->mean, 0.75);
  EXPECT_LE(d->bootstrap_low, 0.75);
  EXPECT_GE(d->bootstrap_high, 0.75);
  EXPECT_GE(d->bootstrap_low, 0.0);  // no resample can do worse than all zeros
  b[2].seed = 99;
  EXPECT_FALSE(Paired(a, b));
  EXPECT_FALSE(Paired(a, std::vector<GameResult>(3)));
}

TEST(TuningTextTest, AKeyIsEditedInItsOwnTableOnlyAndTheCommentStays) {
  const std::string text =
      "name = \"T\"\n[strategy]\ntouch_line_margin_m = 0.5     # formation spots\n"
      "[ball_decision]\ntouch_line_margin_m = 0.6   # dribbles\nshot_points = 3\n[[player]]\nunum = 1\n";
  auto v = TomlNumber(text, "ball_decision", "touch_line_margin_m");
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(*v, 0.6);
  auto edited = SetTomlNumber(text, "ball_decision", "touch_line_margin_m", 1.25, false);
  ASSERT_TRUE(edited);
  EXPECT_NE(edited->find("[ball_decision]\ntouch_line_margin_m = 1.25   # dribbles\n"), std::string::npos) << *edited;
  EXPECT_NE(edited->find("[strategy]\ntouch_line_margin_m = 0.5     # formation spots\n"), std::string::npos);
  auto whole = SetTomlNumber(text, "strategy", "touch_line_margin_m", 2.0, false);
  ASSERT_TRUE(whole);
  EXPECT_NE(whole->find("touch_line_margin_m = 2.0     # formation spots"), std::string::npos) << *whole;
  auto integer = SetTomlNumber(text, "ball_decision", "shot_points", 4.6, true);
  ASSERT_TRUE(integer);
  EXPECT_NE(integer->find("shot_points = 5\n"), std::string::npos);
  EXPECT_FALSE(SetTomlNumber(text, "ball_decision", "no_such_key", 1.0, false));
  EXPECT_FALSE(TomlNumber(text, "player", "unum"));  // keys of arrays of tables are not tunable
}

TEST(TuningTextTest, TheParameterListIsCheckedAgainstTheFile) {
  const std::string text = Read(kConfig + "/team.toml");
  auto keys = ParseTunedKeys("team_play.lurk_ahead_m=0:4, team_play.markers=0:4", text, "team.toml");
  ASSERT_TRUE(keys) << keys.error().message;
  ASSERT_EQ(keys->size(), 2u);
  EXPECT_EQ((*keys)[0].table, "team_play");
  EXPECT_DOUBLE_EQ((*keys)[0].start, 2.0);
  EXPECT_FALSE((*keys)[0].integer);
  EXPECT_TRUE((*keys)[1].integer);
  for (const char* bad : {"team_play.lurk_ahead_m", "team_play.lurk_ahead_m=4:0", "team_play.lurk_ahead_m=a:4",
                          "team_play.nothing=0:1", "team_play.lurk_ahead_m=0:4,team_play.lurk_ahead_m=0:3", ""}) {
    auto k = ParseTunedKeys(bad, text, "team.toml");
    EXPECT_FALSE(k) << bad;
  }
  // A key that is another's prefix is only itself (markers, marker_gap_m).
  auto prefixed = ParseTunedKeys("team_play.marker_gap_m=0:2", text, "team.toml");
  ASSERT_TRUE(prefixed);
  EXPECT_DOUBLE_EQ((*prefixed)[0].start, 0.8);
  auto edited = SetTomlNumber(text, "team_play", "markers", 4, true);
  ASSERT_TRUE(edited);
  EXPECT_NE(edited->find("\nmarkers = 4 "), std::string::npos);
  EXPECT_NE(edited->find("\nmarker_gap_m = 0.8 "), std::string::npos);
  // The file's value must lie in the range searched (else the start is not the file's team).
  auto outside = ParseTunedKeys("team_play.lurk_ahead_m=3:4", text, "team.toml");
  ASSERT_FALSE(outside);
  EXPECT_NE(outside.error().message.find("outside the range"), std::string::npos) << outside.error().message;
  auto k = ParseTunedKeys("team_play.nothing=0:1", text, "team.toml");
  ASSERT_FALSE(k);
  EXPECT_NE(k.error().message.find("team_play.nothing"), std::string::npos) << k.error().message;
}

}  // namespace
}  // namespace nomo::tactics
