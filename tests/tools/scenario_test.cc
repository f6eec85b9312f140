// Scenario files (validation with the key named), the predicates over frames, JUnit XML, and a
// scenario played in field2d.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "nomo/core/field.h"
#include "scenario/junit.h"
#include "scenario/predicates.h"
#include "scenario/run.h"
#include "scenario/scenario.h"

namespace nomo::scenario {
namespace {

const std::string kConfig = NOMO_SOURCE_DIR "/config";

FieldGeometry Field() { return *LoadFieldGeometry(kConfig + "/field.toml"); }

std::string Write(const std::string& text) {
  static int n = 0;
  // Each test runs as its own process, two at a time: the process id keeps their files apart.
  const std::string file =
      (std::filesystem::temp_directory_path() / ("nomo_scenario_test_" + std::to_string(getpid()) + "_" + std::to_string(n++) + ".toml")).string();
  std::ofstream(file) << text;
  return file;
}

const char* kMinimal = R"(
duration_s = 10
[ball]
pos = [1.0, 0.0]
[[player]]
team = "left"
unum = 9
pose = [0.0, 0.0, 0]
)";

// `top`: root keys (before the file's tables), `extra`: tables after them.
Result<Scenario> Load(const std::string& extra, const std::string& top = "") {
  return LoadScenario(Write(top + std::string(kMinimal) + extra), Field());
}

TEST(ScenarioFile, ReadsPlayersPredicatesAndNamedAreas) {
  auto s = Load(R"(
[[expect]]
predicate = "ball_never_in"
area = "left_penalty_area"
[[expect]]
predicate = "goal"
team = "left"
within_s = 8
)");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->players.size(), 1u);
  EXPECT_EQ(s->players[0].unum, 9);
  ASSERT_EQ(s->expect.size(), 2u);
  ASSERT_TRUE(s->expect[0].area);
  const FieldGeometry f = Field();
  EXPECT_TRUE(s->expect[0].area->Contains({-f.HalfLength() + 0.5, 0.0}));
  EXPECT_FALSE(s->expect[0].area->Contains({0.0, 0.0}));
  EXPECT_DOUBLE_EQ(*s->expect[1].within_s, 8.0);
  EXPECT_EQ(s->seeds, 1);
  EXPECT_EQ(s->must_pass, 1);
}

TEST(ScenarioFile, AnUnknownPredicateIsAnErrorNamingIt) {
  auto s = Load("[[expect]]\npredicate = \"scores_a_lot\"\n");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("unknown predicate \"scores_a_lot\""), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("expect[0].predicate"), std::string::npos) << s.error().message;
}

