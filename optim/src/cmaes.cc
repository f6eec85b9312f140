#include "nomo/optim/cmaes.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace nomo::tune {

CmaEs::CmaEs(const Eigen::VectorXd& mean0, const CmaEsOptions& o) {
  n_ = static_cast<int>(mean0.size());
  lambda_ = o.lambda > 0 ? o.lambda : 4 + static_cast<int>(std::floor(3.0 * std::log(n_)));
  mu_ = o.mu > 0 ? std::min(o.mu, lambda_) : lambda_ / 2;
  sigma_ = o.sigma0;
  mean_ = mean0;
  seed_ = o.seed;
  rng_.Seed(o.seed);
  Setup();
  pc_ = Eigen::VectorXd::Zero(n_);
  ps_ = Eigen::VectorXd::Zero(n_);
  C_ = Eigen::MatrixXd::Identity(n_, n_);
  B_ = Eigen::MatrixXd::Identity(n_, n_);
  D_ = Eigen::VectorXd::Ones(n_);
}

void CmaEs::Setup() {
  // Strategy parameters (Hansen, "The CMA Evolution Strategy: A Tutorial", 2016, Table 1).
  weights_.resize(mu_);
  for (int i = 0; i < mu_; ++i) weights_[i] = std::log(mu_ + 0.5) - std::log(i + 1.0);
  weights_ /= weights_.sum();
  mueff_ = 1.0 / weights_.squaredNorm();
  const double n = n_;
  cc_ = (4.0 + mueff_ / n) / (n + 4.0 + 2.0 * mueff_ / n);
  cs_ = (mueff_ + 2.0) / (n + mueff_ + 5.0);
  c1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mueff_);
  cmu_ = std::min(1.0 - c1_, 2.0 * (mueff_ - 2.0 + 1.0 / mueff_) / ((n + 2.0) * (n + 2.0) + mueff_));
  damps_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff_ - 1.0) / (n + 1.0)) - 1.0) + cs_;
  chi_n_ = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
}

const Eigen::MatrixXd& CmaEs::Ask() {
  // A generation's draws depend only on the seed and the generation: a resumed run is identical.
  rng_.Seed(seed_ * 7919 + static_cast<std::uint64_t>(generation_));
  arz_.resize(n_, lambda_);
  arx_.resize(n_, lambda_);
  for (int k = 0; k < lambda_; ++k) {
    for (int i = 0; i < n_; ++i) arz_(i, k) = rng_.Normal(0.0, 1.0);
    arx_.col(k) = mean_ + sigma_ * (B_ * (D_.cwiseProduct(arz_.col(k))));
  }
  return arx_;
}

void CmaEs::Tell(const std::vector<double>& fitness) {
  std::vector<int> order(static_cast<std::size_t>(lambda_));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return fitness[static_cast<std::size_t>(a)] < fitness[static_cast<std::size_t>(b)]; });
  evaluations_ += lambda_;
  ++generation_;
  const int best = order[0];
  if (fitness[static_cast<std::size_t>(best)] < best_f_) {
    best_f_ = fitness[static_cast<std::size_t>(best)];
    best_x_ = arx_.col(best);
  }
  const Eigen::VectorXd old_mean = mean_;
  Eigen::VectorXd zmean = Eigen::VectorXd::Zero(n_);
  mean_.setZero();
  for (int i = 0; i < mu_; ++i) {
    mean_ += weights_[i] * arx_.col(order[static_cast<std::size_t>(i)]);
    zmean += weights_[i] * arz_.col(order[static_cast<std::size_t>(i)]);
  }
  // Cumulation: step-size path (in the isotropic coordinates) and covariance path.
  ps_ = (1.0 - cs_) * ps_ + std::sqrt(cs_ * (2.0 - cs_) * mueff_) * (B_ * zmean);
  const double ps_norm = ps_.norm();
  const bool hsig = ps_norm / std::sqrt(1.0 - std::pow(1.0 - cs_, 2.0 * generation_)) / chi_n_ < 1.4 + 2.0 / (n_ + 1.0);
  const Eigen::VectorXd y = (mean_ - old_mean) / sigma_;
  pc_ = (1.0 - cc_) * pc_ + (hsig ? std::sqrt(cc_ * (2.0 - cc_) * mueff_) : 0.0) * y;
  // Rank-one and rank-mu update.
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n_, n_);
  for (int i = 0; i < mu_; ++i) {
    const Eigen::VectorXd yi = (arx_.col(order[static_cast<std::size_t>(i)]) - old_mean) / sigma_;
    rank_mu += weights_[i] * yi * yi.transpose();
  }
  C_ = (1.0 - c1_ - cmu_) * C_ + c1_ * (pc_ * pc_.transpose() + (hsig ? 0.0 : cc_ * (2.0 - cc_)) * C_) + cmu_ * rank_mu;
  // Cumulative step-size adaptation.
  sigma_ *= std::exp((cs_ / damps_) * (ps_norm / chi_n_ - 1.0));
  if (static_cast<double>(evaluations_ - eigen_evaluation_) > lambda_ / (c1_ + cmu_) / n_ / 10.0) UpdateEigen();
}

