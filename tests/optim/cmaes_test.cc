#include "nomo/optim/cmaes.h"

#include <gtest/gtest.h>

#include "nomo/core/rng.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>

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

// One generation of Rosenbrock.
void RosenbrockGeneration(CmaEs& es) {
  const Eigen::MatrixXd& X = es.Ask();
  std::vector<double> fit;
  for (int k = 0; k < X.cols(); ++k) fit.push_back(Rosenbrock(X.col(k)));
  es.Tell(fit);
}

TEST(CmaEsTest, CheckpointResumesExactly) {
  CmaEsOptions o;
  o.seed = 5;
  CmaEs a(Eigen::VectorXd::Constant(6, 1.0), o);
  for (int g = 0; g < 30; ++g) RosenbrockGeneration(a);
  auto b = CmaEs::Restore(a.Save());
  ASSERT_TRUE(b.has_value());
  for (int g = 0; g < 30; ++g) {
    RosenbrockGeneration(a);
    RosenbrockGeneration(*b);
  }
  EXPECT_EQ(a.Save(), b->Save());  // bit for bit: the eigendecomposition is in the checkpoint too
  EXPECT_FALSE(CmaEs::Restore("garbage").has_value());
  EXPECT_FALSE(CmaEs::Restore("cmaes 1\n-3 0 0 0 0 0 0 0 0\n").has_value());
}

// The checkpoint's lines: magic, header, mean, pc, ps, best, n rows of C (version 2: then n rows of B
// and D), the generation.
std::vector<std::string> CheckpointLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

bool AsymmetricC(const std::vector<std::string>& lines, int n) {
  std::vector<std::vector<double>> rows;
  for (int r = 0; r < n; ++r) {
    std::istringstream row(lines[static_cast<std::size_t>(6 + r)]);
    rows.emplace_back(std::istream_iterator<double>(row), std::istream_iterator<double>());
  }
  for (int r = 0; r < n; ++r) {
    for (int k = 0; k < n; ++k) {
      if (rows[r][k] != rows[k][r]) return true;
    }
  }
  return false;
}

TEST(CmaEsTest, AVersionOneCheckpointWhoseCovarianceIsAsymmetricInItsLastBitsResumesExactly) {
  // A version 1 checkpoint has no B and D, and a restore that symmetrised C again moved it
  // by the last bits its two triangles differ in (CmaEs::UpdateEigen), so the resumed run drifted.
  CmaEsOptions o;
  o.sigma0 = 0.3;
  o.seed = 21;
  o.lambda = 40;
  o.mu = 5;  // the walk grid's (5,40), in 12-D
  CmaEs a(Eigen::VectorXd::Constant(12, 0.5), o);
  std::vector<std::string> lines;
  for (int g = 0; g < 200; ++g) {
    RosenbrockGeneration(a);
    lines = CheckpointLines(a.Save());
    if (AsymmetricC(lines, 12)) break;
  }
  ASSERT_TRUE(AsymmetricC(lines, 12)) << "no generation left C asymmetric: the case this test is about";
  ASSERT_EQ(lines.size(), 1U + 1U + 4U + 12U + 12U + 1U + 1U);
  std::string v1 = "cmaes 1\n";
  for (std::size_t i = 1; i < 6 + 12; ++i) v1 += lines[i] + "\n";
  v1 += lines.back() + "\n";
  auto old = CmaEs::Restore(v1);
  ASSERT_TRUE(old.has_value());
  EXPECT_EQ(old->generation(), a.generation());
  for (int g = 0; g < 20; ++g) {
    RosenbrockGeneration(a);
    RosenbrockGeneration(*old);
  }
  EXPECT_EQ(old->Save(), a.Save());
}

double Rastrigin(const Eigen::VectorXd& x) {
  double v = 10.0 * static_cast<double>(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) v += x[i] * x[i] - 10.0 * std::cos(2.0 * 3.141592653589793 * x[i]);
  return v;
}

// CMA-ES options for 10-D (or 6-D) Rastrigin from 0.5: a wide first step, as the restart tests use.
CmaEsOptions RastriginOptions(std::uint64_t seed) {
  CmaEsOptions o;
  o.sigma0 = 2.0;
  o.seed = seed;
  return o;
}

