#include "lab/tournament.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "nomo/core/rng.h"

namespace nomo::tactics {

double StudentT975(int dof) {
  static const double kTable[] = {0.0,   12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                  2.201, 2.179,  2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080,
                                  2.074, 2.069,  2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof <= 0) return std::numeric_limits<double>::quiet_NaN();  // one game: no interval
  if (dof <= 30) return kTable[dof];
  // Beyond the table: the normal quantile with the first terms of the Cornish-Fisher expansion.
  const double z = 1.959964, d = dof;
  return z + (z * z * z + z) / (4.0 * d) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96.0 * d * d);
}

double EncodeGame(const GameResult& g) {
  const auto byte = [](int v) { return static_cast<std::uint64_t>(std::clamp(v, 0, 255)); };
  const std::uint64_t code = byte(g.match.score_left) | byte(g.match.score_right) << 8 | byte(g.match.passes[0]) << 16 |
                             byte(g.match.passes[1]) << 24 | byte(g.kicks[0]) << 32 | byte(g.kicks[1]) << 40;
  return static_cast<double>(code);  // 48 bits: exact in a double
}

GameResult DecodeGame(double code, std::uint64_t seed) {
  const auto c = static_cast<std::uint64_t>(code);
  const auto byte = [&](int k) { return static_cast<int>((c >> (8 * k)) & 0xff); };
  GameResult g;
  g.seed = seed;
  g.match.score_left = byte(0);
  g.match.score_right = byte(1);
  g.match.passes = {byte(2), byte(3)};
  g.kicks = {byte(4), byte(5)};
  g.remote = true;
  return g;
}

tune::Fitness GameFitness(const LabWorld& world, const TeamSpec& left, const TeamSpec& right, const LabOptions& lab) {
  return [&world, &left, &right, lab](const Eigen::VectorXd& x, std::uint64_t) {
    auto g = PlayGame(world, left, right, static_cast<std::uint64_t>(x[0]), lab);
    return g ? EncodeGame(*g) : -1.0;
  };
}

namespace {

Result<std::vector<GameResult>> RunRemote(const LabWorld& world, const TeamSpec& left, const TeamSpec& right, const TournamentOptions& o) {
  std::vector<GameResult> results;
  const tune::Fitness fitness = GameFitness(world, left, right, o.lab);
  const int batch = std::max(1, o.remote_batch);
  for (int first = 0; first < o.games; first += batch) {
    const int n = std::min(batch, o.games - first);
    Eigen::MatrixXd X(1, n);
    for (int k = 0; k < n; ++k) X(0, k) = static_cast<double>(o.first_seed + static_cast<std::uint64_t>(first + k));
    const std::vector<double> codes = o.remote->Evaluate(X, 0, fitness);
    for (int k = 0; k < n; ++k) {
      const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(first + k);
      if (codes[static_cast<std::size_t>(k)] < 0.0) return Error{"tournament: the game of seed " + std::to_string(seed) + " failed"};
      results.push_back(DecodeGame(codes[static_cast<std::size_t>(k)], seed));
    }
    if (o.progress) o.progress(first + n, o.games);
  }
  return results;
}

}  // namespace

Result<std::vector<GameResult>> RunTournament(const LabWorld& world, const TeamSpec& left, const TeamSpec& right,
                                              const TournamentOptions& o) {
  if (o.games < 1) return Error{"tournament: --games must be at least 1"};
  if (o.remote) {
    // A seed travels to the ranks as a double.
    if (o.first_seed + static_cast<std::uint64_t>(o.games) > (1ULL << 53)) return Error{"tournament: with --mpi the seeds must stay below 2^53"};
    return RunRemote(world, left, right, o);
  }
  std::vector<GameResult> results(static_cast<std::size_t>(o.games));
  std::vector<std::string> errors;
  std::atomic<int> next{0};
  int done = 0;
  std::mutex mutex;
  const auto work = [&] {
    for (int k = next++; k < o.games; k = next++) {
      auto g = PlayGame(world, left, right, o.first_seed + static_cast<std::uint64_t>(k), o.lab);
      std::lock_guard<std::mutex> lock(mutex);
      if (!g) {
        errors.push_back(g.error().message);
      } else {
        results[static_cast<std::size_t>(k)] = *g;
      }
      ++done;
      if (o.progress) o.progress(done, o.games);
    }
  };
  const int workers = std::clamp(o.workers, 1, o.games);
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (!errors.empty()) return Error{"tournament: " + errors.front()};
  return results;
}