void CmaEs::UpdateEigen() {
  eigen_evaluation_ = evaluations_;
  // In place, the transpose read while C_ is written (aliasing), so C_'s triangles can end up apart in
  // their last bits. Kept as it is: every committed run's samples depend on these exact bits, and the
  // checkpoint carries C_, B_ and D_ as they are, so a resume does not depend on them being symmetric.
  C_ = 0.5 * (C_ + C_.transpose());
  Decompose();
}

void CmaEs::Decompose() {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C_);
  B_ = es.eigenvectors();
  D_ = es.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
}

double CmaEs::condition() const { return (D_.maxCoeff() / D_.minCoeff()) * (D_.maxCoeff() / D_.minCoeff()); }

Eigen::VectorXd CmaEs::ToUnitBox(const Eigen::VectorXd& x) {
  return (1.0 - (x.array() * 3.14159265358979323846).cos()) / 2.0;
}

Eigen::VectorXd CmaEs::FromUnitBox(const Eigen::VectorXd& u) {
  return (1.0 - 2.0 * u.array().min(1.0).max(0.0)).acos() / 3.14159265358979323846;
}

std::string CmaEs::Save() const {
  std::ostringstream out;
  out.precision(17);
  out << "cmaes 2\n" << n_ << ' ' << lambda_ << ' ' << mu_ << ' ' << sigma_ << ' ' << generation_ << ' ' << evaluations_
      << ' ' << eigen_evaluation_ << ' ' << best_f_ << ' ' << seed_ << '\n';
  auto vec = [&](const Eigen::VectorXd& v) {
    for (int i = 0; i < v.size(); ++i) out << v[i] << ' ';
    out << '\n';
  };
  vec(mean_);
  vec(pc_);
  vec(ps_);
  vec(best_x_.size() ? best_x_ : Eigen::VectorXd::Zero(n_));
  for (int r = 0; r < n_; ++r) vec(C_.row(r).transpose());
  // The eigendecomposition the next generation samples with, as it is: it is only refreshed every few
  // generations, and C's triangles can differ in their last bits (UpdateEigen), so recomputing it on
  // restore could sample differently.
  for (int r = 0; r < n_; ++r) vec(B_.row(r).transpose());
  vec(D_);
  out << generation_ << '\n';  // the RNG is re-seeded from seed and generation on restore
  return out.str();
}

