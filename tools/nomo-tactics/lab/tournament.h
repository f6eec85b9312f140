#pragma once
// Tournaments of 2D games between two teams: the games on worker threads (each game deterministic for
// its seed, so the result does not depend on the number of workers), and the summary a tactic's
// A/B test needs: wins, draws, losses, goals, the mean goal difference with a 95 % bootstrap interval
// (percentile, 10 000 resamples) and Student's t interval beside it, and the number of games a
// difference of the observed size needs to be told from luck (two-sided 5 %, power 80 %).

#include <cstdint>
#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "gait_tune/gait_tuner.h"
#include "lab/game2d.h"

namespace nomo::tactics {

struct TournamentOptions {
  int games = 100;
  std::uint64_t first_seed = 1;  // games use seeds first_seed .. first_seed + games - 1
  int workers = 1;
  LabOptions lab;
  // Called from the thread that finished a game (serialised), with the games done so far.
  std::function<void(int done, int total)> progress;
  // Elsewhere (the ranks of an Open MPI job, not owned): the games go out in rounds of `remote_batch`,
  // each a seed, and come back as GameFitness's numbers (the scores, passes and kicks only).
  tune::GenerationEvaluator* remote = nullptr;
  int remote_batch = 16;
};

// One game as the number a remote rank returns (the scores, passes and kicks per side, each up to 255)
// and back.
double EncodeGame(const GameResult& g);
GameResult DecodeGame(double code, std::uint64_t seed);
// What a remote rank runs for a seed (the first coordinate of x): the game, encoded.
tune::Fitness GameFitness(const LabWorld& world, const TeamSpec& left, const TeamSpec& right, const LabOptions& lab);

Result<std::vector<GameResult>> RunTournament(const LabWorld& world, const TeamSpec& left, const TeamSpec& right,
                                              const TournamentOptions& options);

struct TournamentSummary {
  int games = 0, wins = 0, draws = 0, losses = 0;  // the left team's
  int goals_for = 0, goals_against = 0;
  double mean_goal_difference = 0.0, sd_goal_difference = 0.0;
  double bootstrap_low = 0.0, bootstrap_high = 0.0;  // 95 %, percentile bootstrap
  double t_low = 0.0, t_high = 0.0;                  // 95 %, Student's t
  // Games for a difference of this size to be told from 0 (two-sided 5 %, power 80 %, the observed
  // spread); 0 when the mean is 0 or the spread is 0.
  long games_needed = 0;
  double goals_per_game = 0.0;
  double passes_per_game_left = 0.0, passes_per_game_right = 0.0;
  double kicks_per_game_left = 0.0, kicks_per_game_right = 0.0;
  double seconds_per_game = 0.0;  // wall time of one game on one core, mean
};

TournamentSummary Summarise(const std::vector<GameResult>& games, std::uint64_t bootstrap_seed = 1);

// Two teams' games on the same seeds against the same opponent: the mean of the per-seed difference of
// their goal differences (b - a) with its 95 % intervals (percentile bootstrap, Student's t).
struct PairedDifference {
  int games = 0;
  double mean = 0.0, bootstrap_low = 0.0, bootstrap_high = 0.0, t_low = 0.0, t_high = 0.0;
};
Result<PairedDifference> Paired(const std::vector<GameResult>& a, const std::vector<GameResult>& b, std::uint64_t bootstrap_seed = 1);
nlohmann::json ToJson(const PairedDifference& d);
nlohmann::json ToJson(const TournamentSummary& s);
nlohmann::json ToJson(const GameResult& g);

// The two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom.
double StudentT975(int dof);

}  // namespace nomo::tactics
