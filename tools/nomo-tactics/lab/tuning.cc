#include "lab/tuning.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "nomo/optim/cmaes.h"

namespace nomo::tactics {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Whether the line is a header, and the [table] it opens.
bool Header(const std::string& line, std::string& table) {
  const std::string t = Trim(line);
  if (t.size() < 2 || t[0] != '[') return false;
  if (t.rfind("[[", 0) == 0) {
    table = "[[]]";  // an array of tables: its keys are never tuned
  } else {
    table = Trim(t.substr(1, t.find(']') - 1));
  }
  return true;
}

// Line index and the value's [begin, end) within it of table.key; -1 if absent.
struct Place {
  int line = -1;
  std::size_t begin = 0, end = 0;
};
Place Find(const std::vector<std::string>& lines, const std::string& table, const std::string& key) {
  std::string current;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    std::string h;
    if (Header(l, h)) {
      current = h;
      continue;
    }
    if (current != table) continue;
    const auto k = l.find_first_not_of(" \t");
    if (k == std::string::npos || l.compare(k, key.size(), key) != 0) continue;
    auto eq = l.find_first_not_of(" \t", k + key.size());
    if (eq == std::string::npos || l[eq] != '=') continue;
    const auto vb = l.find_first_not_of(" \t", eq + 1);
    if (vb == std::string::npos) continue;
    auto ve = l.find('#', vb);
    if (ve == std::string::npos) ve = l.size();
    while (ve > vb && (l[ve - 1] == ' ' || l[ve - 1] == '\t' || l[ve - 1] == '\r')) --ve;
    return Place{static_cast<int>(i), vb, ve};
  }
  return Place{};
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

std::string Name(const std::string& table, const std::string& key) { return table.empty() ? key : table + "." + key; }

std::string lo_hi_format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

Result<double> TomlNumber(const std::string& text, const std::string& table, const std::string& key) {
  const std::vector<std::string> lines = Lines(text);
  const Place p = Find(lines, table, key);
  if (p.line < 0) return Error{"no key " + Name(table, key) + " in the team file"};
  const std::string v = lines[static_cast<std::size_t>(p.line)].substr(p.begin, p.end - p.begin);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || Trim(end) != "") return Error{"key " + Name(table, key) + " = " + v + " is not a number"};
  return d;
}

Result<std::string> SetTomlNumber(const std::string& text, const std::string& table, const std::string& key, double value, bool integer) {
  std::vector<std::string> lines = Lines(text);
  const Place p = Find(lines, table, key);
  if (p.line < 0) return Error{"no key " + Name(table, key) + " in the team file"};
  char buf[64];
  if (integer) {
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(std::llround(value)));
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", value);
    // TOML needs a float to look like one where the file had a float.
    if (std::string(buf).find_first_of(".eE") == std::string::npos) std::strcat(buf, ".0");
  }
  std::string& l = lines[static_cast<std::size_t>(p.line)];
  l = l.substr(0, p.begin) + buf + l.substr(p.end);
  return Join(lines);
}