std::optional<CmaEs> CmaEs::Restore(const std::string& text) {
  std::istringstream in(text);
  std::string magic;
  int version = 0;
  CmaEs c;
  // A version 1 checkpoint has no eigendecomposition; it is computed from C as saved.
  if (!(in >> magic >> version) || magic != "cmaes" || (version != 1 && version != 2)) return std::nullopt;
  if (!(in >> c.n_ >> c.lambda_ >> c.mu_ >> c.sigma_ >> c.generation_ >> c.evaluations_ >> c.eigen_evaluation_ >> c.best_f_ >> c.seed_)) {
    return std::nullopt;
  }
  if (c.n_ <= 0 || c.n_ > 1000 || c.lambda_ < 2 || c.mu_ < 1 || c.mu_ > c.lambda_ || !(c.sigma_ > 0) || !std::isfinite(c.sigma_)) return std::nullopt;
  auto vec = [&](Eigen::VectorXd& v) {
    v.resize(c.n_);
    for (int i = 0; i < c.n_; ++i) {
      if (!(in >> v[i])) return false;
    }
    return true;
  };
  if (!vec(c.mean_) || !vec(c.pc_) || !vec(c.ps_) || !vec(c.best_x_)) return std::nullopt;
  c.C_.resize(c.n_, c.n_);
  for (int r = 0; r < c.n_; ++r) {
    for (int k = 0; k < c.n_; ++k) {
      if (!(in >> c.C_(r, k))) return std::nullopt;
    }
  }
  c.Setup();
  if (version == 1) {
    // The eigendecomposition is that of C as saved, if the run refreshed it in its last generation (as
    // it does whenever lambda is not small against the dimension). Symmetrising C again first, as this
    // used to, moves it by the last bits its triangles differ in (see UpdateEigen).
    c.Decompose();
    return c;
  }
  c.B_.resize(c.n_, c.n_);
  for (int r = 0; r < c.n_; ++r) {
    for (int k = 0; k < c.n_; ++k) {
      if (!(in >> c.B_(r, k))) return std::nullopt;
    }
  }
  if (!vec(c.D_) || !(c.D_.array() > 0.0).all()) return std::nullopt;
  return c;
}

std::optional<RestartStrategy> ParseRestartStrategy(const std::string& name) {
  if (name == "none") return RestartStrategy::kNone;
  if (name == "ipop") return RestartStrategy::kIpop;
  if (name == "bipop") return RestartStrategy::kBipop;
  if (name == "local") return RestartStrategy::kLocal;
  return std::nullopt;
}

RestartingCmaEs::RestartingCmaEs(const Eigen::VectorXd& mean0, const CmaEsOptions& options, const RestartOptions& restarts)
    : mean0_(mean0), base_(options), r_(restarts) {
  rng_.Seed(options.seed * 31 + 17);
  es_.emplace(mean0, options);
  base_.lambda = es_->lambda();
  base_.mu = es_->mu();
}

RestartingCmaEs::RestartingCmaEs(CmaEs resumed, const Eigen::VectorXd& mean0, const CmaEsOptions& options, const RestartOptions& restarts)
    : mean0_(mean0), base_(options), r_(restarts) {
  rng_.Seed(options.seed * 31 + 17);
  es_.emplace(std::move(resumed));
  base_.lambda = es_->lambda();
  base_.mu = es_->mu();
  best_f_ = es_->best_fitness();
  best_x_ = es_->best();
  run_best_generation_ = es_->generation();
}

bool RestartingCmaEs::Stagnated() const {
  // The limit counts the large (doubling) restarts; BIPOP's small runs in between come on top.
  if (r_.strategy == RestartStrategy::kNone) return false;
  if ((r_.strategy == RestartStrategy::kLocal ? restarts_ : large_restarts_) >= r_.max_restarts) return false;
  const CmaEs& e = *es_;
  if (e.sigma() < r_.tol_x * base_.sigma0) return true;
  if (e.condition() > 1e14) return true;
  if (r_.stall_generations > 0 && e.generation() - run_best_generation_ >= r_.stall_generations) return true;
  const std::size_t window = 10 + static_cast<std::size_t>(std::ceil(30.0 * static_cast<double>(mean0_.size()) / e.lambda()));
  if (recent_bests_.size() >= window) {
    const auto [lo, hi] = std::minmax_element(recent_bests_.end() - static_cast<std::ptrdiff_t>(window), recent_bests_.end());
    if (*hi - *lo < r_.tol_fun) return true;
  }
  return false;
}

