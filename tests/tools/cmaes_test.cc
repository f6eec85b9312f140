#include "gait_tune/cmaes.h"

#include <gtest/gtest.h>

#include "nomo/core/rng.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace nomo::tune {
namespace {

using Function = std::function<double(const Eigen::VectorXd&)>;

double Sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }
double Ellipsoid(const Eigen::VectorXd& x) {
  double f = 0;
  for (int i = 0; i < x.size(); ++i) f += std::pow(1e6, static_cast<double>(i) / static_cast<double>(x.size() - 1)) * x[i] * x[i];
  return f;
}
double Rosenbrock(const Eigen::VectorXd& x) {
  double f = 0;
  for (int i = 0; i + 1 < x.size(); ++i) f += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  return f;
}

// Evaluations until f < 1e-8 (or -1 if the budget runs out).
long Optimise(const Function& f, int n, double sigma0, std::uint64_t seed, long budget) {
  CmaEsOptions o;
  o.sigma0 = sigma0;
  o.seed = seed;
  CmaEs es(Eigen::VectorXd::Constant(n, 0.5), o);
  while (es.evaluations() < budget) {
    const Eigen::MatrixXd& X = es.Ask();
    std::vector<double> fit(static_cast<std::size_t>(X.cols()));
    for (int k = 0; k < X.cols(); ++k) fit[static_cast<std::size_t>(k)] = f(X.col(k));
    es.Tell(fit);
    if (es.best_fitness() < 1e-8) return es.evaluations();
  }
  return -1;
}

TEST(CmaEsTest, SolvesSphereEllipsoidAndRosenbrockIn10D) {
  // Reference counts for the default (mu/mu_w, lambda)-CMA-ES in 10-D (Hansen's tutorial and
  // pycma's published runs): sphere ~1.5e3, ellipsoid ~6e3, Rosenbrock ~6e3 evaluations to 1e-8.
  const long sphere = Optimise(Sphere, 10, 0.3, 1, 20000);
  const long ellipsoid = Optimise(Ellipsoid, 10, 0.3, 2, 60000);
  const long rosenbrock = Optimise(Rosenbrock, 10, 0.3, 3, 60000);
  std::printf("evaluations to 1e-8 (10-D): sphere %ld, ellipsoid %ld, rosenbrock %ld\n", sphere, ellipsoid, rosenbrock);
  EXPECT_GT(sphere, 0);
  EXPECT_LT(sphere, 1.5 * 1500);
  EXPECT_GT(ellipsoid, 0);
  EXPECT_LT(ellipsoid, 1.5 * 6500);
  EXPECT_GT(rosenbrock, 0);
  EXPECT_LT(rosenbrock, 1.5 * 7000);
}

TEST(CmaEsTest, AnyMuAndLambdaAndTheUnitBox) {
  CmaEsOptions o;
  o.lambda = 40;
  o.mu = 5;  // the NomoFC paper's (5, 40): not expressible with mu = lambda / 2 fixed
  o.sigma0 = 0.5;
  CmaEs es(Eigen::VectorXd::Constant(12, 0.3), o);
  EXPECT_EQ(es.lambda(), 40);
  EXPECT_EQ(es.mu(), 5);
  // Optimum at 0.8 in every coordinate of the unit box, searched through the smooth mapping.
  for (int g = 0; g < 200; ++g) {
    const Eigen::MatrixXd& X = es.Ask();
    ASSERT_EQ(X.cols(), 40);
    std::vector<double> fit;
    for (int k = 0; k < X.cols(); ++k) {
      const Eigen::VectorXd u = CmaEs::ToUnitBox(X.col(k));
      EXPECT_TRUE((u.array() >= 0).all() && (u.array() <= 1).all());
      fit.push_back((u.array() - 0.8).square().sum());
    }
    es.Tell(fit);
  }
  EXPECT_LT(es.best_fitness(), 1e-10);
  EXPECT_LT((CmaEs::ToUnitBox(CmaEs::FromUnitBox(Eigen::VectorXd::Constant(3, 0.25))).array() - 0.25).abs().maxCoeff(), 1e-12);
}

