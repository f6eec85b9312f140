#include "gait_tune/gait_tuner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "gait_tune/flat_foot_stride.h"
#include "gait_tune/walk_fitness.h"

namespace nomo::tune {
namespace {

TEST(WalkFitnessTest, DeterministicAndMeasuresTheConfiguredWalk) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto params = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  WalkTrialOptions o;
  o.speed_m_s = 0.4;
  const WalkTrial a = EvaluateWalk(model, params, o);
  const WalkTrial b = EvaluateWalk(model, params, o);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_FALSE(a.fell);
  EXPECT_GT(a.distance_m, 3.0);
  EXPECT_NEAR(a.fitness, a.distance_m - std::abs(a.lateral_m), 1e-12);
  EXPECT_GT(a.speed_m_s, 0.3);
}

// Every set committed under docs/tuning/sets loads for the robot type it names, and the fastest one
// walks the 13.63 m docs/results/gait_tuning.md reports for it (deterministic: the same build, the same metres).
TEST(WalkFitnessTest, TheCommittedSetsLoadAndTheFastestWalksWhatTheDocsSay) {
  int sets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(NOMO_SOURCE_DIR "/docs/tuning/sets")) {
    if (entry.path().extension() != ".toml") continue;
    const std::string name = entry.path().filename().string();
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::size_t at = text.str().find("\nrobot_type = ");
    ASSERT_NE(at, std::string::npos) << name;
    const int type = text.str()[at + 14] - '0';
    ASSERT_TRUE(type >= 0 && type <= 4) << name;
    const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
    const auto p = loco::LoadWalkParameters(entry.path().string(), model);
    EXPECT_TRUE(p.ok()) << name << ": " << p.error().message;
    ++sets;
  }
  EXPECT_GE(sets, 40);
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 3);
  const auto fastest = loco::LoadWalkParameters(NOMO_SOURCE_DIR "/docs/tuning/sets/searchpush_type3.toml", model);
  ASSERT_TRUE(fastest.ok()) << fastest.error().message;
  WalkTrialOptions o;
  o.steering = *loco::LoadWalkSteering(NOMO_CONFIG_DIR "/locomotion.toml");
  const WalkTrial t = EvaluateWalk(model, *fastest, o);
  EXPECT_FALSE(t.fell);
  EXPECT_NEAR(t.fitness, 13.631, 0.01);
}

TEST(WalkFitnessTest, StridesAtTheOscillatorsFrequencyWhileTheyHoldTheirPattern) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto params = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  WalkTrialOptions o;
  o.speed_m_s = 0.3;
  o.window_s = 4.0;
  const WalkTrial t = EvaluateWalk(model, params, o);
  ASSERT_FALSE(t.fell);
  EXPECT_NEAR(t.stride_hz, params.omega_rad_s / (2.0 * 3.141592653589793), 1e-3);
}

TEST(FlatFootStrideTest, TheFastestStrideIsInTheRangesAndNoShippedSetBeatsIt) {
  double previous_leg = 0.0, previous_speed = 0.0;
  for (int type : {0, 3}) {
    const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, type);
    const loco::WalkParameterRanges ranges(model.Legs());
    const FlatFootStride s = SearchFastestFlatFootStride(model, 4);
    EXPECT_EQ(s.candidates, 3 * 4 * 4 * 4 * 4);
    EXPECT_TRUE(ranges.Validate(s.best).ok()) << type;
    const auto shipped = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, type, model);
    EXPECT_GE(s.kinematics.trackable_speed_m_s, loco::AnalyseGaitKinematics(model, shipped).trackable_speed_m_s) << type;
    EXPECT_GE(s.reach_only_m_s, s.kinematics.sweep_speed_m_s);
    // Its joints keep within about their limit (the grid's resolution), or it would not be the fastest.
    EXPECT_LT(s.kinematics.peak_joint_rate_rad_s, 1.2 * s.kinematics.peak_joint_limit_rad_s) << type;
    // Longer legs stride faster.
    EXPECT_GT(ranges.leg_m, previous_leg);
    EXPECT_GT(s.kinematics.trackable_speed_m_s, previous_speed) << type;
    previous_leg = ranges.leg_m;
    previous_speed = s.kinematics.trackable_speed_m_s;
  }
}

