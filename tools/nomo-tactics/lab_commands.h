#pragma once
// nomo-tactics' lab subcommands: match, tournament, tune (on field2d with the real strategy).

#include <cstdint>
#include <string>

#include <memory>

#include <CLI/CLI.hpp>

#include "gait_tune/gait_tuner.h"

namespace nomo::tactics {

// Adds the subcommands to `app`; Run returns the exit code of the one parsed, or -1 if none of them was.
class LabCommands {
 public:
  LabCommands(CLI::App& app, const std::string& default_config_dir);
  // argc and argv: for an Open MPI job (--mpi), which every rank runs with the same command line.
  int Run(int& argc, char**& argv);

 private:
  int Match();
  int Tournament(tune::GenerationEvaluator* remote);
  int Tune();
  // Under --mpi: runs the job's other ranks' side (every rank's own games) and returns its exit code,
  // or sets `remote` for rank 0 and returns -1.
  int StartMpi(int& argc, char**& argv, tune::GenerationEvaluator*& remote);
  int StopMpi(int code);

  CLI::App* match_ = nullptr;
  CLI::App* tournament_ = nullptr;
  CLI::App* tune_ = nullptr;
  std::string config_dir_, left_ = "nomo", right_ = "chase", log_, json_, plot_, team_, against_, params_, out_;
  std::uint64_t seed_ = 1;
  int games_ = 100, tune_games_ = 40, final_games_ = 200, workers_ = 1, generations_ = 10, population_ = 0;
  double decide_every_s_ = 0.1, sigma_ = 0.3;
  bool no_noise_ = false, quiet_ = false, mpi_ = false;
  double mpi_timeout_s_ = 600.0;
  std::shared_ptr<void> mpi_session_;  // the MpiSession of an --mpi run (its header stays in the .cc)
  std::unique_ptr<tune::GenerationEvaluator> mpi_evaluator_;
};

}  // namespace nomo::tactics
