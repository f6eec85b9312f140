// nomo-gait-tune (no subcommand): the CMA-ES run over the walk parameters, its options and their checks.
#include <cstdio>

#include "nomo-gait-tune/subcommands.h"
#include "nomo/core/angles.h"

namespace nomo::gait_tune_cli {

void AddTuneOptions(CLI::App& app, TuneArgs& a) {
  auto& o = a.o;
  auto& ranges_name = a.ranges_name;
  auto& tuner_restarts = a.tuner_restarts;
  auto& restart_at = a.restart_at;
  auto& arms_out_deg = a.arms_out_deg;
  auto& no_self_collision_rule = a.no_self_collision_rule;
  auto& feedback_reference = a.feedback_reference;
  app.add_option("--config-dir", o.config_dir, "folder with robots/ and walk/")->check(CLI::ExistingDirectory);
  app.add_option("--robot-type", o.robot_type, "robot type 0-4")->check(CLI::Range(0, 4));
  app.add_option("--mu", o.mu, "parents")->check(CLI::Range(1, 1000));
  app.add_option("--lambda", o.lambda, "candidates per generation")->check(CLI::Range(2, 10000));
  app.add_option("--sigma0", o.sigma0, "initial step size (unit box)")->check(CLI::Range(1e-6, 10.0));
  app.add_option("--generations", o.generations, "generations")->check(CLI::Range(1, 100000));
  app.add_option("--max-evals", o.max_evaluations, "stop after this many evaluations (0: no limit)")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", o.seed, "random seed");
  app.add_option("--window", o.window_s, "walking window in seconds")->check(CLI::Range(0.5, 600.0));
  app.add_option("--workers", o.workers, "parallel evaluations (threads, one simulator world each)")->check(CLI::Range(1, 256));
  app.add_option("--robust", o.robust_trials, "mean of K noisy trials per candidate (0: one deterministic trial)")->check(CLI::Range(0, 1000));
  app.add_option("--ranges", ranges_name, "the parameter box: design (Table 1) or extended (omega to 20 rad/s, r to 50 deg)")
      ->check(CLI::IsMember({"design", "extended"}));
  app.add_flag("--fresh-noise", o.fresh_noise, "with --robust: new noise seeds every generation; writes the final mean, scored on unused seeds");
  app.add_flag("--resume", o.resume, "continue the run in --out from its checkpoint");
  app.add_option("--restarts", tuner_restarts,
                 "none, ipop, bipop (restart a stagnated run with a new population) or local (from the best so far, with --restart-sigma)")
      ->check(CLI::IsMember({"none", "ipop", "bipop", "local"}));
  app.add_option("--restart-stall", o.restart_stall_generations,
                 "with --restarts: also restart a run whose best has not improved for N generations (0: only when it converges)")
      ->check(CLI::Range(0, 100000));
  a.max_lambda = app.add_option("--max-lambda", o.restart_max_lambda,
                                     "with --restarts ipop or bipop: the restarts double the population up to N candidates, then keep N")
                         ->check(CLI::Range(1, 1000000));
  a.restart_at_option =
      app.add_option("--restart-at", restart_at,
                     "with --restarts ipop or bipop: start each restart at a random point near the run's start (random) or at it (start)")
          ->check(CLI::IsMember({"random", "start"}));
  a.restart_sigma = app.add_option("--restart-sigma", o.restart_local_sigma, "with --restarts local: the restarted run's step size")
      ->check(CLI::Range(1e-6, 10.0));
  auto* from_config = app.add_flag("--from-config", o.start_from_config, "start from config/walk/typeT.toml instead of the unit box centre");
  app.add_option("--start", o.start_file, "start from this walk parameter file instead of the unit box centre")
      ->check(CLI::ExistingFile)
      ->excludes(from_config);
  app.add_flag("--combined", o.combined_fitness, "fitness also requires stopping and turning on the spot without falling");
  app.add_flag("--circle", o.circle_fitness, "curve-walk fitness: arc length along a 1 m-radius circle minus the radial error");
  app.add_option("--fall-penalty", o.fall_penalty_m, "a fall within the window costs this many metres more (0: the design's eq. 8 alone)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--arms-out", arms_out_deg, "shoulder roll outwards in degrees for every candidate, written into the set (not searched)")
      ->check(CLI::Range(0.0, nomo::loco::kMaxArmsOutDeg));
  app.add_option("--support-push", o.support_push_m,
                 "the support leg's extension mid-stance in metres for every candidate, written into the set (not searched unless --search-push; 0: the design)")
      ->check(CLI::Range(0.0, nomo::loco::kMaxSupportPushM));
  app.add_option("--push-peak", o.support_push_peak,
                 "where in support the push peaks, a fraction of the support from touch-down, written into the set (not "
                 "searched unless --search-push; 0.5: mid-stance, later: a push-off)")
      ->check(CLI::Range(nomo::loco::kMinPushPeak, nomo::loco::kMaxPushPeak));
  app.add_option("--duty-factor", o.duty_factor,
                 "the fraction of each leg's cycle in support for every candidate, written into the set (not searched; 0.5: the "
                 "design; below it a flight phase)")
      ->check(CLI::Range(nomo::loco::kMinDutyFactor, nomo::loco::kMaxDutyFactor));
  app.add_flag("--search-duty", o.search_duty,
               "also search the duty factor (one more dimension), starting from the start set's or --duty-factor");
  app.add_flag("--search-push", o.search_push,
               "also search the support push and its peak (two more dimensions), starting from the start set's or "
               "--support-push and --push-peak");
  app.add_flag("--no-self-collision-rule", no_self_collision_rule,
               "trials without the referee's self-collision rule (for comparisons with sets tuned without it)");
  app.add_flag("--feedback", o.feedback, "also tune the walk's four feedback gains (torso pitch and roll; 16-D)");
  a.feedback_reference_option =
      app.add_option("--feedback-reference", feedback_reference,
                     "with --feedback: the errors against the standing tilt (tilt) or against the stride's own usual attitude at "
                     "each point of its phase (stride)")
          ->check(CLI::IsMember({"tilt", "stride"}));
  app.add_option("--out", o.out_dir, "output folder: generations.csv, checkpoint.txt, typeT.toml");

}

int CheckTuneOptions(TuneArgs& a) {
  auto& o = a.o;
  const auto& ranges_name = a.ranges_name;
  const auto& tuner_restarts = a.tuner_restarts;
  const auto& restart_at = a.restart_at;
  const auto& feedback_reference = a.feedback_reference;
  o.self_collision_rule = !a.no_self_collision_rule;
  o.arms_out_rad = nomo::DegToRad(a.arms_out_deg);
  if (o.fresh_noise && o.robust_trials <= 0) {
    std::fprintf(stderr, "nomo-gait-tune: --fresh-noise needs --robust K with K >= 1 (deterministic trials have no noise)\n");
    return 2;
  }
  o.ranges = nomo::loco::ParseWalkRanges(ranges_name).value_or(nomo::loco::WalkRanges::kDesign);
  if (a.feedback_reference_option->count() > 0 && !o.feedback) {
    std::fprintf(stderr, "nomo-gait-tune: --feedback-reference says what the tuned feedback answers; it needs --feedback\n");
    return 2;
  }
  o.feedback_reference = feedback_reference == "stride" ? nomo::loco::FeedbackReference::kStride : nomo::loco::FeedbackReference::kTilt;
  o.restarts = nomo::tune::ParseRestartStrategy(tuner_restarts).value_or(nomo::tune::RestartStrategy::kNone);  // checked by CLI11
  if (a.restart_sigma->count() > 0 && o.restarts != nomo::tune::RestartStrategy::kLocal) {
    std::fprintf(stderr, "nomo-gait-tune: --restart-sigma is the step size of local restarts; it needs --restarts local\n");
    return 2;
  }
  const bool ipop_or_bipop = o.restarts == nomo::tune::RestartStrategy::kIpop || o.restarts == nomo::tune::RestartStrategy::kBipop;
  if (a.max_lambda->count() > 0 && !ipop_or_bipop) {
    std::fprintf(stderr, "nomo-gait-tune: --max-lambda caps the population of IPOP/BIPOP restarts; it needs --restarts ipop or bipop\n");
    return 2;
  }
  if (a.restart_at_option->count() > 0 && !ipop_or_bipop) {
    std::fprintf(stderr, "nomo-gait-tune: --restart-at says where IPOP/BIPOP restarts start; it needs --restarts ipop or bipop\n");
    return 2;
  }
  o.restart_at_start = restart_at == "start";
  if (a.max_lambda->count() > 0 && o.restart_max_lambda < o.lambda) {
    std::fprintf(stderr, "nomo-gait-tune: --max-lambda %d is below --lambda %d; the restarts never shrink the population\n", o.restart_max_lambda,
                 o.lambda);
    return 2;
  }
  return 0;
}

int RunTune(const nomo::tune::TunerOptions& o) {
  auto result = nomo::tune::RunTuner(o, [](const nomo::tune::GenerationReport& r) {
    const int width = 30;
    const int done = r.generations > 0 ? width * r.generation / r.generations : width;
    std::fprintf(stderr, "\r[%s%s] gen %d/%d  best %.3f  mean %.3f  sigma %.4f  %.1f evals/s   ",
                 std::string(static_cast<std::size_t>(done), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - done), '.').c_str(), r.generation, r.generations, r.best,
                 r.mean, r.sigma, r.evaluations_per_s);
  });
  std::fprintf(stderr, "\n");
  if (!result) {
    std::fprintf(stderr, "nomo-gait-tune: %s\n", result.error().message.c_str());
    return 1;
  }
  std::printf("nomo-gait-tune: %s %.3f after %d generations, %ld evaluations, sigma %.4f -> %s\n",
              o.fresh_noise ? "final mean's fitness on unused seeds" : "best fitness", result->best_fitness, result->generations, result->evaluations, result->final_sigma,
              result->params_file.c_str());
  return 0;
}

}  // namespace nomo::gait_tune_cli
