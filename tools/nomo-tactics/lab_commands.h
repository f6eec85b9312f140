#pragma once
// nomo-tactics' lab subcommands: match, tournament, tune (on field2d with the real strategy).

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace nomo::tactics {

// Adds the subcommands to `app`; Run returns the exit code of the one parsed, or -1 if none of them was.
class LabCommands {
 public:
  LabCommands(CLI::App& app, const std::string& default_config_dir);
  int Run();

 private:
  int Match();
  int Tournament();
  int Tune();

  CLI::App* match_ = nullptr;
  CLI::App* tournament_ = nullptr;
  CLI::App* tune_ = nullptr;
  std::string config_dir_, left_ = "nomo", right_ = "chase", log_, json_, plot_, team_, against_, params_, out_;
  std::uint64_t seed_ = 1;
  int games_ = 100, tune_games_ = 40, final_games_ = 200, workers_ = 1, generations_ = 10, population_ = 0;
  double decide_every_s_ = 0.1, sigma_ = 0.3;
  bool no_noise_ = false, quiet_ = false, mpi_ = false;
};

}  // namespace nomo::tactics