TEST(CmaEsTest, CheckpointResumesExactly) {
  CmaEsOptions o;
  o.seed = 5;
  CmaEs a(Eigen::VectorXd::Constant(6, 1.0), o);
  auto generation = [](CmaEs& es) {
    const Eigen::MatrixXd& X = es.Ask();
    std::vector<double> fit;
    for (int k = 0; k < X.cols(); ++k) fit.push_back(Rosenbrock(X.col(k)));
    es.Tell(fit);
  };
  for (int g = 0; g < 30; ++g) generation(a);
  auto b = CmaEs::Restore(a.Save());
  ASSERT_TRUE(b.has_value());
  for (int g = 0; g < 30; ++g) {
    generation(a);
    generation(*b);
  }
  EXPECT_LT((a.mean() - b->mean()).norm(), 1e-9);
  EXPECT_NEAR(a.sigma(), b->sigma(), 1e-12);
  EXPECT_FALSE(CmaEs::Restore("garbage").has_value());
  EXPECT_FALSE(CmaEs::Restore("cmaes 1\n-3 0 0 0 0 0 0 0 0\n").has_value());
}

double Rastrigin(const Eigen::VectorXd& x) {
  double v = 10.0 * static_cast<double>(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) v += x[i] * x[i] - 10.0 * std::cos(2.0 * 3.141592653589793 * x[i]);
  return v;
}

// Runs until the target, the budget, or (without restarts) convergence; the best value found.
double Minimise(RestartStrategy strategy, std::uint64_t seed, long budget, int* runs) {
  CmaEsOptions o;
  o.sigma0 = 2.0;
  o.seed = seed;
  RestartOptions r;
  r.strategy = strategy;
  RestartingCmaEs es(Eigen::VectorXd::Constant(10, 0.5), o, r);
  while (es.evaluations() < budget && es.best_fitness() > 1e-8) {
    const Eigen::MatrixXd& X = es.Ask();
    std::vector<double> f;
    for (Eigen::Index k = 0; k < X.cols(); ++k) f.push_back(Rastrigin(X.col(k)));
    es.Tell(f);
    if (strategy == RestartStrategy::kNone && es.current().sigma() < 1e-12) break;
  }
  *runs = es.restarts() + 1;
  return es.best_fitness();
}

TEST(CmaEsTest, IpopAndBipopRestartsSolveRastriginWhereOneRunGetsStuck) {
  // 10-D Rastrigin: one run with the default population ends in a local minimum; restarts with
  // growing populations (IPOP), or alternating with small ones (BIPOP), find the global one.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    int runs = 0;
    EXPECT_GT(Minimise(RestartStrategy::kNone, seed, 200000, &runs), 1.0) << seed;
    EXPECT_EQ(runs, 1);
    EXPECT_LE(Minimise(RestartStrategy::kIpop, seed, 200000, &runs), 1e-8) << seed;
    EXPECT_GT(runs, 1);
    EXPECT_LE(Minimise(RestartStrategy::kBipop, seed, 300000, &runs), 1e-8) << seed;
  }
}

TEST(CmaEsTest, ARunWhoseBestStallsRestartsWhenAskedOnANoisyFitness) {
  // Sphere plus noise (the walk's fitness is chaotic): the generation bests never agree within
  // tol_fun and the step size never falls to tol_x, so only the stall criterion restarts the run.
  auto run = [](int stall) {
    CmaEsOptions o;
    o.sigma0 = 0.3;
    o.seed = 5;
    o.lambda = 12;
    RestartOptions r;
    r.strategy = RestartStrategy::kIpop;
    r.stall_generations = stall;
    RestartingCmaEs es(Eigen::VectorXd::Constant(6, 0.5), o, r);
    Rng noise(9);
    int most_generations_without_gain = 0, since_gain = 0;
    double best = 1e300;
    for (int g = 0; g < 400; ++g) {
      const int restarts_before = es.restarts();
      const Eigen::MatrixXd& X = es.Ask();
      std::vector<double> f;
      for (Eigen::Index k = 0; k < X.cols(); ++k) f.push_back(X.col(k).squaredNorm() + noise.Uniform(0.0, 1.0));
      es.Tell(f);
      const double run_best = *std::min_element(f.begin(), f.end());
      if (es.restarts() != restarts_before) {
        best = 1e300;
        since_gain = 0;
      } else if (run_best < best) {
        best = run_best;
        since_gain = 0;
      } else {
        most_generations_without_gain = std::max(most_generations_without_gain, ++since_gain);
      }
    }
    return std::make_pair(es.restarts(), most_generations_without_gain);
  };
  EXPECT_EQ(run(0).first, 0);
  const auto [restarts, longest_stall] = run(25);
  EXPECT_GE(restarts, 3);
  EXPECT_LE(longest_stall, 25);
}

}  // namespace
}  // namespace nomo::tune