TEST(WalkFitnessTest, CombinedFitnessAlsoStopsAndTurns) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto params = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  WalkTrialOptions o;
  o.speed_m_s = 0.4;
  o.combined = true;
  const WalkTrial t = EvaluateWalk(model, params, o);
  EXPECT_FALSE(t.fell);
  EXPECT_FALSE(t.fell_stopping);
  EXPECT_FALSE(t.fell_turning);
  EXPECT_NEAR(t.fitness, t.distance_m - std::abs(t.lateral_m), 1e-12);  // no penalty
}

TEST(WalkFitnessTest, AFallEndsTheTrialWhereTheRobotFell) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  loco::WalkParameters p = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  p.roll_max_rad = 0.0;  // no sway and a high lift: it topples
  p.h_m = 0.1;
  p.omega_rad_s = 3.0;
  WalkTrialOptions o;
  const WalkTrial t = EvaluateWalk(model, p, o);
  EXPECT_TRUE(t.fell);
  EXPECT_GT(t.fall_time_s, 0.0);
  EXPECT_LT(t.fall_time_s, 10.0);
  EXPECT_NEAR(t.fitness, (t.forward_m >= 0 ? t.distance_m : -t.distance_m) - std::abs(t.lateral_m), 1e-12);
  // With a fall penalty the same trial (bit for bit) costs that much more.
  o.window_fall_penalty_m = 4.0;
  const WalkTrial penalised = EvaluateWalk(model, p, o);
  EXPECT_TRUE(penalised.fell);
  EXPECT_EQ(penalised.distance_m, t.distance_m);
  EXPECT_NEAR(penalised.fitness, t.fitness - 4.0, 1e-12);
}