TEST(ScenarioFile, BadKeysAndValuesAreErrorsNamingTheKey) {
  struct Case {
    const char* extra;
    const char* expected;
    const char* top = "";
  };
  const Case cases[] = {
      {"[[expect]]\npredicate = \"goal\"\nteam = \"left\"\nwithin_s = 5\nwhithin = 3\n", "expect[0].whithin"},  // unknown key
      {"[[expect]]\npredicate = \"goal\"\nteam = \"middle\"\nwithin_s = 5\n", "left or right"},
      {"[[expect]]\npredicate = \"goal\"\nteam = \"left\"\n", "expect[0].within_s"},  // required
      {"[[expect]]\npredicate = \"goal\"\nteam = \"left\"\nwithin_s = 50\n", "expect[0].within_s"},  // beyond duration_s
      {"[[expect]]\npredicate = \"reaches\"\nteam = \"left\"\nwithin_s = 5\n", "missing the area"},
      {"[[expect]]\npredicate = \"no_foul\"\nkinds = [\"rudeness\"]\n", "unknown foul kind \"rudeness\""},
      {"[[expect]]\npredicate = \"keeps_out\"\nteam = \"left\"\narea = \"moon\"\n", "area = \"moon\""},
      {"[[expect]]\npredicate = \"keeps_out\"\nteam = \"left\"\narea = \"field\"\nmodes = [\"Recess\"]\n", "unknown play mode \"Recess\""},
      {"[[expect]]\npredicate = \"game_running\"\n", "must_pass", "seeds = 2\nmust_pass = 3\n"},
      {"[[expect]]\npredicate = \"game_running\"\n", "the game clock stands", "play_mode = \"BeforeKickOff\"\n"},
      {"[[player]]\nteam = \"left\"\nunum = 9\npose = [1, 1, 0]\n[[expect]]\npredicate = \"game_running\"\n", "listed twice"},
      {"[[event]]\nat_s = 1\nkill = \"coach\"\nteam = \"left\"\n[[expect]]\npredicate = \"game_running\"\n", "has no coach"},
      {"[[event]]\nat_s = 1\nkill = \"agent\"\nteam = \"left\"\nunum = 4\n[[expect]]\npredicate = \"game_running\"\n", "not in the scenario"},
      {"[[expect]]\npredicate = \"exit_reported\"\nteam = \"left\"\n", "names a player"},
      {"", "at least one [[expect]]"},
  };
  for (const Case& c : cases) {
    auto s = Load(c.extra, c.top);
    ASSERT_FALSE(s) << c.extra;
    EXPECT_NE(s.error().message.find(c.expected), std::string::npos) << c.extra << "\n-> " << s.error().message;
  }
  auto none = LoadScenario("/nonexistent/scenario.toml", Field());
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("/nonexistent/scenario.toml"), std::string::npos);
}

Frame At(double t) {
  Frame f;
  f.t_s = t;
  f.ball_m = Eigen::Vector2d(0.0, 0.0);
  return f;
}

Scenario With(Predicate p, double duration_s = 10.0) {
  Scenario s;
  s.duration_s = duration_s;
  s.name = p.name;
  s.expect.push_back(std::move(p));
  return s;
}

TEST(Judge, AGoalPassesWhenItFallsInTimeAndFailsLate) {
  Predicate p;
  p.kind = PredicateKind::kGoal;
  p.name = "goal";
  p.side = Side::kLeft;
  p.within_s = 5.0;
  const Scenario s = With(p);
  Judge in_time(s, {}, 0.3);
  in_time.Observe(At(0.0));
  Frame g = At(4.0);
  g.score = {1, 0};
  in_time.Observe(g);
  EXPECT_EQ(in_time.results()[0].verdict, Verdict::kPass);
  EXPECT_TRUE(in_time.AllDecided());

  Judge late(s, {}, 0.3);
  late.Observe(At(0.0));
  late.Observe(At(5.04));
  EXPECT_EQ(late.results()[0].verdict, Verdict::kFail);
  // A goal of the other side is not ours.
  Judge theirs(s, {}, 0.3);
  theirs.Observe(At(0.0));
  Frame o = At(1.0);
  o.score = {0, 1};
  theirs.Observe(o);
  theirs.Finish(1.0, {});
  EXPECT_FALSE(theirs.Passed());
}

TEST(Judge, AScoreAlreadyStandingAtTheStartIsNoGoal) {
  Predicate p;
  p.kind = PredicateKind::kNoGoal;
  p.name = "no_goal";
  p.side = Side::kRight;
  const Scenario s = With(p);
  Judge j(s, {}, 0.3);
  Frame f = At(0.0);
  f.score = {2, 3};
  j.Observe(f);
  f.t_s = 9.0;
  j.Observe(f);
  j.Finish(10.0, {});
  EXPECT_EQ(j.results()[0].verdict, Verdict::kPass);
  Judge k(s, {}, 0.3);
  k.Observe(At(0.0));
  Frame g = At(3.0);
  g.score = {0, 1};
  k.Observe(g);
  EXPECT_EQ(k.results()[0].verdict, Verdict::kFail);
  EXPECT_NE(k.results()[0].detail.find("3.00 s"), std::string::npos);
}

