#include "gait_tuner.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "nomo/optim/cmaes.h"
#include "nomo/core/angles.h"

namespace nomo::tune {
namespace {

std::array<double, loco::WalkParameters::kCount> ToArray(const Eigen::VectorXd& u) {
  std::array<double, loco::WalkParameters::kCount> a{};
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = u[static_cast<Eigen::Index>(i)];
  return a;
}

}  // namespace

std::uint64_t RobustTrialSeed(std::uint64_t run_seed, std::uint64_t noise_round, int trial) {
  // Round 0 keeps the seeds runs always had. K is at most 1000, so rounds never share a seed.
  return run_seed * 100003 + noise_round * 1000003 + static_cast<std::uint64_t>(trial);
}

std::uint64_t NoiseRound(const TunerOptions& o, int generation) {
  return o.fresh_noise ? static_cast<std::uint64_t>(generation) : 0;
}

int SearchDimension(const TunerOptions& o) {
  return static_cast<int>(loco::WalkParameters::kCount + (o.feedback ? loco::WalkFeedback::kCount : 0) + (o.search_duty ? 1 : 0) +
                          (o.search_push ? 2 : 0));
}

namespace {

// Where the searched extras sit in a point of the search space: after the twelve and the feedback gains,
// the duty factor, then the push and its peak (each index only meaningful when that extra is searched).
struct ExtraIndices {
  Eigen::Index duty = 0;
  Eigen::Index push = 0;
  Eigen::Index peak = 0;
};

ExtraIndices Extras(const TunerOptions& o) {
  ExtraIndices e;
  Eigen::Index next = static_cast<Eigen::Index>(loco::WalkParameters::kCount + (o.feedback ? loco::WalkFeedback::kCount : 0));
  if (o.search_duty) e.duty = next++;
  if (o.search_push) {
    e.push = next++;
    e.peak = next++;
  }
  return e;
}

}  // namespace

loco::WalkParameters DecodeCandidate(const loco::WalkParameterRanges& ranges, const Eigen::VectorXd& x, const TunerOptions& o) {
  const Eigen::VectorXd u = CmaEs::ToUnitBox(x);
  loco::WalkParameters p = ranges.Decode(ToArray(u));
  // The angles as typeT.toml stores them (degrees): the set measured is bit for bit the set written.
  p.r_rad = DegToRad(RadToDeg(p.r_rad));
  p.roll_max_rad = DegToRad(RadToDeg(p.roll_max_rad));
  p.arms_out_rad = o.arms_out_rad;
  p.support_push_m = o.support_push_m;
  p.support_push_peak = o.support_push_peak;
  p.duty_factor = o.duty_factor;
  if (o.feedback && u.size() >= static_cast<Eigen::Index>(loco::WalkParameters::kCount + loco::WalkFeedback::kCount)) {
    std::array<double, loco::WalkFeedback::kCount> f{};
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = u[static_cast<Eigen::Index>(loco::WalkParameters::kCount + i)];
    p.feedback = loco::WalkFeedback::Decode(f);
    p.feedback.reference = o.feedback_reference;
  }
  if (u.size() == SearchDimension(o)) {
    const ExtraIndices e = Extras(o);
    if (o.search_duty) p.duty_factor = loco::DutyFactorFromUnit(u[e.duty]);
    if (o.search_push) {
      p.support_push_m = loco::SupportPushFromUnit(u[e.push]);
      p.support_push_peak = loco::PushPeakFromUnit(u[e.peak]);
    }
  }
  return p;
}

Result<Fitness> MakeFitness(const TunerOptions& o) {
  auto model = LoadRobotModel(o.config_dir, o.robot_type);
  if (!model) return model.error();
  auto steering = loco::LoadWalkSteering(o.config_dir + "/locomotion.toml");
  if (!steering) return steering.error();
  auto attitude = LoadAttitudeConfig(o.config_dir + "/imu.toml");
  if (!attitude) return attitude.error();
  const loco::WalkParameterRanges ranges(model->Legs(), o.ranges);
  return Fitness([model = *model, steering = *steering, attitude = *attitude, ranges, o](const Eigen::VectorXd& x, std::uint64_t noise_round) {
    const loco::WalkParameters p = DecodeCandidate(ranges, x, o);
    WalkTrialOptions t;
    t.steering = steering;
    t.attitude = attitude;
    t.combined = o.combined_fitness;
    t.circle = o.circle_fitness;
    t.window_s = o.window_s;
    t.window_fall_penalty_m = o.fall_penalty_m;
    t.self_collision_rule = o.self_collision_rule;
    if (o.robust_trials <= 0) return EvaluateWalk(model, p, t).fitness;
    double sum = 0.0;
    for (int k = 0; k < o.robust_trials; ++k) {
      t.noisy = true;
      t.seed = RobustTrialSeed(o.seed, noise_round, k);
      sum += EvaluateWalk(model, p, t).fitness;
    }
    return sum / o.robust_trials;
  });
}

namespace {

RestartOptions RestartOptionsOf(const TunerOptions& o) {
  RestartOptions r;
  r.strategy = o.restarts;
  r.stall_generations = o.restart_stall_generations;
  r.local_sigma = o.restart_local_sigma;
  r.max_lambda = o.restart_max_lambda;
  r.at_start = o.restart_at_start;
  return r;
}

CmaEsOptions CmaEsOptionsOf(const TunerOptions& o) {
  CmaEsOptions co;
  co.mu = o.mu;
  co.lambda = o.lambda;
  co.sigma0 = o.sigma0;
  co.seed = o.seed;
  return co;
}

// A start set (read from `start`) must agree with the run on everything the run does not search.
Status CheckStartSet(const loco::WalkParameters& p, const std::string& start, const TunerOptions& o) {
  if (p.ranges == loco::WalkRanges::kExtended && o.ranges == loco::WalkRanges::kDesign) {
    return Error{start + ": an extended-range set does not fit a design-range run (give --ranges extended)"};
  }
  if (std::abs(RadToDeg(p.arms_out_rad) - RadToDeg(o.arms_out_rad)) > 1e-9) {
    return Error{start + ": its arms_out_deg is " + std::to_string(RadToDeg(p.arms_out_rad)) + ", the run's " +
                 std::to_string(RadToDeg(o.arms_out_rad)) + " (give --arms-out to match; the arms are not searched)"};
  }
  if (!o.search_push && p.support_push_m != o.support_push_m) {
    return Error{start + ": its support_push_m is " + std::to_string(p.support_push_m) + ", the run's " +
                 std::to_string(o.support_push_m) + " (give --support-push to match, or --search-push)"};
  }
  if (!o.search_push && p.support_push_peak != o.support_push_peak) {
    return Error{start + ": its support_push_peak is " + std::to_string(p.support_push_peak) + ", the run's " +
                 std::to_string(o.support_push_peak) + " (give --push-peak to match, or --search-push)"};
  }
  if (!o.search_duty && p.duty_factor != o.duty_factor) {
    return Error{start + ": its duty_factor is " + std::to_string(p.duty_factor) + ", the run's " +
                 std::to_string(o.duty_factor) + " (give --duty-factor to match; the duty factor is not searched)"};
  }
  if (o.feedback && p.feedback.Any() && p.feedback.reference != o.feedback_reference) {
    return Error{start + ": its feedback is measured against the " + loco::FeedbackReferenceName(p.feedback.reference) +
                 ", the run's against the " + loco::FeedbackReferenceName(o.feedback_reference) + " (give --feedback-reference to match)"};
  }
  return Ok{};
}

// Where the search starts, in unit coordinates: the centre of the box, or the start set if there is one.
Result<Eigen::VectorXd> StartMean(const TunerOptions& o, const RobotModel& model, const loco::WalkParameterRanges& ranges) {
  Eigen::VectorXd mean = Eigen::VectorXd::Constant(SearchDimension(o), 0.5);
  // Where the searched extras start: the start set's values if there is one, else the options'.
  double start_duty = o.duty_factor, start_push = o.support_push_m, start_peak = o.support_push_peak;
  if (o.start_from_config || !o.start_file.empty()) {
    auto p = o.start_from_config ? loco::LoadWalkParameters(o.config_dir, o.robot_type, model)
                                 : loco::LoadWalkParameters(o.start_file, model);
    if (!p) return p.error();
    const std::string start = o.start_from_config ? o.config_dir + "/walk/type" + std::to_string(o.robot_type) + ".toml" : o.start_file;
    if (auto s = CheckStartSet(*p, start, o); !s) return s.error();
    const auto u = ranges.Encode(*p);
    for (std::size_t i = 0; i < u.size(); ++i) mean[static_cast<Eigen::Index>(i)] = u[i];
    if (o.feedback) {
      const auto f = p->feedback.Encode();
      for (std::size_t i = 0; i < f.size(); ++i) mean[static_cast<Eigen::Index>(u.size() + i)] = f[i];
    }
    start_duty = p->duty_factor;
    start_push = p->support_push_m;
    start_peak = p->support_push_peak;
  }
  const ExtraIndices extras = Extras(o);
  if (o.search_duty) mean[extras.duty] = loco::DutyFactorToUnit(start_duty);
  if (o.search_push) {
    mean[extras.push] = loco::SupportPushToUnit(start_push);
    mean[extras.peak] = loco::PushPeakToUnit(start_peak);
  }
  return mean;
}

// The run checkpointed in `checkpoint`, continued.
Result<RestartingCmaEs> ResumeSearch(const std::string& checkpoint, const Eigen::VectorXd& mean, const CmaEsOptions& co,
                                     const RestartOptions& restart_options) {
  std::ifstream in(checkpoint);
  if (!in) return Error{checkpoint + ": no checkpoint to resume from"};
  std::stringstream text;
  text << in.rdbuf();
  auto restored = RestartingCmaEs::Restore(text.str(), CmaEs::FromUnitBox(mean), co, restart_options);
  if (!restored) {
    // Name a dimension mismatch rather than calling the file broken.
    const std::string all = text.str();
    const std::size_t at = all.rfind("cmaes ");
    auto current = at == std::string::npos ? std::nullopt : CmaEs::Restore(all.substr(at));
    if (current && current->mean().size() != mean.size()) {
      return Error{checkpoint + ": a " + std::to_string(current->mean().size()) + "-D run, resumed as " +
                   std::to_string(mean.size()) + "-D (give --feedback, --search-duty and --search-push exactly when the run had them)"};
    }
    return Error{checkpoint + ": not a valid checkpoint"};
  }
  return std::move(*restored);
}

// The search: resumed from its checkpoint, or new from `mean` with a new CSV file of generations.
Result<RestartingCmaEs> StartSearch(const TunerOptions& o, const Eigen::VectorXd& mean, const std::string& checkpoint,
                                    const std::string& csv_file) {
  const CmaEsOptions co = CmaEsOptionsOf(o);
  const RestartOptions restart_options = RestartOptionsOf(o);
  if (o.resume) return ResumeSearch(checkpoint, mean, co, restart_options);
  RestartingCmaEs es(CmaEs::FromUnitBox(mean), co, restart_options);
  std::ofstream csv(csv_file);
  if (!csv) return Error{csv_file + ": cannot write"};
  csv << "generation,best,mean,sigma2,evaluations\n";
  return es;
}

// Every candidate's (column of X's) fitness, negated for the minimising search: by the options'
// evaluator, else by the local worker threads.
std::vector<double> EvaluateGeneration(const TunerOptions& o, const Eigen::MatrixXd& X, std::uint64_t round, const Fitness& fitness_of) {
  std::vector<double> minimise(static_cast<std::size_t>(X.cols()));
  if (o.evaluator) {
    const std::vector<double> f = o.evaluator->Evaluate(X, round, fitness_of);
    for (std::size_t k = 0; k < minimise.size(); ++k) minimise[k] = -f[k];
    return minimise;
  }
  const int workers = std::max(1, o.workers);
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (int k = next++; k < X.cols(); k = next++) minimise[static_cast<std::size_t>(k)] = -fitness_of(X.col(k), round);
    });
  }
  for (auto& t : pool) t.join();
  return minimise;
}