TEST(WalkFitnessTest, TheFallPenaltyLeavesAWalkThatStaysUpAlone) {
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto params = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  WalkTrialOptions o;
  o.speed_m_s = 0.4;
  o.window_s = 4.0;
  const WalkTrial a = EvaluateWalk(model, params, o);
  o.window_fall_penalty_m = 4.0;
  const WalkTrial b = EvaluateWalk(model, params, o);
  ASSERT_FALSE(a.fell);
  EXPECT_EQ(a.fitness, b.fitness);
  // And a tuner run with it scores its candidates with the penalty: the same falling candidate scores 4 less.
  TunerOptions with, without;
  with.config_dir = without.config_dir = NOMO_CONFIG_DIR;
  with.window_s = without.window_s = 2.0;
  with.fall_penalty_m = 4.0;
  auto f_with = MakeFitness(with);
  auto f_without = MakeFitness(without);
  ASSERT_TRUE(f_with.ok() && f_without.ok());
  Eigen::VectorXd x = Eigen::VectorXd::Constant(SearchDimension(with), 0.5);
  x[0] = 0.0;  // the slowest oscillators and ...
  x[6] = 1.0;  // ... the highest lift of the design's box topple the robot
  WalkTrialOptions check;
  check.window_s = 2.0;
  check.steering = *loco::LoadWalkSteering(std::string(NOMO_CONFIG_DIR) + "/locomotion.toml");
  ASSERT_TRUE(EvaluateWalk(model, DecodeCandidate(loco::WalkParameterRanges(model.Legs()), x, TunerOptions{}), check).fell);
  const double fw = (*f_with)(x, 0), fo = (*f_without)(x, 0);
  EXPECT_NEAR(fw, fo - 4.0, 1e-12);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A tiny run in a fresh temporary folder: (2, 4), 1 s windows.
TunerOptions TinyRun(const std::string& name, int generations, double sigma0) {
  TunerOptions o;
  o.config_dir = NOMO_CONFIG_DIR;
  o.out_dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(o.out_dir);
  o.mu = 2;
  o.lambda = 4;
  o.generations = generations;
  o.window_s = 1.0;
  o.sigma0 = sigma0;
  return o;
}

// Resuming the run in o.out_dir with options of another dimension is refused with `message`.
void ExpectResumeRefused(TunerOptions o, const std::string& message) {
  o.resume = true;
  o.generations = 2;
  auto mismatched = RunTuner(o, nullptr);
  ASSERT_FALSE(mismatched.ok());
  EXPECT_NE(mismatched.error().message.find(message), std::string::npos) << mismatched.error().message;
}

TEST(GaitTunerTest, RunsWritesResumesAndProducesALoadableParameterFile) {
  TunerOptions o = TinyRun("gait_tune_run", 2, 0.05);
  const std::string out = o.out_dir;
  o.start_from_config = true;
  int reports = 0;
  auto r = RunTuner(o, [&](const GenerationReport& g) {
    ++reports;
    EXPECT_EQ(g.evaluations, 4L * g.generation);
  });
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(reports, 2);
  EXPECT_EQ(r->evaluations, 8);
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto written = loco::LoadWalkParameters(r->params_file, model);
  ASSERT_TRUE(written.ok()) << written.error().message;
  // The file walks exactly as the tuner measured it (the walk is chaotic: 6 decimals were not enough).
  WalkTrialOptions t;
  t.window_s = o.window_s;
  t.steering = *loco::LoadWalkSteering(std::string(NOMO_CONFIG_DIR) + "/locomotion.toml");
  EXPECT_EQ(EvaluateWalk(model, *written, t).fitness, r->best_fitness);
  // Resume to 3 generations: one more row in the CSV.
  o.generations = 3;
  o.resume = true;
  auto r2 = RunTuner(o, nullptr);
  ASSERT_TRUE(r2.ok()) << r2.error().message;
  EXPECT_EQ(r2->generations, 3);
  std::ifstream csv(out + "/generations.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 4);  // header + 3 generations
  o.out_dir = out + "/none";
  EXPECT_FALSE(RunTuner(o, nullptr).ok());  // nothing to resume there
}

// A run with local restarts, stopped after it restarted and resumed, writes the CSV and the set that
// running it in one go does: the checkpoint carries the restarts, the best so far and the counts.
TEST(GaitTunerTest, ARunWithRestartsResumedAfterARestartIsTheRunDoneAtOnce) {
  auto run = [](const std::string& name, bool twice) {
    TunerOptions o = TinyRun(name, 6, 0.05);
    o.start_from_config = true;
    o.restarts = RestartStrategy::kLocal;
    o.restart_stall_generations = 1;
    o.restart_local_sigma = 0.02;
    if (twice) {
      o.generations = 4;
      EXPECT_TRUE(RunTuner(o, nullptr).ok());
      o.generations = 6;
      o.resume = true;
    }
    auto r = RunTuner(o, nullptr);
    EXPECT_TRUE(r.ok()) << r.error().message;
    return std::make_tuple(ReadAll(o.out_dir + "/generations.csv"), r.ok() ? r->best.AsArray() : decltype(r->best.AsArray()){},
                           ReadAll(o.out_dir + "/checkpoint.txt"));
  };
  const auto [once_csv, once_best, once_checkpoint] = run("gait_tune_restarts_once", false);
  const auto [twice_csv, twice_best, twice_checkpoint] = run("gait_tune_restarts_twice", true);
  EXPECT_EQ(once_csv, twice_csv);
  EXPECT_EQ(once_best, twice_best);
  EXPECT_EQ(once_checkpoint, twice_checkpoint);
  // It did restart: the checkpoint counts the restarts on its second line.
  std::istringstream lines(once_checkpoint);
  std::string magic;
  int version = 0, base_lambda = 0, base_mu = 0, restarts = 0;
  lines >> magic >> version >> base_lambda >> base_mu >> restarts;
  EXPECT_EQ(magic, "restarting");
  EXPECT_EQ(base_lambda, 4);
  EXPECT_GE(restarts, 2) << once_checkpoint.substr(0, 80);
}

TEST(GaitTunerTest, StartsFromAGivenWalkSet) {
  TunerOptions o = TinyRun("gait_tune_start", 1, 1e-3);
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto start = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  start.omega_rad_s = 3.0;
  std::filesystem::create_directories(o.out_dir);
  o.start_file = o.out_dir + "/start.toml";
  ASSERT_TRUE(loco::SaveWalkParameters(o.start_file, start, 0, "test start").ok());
  auto r = RunTuner(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->best.omega_rad_s, 3.0, 0.05);  // the unit-box centre would be 6
  // A set of another robot type is refused, naming the file.
  o.robot_type = 3;
  auto wrong = RunTuner(o, nullptr);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("start.toml"), std::string::npos) << wrong.error().message;
}

// --feedback searches 16-D: the twelve and the four feedback gains, which the written set carries; a
// 12-D checkpoint does not resume as a 16-D run.
TEST(GaitTunerTest, FeedbackTuningWritesTheGainsAndRefusesAMismatchedResume) {
  TunerOptions o = TinyRun("gait_tune_feedback", 1, 0.3);
  o.feedback = true;
  EXPECT_EQ(SearchDimension(o), 16);
  auto r = RunTuner(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->best.feedback.Any());
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto loaded = loco::LoadWalkParameters(r->params_file, model);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_NEAR(loaded->feedback.hip_pitch_per_rad, r->best.feedback.hip_pitch_per_rad, 1e-5);
  EXPECT_EQ(loaded->feedback.reference, loco::FeedbackReference::kTilt);
  o.feedback = false;
  ExpectResumeRefused(o, "16-D run, resumed as 12-D");
}

// --feedback-reference stride: every candidate's and the written set's feedback answers the stride's
// departures (FeedbackReference::kStride); a start set whose feedback has the other reference is refused.
TEST(GaitTunerTest, StrideReferencedFeedbackIsWrittenAndAStartSetWithTheOtherReferenceIsRefused) {
  TunerOptions o = TinyRun("gait_tune_feedback_stride", 1, 0.3);
  o.feedback = true;
  o.feedback_reference = loco::FeedbackReference::kStride;
  auto r = RunTuner(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto loaded = loco::LoadWalkParameters(r->params_file, model);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_TRUE(loaded->feedback.Any());
  EXPECT_EQ(loaded->feedback.reference, loco::FeedbackReference::kStride);
  EXPECT_EQ(DecodeCandidate(loco::WalkParameterRanges(model.Legs()), Eigen::VectorXd::Constant(16, 0.1), o).feedback.reference,
            loco::FeedbackReference::kStride);
  // That set as the start of a tilt-referenced run: refused, naming the flag.
  TunerOptions t = TinyRun("gait_tune_feedback_tilt", 1, 0.3);
  t.feedback = true;
  t.start_file = r->params_file;
  auto refused = RunTuner(t, nullptr);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("--feedback-reference"), std::string::npos) << refused.error().message;
}

// --search-duty adds one dimension, after the feedback gains: the duty factor, from --duty-factor (or
// the start set's), within its bounds and written into the set; a start set's other duty factor is then
// no mismatch, and a 13-D checkpoint does not resume as a 12-D run.
TEST(GaitTunerTest, SearchedDutyFactorStartsWhereAskedIsWrittenAndRefusesAMismatchedResume) {
  TunerOptions o = TinyRun("gait_tune_duty", 1, 1e-4);
  o.search_duty = true;
  o.duty_factor = 0.42;
  EXPECT_EQ(SearchDimension(o), 13);
  o.feedback = true;
  EXPECT_EQ(SearchDimension(o), 17);
  o.feedback = false;
  auto r = RunTuner(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->best.duty_factor, 0.42, 1e-3);  // sigma 1e-4 of the unit box around the start
  EXPECT_NE(r->best.duty_factor, 0.42);          // but searched
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto loaded = loco::LoadWalkParameters(r->params_file, model);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->duty_factor, r->best.duty_factor);
  // From that set as the start, with another --duty-factor: the set's is where the search starts.
  TunerOptions from = TinyRun("gait_tune_duty_from", 1, 1e-4);
  from.search_duty = true;
  from.start_file = r->params_file;
  auto again = RunTuner(from, nullptr);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_NEAR(again->best.duty_factor, 0.42, 2e-3);
  from.search_duty = false;  // not searched: the start set's 0.42 is not the run's 0.5
  auto refused = RunTuner(from, nullptr);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("duty_factor"), std::string::npos) << refused.error().message;
  o.search_duty = false;
  ExpectResumeRefused(o, "13-D run, resumed as 12-D");
}

