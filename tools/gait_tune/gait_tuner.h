#pragma once
// The gait tuner: CMA-ES over the twelve walk parameters of one robot type, candidates of a generation
// evaluated in parallel worker threads (each in its own simulator world), a CSV row per generation,
// a checkpoint after every generation (a run resumes exactly), and the best set written as the TOML
// file the agent loads.

#include <cstdint>
#include <functional>
#include <vector>

#include <string>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/optim/cmaes.h"
#include "walk_fitness.h"

namespace nomo::tune {

// Fitness (maximised) of one point of the CMA-ES search space. `noise_round` picks the noise seeds of a
// robust evaluation: every candidate of a generation gets the same round (common random numbers, so the
// ranking within a generation is fair); with fresh noise the round is the generation, else always 0.
using Fitness = std::function<double(const Eigen::VectorXd& x, std::uint64_t noise_round)>;

// Evaluates one generation: the fitness of every column of X, in order. The default (no evaluator in
// the options) runs `workers` threads on this machine; the MPI evaluator spreads them over ranks.
class GenerationEvaluator {
 public:
  virtual ~GenerationEvaluator() = default;
  virtual std::vector<double> Evaluate(const Eigen::MatrixXd& X, std::uint64_t noise_round, const Fitness& fitness) = 0;
};

struct TunerOptions {
  std::string config_dir;
  std::string out_dir = "tuning";
  int robot_type = 0;
  int mu = 5;
  int lambda = 40;
  double sigma0 = 0.5;
  bool start_from_config = false;  // default: the design's mean 0.5 in every unit coordinate
  std::string start_file;          // else, if set: start from this walk set (a typeT.toml of robot_type)
  int generations = 50;
  long max_evaluations = 0;  // 0 = no limit
  std::uint64_t seed = 1;
  double window_s = 10.0;
  int workers = 2;
  int robust_trials = 0;  // 0 = one deterministic trial per candidate; K = mean of K noisy trials
  // With robust_trials: draw the K noise seeds anew every generation instead of the same K throughout
  // (which the search overfits). The written set is then the search's final mean, evaluated once more
  // on seeds no generation used, since the best single score of a noisy run is biased upwards.
  bool fresh_noise = false;
  bool resume = false;
  bool combined_fitness = false;  // straight walk, then stop and turn on the spot (see WalkTrialOptions)
  bool circle_fitness = false;    // the curve walk: a 1 m-radius circle (see WalkTrialOptions)
  double fall_penalty_m = 0.0;    // a fall within the window costs this much more (see WalkTrialOptions)
  bool self_collision_rule = true;  // the referee's rule in every trial (see WalkTrialOptions)
  double arms_out_rad = 0.0;        // every candidate's (and the written set's) arms_out_rad (not searched)
  double support_push_m = 0.0;      // every candidate's (and the written set's) support_push_m (not searched)
  double support_push_peak = loco::kMidStancePushPeak;  // every candidate's (and the written set's) support_push_peak (not searched)
  // Every candidate's (and the written set's) duty_factor; with search_duty, only where the search starts
  // without a start set.
  double duty_factor = loco::kDesignDutyFactor;
  bool search_duty = false;  // also search the duty factor: one more dimension, after the feedback gains
  // Also search the support push and its peak: two more dimensions, after the duty factor, starting from
  // the start set's or support_push_m and support_push_peak.
  bool search_push = false;
  bool feedback = false;          // also tune the four feedback gains (16-D; the design's twelve otherwise)
  // With feedback: what its errors are measured against, for every candidate and the written set (not searched).
  loco::FeedbackReference feedback_reference = loco::FeedbackReference::kTilt;
  loco::WalkRanges ranges = loco::WalkRanges::kDesign;  // the box decoded into (Table 1, or extended)
  GenerationEvaluator* evaluator = nullptr;  // not owned; nullptr = `workers` local threads
  RestartStrategy restarts = RestartStrategy::kNone;  // IPOP/BIPOP/local; `generations` counts all runs
  int restart_stall_generations = 0;  // with restarts: also restart a run whose best has not improved this long (0: off)
  double restart_local_sigma = RestartOptions{}.local_sigma;  // RestartStrategy::kLocal: the restarted run's step size
  int restart_max_lambda = 0;     // IPOP/BIPOP: the large restarts' population stops doubling here (0: no cap)
  bool restart_at_start = false;  // IPOP/BIPOP: restart from the run's start point, not a random one near it
};

// The search space's dimension and the walk set a point of it (in CMA-ES coordinates) stands for.
int SearchDimension(const TunerOptions& options);
loco::WalkParameters DecodeCandidate(const loco::WalkParameterRanges& ranges, const Eigen::VectorXd& x, const TunerOptions& options);

// The noise seed of robust trial `trial` (0..K-1) in `noise_round`, and the round generation
// `generation` (1-based) evaluates in: always 0 unless the options ask for fresh noise.
std::uint64_t RobustTrialSeed(std::uint64_t run_seed, std::uint64_t noise_round, int trial);
std::uint64_t NoiseRound(const TunerOptions& options, int generation);

// The fitness these options define (what every worker, local or remote, evaluates).
Result<Fitness> MakeFitness(const TunerOptions& options);

struct GenerationReport {
  int generation = 0;
  int generations = 0;
  double best = 0.0;   // best fitness so far (maximised)
  double mean = 0.0;   // mean fitness of this generation
  double sigma = 0.0;
  long evaluations = 0;
  double evaluations_per_s = 0.0;
};

struct TunerResult {
  loco::WalkParameters best;  // the best candidate, or with fresh noise the final mean
  double best_fitness = 0.0;  // with fresh noise: the written (final mean) set's fitness on unused seeds
  long evaluations = 0;
  int generations = 0;
  double final_sigma = 0.0;
  std::string params_file;  // where the best set was written
};

// Runs the tuning; `progress` is called after every generation.
Result<TunerResult> RunTuner(const TunerOptions& options, const std::function<void(const GenerationReport&)>& progress);

}  // namespace nomo::tune