TournamentSummary Summarise(const std::vector<GameResult>& games, std::uint64_t bootstrap_seed) {
  TournamentSummary s;
  s.games = static_cast<int>(games.size());
  if (games.empty()) return s;
  std::vector<double> gd;
  double seconds = 0.0;
  for (const GameResult& g : games) {
    const int f = g.match.score_left, a = g.match.score_right;
    s.goals_for += f;
    s.goals_against += a;
    s.wins += f > a;
    s.draws += f == a;
    s.losses += f < a;
    gd.push_back(f - a);
    s.passes_per_game_left += g.match.passes[0];
    s.passes_per_game_right += g.match.passes[1];
    s.kicks_per_game_left += g.kicks[0];
    s.kicks_per_game_right += g.kicks[1];
    seconds += g.seconds;
  }
  const double n = s.games;
  s.passes_per_game_left /= n;
  s.passes_per_game_right /= n;
  s.kicks_per_game_left /= n;
  s.kicks_per_game_right /= n;
  s.seconds_per_game = seconds / n;
  s.goals_per_game = (s.goals_for + s.goals_against) / n;
  double mean = 0.0;
  for (double d : gd) mean += d;
  mean /= n;
  double var = 0.0;
  for (double d : gd) var += (d - mean) * (d - mean);
  var = s.games > 1 ? var / (n - 1) : 0.0;
  s.mean_goal_difference = mean;
  s.sd_goal_difference = std::sqrt(var);
  const double half = StudentT975(s.games - 1) * s.sd_goal_difference / std::sqrt(n);
  s.t_low = mean - half;
  s.t_high = mean + half;
  // The percentile bootstrap of the mean.
  Rng rng(bootstrap_seed);
  constexpr int kResamples = 10000;
  std::vector<double> means(kResamples);
  for (double& m : means) {
    double sum = 0.0;
    for (int i = 0; i < s.games; ++i) sum += gd[static_cast<std::size_t>(rng.NextU64() % static_cast<std::uint64_t>(s.games))];
    m = sum / n;
  }
  std::sort(means.begin(), means.end());
  s.bootstrap_low = means[static_cast<std::size_t>(0.025 * kResamples)];
  s.bootstrap_high = means[static_cast<std::size_t>(0.975 * kResamples) - 1];
  if (std::abs(mean) > 1e-12 && s.sd_goal_difference > 0.0) {
    const double k = (1.959964 + 0.841621) * s.sd_goal_difference / std::abs(mean);
    s.games_needed = static_cast<long>(std::ceil(k * k));
  }
  return s;
}

Result<PairedDifference> Paired(const std::vector<GameResult>& a, const std::vector<GameResult>& b, std::uint64_t bootstrap_seed) {
  if (a.size() != b.size() || a.empty()) return Error{"paired: the two tournaments must have the same games"};
  // The per-seed differences as games whose score is the difference, so Summarise's statistics apply.
  std::vector<GameResult> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].seed != b[i].seed) return Error{"paired: game " + std::to_string(i) + " has different seeds"};
    const int gd = (b[i].match.score_left - b[i].match.score_right) - (a[i].match.score_left - a[i].match.score_right);
    d[i].match.score_left = std::max(gd, 0);
    d[i].match.score_right = std::max(-gd, 0);
  }
  const TournamentSummary s = Summarise(d, bootstrap_seed);
  return PairedDifference{s.games, s.mean_goal_difference, s.bootstrap_low, s.bootstrap_high, s.t_low, s.t_high};
}

nlohmann::json ToJson(const PairedDifference& d) {
  return {{"games", d.games},
          {"mean", d.mean},
          {"interval_95", {{"method", "percentile bootstrap, 10000 resamples"}, {"low", d.bootstrap_low}, {"high", d.bootstrap_high}}},
          {"interval_95_t", {{"method", "Student's t"}, {"low", d.t_low}, {"high", d.t_high}}}};
}

nlohmann::json ToJson(const TournamentSummary& s) {
  return {{"games", s.games},
          {"wins", s.wins},
          {"draws", s.draws},
          {"losses", s.losses},
          {"goals_for", s.goals_for},
          {"goals_against", s.goals_against},
          {"goals_per_game", s.goals_per_game},
          {"mean_goal_difference", s.mean_goal_difference},
          {"sd_goal_difference", s.sd_goal_difference},
          {"interval_95", {{"method", "percentile bootstrap, 10000 resamples"}, {"low", s.bootstrap_low}, {"high", s.bootstrap_high}}},
          {"interval_95_t", {{"method", "Student's t"}, {"low", s.t_low}, {"high", s.t_high}}},
          {"games_needed", s.games_needed},
          {"passes_per_game", {s.passes_per_game_left, s.passes_per_game_right}},
          {"kicks_per_game", {s.kicks_per_game_left, s.kicks_per_game_right}},
          {"seconds_per_game", s.seconds_per_game}};
}

nlohmann::json ToJson(const GameResult& g) {
  const field2d::MatchResult& m = g.match;
  if (g.remote) {
    return {{"seed", g.seed}, {"score", {m.score_left, m.score_right}}, {"passes", {m.passes[0], m.passes[1]}}, {"kicks", {g.kicks[0], g.kicks[1]}}};
  }
  return {{"seed", g.seed},
          {"score", {m.score_left, m.score_right}},
          {"passes", {m.passes[0], m.passes[1]}},
          {"touches", {m.touches[0], m.touches[1]}},
          {"falls", {m.falls[0], m.falls[1]}},
          {"robot_contacts", m.robot_contacts},
          {"touching_fouls", {m.touching_fouls[0], m.touching_fouls[1]}},
          {"illegal_defence", {m.illegal_defence[0], m.illegal_defence[1]}},
          {"kicks", {g.kicks[0], g.kicks[1]}},
          {"kick_ins", m.kick_ins},
          {"corners", m.corners},
          {"goal_kicks", m.goal_kicks},
          {"drop_balls", m.drop_balls},
          {"seconds", g.seconds}};
}

}  // namespace nomo::tactics
