#pragma once
// CMA-ES (Hansen's (mu/mu_w, lambda)-CMA-ES with cumulative step-size adaptation and rank-one plus
// rank-mu covariance updates) on Eigen, with any (mu, lambda), an ask/tell interface that hands out a
// whole generation at once, and seeding. The search runs on R^n; CmaEs::ToUnitBox maps a point into
// [0,1]^n smoothly (x -> (1 - cos(pi x)) / 2, periodic), so bounded problems need no clipping.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/rng.h"

namespace nomo::tune {

struct CmaEsOptions {
  int lambda = 0;        // population; 0 = 4 + floor(3 ln n)
  int mu = 0;            // parents; 0 = lambda / 2
  double sigma0 = 0.3;
  std::uint64_t seed = 1;
};

class CmaEs {
 public:
  CmaEs(const Eigen::VectorXd& mean0, const CmaEsOptions& options);

  // A generation of lambda candidates (columns).
  const Eigen::MatrixXd& Ask();
  // Their fitness, to be MINIMISED, in the order Ask returned them.
  void Tell(const std::vector<double>& fitness);

  const Eigen::VectorXd& mean() const { return mean_; }
  double sigma() const { return sigma_; }
  int generation() const { return generation_; }
  long evaluations() const { return evaluations_; }
  int lambda() const { return lambda_; }
  int mu() const { return mu_; }
  const Eigen::VectorXd& best() const { return best_x_; }
  double best_fitness() const { return best_f_; }
  // Condition number of C, for stopping rules.
  double condition() const;

  static Eigen::VectorXd ToUnitBox(const Eigen::VectorXd& x);
  // A point whose ToUnitBox is `unit` (the inverse on [0, 1]).
  static Eigen::VectorXd FromUnitBox(const Eigen::VectorXd& unit);

  // Checkpoint: the whole state as text; Restore() continues exactly where it stopped.
  std::string Save() const;
  static std::optional<CmaEs> Restore(const std::string& text);

 private:
  CmaEs() = default;
  void Setup();
  void UpdateEigen();  // symmetrise C, then Decompose
  void Decompose();    // B and D from C

  int n_ = 0, lambda_ = 0, mu_ = 0;
  Eigen::VectorXd weights_;
  double mueff_ = 0, cc_ = 0, cs_ = 0, c1_ = 0, cmu_ = 0, damps_ = 0, chi_n_ = 0;
  Eigen::VectorXd mean_, pc_, ps_;
  Eigen::MatrixXd C_, B_;
  Eigen::VectorXd D_;
  double sigma_ = 0;
  Eigen::MatrixXd arz_, arx_;
  int generation_ = 0;
  long evaluations_ = 0;
  long eigen_evaluation_ = 0;
  Eigen::VectorXd best_x_;
  double best_f_ = 1e300;
  Rng rng_{1};
  std::uint64_t seed_ = 1;
};

// Restarts (Auger & Hansen 2005, IPOP; Hansen 2009, BIPOP): when a run stagnates (step size below
// tol_x times its start, covariance condition above 1e14, or the generation bests of the last
// 10 + 30 n / lambda generations within tol_fun), start again from a random point near the initial
// mean — IPOP with twice the population each time; BIPOP alternating that with small populations
// and smaller steps, whichever regime has used fewer evaluations. On a noisy or chaotic fitness (the
// walk's) those numeric criteria never fire, so a run can also count as stagnated when its best has
// not improved for `stall_generations`.
// Local restarts (ours, for such a fitness): start again from the best point found so far, with the
// same population, a fresh (isotropic) covariance and the step size `local_sigma` — a run that has
// converged onto a narrow ridge of a chaotic fitness explores that point's neighbourhood again.
enum class RestartStrategy { kNone, kIpop, kBipop, kLocal };

// "none", "ipop", "bipop" or "local" (the CLI's names); nullopt for anything else.
std::optional<RestartStrategy> ParseRestartStrategy(const std::string& name);

struct RestartOptions {
  RestartStrategy strategy = RestartStrategy::kNone;
  int max_restarts = 9;  // large (population-doubling) restarts; with kLocal, all restarts
  double tol_x = 1e-11;    // relative to sigma0
  double tol_fun = 1e-12;
  int stall_generations = 0;  // > 0: also restart when the run's best has not improved for this many generations
  double local_sigma = 0.1;   // kLocal: the restarted run's step size
  // > 0: IPOP/BIPOP's large restarts double the population up to this many candidates and then keep
  // it (mu in proportion): once at the cap, each restart is a fresh run of that size from a random start.
  int max_lambda = 0;
  // IPOP/BIPOP: restart from the run's own start mean (with a new seed) instead of a random point near it.
  bool at_start = false;
};

class RestartingCmaEs {
 public:
  RestartingCmaEs(const Eigen::VectorXd& mean0, const CmaEsOptions& options, const RestartOptions& restarts);
  // Continues a checkpointed run (CmaEs::Restore); later restarts double from its population.
  RestartingCmaEs(CmaEs resumed, const Eigen::VectorXd& mean0, const CmaEsOptions& options, const RestartOptions& restarts);
  const Eigen::MatrixXd& Ask() { return es_->Ask(); }
  // Tells the current run; restarts it when it stagnated (the next Ask belongs to the new run).
  void Tell(const std::vector<double>& fitness);
  const Eigen::VectorXd& best() const { return best_x_; }
  double best_fitness() const { return best_f_; }
  long evaluations() const { return evaluations_before_ + es_->evaluations(); }
  int generations() const { return generations_before_ + es_->generation(); }
  int restarts() const { return restarts_; }
  int lambda() const { return es_->lambda(); }
  double sigma() const { return es_->sigma(); }
  const CmaEs& current() const { return *es_; }

  // Checkpoint of everything a restarting run carries between its runs (the restart counts, the
  // evaluations and generations before the current run, the best so far, the restart RNG) and the
  // current run (CmaEs::Save). Restore continues exactly; it also takes a plain CmaEs checkpoint (one
  // written before restarts were checkpointed, or by a run without restarts) as a run that has not
  // restarted yet. mean0, options and restarts must be the run's own.
  std::string Save() const;
  static std::optional<RestartingCmaEs> Restore(const std::string& text, const Eigen::VectorXd& mean0, const CmaEsOptions& options,
                                                const RestartOptions& restarts);

 private:
  bool Stagnated() const;
  void Restart();
  // The population of the large run after `large_restarts` doublings, held to max_lambda.
  int LargeLambda(int large_restarts) const;

  Eigen::VectorXd mean0_;
  CmaEsOptions base_;
  RestartOptions r_;
  std::optional<CmaEs> es_;
  std::vector<double> recent_bests_;
  int run_best_generation_ = 0;  // the generation the current run last improved its best in
  Eigen::VectorXd best_x_;
  double best_f_ = 1e300;
  long evaluations_before_ = 0;
  int generations_before_ = 0;
  int restarts_ = 0;
  int large_restarts_ = 0;
  long large_evaluations_ = 0, small_evaluations_ = 0;
  bool current_is_small_ = false;
  Rng rng_{1};
};

}  // namespace nomo::tune