void RestartingCmaEs::Tell(const std::vector<double>& fitness) {
  const double run_best_before = es_->best_fitness();
  es_->Tell(fitness);
  recent_bests_.push_back(*std::min_element(fitness.begin(), fitness.end()));
  if (es_->best_fitness() < run_best_before) run_best_generation_ = es_->generation();
  if (es_->best_fitness() < best_f_) {
    best_f_ = es_->best_fitness();
    best_x_ = es_->best();
  }
  if (Stagnated()) Restart();
}

int RestartingCmaEs::LargeLambda(int large_restarts) const {
  long lambda = base_.lambda;
  for (int k = 0; k < large_restarts && (r_.max_lambda <= 0 || lambda < r_.max_lambda); ++k) lambda *= 2;
  if (r_.max_lambda > 0) lambda = std::min<long>(lambda, std::max(r_.max_lambda, base_.lambda));
  return static_cast<int>(lambda);
}

void RestartingCmaEs::Restart() {
  evaluations_before_ += es_->evaluations();
  generations_before_ += es_->generation();
  (current_is_small_ ? small_evaluations_ : large_evaluations_) += es_->evaluations();
  ++restarts_;
  CmaEsOptions o = base_;
  o.seed = base_.seed + static_cast<std::uint64_t>(restarts_) * 1000003ULL;
  if (r_.strategy == RestartStrategy::kLocal) {
    o.sigma0 = r_.local_sigma;
    es_.emplace(best_x_, o);
    recent_bests_.clear();
    run_best_generation_ = 0;
    return;
  }
  const bool small = r_.strategy == RestartStrategy::kBipop && large_restarts_ > 0 && small_evaluations_ < large_evaluations_;
  if (small) {
    // BIPOP's small regime: a population between the default and half the last large one, a smaller step.
    const double u = rng_.Uniform01();
    const double large_lambda = LargeLambda(large_restarts_);
    o.lambda = std::max(base_.lambda, static_cast<int>(std::floor(base_.lambda * std::pow(0.5 * large_lambda / base_.lambda, u * u))));
    o.mu = std::max(1, o.lambda * base_.mu / base_.lambda);
    o.sigma0 = base_.sigma0 * std::pow(10.0, -2.0 * rng_.Uniform01());
  } else {
    ++large_restarts_;
    o.lambda = LargeLambda(large_restarts_);
    o.mu = std::max(1, static_cast<int>(static_cast<long>(base_.mu) * o.lambda / base_.lambda));
  }
  current_is_small_ = small;
  Eigen::VectorXd mean = mean0_;
  if (!r_.at_start)
    for (Eigen::Index i = 0; i < mean.size(); ++i) mean[i] += base_.sigma0 * rng_.Uniform(-1.0, 1.0);
  es_.emplace(mean, o);
  recent_bests_.clear();
  run_best_generation_ = 0;
}

std::string RestartingCmaEs::Save() const {
  std::ostringstream out;
  out.precision(17);
  out << "restarting 1\n"
      << base_.lambda << ' ' << base_.mu << ' ' << restarts_ << ' ' << large_restarts_ << ' ' << evaluations_before_ << ' ' << generations_before_ << ' '
      << large_evaluations_ << ' ' << small_evaluations_ << ' ' << (current_is_small_ ? 1 : 0) << ' ' << run_best_generation_
      << ' ' << best_f_ << ' ' << best_x_.size() << '\n';
  for (Eigen::Index i = 0; i < best_x_.size(); ++i) out << best_x_[i] << ' ';
  out << '\n' << recent_bests_.size();
  for (double b : recent_bests_) out << ' ' << b;
  const Rng::State rs = rng_.state();
  out << '\n' << rs.words[0] << ' ' << rs.words[1] << ' ' << rs.words[2] << ' ' << rs.words[3] << ' ' << rs.spare_normal << ' '
      << (rs.has_spare_normal ? 1 : 0) << '\n';
  out << es_->Save();
  return out.str();
}