TEST(Judge, KeepsOutOnlyWhileTheModesLastAndNotForTheExcepted) {
  Predicate p;
  p.kind = PredicateKind::kKeepsOut;
  p.name = "keeps_out";
  p.side = Side::kLeft;
  Area a;
  a.shape = Area::Shape::kCircle;
  a.radius_m = 2.0;
  a.text = "circle";
  p.area = a;
  p.modes = {PlayMode::kKickOffRight};
  p.except = {9};
  const Scenario s = With(p);
  Judge j(s, {}, 0.3);
  Frame f = At(0.0);
  f.mode = PlayMode::kKickOffRight;
  f.robots = {{Side::kLeft, 9, {0.5, 0.0}, false}, {Side::kRight, 9, {0.2, 0.0}, false}, {Side::kLeft, 7, {-3.0, 0.0}, false}};
  j.Observe(f);
  EXPECT_EQ(j.results()[0].verdict, Verdict::kOpen);  // the excepted and the other team may be there
  f.mode = PlayMode::kPlayOn;
  f.robots[2].position_m = {-1.0, 0.0};
  j.Observe(f);
  EXPECT_EQ(j.results()[0].verdict, Verdict::kOpen);  // in play it may
  f.mode = PlayMode::kKickOffRight;
  j.Observe(f);
  EXPECT_EQ(j.results()[0].verdict, Verdict::kFail);
  EXPECT_NE(j.results()[0].detail.find("left 7"), std::string::npos) << j.results()[0].detail;
}

TEST(Judge, StandsAgainNeedsAFallThenTheHold) {
  Predicate p;
  p.kind = PredicateKind::kStandsAgain;
  p.name = "stands_again";
  p.side = Side::kLeft;
  p.unum = 7;
  p.within_s = 10.0;
  p.hold_s = 1.0;
  const Scenario s = With(p);
  Judge j(s, {}, 0.3);
  const auto robot = [](double t, bool down) {
    Frame f = At(t);
    f.robots = {{Side::kLeft, 7, {0, 0}, down}};
    return f;
  };
  j.Observe(robot(0.0, false));
  j.Observe(robot(1.0, false));
  EXPECT_EQ(j.results()[0].verdict, Verdict::kOpen);  // standing from the start is not standing again
  j.Observe(robot(2.0, true));
  j.Observe(robot(5.0, false));
  j.Observe(robot(5.5, false));
  EXPECT_EQ(j.results()[0].verdict, Verdict::kOpen);
  j.Observe(robot(6.0, false));
  EXPECT_EQ(j.results()[0].verdict, Verdict::kPass);
  Judge never(s, {}, 0.3);
  never.Observe(robot(0.0, false));
  never.Observe(robot(10.5, false));
  EXPECT_EQ(never.results()[0].verdict, Verdict::kFail);
  EXPECT_EQ(never.results()[0].detail, "never down");
}

TEST(Judge, PassFromAndToAndContacts) {
  Predicate pass;
  pass.kind = PredicateKind::kPass;
  pass.name = "pass";
  pass.side = Side::kLeft;
  pass.to = 10;
  pass.within_s = 10.0;
  Predicate contact;
  contact.kind = PredicateKind::kNoContact;
  contact.name = "no_contact";
  contact.side = Side::kLeft;
  contact.unum = 9;
  Scenario s = With(pass);
  s.expect.push_back(contact);
  Judge j(s, {}, 0.3);
  Frame f = At(1.0);
  f.passes = {{Side::kLeft, 9, 8}};
  f.robots = {{Side::kLeft, 9, {0, 0}, false}, {Side::kRight, 4, {0.35, 0}, false}, {Side::kLeft, 8, {0.1, 0}, false}};
  j.Observe(f);
  EXPECT_EQ(j.results()[0].verdict, Verdict::kOpen);  // to 8, not 10
  EXPECT_EQ(j.results()[1].verdict, Verdict::kOpen);  // 0.35 m off, and a team-mate does not count
  f.t_s = 2.0;
  f.passes = {{Side::kLeft, 9, 10}};
  f.robots[1].position_m = {0.25, 0.0};
  j.Observe(f);
  EXPECT_EQ(j.results()[0].verdict, Verdict::kPass);
  EXPECT_EQ(j.results()[1].verdict, Verdict::kFail);
  // An engine that does not know who passed to whom does not judge it.
  EngineAbilities blind;
  blind.pass_players = false;
  Judge k(s, blind, 0.3);
  EXPECT_EQ(k.results()[0].verdict, Verdict::kNotJudged);
}