// One generation: its candidates asked for, evaluated and told; what it did.
GenerationReport RunGeneration(const TunerOptions& o, RestartingCmaEs& es, const Fitness& fitness_of) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXd X = es.Ask();
  const std::uint64_t round = NoiseRound(o, es.generations() + 1);
  const std::vector<double> minimise = EvaluateGeneration(o, X, round, fitness_of);
  es.Tell(minimise);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  GenerationReport r;
  r.generation = es.generations();
  r.generations = o.generations;
  r.best = -es.best_fitness();
  double mean_fitness = 0.0;
  for (double f : minimise) mean_fitness -= f;
  r.mean = mean_fitness / static_cast<double>(minimise.size());
  r.sigma = es.sigma();
  r.evaluations = es.evaluations();
  r.evaluations_per_s = static_cast<double>(X.cols()) * std::max(1, o.robust_trials) / std::max(1e-9, seconds);
  return r;
}

// The generation's CSV row, and the checkpoint after it.
void WriteGeneration(const GenerationReport& r, const RestartingCmaEs& es, const std::string& csv_file, const std::string& checkpoint) {
  std::ofstream csv(csv_file, std::ios::app);
  csv << r.generation << ',' << r.best << ',' << r.mean << ',' << r.sigma * r.sigma << ',' << r.evaluations << '\n';
  std::ofstream cp(checkpoint + ".tmp");
  cp << es.Save();
  cp.close();
  std::error_code ec;
  std::filesystem::rename(checkpoint + ".tmp", checkpoint, ec);  // atomic: a crash leaves the old one
}

