#pragma once
// A stability run of the whole simulator: the agent server with 22 robots (11 per team, a legal mix
// of types) driven by in-process agent threads over TCP that send random legal joint velocities every
// cycle, through kick-off and PlayOn with vision, hearing and the referee on. Every cycle checks that
// no body position is NaN or outside the walls and measures the cycle's wall time; memory is sampled.

#include <cstdint>
#include <string>

namespace nomo::sim {

struct SoakOptions {
  std::string config_dir;
  int robots = 22;
  double game_seconds = 60.0;
  int physics_threads = 2;
  std::uint64_t seed = 1;
};

struct SoakResult {
  std::int64_t cycles = 0;
  int robots_connected = 0;
  int robots_at_end = 0;       // still connected when the run ended (a stalled agent is dropped)
  std::int64_t sync_stalls = 0; // cycles an agent stayed silent past the sync timeout (AgentServer::sync_stalls)
  bool finite = true;          // no NaN/inf anywhere
  bool inside_walls = true;    // every body stayed within the outer walls
  std::string first_escape;    // when not: which robot's body, where, in which cycle
  double deepest_z_m = 0.0;    // the lowest any body's centre went (below 0: into the ground plane)
  std::string deepest;         // which robot's body, where, in which cycle
  double max_cycle_ms = 0.0;   // slowest cycle (wall time)
  double mean_cycle_ms = 0.0;
  double cycles_per_s = 0.0;
  long rss_start_kb = 0;       // after all robots joined
  long rss_warm_kb = 0;        // after a tenth of the run (ODE's step arena and buffers have grown)
  long rss_end_kb = 0;
  std::int64_t recoveries = 0; // robots or the ball rebuilt after a non-finite physics state
  std::string error;           // empty when the run itself worked
};

SoakResult RunSoak(const SoakOptions& options);

}  // namespace nomo::sim
