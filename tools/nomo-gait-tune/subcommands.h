#pragma once
// nomo-gait-tune's subcommands, one file each: the options each adds to the command line and what it
// runs. The tuning run itself (no subcommand) is tune.cc; main.cc parses, wires MPI and dispatches.

#include <string>

#include <CLI/CLI.hpp>

#include "gait_tune/gait_tuner.h"

namespace nomo::gait_tune_cli {

struct TuneArgs {
  tune::TunerOptions o;
  std::string ranges_name = "design";
  std::string tuner_restarts = "none";
  std::string restart_at = "random";
  std::string feedback_reference = "tilt";
  double arms_out_deg = 0.0;
  bool no_self_collision_rule = false;
  CLI::Option* max_lambda = nullptr;
  CLI::Option* restart_at_option = nullptr;
  CLI::Option* restart_sigma = nullptr;
  CLI::Option* feedback_reference_option = nullptr;
};
void AddTuneOptions(CLI::App& app, TuneArgs& a);
// After parsing: the options that need another one; 0 when all hold, else the exit code (reason printed).
int CheckTuneOptions(TuneArgs& a);
int RunTune(const tune::TunerOptions& o);

struct EvaluateArgs {
  std::string params_file;
  int trials = 1;
  bool robust = false;
  double window = 10.0;
  int type = 0;
  bool combined = false;
  bool circle = false;
  double eval_fall_penalty = -1.0;  // not given: the tuner's --fall-penalty (default 0)
  double speed = -1.0;
  bool trace = false;
  int trace_every = 5;
};
CLI::App* AddEvaluate(CLI::App& app, EvaluateArgs& a);
int RunEvaluate(const EvaluateArgs& a, const tune::TunerOptions& o);

struct BenchmarkArgs {
  std::string function = "sphere";
  int dim = 10;
  double target = 1e-8;
  std::string restarts = "none";
};
CLI::App* AddBenchmark(CLI::App& app, BenchmarkArgs& a);
int RunBenchmark(const BenchmarkArgs& a, const tune::TunerOptions& o);

struct StrideArgs {
  int stride_type = 0;
  int stride_steps = 12;
};
CLI::App* AddStride(CLI::App& app, StrideArgs& a);
int RunStride(const StrideArgs& a, const tune::TunerOptions& o);

}  // namespace nomo::gait_tune_cli