// Runs until the target, the budget, or (without restarts) convergence; the best value found.
double Minimise(RestartStrategy strategy, std::uint64_t seed, long budget, int* runs) {
  CmaEsOptions o = RastriginOptions(seed);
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


// One generation of Rastrigin, through a CmaEs or a RestartingCmaEs.
template <class Es>
void RastriginGeneration(Es& es) {
  const Eigen::MatrixXd& X = es.Ask();
  std::vector<double> f;
  for (Eigen::Index k = 0; k < X.cols(); ++k) f.push_back(Rastrigin(X.col(k)));
  es.Tell(f);
}

TEST(CmaEsTest, ACappedIpopDoublesThePopulationUpToTheCapAndThenKeepsIt) {
  // --max-lambda: base 10, cap 40: IPOP's restarts run 20, 40, 40, 40 candidates (mu in proportion);
  // uncapped they run 20, 40, 80, 160. BIPOP's large runs stop at the cap too, and its small ones
  // stay below them.
  for (RestartStrategy strategy : {RestartStrategy::kIpop, RestartStrategy::kBipop}) {
    for (int cap : {0, 40}) {
      CmaEsOptions o = RastriginOptions(17);
      o.lambda = 10;
      o.mu = 5;
      RestartOptions r;
      r.strategy = strategy;
      r.stall_generations = 3;
      r.max_lambda = cap;
      RestartingCmaEs es(Eigen::VectorXd::Constant(6, 0.5), o, r);
      std::vector<int> lambdas;  // each restarted run's population
      const std::size_t wanted = strategy == RestartStrategy::kIpop ? 8 : 24;  // BIPOP: most of its runs are small
      for (int g = 0; g < 20000 && lambdas.size() < wanted; ++g) {
        const int restarts_before = es.restarts();
        RastriginGeneration(es);
        if (es.restarts() != restarts_before) {
          lambdas.push_back(es.lambda());
          EXPECT_EQ(es.current().mu(), es.lambda() * 5 / 10);
        }
      }
      ASSERT_EQ(lambdas.size(), wanted) << static_cast<int>(strategy) << " cap " << cap;
      const int most = *std::max_element(lambdas.begin(), lambdas.end());
      if (strategy == RestartStrategy::kIpop) {
        const std::vector<int> expected =
            cap > 0 ? std::vector<int>{20, 40, 40, 40, 40, 40, 40, 40} : std::vector<int>{20, 40, 80, 160, 320, 640, 1280, 2560};
        EXPECT_EQ(lambdas, expected) << "cap " << cap;
      } else if (cap > 0) {
        EXPECT_EQ(most, 40);
        EXPECT_GE(std::count(lambdas.begin(), lambdas.end(), 40), 3) << ::testing::PrintToString(lambdas);
      } else {
        EXPECT_GT(most, 40) << ::testing::PrintToString(lambdas);
      }
    }
  }
}

TEST(CmaEsTest, ARestartingRunsCheckpointResumesExactlyAfterItRestarted) {
  // IPOP, BIPOP and local restarts, saved after the run has restarted at least twice: the restored run
  // goes on exactly as the one that never stopped (the counts, the best so far, the population, the
  // next run's random start all carried over).
  for (RestartStrategy strategy : {RestartStrategy::kIpop, RestartStrategy::kBipop, RestartStrategy::kLocal}) {
    CmaEsOptions o = RastriginOptions(11);
    RestartOptions r;
    r.strategy = strategy;
    r.stall_generations = 8;
    const Eigen::VectorXd mean0 = Eigen::VectorXd::Constant(10, 0.5);
    RestartingCmaEs a(mean0, o, r);
    while (a.restarts() < 2) RastriginGeneration(a);
    RastriginGeneration(a);
    auto b = RestartingCmaEs::Restore(a.Save(), mean0, o, r);
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(b->restarts(), a.restarts());
    EXPECT_EQ(b->evaluations(), a.evaluations());
    EXPECT_EQ(b->generations(), a.generations());
    EXPECT_EQ(b->best_fitness(), a.best_fitness());
    for (int g = 0; g < 1000 && (g < 60 || a.restarts() < 3); ++g) {
      RastriginGeneration(a);
      RastriginGeneration(*b);
    }
    EXPECT_GE(a.restarts(), 3) << static_cast<int>(strategy);  // the continuation restarted too
    EXPECT_EQ(b->restarts(), a.restarts());
    EXPECT_EQ(b->lambda(), a.lambda());
    EXPECT_EQ(b->evaluations(), a.evaluations());
    EXPECT_EQ(b->generations(), a.generations());
    EXPECT_EQ(b->best_fitness(), a.best_fitness());
    EXPECT_LT((b->current().mean() - a.current().mean()).norm(), 1e-12);
  }
}

TEST(CmaEsTest, APlainCheckpointRestoresAsARunThatHasNotRestartedAndBrokenOnesAreRefused) {
  CmaEsOptions o = RastriginOptions(3);
  RestartOptions r;
  r.strategy = RestartStrategy::kIpop;
  const Eigen::VectorXd mean0 = Eigen::VectorXd::Constant(10, 0.5);
  CmaEs plain(mean0, o);
  for (int g = 0; g < 5; ++g) RastriginGeneration(plain);
  auto resumed = RestartingCmaEs::Restore(plain.Save(), mean0, o, r);
  ASSERT_TRUE(resumed.has_value());
  EXPECT_EQ(resumed->restarts(), 0);
  EXPECT_EQ(resumed->generations(), 5);
  EXPECT_EQ(resumed->best_fitness(), plain.best_fitness());

  RestartingCmaEs a(mean0, o, r);
  RastriginGeneration(a);
  const std::string good = a.Save();
  EXPECT_TRUE(RestartingCmaEs::Restore(good, mean0, o, r).has_value());
  EXPECT_FALSE(RestartingCmaEs::Restore("restarting 1\n", mean0, o, r).has_value());
  EXPECT_FALSE(RestartingCmaEs::Restore(good.substr(0, good.size() / 2), mean0, o, r).has_value());
  EXPECT_FALSE(RestartingCmaEs::Restore(good, Eigen::VectorXd::Constant(6, 0.5), o, r).has_value());  // another dimension
  const std::size_t header_end = good.find('\n') + 1;
  const std::string negative = good.substr(0, header_end) + "-" + good.substr(header_end);  // a negative base population
  EXPECT_FALSE(RestartingCmaEs::Restore(negative, mean0, o, r).has_value());
}

TEST(CmaEsTest, ACutOrGarbledCheckpointIsRefusedOrRestoredNeverACrash) {
  CmaEsOptions o = RastriginOptions(13);
  RestartOptions r;
  r.strategy = RestartStrategy::kBipop;
  r.stall_generations = 4;
  const Eigen::VectorXd mean0 = Eigen::VectorXd::Constant(6, 0.5);
  RestartingCmaEs a(mean0, o, r);
  while (a.restarts() < 2) RastriginGeneration(a);
  const std::string good = a.Save();
  int refused = 0;
  for (std::size_t cut = 0; cut < good.size(); cut += 5) {
    if (!RestartingCmaEs::Restore(good.substr(0, cut), mean0, o, r)) ++refused;
  }
  EXPECT_GT(refused, 0);
  Rng rng(4);
  for (int k = 0; k < 300; ++k) {
    std::string bad = good;
    const std::size_t at = static_cast<std::size_t>(rng.Uniform(0.0, static_cast<double>(bad.size())));
    const char* junk[] = {"-", "9", "e9", "nan", "inf", " ", "x", "99999999999"};
    bad = bad.substr(0, at) + junk[k % 8] + bad.substr(at + 1);
    auto restored = RestartingCmaEs::Restore(bad, mean0, o, r);
    if (restored) {
      EXPECT_GE(restored->lambda(), 2);
      EXPECT_TRUE(std::isfinite(restored->sigma()) && restored->sigma() > 0.0);
    }
  }
}

TEST(CmaEsTest, ALocalRestartStartsAgainAtTheBestSoFarWithItsOwnStepAndTheSamePopulation) {
  CmaEsOptions o = RastriginOptions(7);
  o.lambda = 12;
  RestartOptions r;
  r.strategy = RestartStrategy::kLocal;
  r.stall_generations = 6;
  r.local_sigma = 0.25;
  r.max_restarts = 4;
  RestartingCmaEs es(Eigen::VectorXd::Constant(10, 0.5), o, r);
  int checked = 0;
  for (int g = 0; g < 600; ++g) {
    const int before = es.restarts();
    const Eigen::VectorXd best_before = es.best();
    RastriginGeneration(es);
    if (es.restarts() != before) {
      ++checked;
      EXPECT_EQ(es.lambda(), 12);
      EXPECT_DOUBLE_EQ(es.sigma(), 0.25);
      EXPECT_EQ(es.current().generation(), 0);
      // The new run's mean is the best point so far (this generation's, if it improved on the best).
      EXPECT_LT((es.current().mean() - es.best()).norm(), 1e-15);
      EXPECT_LE(es.best_fitness(), Rastrigin(best_before) + 1e-12);
    }
  }
  EXPECT_EQ(checked, 4);  // max_restarts counts every local restart
  EXPECT_EQ(es.restarts(), 4);
}

TEST(CmaEsTest, RestartsAtTheStartBeginAtTheRunsOwnMeanWithANewSeedAndTheRandomOnesNear) {
  // --restart-at start: every IPOP/BIPOP restart begins at mean0 itself (its samples differ, by the
  // seed); random: within sigma0 of it per coordinate, and not at it.
  for (bool at_start : {true, false}) {
    CmaEsOptions o = RastriginOptions(23);
    o.sigma0 = 0.3;
    o.lambda = 10;
    RestartOptions r;
    r.strategy = RestartStrategy::kIpop;
    r.stall_generations = 4;
    r.max_lambda = 10;  // every run the same size, so their samples compare
    r.at_start = at_start;
    const Eigen::VectorXd mean0 = Eigen::VectorXd::LinSpaced(6, 0.2, 0.7);
    RestartingCmaEs es(mean0, o, r);
    Eigen::MatrixXd first_samples;
    int checked = 0;
    for (int g = 0; g < 2000 && checked < 3; ++g) {
      const int before = es.restarts();
      RastriginGeneration(es);
      if (es.restarts() == before) continue;
      ++checked;
      const double offset = (es.current().mean() - mean0).cwiseAbs().maxCoeff();
      if (at_start) {
        EXPECT_EQ(offset, 0.0);
      } else {
        EXPECT_GT(offset, 0.0);
        EXPECT_LE(offset, 0.3);
      }
      const Eigen::MatrixXd samples = es.Ask();
      if (checked == 1) first_samples = samples;
      else EXPECT_GT((samples - first_samples).norm(), 0.0);
      std::vector<double> f;
      for (Eigen::Index k = 0; k < samples.cols(); ++k) f.push_back(Rastrigin(samples.col(k)));
      es.Tell(f);
    }
    EXPECT_EQ(checked, 3) << at_start;
  }
}

}  // namespace
}  // namespace nomo::tune