// The run's result, its set written as the TOML file the agent loads.
Result<TunerResult> FinishRun(const TunerOptions& o, const loco::WalkParameterRanges& ranges, const RestartingCmaEs& es,
                              const Fitness& fitness_of) {
  TunerResult result;
  if (o.fresh_noise && o.robust_trials > 0) {
    // A round past every generation's: seeds the search never saw.
    result.best = DecodeCandidate(ranges, es.current().mean(), o);
    result.best_fitness = fitness_of(es.current().mean(), NoiseRound(o, es.generations() + 1));
  } else {
    result.best = DecodeCandidate(ranges, es.best(), o);
    result.best_fitness = -es.best_fitness();
  }
  result.evaluations = es.evaluations();
  result.generations = es.generations();
  result.final_sigma = es.sigma();
  result.params_file = o.out_dir + "/type" + std::to_string(o.robot_type) + ".toml";
  char comment[160];
  std::snprintf(comment, sizeof comment, "nomo-gait-tune: mu %d, lambda %d, %d generations, %ld evaluations, fitness %.3f",
                es.current().mu(), es.lambda(), result.generations, result.evaluations, result.best_fitness);
  if (auto s = loco::SaveWalkParameters(result.params_file, result.best, o.robot_type, comment); !s) return s.error();
  return result;
}

}  // namespace

Result<TunerResult> RunTuner(const TunerOptions& o, const std::function<void(const GenerationReport&)>& progress) {
  auto model = LoadRobotModel(o.config_dir, o.robot_type);
  if (!model) return model.error();
  const loco::WalkParameterRanges ranges(model->Legs(), o.ranges);
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) return Error{o.out_dir + ": cannot create: " + ec.message()};
  const std::string checkpoint = o.out_dir + "/checkpoint.txt";
  const std::string csv_file = o.out_dir + "/generations.csv";

  auto mean = StartMean(o, *model, ranges);
  if (!mean) return mean.error();
  auto started = StartSearch(o, *mean, checkpoint, csv_file);
  if (!started) return started.error();
  RestartingCmaEs es = std::move(started).value();

  auto fitness = MakeFitness(o);
  if (!fitness) return fitness.error();
  const Fitness& fitness_of = *fitness;

  while (es.generations() < o.generations && (o.max_evaluations <= 0 || es.evaluations() < o.max_evaluations)) {
    const GenerationReport r = RunGeneration(o, es, fitness_of);
    WriteGeneration(r, es, csv_file, checkpoint);
    if (progress) progress(r);
  }
  return FinishRun(o, ranges, es, fitness_of);
}

}  // namespace nomo::tune