// --search-push adds two dimensions, after the duty factor: the support push and its peak, from
// --support-push and --push-peak (or the start set's), written into the set; a start set's other push is
// then no mismatch, and a 14-D checkpoint does not resume as a 12-D run.
TEST(GaitTunerTest, SearchedPushAndPeakStartWhereAskedAreWrittenAndRefuseAMismatchedResume) {
  TunerOptions o = TinyRun("gait_tune_push", 1, 1e-4);
  o.search_push = true;
  EXPECT_EQ(SearchDimension(o), 14);
  o.search_duty = true;
  o.feedback = true;
  EXPECT_EQ(SearchDimension(o), 19);
  o.feedback = false;
  // With the duty factor searched too, each extra keeps its own coordinate.
  o.duty_factor = 0.46;
  o.support_push_m = 0.01;
  o.support_push_peak = 0.7;
  auto r = RunTuner(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->best.duty_factor, 0.46, 2e-3);
  EXPECT_NEAR(r->best.support_push_m, 0.01, 1e-4);  // sigma 1e-4 of the unit box around the start
  EXPECT_NEAR(r->best.support_push_peak, 0.7, 2e-3);
  EXPECT_NE(r->best.support_push_m, 0.01);  // but searched
  EXPECT_NE(r->best.support_push_peak, 0.7);
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto loaded = loco::LoadWalkParameters(r->params_file, model);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->support_push_m, r->best.support_push_m);
  EXPECT_EQ(loaded->support_push_peak, r->best.support_push_peak);
  // From that set as the start, the run's own push and peak left at the design's: the set's are where
  // the search starts.
  TunerOptions from = TinyRun("gait_tune_push_from", 1, 1e-4);
  from.search_push = true;
  from.search_duty = true;
  from.start_file = r->params_file;
  auto again = RunTuner(from, nullptr);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_NEAR(again->best.support_push_m, 0.01, 2e-4);
  EXPECT_NEAR(again->best.support_push_peak, 0.7, 4e-3);
  from.search_push = false;  // not searched: the start set's push is not the run's 0
  auto refused = RunTuner(from, nullptr);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("support_push_m"), std::string::npos) << refused.error().message;
  TunerOptions p = TinyRun("gait_tune_push_resume", 1, 1e-4);
  p.search_push = true;
  ASSERT_TRUE(RunTuner(p, nullptr).ok());
  p.search_push = false;
  ExpectResumeRefused(p, "14-D run, resumed as 12-D");
}