TEST(Judge, ExitRecordsAndGameRunningAreDecidedAtTheEnd) {
  Predicate exit;
  exit.kind = PredicateKind::kExitReported;
  exit.name = "exit_reported";
  exit.side = Side::kLeft;
  exit.unum = 9;
  Predicate running;
  running.kind = PredicateKind::kGameRunning;
  running.name = "game_running";
  running.until_s = 8.0;
  Scenario s = With(exit);
  s.expect.push_back(running);
  Judge j(s, {}, 0.3);
  j.Observe(At(0.0));
  j.Observe(At(8.0));
  EXPECT_EQ(j.results()[1].verdict, Verdict::kPass);
  EXPECT_FALSE(j.AllDecided());
  j.Finish(8.0, {{Side::kLeft, 9, 3.0, "crashed"}});
  EXPECT_EQ(j.results()[0].verdict, Verdict::kPass);
  EXPECT_TRUE(j.Passed());
  Judge k(s, {}, 0.3);
  k.Observe(At(0.0));
  k.Observe(At(4.0));
  k.Finish(4.0, {{Side::kLeft, 10, 3.0, "crashed"}});
  EXPECT_EQ(k.results()[0].verdict, Verdict::kFail);
  EXPECT_EQ(k.results()[1].verdict, Verdict::kFail);
  EngineAbilities no_processes;
  no_processes.processes = false;
  Judge two_d(s, no_processes, 0.3);
  EXPECT_EQ(two_d.results()[0].verdict, Verdict::kNotJudged);
}

TEST(Judge, ARefereesMoveIsAJumpBetweenCloseFramesAWalkIsNot) {
  Predicate p;
  p.kind = PredicateKind::kNotMoved;
  p.name = "not_moved_by_referee";
  p.side = Side::kLeft;
  const Scenario s = With(p);
  Judge j(s, {}, 0.3);
  const auto at = [](double t, double x) {
    Frame f = At(t);
    f.robots = {{Side::kLeft, 4, {x, 0.0}, false}, {Side::kRight, 9, {1.0 + 10.0 * t, 0.0}, false}};
    return f;
  };
  for (int k = 0; k <= 50; ++k) j.Observe(at(0.04 * k, -3.0 + 0.02 * k));  // a walk at 0.5 m/s; the opponent's jumps are not ours
  EXPECT_EQ(j.results()[0].verdict, Verdict::kOpen);
  j.Observe(at(5.0, 0.0));  // frames 3 s apart: not compared
  EXPECT_EQ(j.results()[0].verdict, Verdict::kOpen);
  j.Observe(at(5.04, 0.5));
  EXPECT_EQ(j.results()[0].verdict, Verdict::kFail);
  EXPECT_NE(j.results()[0].detail.find("left 4 moved 0.50 m at 5.04 s"), std::string::npos) << j.results()[0].detail;
}

TEST(Judge, AFoulKindTheEngineCannotSeeIsNotJudgedNeverPassed) {
  Predicate p;
  p.kind = PredicateKind::kNoFoul;
  p.name = "no_foul";
  p.foul_kinds = {6};  // charging
  const Scenario s = With(p);
  EngineAbilities a;
  for (bool& k : a.foul_kinds) k = false;
  a.foul_kinds[1] = true;
  Judge j(s, a, 0.3);
  EXPECT_EQ(j.results()[0].verdict, Verdict::kNotJudged);
  Judge seen(s, {}, 0.3);
  Frame f = At(1.0);
  f.fouls = {{1, Side::kLeft, 4}};  // touching: not asked about
  seen.Observe(f);
  EXPECT_EQ(seen.results()[0].verdict, Verdict::kOpen);
  f.fouls = {{6, Side::kRight, 2}};
  seen.Observe(f);
  EXPECT_EQ(seen.results()[0].verdict, Verdict::kFail);
  EXPECT_NE(seen.results()[0].detail.find("charging by right 2"), std::string::npos) << seen.results()[0].detail;
}