Result<std::vector<TunedKey>> ParseTunedKeys(const std::string& list, const std::string& text, const std::string& file_name) {
  std::vector<TunedKey> keys;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    item = Trim(item);
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const auto colon = item.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos) {
      return Error{"--params \"" + item + "\": expected table.key=LOW:HIGH"};
    }
    TunedKey k;
    const std::string path = Trim(item.substr(0, eq));
    const auto dot = path.rfind('.');
    k.table = dot == std::string::npos ? "" : path.substr(0, dot);
    k.key = dot == std::string::npos ? path : path.substr(dot + 1);
    char* end = nullptr;
    const std::string lo = item.substr(eq + 1, colon - eq - 1), hi = item.substr(colon + 1);
    k.low = std::strtod(lo.c_str(), &end);
    const bool lo_ok = end != lo.c_str() && Trim(end).empty();
    k.high = std::strtod(hi.c_str(), &end);
    const bool hi_ok = end != hi.c_str() && Trim(end).empty();
    if (!lo_ok || !hi_ok || !(k.low < k.high)) return Error{"--params " + path + ": the range must be LOW:HIGH with LOW < HIGH"};
    auto v = TomlNumber(text, k.table, k.key);
    if (!v) return Error{"--params " + path + ": " + v.error().message + " (" + file_name + ")"};
    if (*v < k.low || *v > k.high) {
      return Error{"--params " + path + ": the team file's value " + lo_hi_format(*v) + " is outside the range " + lo + ":" + hi};
    }
    k.start = *v;
    const std::vector<std::string> lines = Lines(text);
    const Place p = Find(lines, k.table, k.key);
    const std::string literal = lines[static_cast<std::size_t>(p.line)].substr(p.begin, p.end - p.begin);
    k.integer = literal.find_first_of(".eE") == std::string::npos;
    for (const TunedKey& other : keys) {
      if (other.table == k.table && other.key == k.key) return Error{"--params " + path + ": named twice"};
    }
    keys.push_back(k);
  }
  if (keys.empty()) return Error{"--params: no keys to tune"};
  return keys;
}

namespace {

// A team spec with the values `v` written into its file's text (a temporary file read back through
// the loader, so the loader's checks apply).
Result<std::pair<TeamSpec, std::string>> Candidate(const std::string& team_name, const std::string& config_dir, const FieldGeometry& field,
                                                   const std::vector<TunedKey>& keys, const std::string& text,
                                                   const std::vector<double>& v, const std::string& scratch) {
  std::string t = text;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    auto next = SetTomlNumber(t, keys[i].table, keys[i].key, v[i], keys[i].integer);
    if (!next) return next.error();
    t = *next;
  }
  {
    std::ofstream f(scratch);
    f << t;
    if (!f) return Error{"tune: cannot write " + scratch};
  }
  // Read as the named team (its folder's formations and set plays), with this file's values.
  auto base = LoadTeam(team_name, config_dir, field);
  if (!base) return base.error();
  auto tc = strategy::LoadTeamConfig(scratch);
  if (!tc) return Error{"tune: a candidate the team loader refuses: " + tc.error().message};
  TeamSpec spec = *base;
  spec.team = *tc;
  return std::make_pair(spec, t);
}

// The games' seeds: each search its own block of 10^9, the generations 10^5 apart within its first
// half, the held-out games in its second half (so they never meet, within the limits CheckTuneOptions sets).
std::uint64_t SearchSeed(std::uint64_t seed, int generation) { return 1 + seed * 1000000000ULL + static_cast<std::uint64_t>(generation) * 100000ULL; }
std::uint64_t HeldOutSeed(std::uint64_t seed) { return 1 + seed * 1000000000ULL + 500000000ULL; }

std::vector<double> Values(const std::vector<TunedKey>& keys, const Eigen::VectorXd& x) {
  const Eigen::VectorXd u = tune::CmaEs::ToUnitBox(x);
  std::vector<double> v;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    double d = keys[i].low + (keys[i].high - keys[i].low) * u[static_cast<Eigen::Index>(i)];
    if (keys[i].integer) d = std::round(d);
    v.push_back(d);
  }
  return v;
}

}  // namespace

Status CheckTuneOptions(const TuneOptions& o) {
  if (o.generations < 1 || o.generations > kMaxGenerations) return Error{"--generations must be 1.." + std::to_string(kMaxGenerations)};
  if (o.games < 1 || o.games > kMaxGamesPerCandidate) return Error{"--games must be 1.." + std::to_string(kMaxGamesPerCandidate)};
  if (o.final_games < 1 || o.final_games > kMaxFinalGames) return Error{"--final-games must be 1.." + std::to_string(kMaxFinalGames)};
  if (o.population == 1 || o.population < 0) return Error{"--population must be 0 (CMA-ES's default) or at least 2"};
  if (o.seed > kMaxSeed) return Error{"--seed must be at most " + std::to_string(kMaxSeed)};
  return Ok{};
}