// --ranges extended: decoded into the wider box, the written set says so and loads; an extended set
// cannot start a design-range run (it would be clamped into Table 1 without a word).
TEST(GaitTunerTest, ExtendedRangesRunWritesAnExtendedSetThatADesignRunRefusesToStartFrom) {
  TunerOptions o = TinyRun("gait_tune_extended", 1, 0.05);
  o.ranges = loco::WalkRanges::kExtended;
  auto r = RunTuner(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->best.ranges, loco::WalkRanges::kExtended);
  EXPECT_GT(r->best.omega_rad_s, 10.0);  // near the extended centre, 11 rad/s
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  auto loaded = loco::LoadWalkParameters(r->params_file, model);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->ranges, loco::WalkRanges::kExtended);
  TunerOptions design = TinyRun("gait_tune_extended_start", 1, 0.05);
  design.start_file = r->params_file;
  auto refused = RunTuner(design, nullptr);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("give --ranges extended"), std::string::npos) << refused.error().message;
  design.ranges = loco::WalkRanges::kExtended;
  auto started = RunTuner(design, nullptr);
  ASSERT_TRUE(started.ok()) << started.error().message;
  EXPECT_NEAR(started->best.omega_rad_s, loaded->omega_rad_s, 0.5);
}

// Robust trials: the same K seeds in every generation unless fresh noise is asked for, in which case
// every generation draws its own (shared by all its candidates) and no two rounds share a seed.
TEST(GaitTunerTest, FreshNoiseDrawsNewSeedsEveryGenerationAndSharesThemWithinOne) {
  TunerOptions o = TinyRun("gait_tune_noise_rounds", 1, 0.05);
  o.robust_trials = 3;
  EXPECT_EQ(NoiseRound(o, 1), 0u);
  EXPECT_EQ(NoiseRound(o, 7), 0u);
  EXPECT_EQ(RobustTrialSeed(o.seed, 0, 2), o.seed * 100003 + 2);  // the seeds runs always had
  o.fresh_noise = true;
  EXPECT_EQ(NoiseRound(o, 1), 1u);
  EXPECT_EQ(NoiseRound(o, 7), 7u);
  std::set<std::uint64_t> seeds;
  for (std::uint64_t round = 0; round < 50; ++round) {
    for (int k = 0; k < 1000; ++k) seeds.insert(RobustTrialSeed(o.seed, round, k));
  }
  EXPECT_EQ(seeds.size(), 50u * 1000u);
  // The fitness sees the round: the same candidate scores the same within a round, and differently in
  // another (other noise, a chaotic walk).
  auto fitness = MakeFitness(o);
  ASSERT_TRUE(fitness.ok()) << fitness.error().message;
  const Eigen::VectorXd x = CmaEs::FromUnitBox(Eigen::VectorXd::Constant(12, 0.5));
  EXPECT_EQ((*fitness)(x, 3), (*fitness)(x, 3));
  EXPECT_NE((*fitness)(x, 3), (*fitness)(x, 4));
}

