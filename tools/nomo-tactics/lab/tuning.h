#pragma once
// Tactic tuning: CMA-ES (optim/, the project's own) over chosen keys of a team file, the fitness the
// mean goal difference of a 2D tournament against a fixed opponent. A key is `table.key` of
// team.toml (`name` alone for a top-level one) with the range to search, `team_play.lurk_ahead_m=0:4`
// (the file's value must lie in it); a key whose value the file writes without a decimal point or
// exponent is an integer key, searched as a real number and rounded. The team file is edited as text, so its
// comments and layout survive, and every candidate is read back through the team loader, so a value
// the loader refuses is an error, not a silent clamp.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lab/tournament.h"

namespace nomo::tactics {

struct TunedKey {
  std::string table;  // "" for a top-level key
  std::string key;
  double low = 0.0, high = 1.0;
  bool integer = false;  // the file holds an integer there
  double start = 0.0;    // its value in the team file
};

// Parses "table.key=LOW:HIGH,..." against the team file's text (every key must be in it).
Result<std::vector<TunedKey>> ParseTunedKeys(const std::string& list, const std::string& team_text, const std::string& file_name);

// The value of `table.key` in a TOML text (the first number after `key =` in that table).
Result<double> TomlNumber(const std::string& text, const std::string& table, const std::string& key);
// The text with `table.key`'s value replaced (a comment on the line is kept).
Result<std::string> SetTomlNumber(const std::string& text, const std::string& table, const std::string& key, double value, bool integer);

struct TuneOptions {
  int generations = 10;
  int population = 0;  // 0: CMA-ES's default for the dimension
  double sigma = 0.3;  // in the unit box of the ranges
  int games = 40;      // games per candidate; the seeds are new every generation, shared within one
  int final_games = 200;  // the start and the tuned team, each on held-out seeds
  std::uint64_t seed = 1;
  int workers = 1;
  LabOptions lab;
  std::function<void(const std::string& line)> report;
  std::function<void(int done, int total)> progress;
};

struct TuneResult {
  std::vector<double> start, tuned;  // per key
  std::string tuned_text;            // the team file with the tuned values
  TournamentSummary start_final, tuned_final;  // each against the opponent, on the held-out seeds
  TournamentSummary head_to_head;              // the tuned team (left) against its start, the same seeds
  PairedDifference gain;                       // tuned minus start, seed by seed, against the opponent
  std::vector<double> generation_best;          // the best candidate's mean goal difference per generation
  std::vector<double> generation_mean;          // the mean candidate's
};

// The limits that keep the search's seeds and the held-out ones apart (and exact in a double).
constexpr int kMaxGenerations = 4999;
constexpr int kMaxGamesPerCandidate = 99999;
constexpr int kMaxFinalGames = 499999999;
constexpr std::uint64_t kMaxSeed = 1000000;
Status CheckTuneOptions(const TuneOptions& options);

Result<TuneResult> Tune(const LabWorld& world, const std::string& team_name, const std::string& config_dir, const TeamSpec& against,
                        const std::vector<TunedKey>& keys, const std::string& team_text, const TuneOptions& options);

}  // namespace nomo::tactics
