// nomo-gait-tune: CMA-ES tuning of the CPG walk in the embedded simulator.
//   nomo-gait-tune --robot-type 0 --mu 5 --lambda 40 --generations 50 --workers 2 --out DIR
//   nomo-gait-tune evaluate --params FILE --robot-type T --trials K [--window 10] [--robust]
//   nomo-gait-tune stride --robot-type T [--steps 12]

#include <CLI/CLI.hpp>

#ifdef NOMO_WITH_MPI
#include "gait_tune/mpi_evaluator.h"
#endif

#include <cstdio>

#include <cmath>
#include <functional>
#include <string>

#include "nomo/optim/cmaes.h"
#include "gait_tune/flat_foot_stride.h"
#include "gait_tune/gait_tuner.h"
#include "gait_tune/walk_fitness.h"
#include "nomo/core/angles.h"
#include "nomo/core/robot_model.h"

int main(int argc, char** argv) {
  CLI::App app{"nomo-gait-tune: CMA-ES tuning of the NomoFC CPG walk in nomo-sim"};
  nomo::tune::TunerOptions o;
  o.config_dir = NOMO_DEFAULT_CONFIG_DIR;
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
  std::string ranges_name = "design";
  app.add_option("--ranges", ranges_name, "the parameter box: design (Table 1) or extended (omega to 20 rad/s, r to 50 deg)")
      ->check(CLI::IsMember({"design", "extended"}));
  app.add_flag("--fresh-noise", o.fresh_noise, "with --robust: new noise seeds every generation; writes the final mean, scored on unused seeds");
  app.add_flag("--resume", o.resume, "continue the run in --out from its checkpoint");
  std::string tuner_restarts = "none";
  app.add_option("--restarts", tuner_restarts,
                 "none, ipop, bipop (restart a stagnated run with a new population) or local (from the best so far, with --restart-sigma)")
      ->check(CLI::IsMember({"none", "ipop", "bipop", "local"}));
  app.add_option("--restart-stall", o.restart_stall_generations,
                 "with --restarts: also restart a run whose best has not improved for N generations (0: only when it converges)")
      ->check(CLI::Range(0, 100000));
  auto* max_lambda = app.add_option("--max-lambda", o.restart_max_lambda,
                                     "with --restarts ipop or bipop: the restarts double the population up to N candidates, then keep N")
                         ->check(CLI::Range(1, 1000000));
  std::string restart_at = "random";
  auto* restart_at_option =
      app.add_option("--restart-at", restart_at,
                     "with --restarts ipop or bipop: start each restart at a random point near the run's start (random) or at it (start)")
          ->check(CLI::IsMember({"random", "start"}));
  auto* restart_sigma = app.add_option("--restart-sigma", o.restart_local_sigma, "with --restarts local: the restarted run's step size")
      ->check(CLI::Range(1e-6, 10.0));
  auto* from_config = app.add_flag("--from-config", o.start_from_config, "start from config/walk/typeT.toml instead of the unit box centre");
  app.add_option("--start", o.start_file, "start from this walk parameter file instead of the unit box centre")
      ->check(CLI::ExistingFile)
      ->excludes(from_config);
  app.add_flag("--combined", o.combined_fitness, "fitness also requires stopping and turning on the spot without falling");
  app.add_flag("--circle", o.circle_fitness, "curve-walk fitness: arc length along a 1 m-radius circle minus the radial error");
  app.add_option("--fall-penalty", o.fall_penalty_m, "a fall within the window costs this many metres more (0: the design's eq. 8 alone)")
      ->check(CLI::Range(0.0, 1000.0));
  double arms_out_deg = 0.0;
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
  bool no_self_collision_rule = false;
  app.add_flag("--no-self-collision-rule", no_self_collision_rule,
               "trials without the referee's self-collision rule (for comparisons with sets tuned without it)");
  app.add_flag("--feedback", o.feedback, "also tune the walk's four feedback gains (torso pitch and roll; 16-D)");
  std::string feedback_reference = "tilt";
  auto* feedback_reference_option =
      app.add_option("--feedback-reference", feedback_reference,
                     "with --feedback: the errors against the standing tilt (tilt) or against the stride's own usual attitude at "
                     "each point of its phase (stride)")
          ->check(CLI::IsMember({"tilt", "stride"}));
  app.add_option("--out", o.out_dir, "output folder: generations.csv, checkpoint.txt, typeT.toml");

  auto* evaluate = app.add_subcommand("evaluate", "evaluate a parameter file; prints one JSON object");
  std::string params_file;
  int trials = 1;
  bool robust = false;
  double window = 10.0;
  int type = 0;
  evaluate->add_option("--params", params_file, "walk parameter TOML")->required()->check(CLI::ExistingFile);
  evaluate->add_option("--robot-type", type, "robot type 0-4")->check(CLI::Range(0, 4));
  evaluate->add_option("--trials", trials, "trials")->check(CLI::Range(1, 10000));
  evaluate->add_option("--window", window, "walking window in seconds")->check(CLI::Range(0.5, 600.0));
  evaluate->add_flag("--robust", robust, "start-pose and sensor noise in every trial");
  bool combined = false;
  evaluate->add_flag("--combined", combined, "also stop and turn on the spot after the window");
  bool circle = false;
  evaluate->add_flag("--circle", circle, "walk a 1 m-radius circle instead (prints arc length, laps, radial error)");
  double eval_fall_penalty = -1.0;  // not given: the one before `evaluate` (default 0)
  evaluate->add_option("--fall-penalty", eval_fall_penalty, "a fall within the window costs this many metres more in the printed fitness")
      ->check(CLI::Range(0.0, 1000.0));
  double speed = -1.0;
  bool trace = false;
  evaluate->add_flag("--trace", trace, "straight walk: print the torso, feet and step amplitude every 0.1 s (then the JSON)");
  int trace_every = 5;
  evaluate->add_option("--trace-every", trace_every, "with --trace: a line every N 20-ms cycles")->check(CLI::Range(1, 100000));
  evaluate->add_option("--speed", speed, "forward request in m/s (default: the parameter set's maximum)");

  auto* benchmark = app.add_subcommand("benchmark", "CMA-ES on a test function: evaluations to reach the target");
  std::string function = "sphere";
  int dim = 10;
  double target = 1e-8;
  std::string restarts = "none";
  benchmark->add_option("--restarts", restarts, "none, ipop, bipop or local")->check(CLI::IsMember({"none", "ipop", "bipop", "local"}));
  benchmark->add_option("--function", function, "sphere, ellipsoid, rosenbrock or rastrigin")
      ->check(CLI::IsMember({"sphere", "ellipsoid", "rosenbrock", "rastrigin"}));
  benchmark->add_option("--dim", dim, "dimension")->check(CLI::Range(2, 200));
  benchmark->add_option("--target", target, "stop at this function value")->check(CLI::PositiveNumber);

  auto* stride_cmd = app.add_subcommand("stride", "the fastest flat-foot stride the joints can track within the design's ranges (kinematics only); one JSON object");
  int stride_type = 0;
  int stride_steps = 12;
  stride_cmd->add_option("--robot-type", stride_type, "robot type 0-4")->check(CLI::Range(0, 4));
  stride_cmd->add_option("--steps", stride_steps, "grid points per searched parameter")->check(CLI::Range(2, 40));

  bool use_mpi = false;
  double mpi_timeout_s = 600.0;
  app.add_flag("--mpi", use_mpi, "distribute the evaluations over the ranks of mpirun (rank 0 runs CMA-ES)");
  app.add_option("--mpi-timeout", mpi_timeout_s, "seconds a rank may take for one candidate before it counts as lost")
      ->check(CLI::Range(1.0, 86400.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  o.self_collision_rule = !no_self_collision_rule;
  o.arms_out_rad = nomo::DegToRad(arms_out_deg);
  if (o.fresh_noise && o.robust_trials <= 0) {
    std::fprintf(stderr, "nomo-gait-tune: --fresh-noise needs --robust K with K >= 1 (deterministic trials have no noise)\n");
    return 2;
  }
  o.ranges = nomo::loco::ParseWalkRanges(ranges_name).value_or(nomo::loco::WalkRanges::kDesign);
  if (feedback_reference_option->count() > 0 && !o.feedback) {
    std::fprintf(stderr, "nomo-gait-tune: --feedback-reference says what the tuned feedback answers; it needs --feedback\n");
    return 2;
  }
  o.feedback_reference = feedback_reference == "stride" ? nomo::loco::FeedbackReference::kStride : nomo::loco::FeedbackReference::kTilt;
  o.restarts = nomo::tune::ParseRestartStrategy(tuner_restarts).value_or(nomo::tune::RestartStrategy::kNone);  // checked by CLI11
  if (restart_sigma->count() > 0 && o.restarts != nomo::tune::RestartStrategy::kLocal) {
    std::fprintf(stderr, "nomo-gait-tune: --restart-sigma is the step size of local restarts; it needs --restarts local\n");
    return 2;
  }
  const bool ipop_or_bipop = o.restarts == nomo::tune::RestartStrategy::kIpop || o.restarts == nomo::tune::RestartStrategy::kBipop;
  if (max_lambda->count() > 0 && !ipop_or_bipop) {
    std::fprintf(stderr, "nomo-gait-tune: --max-lambda caps the population of IPOP/BIPOP restarts; it needs --restarts ipop or bipop\n");
    return 2;
  }
  if (restart_at_option->count() > 0 && !ipop_or_bipop) {
    std::fprintf(stderr, "nomo-gait-tune: --restart-at says where IPOP/BIPOP restarts start; it needs --restarts ipop or bipop\n");
    return 2;
  }
  o.restart_at_start = restart_at == "start";
  if (max_lambda->count() > 0 && o.restart_max_lambda < o.lambda) {
    std::fprintf(stderr, "nomo-gait-tune: --max-lambda %d is below --lambda %d; the restarts never shrink the population\n", o.restart_max_lambda,
                 o.lambda);
    return 2;
  }
#ifdef NOMO_WITH_MPI
  std::unique_ptr<nomo::tune::MpiSession> mpi;
  std::unique_ptr<nomo::tune::GenerationEvaluator> mpi_evaluator;
  if (use_mpi && !*benchmark && !*evaluate && !*stride_cmd) {
    mpi = std::make_unique<nomo::tune::MpiSession>(argc, argv);
    if (mpi->rank() > 0) {
      auto fitness = nomo::tune::MakeFitness(o);
      if (!fitness) {
        std::fprintf(stderr, "nomo-gait-tune (rank %d): %s\n", mpi->rank(), fitness.error().message.c_str());
        return 1;
      }
      if (!mpi->ServeAsWorker(*fitness)) {
        mpi.reset();  // MPI_Finalize; the thread of the evaluation that hung must not see exit()'s destructors
        std::fflush(nullptr);
        std::_Exit(0);
      }
      return 0;
    }
    mpi_evaluator = mpi->MakeEvaluator(mpi_timeout_s);
    o.evaluator = mpi_evaluator.get();
    std::fprintf(stderr, "nomo-gait-tune: %d MPI ranks\n", mpi->size());
  }
#else
  if (use_mpi) {
    std::fprintf(stderr, "nomo-gait-tune: built without MPI (install openmpi-bin libopenmpi-dev libboost-mpi-dev and rebuild)\n");
    return 2;
  }
#endif

  if (*benchmark) {
    std::function<double(const Eigen::VectorXd&)> f;
    if (function == "sphere") {
      f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
    } else if (function == "ellipsoid") {
      f = [](const Eigen::VectorXd& x) {
        double v = 0;
        for (Eigen::Index i = 0; i < x.size(); ++i) v += std::pow(1e6, static_cast<double>(i) / static_cast<double>(x.size() - 1)) * x[i] * x[i];
        return v;
      };
    } else if (function == "rastrigin") {
      f = [](const Eigen::VectorXd& x) {
        double v = 10.0 * static_cast<double>(x.size());
        for (Eigen::Index i = 0; i < x.size(); ++i) v += x[i] * x[i] - 10.0 * std::cos(2.0 * 3.141592653589793 * x[i]);
        return v;
      };
    } else {
      f = [](const Eigen::VectorXd& x) {
        double v = 0;
        for (Eigen::Index i = 0; i + 1 < x.size(); ++i) v += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
        return v;
      };
    }
    nomo::tune::CmaEsOptions co;
    co.sigma0 = o.sigma0;
    co.seed = o.seed;
    if (o.lambda != 40) co.lambda = o.lambda;  // default: the CMA-ES default population
    nomo::tune::RestartOptions ro;
    ro.strategy = nomo::tune::ParseRestartStrategy(restarts).value_or(nomo::tune::RestartStrategy::kNone);  // checked by CLI11
    nomo::tune::RestartingCmaEs es(Eigen::VectorXd::Constant(dim, 0.5), co, ro);
    const long budget = o.max_evaluations > 0 ? o.max_evaluations : 1000000;
    while (es.evaluations() < budget && !(es.best_fitness() < target)) {
      const Eigen::MatrixXd& X = es.Ask();
      std::vector<double> fit;
      for (Eigen::Index k = 0; k < X.cols(); ++k) fit.push_back(f(X.col(k)));
      es.Tell(fit);
      if (ro.strategy == nomo::tune::RestartStrategy::kNone && (es.current().sigma() < 1e-12 * co.sigma0)) break;  // converged
    }
    std::printf("{\"function\": \"%s\", \"dim\": %d, \"restarts\": \"%s\", \"evaluations\": %ld, \"reached\": %s, \"best\": %.6g, "
                "\"runs\": %d}\n", function.c_str(), dim, restarts.c_str(), es.evaluations(), es.best_fitness() < target ? "true" : "false",
                es.best_fitness(), es.restarts() + 1);
    return 0;
  }

  if (*stride_cmd) {
    auto model = nomo::LoadRobotModel(o.config_dir, stride_type);
    if (!model) {
      std::fprintf(stderr, "nomo-gait-tune stride: %s\n", model.error().message.c_str());
      return 1;
    }
    const nomo::tune::FlatFootStride b = nomo::tune::SearchFastestFlatFootStride(*model, stride_steps);
    const nomo::loco::GaitKinematics& g = b.kinematics;
    std::printf("{\"robot_type\": %d, \"leg_m\": %.4f, \"trackable_speed_m_s\": %.4f, \"reach_only_speed_m_s\": %.4f, "
                "\"at\": {\"omega_rad_s\": %.3f, \"H_m\": %.4f, \"alpha_max_m\": %.4f, \"h_m\": %.4f, \"r_deg\": %.2f}, "
                "\"sweep_speed_m_s\": %.4f, \"commanded_speed_m_s\": %.4f, \"peak_joint\": \"%s\", \"peak_joint_rate_rad_s\": %.3f, "
                "\"candidates\": %d}\n",
                stride_type, nomo::loco::WalkParameterRanges(model->Legs()).leg_m, g.trackable_speed_m_s, b.reach_only_m_s,
                b.best.omega_rad_s, b.best.H_m, b.best.alpha_max_m, b.best.h_m, nomo::RadToDeg(b.best.r_rad),
                g.sweep_speed_m_s, g.commanded_speed_m_s, std::string(nomo::EffectorName(g.peak_joint)).c_str(),
                g.peak_joint_rate_rad_s, b.candidates);
    return 0;
  }

  if (*evaluate) {
    auto model = nomo::LoadRobotModel(o.config_dir, type);
    if (!model) {
      std::fprintf(stderr, "nomo-gait-tune evaluate: %s\n", model.error().message.c_str());
      return 1;
    }
    auto params = nomo::loco::LoadWalkParameters(params_file, *model);
    if (!params) {
      std::fprintf(stderr, "nomo-gait-tune evaluate: %s\n", params.error().message.c_str());
      return 1;
    }
    auto steering = nomo::loco::LoadWalkSteering(o.config_dir + "/locomotion.toml");
    if (!steering) {
      std::fprintf(stderr, "nomo-gait-tune evaluate: %s\n", steering.error().message.c_str());
      return 1;
    }
    double fitness = 0, mean_speed = 0, lateral = 0, laps = 0, radial = 0, stride_hz = 0;
    int falls = 0, self_collisions = 0, collided = 0;
    std::string fall_times;  // JSON array items: when each fall happened, seconds since the walk started
    for (int k = 0; k < trials; ++k) {
      nomo::tune::WalkTrialOptions t;
      t.window_s = window;
      t.noisy = robust;
      t.speed_m_s = speed;
      t.steering = *steering;
      t.circle = circle;
      t.combined = combined;
      t.window_fall_penalty_m = eval_fall_penalty >= 0.0 ? eval_fall_penalty : o.fall_penalty_m;
      t.self_collision_rule = o.self_collision_rule;
      t.seed = static_cast<std::uint64_t>(k + 1);
      if (trace) t.trace = stdout;
      t.trace_every_cycles = trace_every;
      const auto r = nomo::tune::EvaluateWalk(*model, *params, t);
      fitness += r.fitness;
      mean_speed += r.speed_m_s;
      lateral += std::abs(r.lateral_m);
      laps += r.laps;
      radial += r.radial_error_m;
      stride_hz += r.stride_hz;
      falls += (r.fell || r.fell_stopping || r.fell_turning) ? 1 : 0;
      if (r.fell) {  // within the window (a combined trial's falls stopping or turning have no time)
        char item[32];
        std::snprintf(item, sizeof item, "%s%.2f", fall_times.empty() ? "" : ", ", r.fall_time_s);
        fall_times += item;
      }
      self_collisions += r.self_collision_fouls;
      collided += r.self_collision_fouls > 0 ? 1 : 0;
    }
    if (circle) {
      std::printf("{\"fitness\": %.4f, \"speed_along_circle_m_s\": %.4f, \"laps\": %.3f, \"radial_error_m\": %.4f, \"falls\": %d, "
                  "\"fall_times_s\": [%s], \"self_collision_fouls\": %d, \"trials_with_self_collisions\": %d, \"trials\": %d}\n",
                  fitness / trials, mean_speed / trials, laps / trials, radial / trials, falls, fall_times.c_str(), self_collisions,
                  collided, trials);
    } else {
      // What the set's full-speed stride asks of the joints (kinematics, see `stride`).
      const nomo::loco::GaitKinematics g = nomo::loco::AnalyseGaitKinematics(*model, *params);
      std::printf("{\"fitness\": %.4f, \"forward_speed_m_s\": %.4f, \"lateral_drift_m\": %.4f, \"falls\": %d, \"fall_times_s\": [%s], \"self_collision_fouls\": %d, "
                  "\"trials_with_self_collisions\": %d, \"trials\": %d, \"stride_hz\": %.4f, \"sweep_speed_m_s\": %.4f, \"trackable_speed_m_s\": %.4f, \"peak_joint\": \"%s\", \"peak_joint_rate_rad_s\": %.3f}\n",
                  fitness / trials, mean_speed / trials, lateral / trials, falls, fall_times.c_str(), self_collisions, collided, trials, stride_hz / trials, g.sweep_speed_m_s, g.trackable_speed_m_s,
                  std::string(nomo::EffectorName(g.peak_joint)).c_str(), g.peak_joint_rate_rad_s);
    }
    return 0;
  }

  auto result = nomo::tune::RunTuner(o, [](const nomo::tune::GenerationReport& r) {
    const int width = 30;
    const int done = r.generations > 0 ? width * r.generation / r.generations : width;
    std::fprintf(stderr, "\r[%s%s] gen %d/%d  best %.3f  mean %.3f  sigma %.4f  %.1f evals/s   ",
                 std::string(static_cast<std::size_t>(done), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - done), '.').c_str(), r.generation, r.generations, r.best,
                 r.mean, r.sigma, r.evaluations_per_s);
  });
  std::fprintf(stderr, "\n");
#ifdef NOMO_WITH_MPI
  if (mpi) {
    for (const std::string& line : mpi->StopWorkers(mpi_timeout_s)) std::fprintf(stderr, "nomo-gait-tune: MPI %s\n", line.c_str());
    if (mpi->any_unresponsive()) {
      // A rank can stop answering after its last result without ever being marked lost.
      const bool lost = mpi->any_lost();
      std::fprintf(stderr, "nomo-gait-tune: %sresults are written; a rank did not answer the stop%s, ending the job (MPI_Abort)\n",
                   lost ? "a rank was lost; " : "", lost ? " either" : "");
      std::fflush(nullptr);
      mpi->Abort(3);
    }
    if (mpi->any_lost()) {
      std::fprintf(stderr, "nomo-gait-tune: a rank was lost; results are written (exit code 3)\n");
      return 3;
    }
  }
#endif
  if (!result) {
    std::fprintf(stderr, "nomo-gait-tune: %s\n", result.error().message.c_str());
    return 1;
  }
  std::printf("nomo-gait-tune: %s %.3f after %d generations, %ld evaluations, sigma %.4f -> %s\n",
              o.fresh_noise ? "final mean's fitness on unused seeds" : "best fitness", result->best_fitness, result->generations, result->evaluations, result->final_sigma,
              result->params_file.c_str());
  return 0;
}