// With fresh noise the written set is the search's final mean (the checkpoint's), scored on seeds of a
// round no generation used; not the best single noisy score.
TEST(GaitTunerTest, FreshNoiseWritesTheFinalMeanScoredOnUnusedSeeds) {
  TunerOptions o = TinyRun("gait_tune_fresh_noise", 2, 0.05);
  o.start_from_config = true;
  o.robust_trials = 2;
  o.fresh_noise = true;
  auto r = RunTuner(o, nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto restarting = RestartingCmaEs::Restore(ReadAll(o.out_dir + "/checkpoint.txt"), Eigen::VectorXd::Constant(12, 0.5), CmaEsOptions{}, RestartOptions{});
  ASSERT_TRUE(restarting.has_value());
  const CmaEs* es = &restarting->current();
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const loco::WalkParameterRanges ranges(model.Legs());
  const loco::WalkParameters mean = DecodeCandidate(ranges, es->mean(), TunerOptions{});
  EXPECT_EQ(r->best.AsArray(), mean.AsArray());
  auto fitness = MakeFitness(o);
  ASSERT_TRUE(fitness.ok());
  EXPECT_EQ(r->best_fitness, (*fitness)(es->mean(), 3));  // rounds 1 and 2 were the generations'
  auto written = loco::LoadWalkParameters(r->params_file, model);
  ASSERT_TRUE(written.ok()) << written.error().message;
  EXPECT_NEAR(written->omega_rad_s, mean.omega_rad_s, 1e-12);
}

}  // namespace
}  // namespace nomo::tune

namespace nomo::tune {
namespace {

TEST(WalkFitnessTest, CircleFitnessFollowsAOneMetreCircle) {
  // At 0.15 m/s on a 1 m radius (w = 0.15 rad/s) for 20 s: 3 m of arc, about half a lap, measured
  // about the circle's centre from ground truth.
  const RobotModel model = *LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto params = *loco::LoadWalkParameters(NOMO_CONFIG_DIR, 0, model);
  WalkTrialOptions t;
  t.steering = *loco::LoadWalkSteering(std::string(NOMO_CONFIG_DIR) + "/locomotion.toml");
  t.circle = true;
  t.window_s = 20.0;
  t.speed_m_s = 0.15;
  const WalkTrial r = EvaluateWalk(model, params, t);
  std::printf("circle at 0.15 m/s: %.2f laps, arc %.2f m, radial error %.3f m, fell %d\n", r.laps, r.arc_m, r.radial_error_m, r.fell);
  EXPECT_FALSE(r.fell);
  EXPECT_GT(r.laps, 0.35);
  EXPECT_LT(r.laps, 0.6);
  EXPECT_LT(r.radial_error_m, 0.25);
  EXPECT_NEAR(r.fitness, r.arc_m - r.radial_error_m, 1e-12);
  // Turning the other way round the centre would count negative: the arc is measured with its sign.
  EXPECT_GT(r.arc_m, 0.0);
}

}  // namespace
}  // namespace nomo::tune
