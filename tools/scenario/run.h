#pragma once
// Running one seed of a scenario: on nomo-sim (started here, sync mode) or a running rcssserver3d
// (placed through its trainer port, with NomoFC agents started here), or in field2d. A run leaves its
// folder (monitor log or 2D log, every process's log, result.json) for replay.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "match/match_recorder.h"
#include "scenario/predicates.h"
#include "scenario/scenario.h"

namespace nomo::scenario {

struct RunOptions {
  std::string bin_dir;     // nomo-sim, nomo-agent, nomo-coach
  std::string config_dir;  // for the agents and nomo-sim
  std::string out_dir;     // this run's folder
  std::uint64_t seed = 1;
  // A running server (agent_port > 0), else nomo-sim is started.
  std::string server_host = "127.0.0.1";
  int agent_port = 0, monitor_port = 3200;
  double connect_timeout_s = 20.0;
  std::vector<std::string> agent_args;  // for every nomo-agent
  const std::atomic<bool>* interrupted = nullptr;
};

struct RunResult {
  std::string scenario;
  std::uint64_t seed = 0;
  bool passed = false;
  std::string error;  // a run that could not be made (a process did not start, ...): failed
  std::vector<PredicateResult> results;
  std::vector<std::string> lines;  // the judge's, one per predicate
  double scenario_s = 0.0;         // game seconds played from the set-up
  double wall_s = 0.0;
  std::string out_dir;
  nlohmann::json record;  // as written to result.json
};

RunResult RunOnServer(const Scenario& scenario, const RunOptions& options, const match::RecorderSettings& recorder);
// Why the 2d engine cannot play `scenario` ("": it can): behaviours other than play and stand, two
// strategies in one team, killed processes and exit records.
std::string Why2dCannot(const Scenario& scenario);
RunResult Run2d(const Scenario& scenario, const RunOptions& options, const match::RecorderSettings& recorder);

// result.json of a run, written to its folder.
void WriteResult(RunResult& r);

}  // namespace nomo::scenario
