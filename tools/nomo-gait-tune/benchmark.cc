// nomo-gait-tune benchmark: the CMA-ES on a test function, evaluations to reach the target.
#include <cmath>
#include <cstdio>
#include <functional>

#include "nomo-gait-tune/subcommands.h"
#include "nomo/optim/cmaes.h"

namespace nomo::gait_tune_cli {

CLI::App* AddBenchmark(CLI::App& app, BenchmarkArgs& a) {
  auto& [function, dim, target, restarts] = a;
  CLI::App* benchmark = app.add_subcommand("benchmark", "CMA-ES on a test function: evaluations to reach the target");
  benchmark->add_option("--restarts", restarts, "none, ipop, bipop or local")->check(CLI::IsMember({"none", "ipop", "bipop", "local"}));
  benchmark->add_option("--function", function, "sphere, ellipsoid, rosenbrock or rastrigin")
      ->check(CLI::IsMember({"sphere", "ellipsoid", "rosenbrock", "rastrigin"}));
  benchmark->add_option("--dim", dim, "dimension")->check(CLI::Range(2, 200));
  benchmark->add_option("--target", target, "stop at this function value")->check(CLI::PositiveNumber);

  return benchmark;
}

int RunBenchmark(const BenchmarkArgs& a, const nomo::tune::TunerOptions& o) {
  const auto& [function, dim, target, restarts] = a;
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

}  // namespace nomo::gait_tune_cli