Result<TuneResult> Tune(const LabWorld& world, const std::string& team_name, const std::string& config_dir, const TeamSpec& against,
                        const std::vector<TunedKey>& keys, const std::string& text, const TuneOptions& o) {
  if (auto st = CheckTuneOptions(o); !st) return st.error();
  const std::string scratch = (std::filesystem::temp_directory_path() / ("nomo-tactics-tune-" + std::to_string(::getpid()) + ".toml")).string();
  struct Remove {
    std::string file;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove(file, ec);
    }
  } remove_scratch{scratch};
  Eigen::VectorXd unit(static_cast<Eigen::Index>(keys.size()));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    unit[static_cast<Eigen::Index>(i)] = (keys[i].start - keys[i].low) / (keys[i].high - keys[i].low);
  }
  tune::CmaEsOptions co;
  co.lambda = o.population;
  co.sigma0 = o.sigma;
  co.seed = o.seed;
  tune::CmaEs es(tune::CmaEs::FromUnitBox(unit), co);
  TuneResult result;
  for (const TunedKey& k : keys) result.start.push_back(k.start);
  const int total = o.generations * es.lambda() * o.games;
  int done_before = 0;
  for (int gen = 0; gen < o.generations; ++gen) {
    const Eigen::MatrixXd& X = es.Ask();
    std::vector<double> fitness;
    double best = -1e9, mean = 0.0;
    for (Eigen::Index c = 0; c < X.cols(); ++c) {
      auto cand = Candidate(team_name, config_dir, world.field, keys, text, Values(keys, X.col(c)), scratch);
      if (!cand) return cand.error();
      TournamentOptions to;
      to.games = o.games;
      to.first_seed = SearchSeed(o.seed, gen);  // shared within the generation
      to.workers = o.workers;
      to.lab = o.lab;
      if (o.progress) to.progress = [&](int d, int) { o.progress(done_before + d, total); };
      auto games = RunTournament(world, cand->first, against, to);
      if (!games) return games.error();
      done_before += o.games;
      const double gd = Summarise(*games).mean_goal_difference;
      fitness.push_back(-gd);
      best = std::max(best, gd);
      mean += gd / static_cast<double>(X.cols());
    }
    es.Tell(fitness);
    result.generation_best.push_back(best);
    result.generation_mean.push_back(mean);
    if (o.report) {
      std::string line = "generation " + std::to_string(gen + 1) + ": best " + std::to_string(best) + ", mean " + std::to_string(mean) + "; mean point";
      const std::vector<double> m = Values(keys, es.mean());
      for (std::size_t i = 0; i < keys.size(); ++i) line += " " + Name(keys[i].table, keys[i].key) + "=" + std::to_string(m[i]);
      o.report(line);
    }
  }
  // The tuned team: the search's mean (a noisy fitness's best sample flatters itself).
  result.tuned = Values(keys, es.mean());
  auto tuned = Candidate(team_name, config_dir, world.field, keys, text, result.tuned, scratch);
  if (!tuned) return tuned.error();
  auto start = Candidate(team_name, config_dir, world.field, keys, text, result.start, scratch);
  if (!start) return start.error();
  result.tuned_text = tuned->second;
  // Both on seeds the search never played.
  TournamentOptions fo;
  fo.games = o.final_games;
  fo.first_seed = HeldOutSeed(o.seed);
  fo.workers = o.workers;
  fo.lab = o.lab;
  auto a = RunTournament(world, start->first, against, fo);
  if (!a) return a.error();
  auto b = RunTournament(world, tuned->first, against, fo);
  if (!b) return b.error();
  auto h = RunTournament(world, tuned->first, start->first, fo);
  if (!h) return h.error();
  result.start_final = Summarise(*a);
  result.tuned_final = Summarise(*b);
  result.head_to_head = Summarise(*h);
  auto gain = Paired(*a, *b);
  if (!gain) return gain.error();
  result.gain = *gain;
  return result;
}

}  // namespace nomo::tactics