std::optional<RestartingCmaEs> RestartingCmaEs::Restore(const std::string& text, const Eigen::VectorXd& mean0,
                                                        const CmaEsOptions& options, const RestartOptions& restarts) {
  if (text.rfind("cmaes ", 0) == 0) {  // a plain CmaEs checkpoint
    auto plain = CmaEs::Restore(text);
    if (!plain) return std::nullopt;
    return RestartingCmaEs(std::move(*plain), mean0, options, restarts);
  }
  std::istringstream in(text);
  std::string magic;
  int version = 0;
  if (!(in >> magic >> version) || magic != "restarting" || version != 1) return std::nullopt;
  int base_lambda = 0, base_mu = 0, restarts_done = 0, large = 0, small_flag = 0, run_best_generation = 0;
  long evaluations_before = 0, large_evaluations = 0, small_evaluations = 0;
  int generations_before = 0;
  double best_f = 0;
  long best_size = 0;
  if (!(in >> base_lambda >> base_mu >> restarts_done >> large >> evaluations_before >> generations_before >> large_evaluations >> small_evaluations >> small_flag >>
        run_best_generation >> best_f >> best_size)) {
    return std::nullopt;
  }
  constexpr int kMaxLargeRestarts = 30;  // lambda << large must stay an int
  if (base_lambda < 2 || base_mu < 1 || base_mu > base_lambda || restarts_done < 0 || large < 0 || large > restarts_done || large > kMaxLargeRestarts || evaluations_before < 0 || generations_before < 0 ||
      large_evaluations < 0 || small_evaluations < 0 || (small_flag != 0 && small_flag != 1) || run_best_generation < 0 ||
      (best_size != 0 && best_size != mean0.size())) {
    return std::nullopt;
  }
  Eigen::VectorXd best_x(best_size);
  for (Eigen::Index i = 0; i < best_size; ++i) {
    if (!(in >> best_x[i])) return std::nullopt;
  }
  std::size_t recent = 0;
  if (!(in >> recent) || recent > 1000000) return std::nullopt;
  std::vector<double> recent_bests(recent);
  for (double& b : recent_bests) {
    if (!(in >> b)) return std::nullopt;
  }
  Rng::State rs;
  int has_spare = 0;
  if (!(in >> rs.words[0] >> rs.words[1] >> rs.words[2] >> rs.words[3] >> rs.spare_normal >> has_spare) || (has_spare != 0 && has_spare != 1) ||
      (rs.words[0] | rs.words[1] | rs.words[2] | rs.words[3]) == 0) {
    return std::nullopt;
  }
  rs.has_spare_normal = has_spare == 1;
  std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t start = rest.find_first_not_of(" \n");
  if (start == std::string::npos) return std::nullopt;
  auto current = CmaEs::Restore(rest.substr(start));
  if (!current || current->mean().size() != mean0.size()) return std::nullopt;
  RestartingCmaEs r(std::move(*current), mean0, options, restarts);
  // The base population is that of the first run, not of the (possibly doubled) current one.
  r.base_.lambda = base_lambda;
  r.base_.mu = base_mu;
  r.restarts_ = restarts_done;
  r.large_restarts_ = large;
  r.evaluations_before_ = evaluations_before;
  r.generations_before_ = generations_before;
  r.large_evaluations_ = large_evaluations;
  r.small_evaluations_ = small_evaluations;
  r.current_is_small_ = small_flag == 1;
  r.run_best_generation_ = run_best_generation;
  r.best_f_ = best_f;
  r.best_x_ = best_x;
  r.recent_bests_ = std::move(recent_bests);
  r.rng_.set_state(rs);
  return r;
}

}  // namespace nomo::tune