TEST(JUnit, FailuresSkipsAndEscaping) {
  ScenarioOutcome ok;
  ok.name = "kick <off> & \"legal\"";
  ok.file = "a.toml";
  ok.seeds = 2;
  ok.must_pass = 1;
  RunResult r;
  r.seed = 1;
  r.passed = true;
  r.lines = {"goal left: pass"};
  ok.runs.push_back(r);
  ScenarioOutcome bad = ok;
  bad.name = "bad";
  bad.must_pass = 2;
  bad.runs[0].passed = false;
  bad.runs[0].out_dir = "out/bad/seed_1";
  ScenarioOutcome skipped;
  skipped.name = "skipped";
  skipped.skipped = "no processes in 2d";
  const std::string x = JUnitXml("scenarios.sim", {ok, bad, skipped});
  EXPECT_NE(x.find("tests=\"3\" failures=\"1\" skipped=\"1\""), std::string::npos) << x;
  EXPECT_NE(x.find("name=\"kick &lt;off&gt; &amp; &quot;legal&quot;\""), std::string::npos) << x;
  EXPECT_NE(x.find("<failure message=\"0 of 1 seeds passed, 2 needed\""), std::string::npos) << x;
  EXPECT_NE(x.find("kept for replay: out/bad/seed_1"), std::string::npos) << x;
  EXPECT_NE(x.find("<skipped message=\"no processes in 2d\"/>"), std::string::npos) << x;
  EXPECT_EQ(EscapeXml(std::string("a\x01z")), "a?z");
}

TEST(Run2d, AShotGoesInUnlessARobotStandsInItsWay) {
  const std::string base = R"(
duration_s = 12
[ball]
pos = [-13.0, 0.3]
vel = [-3.5, -0.1, 0.0]
[[expect]]
predicate = "no_goal"
team = "right"
within_s = 12
[[expect]]
predicate = "no_foul"
kinds = ["charging"]
)";
  // A robot standing in the ball's way stops it; the ball rolls into the goal without one.
  const std::string goalie = "[[player]]\nteam = \"left\"\nunum = 1\npose = [-14.0, 0.27, 0]\nbehavior = \"stand\"\n";
  const std::string elsewhere = "[[player]]\nteam = \"left\"\nunum = 1\npose = [-10.0, 8.0, 0]\n";
  auto with = LoadScenario(Write(base + goalie), Field());
  auto without = LoadScenario(Write(base + elsewhere), Field());
  ASSERT_TRUE(with) << with.error().message;
  ASSERT_TRUE(without) << without.error().message;
  auto recorder = match::LoadRecorderSettings(kConfig + "/match.toml");
  ASSERT_TRUE(recorder);
  RunOptions o;
  o.config_dir = kConfig;
  o.out_dir = (std::filesystem::temp_directory_path() / ("nomo_scenario_test_2d_" + std::to_string(getpid()))).string();
  const RunResult saved = Run2d(*with, o, *recorder);
  ASSERT_TRUE(saved.error.empty()) << saved.error;
  EXPECT_EQ(saved.results[0].verdict, Verdict::kPass) << saved.lines[0];
  EXPECT_EQ(saved.results[1].verdict, Verdict::kNotJudged);  // 2D has no charging
  EXPECT_TRUE(saved.passed);
  const RunResult conceded = Run2d(*without, o, *recorder);
  EXPECT_EQ(conceded.results[0].verdict, Verdict::kFail) << conceded.lines[0];
  EXPECT_FALSE(conceded.passed);
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/result.json"));
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/game2d.jsonl"));
}

}  // namespace
}  // namespace nomo::scenario
