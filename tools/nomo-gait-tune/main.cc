// nomo-gait-tune: CMA-ES tuning of the CPG walk in the embedded simulator.
//   nomo-gait-tune --robot-type 0 --mu 5 --lambda 40 --generations 50 --workers 2 --out DIR
//   nomo-gait-tune evaluate --params FILE --robot-type T --trials K [--window 10] [--robust]
//   nomo-gait-tune stride --robot-type T [--steps 12]
//   nomo-gait-tune benchmark --function rosenbrock --dim 10
// Each subcommand is a file of its own (subcommands.h); this parses, wires MPI and dispatches.

#include <CLI/CLI.hpp>

#ifdef NOMO_WITH_MPI
#include "gait_tune/mpi_evaluator.h"
#endif

#include <cstdio>
#include <memory>

#include "nomo-gait-tune/subcommands.h"

int main(int argc, char** argv) {
  namespace cli = nomo::gait_tune_cli;
  CLI::App app{"nomo-gait-tune: CMA-ES tuning of the NomoFC CPG walk in nomo-sim"};
  cli::TuneArgs tune;
  tune.o.config_dir = NOMO_DEFAULT_CONFIG_DIR;
  cli::AddTuneOptions(app, tune);
  cli::EvaluateArgs evaluate_args;
  CLI::App* evaluate = cli::AddEvaluate(app, evaluate_args);
  cli::BenchmarkArgs benchmark_args;
  CLI::App* benchmark = cli::AddBenchmark(app, benchmark_args);
  cli::StrideArgs stride_args;
  CLI::App* stride_cmd = cli::AddStride(app, stride_args);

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
  if (const int bad = cli::CheckTuneOptions(tune); bad != 0) return bad;
  nomo::tune::TunerOptions& o = tune.o;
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

  if (*benchmark) return cli::RunBenchmark(benchmark_args, o);
  if (*stride_cmd) return cli::RunStride(stride_args, o);
  if (*evaluate) return cli::RunEvaluate(evaluate_args, o);

  const int status = cli::RunTune(o);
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
  return status;
}
