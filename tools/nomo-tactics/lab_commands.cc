#include "lab_commands.h"

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>

#ifdef NOMO_WITH_MPI
#include "gait_tune/mpi_evaluator.h"
#endif
#include "lab/progress.h"
#include "lab/tournament.h"
#include "lab/tuning.h"

extern char** environ;

namespace nomo::tactics {
namespace {

std::string Interval(double low, double high) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%+.2f, %+.2f]", low, high);
  return buf;
}

void PrintSummary(const std::string& left, const std::string& right, const TournamentSummary& s) {
  std::printf("%s against %s, %d games: %d won, %d drawn, %d lost; goals %d:%d (%.2f a game)\n", left.c_str(), right.c_str(), s.games,
              s.wins, s.draws, s.losses, s.goals_for, s.goals_against, s.goals_per_game);
  std::printf("mean goal difference %+.3f, 95 %% interval %s (percentile bootstrap), %s (Student's t)\n", s.mean_goal_difference,
              Interval(s.bootstrap_low, s.bootstrap_high).c_str(), Interval(s.t_low, s.t_high).c_str());
  if (s.games_needed > 0) {
    std::printf("a difference of this size needs about %ld game%s to tell from 0 (5 %% two-sided, power 80 %%)\n", s.games_needed,
                s.games_needed == 1 ? "" : "s");
  }
  std::printf("passes a game %.2f : %.2f, kicks a game %.1f : %.1f", s.passes_per_game_left, s.passes_per_game_right,
              s.kicks_per_game_left, s.kicks_per_game_right);
  if (s.seconds_per_game > 0.0) std::printf("; %.3f s a game on one core", s.seconds_per_game);  // (not timed on remote ranks)
  std::printf("\n");
}

// The lab's world and two teams, or the reason on stderr (prefixed with `who`).
struct Loaded {
  LabWorld world;
  TeamSpec a, b;
};
std::optional<Loaded> LoadAll(const char* who, const std::string& config_dir, const std::string& a, const std::string& b) {
  auto world = LoadLabWorld(config_dir);
  if (!world) {
    std::fprintf(stderr, "%s: %s\n", who, world.error().message.c_str());
    return std::nullopt;
  }
  auto ta = LoadTeam(a, config_dir, world->field);
  auto tb = LoadTeam(b, config_dir, world->field);
  if (!ta || !tb) {
    std::fprintf(stderr, "%s: %s\n", who, (!ta ? ta.error() : tb.error()).message.c_str());
    return std::nullopt;
  }
  return Loaded{*world, *ta, *tb};
}

}  // namespace

LabCommands::LabCommands(CLI::App& app, const std::string& default_config_dir) : config_dir_(default_config_dir) {
  const auto common = [&](CLI::App* c) {
    c->add_option("--config", config_dir_, "config folder (field.toml, rules.toml, field2d.toml; what a team file does not bring)")
        ->check(CLI::ExistingDirectory);
    c->add_option("--decide-every", decide_every_s_, "seconds between a player's decisions (staggered; the skills act every 20 ms step)")
        ->check(CLI::Range(0.02, 2.0));
    c->add_flag("--no-noise", no_noise_, "decide on the exact 2D state instead of the world model's measured errors");
  };
  const auto mpi = [&](CLI::App* c) {
    c->add_flag("--mpi", mpi_, "spread the games over the ranks of mpirun (every rank runs the same command line)");
    c->add_option("--mpi-timeout", mpi_timeout_s_, "seconds a rank may take for one game before it counts as lost")
        ->check(CLI::Range(1.0, 86400.0));
  };
  const char* team_help = "a team: nomo | simple | chase (the config's team with that strategy), a folder with team.toml, or a team.toml";
  match_ = app.add_subcommand("match", "one full 2D game (2 x the rules' half time) of two teams; prints the score");
  match_->add_option("--left", left_, team_help);
  match_->add_option("--right", right_, team_help);
  match_->add_option("--seed", seed_, "the game's seed (noise, kicks, falls)");
  match_->add_option("--log", log_, "write the game as JSON lines (a frame every 0.1 s)");
  common(match_);
  tournament_ = app.add_subcommand("tournament", "N 2D games of two teams: wins, goals, the mean goal difference with its 95 % interval");
  tournament_->add_option("--left", left_, team_help);
  tournament_->add_option("--right", right_, team_help);
  tournament_->add_option("--games", games_, "games (seeds --seed .. --seed + N - 1)")->check(CLI::Range(1, 1000000));
  tournament_->add_option("--seed", seed_, "the first game's seed");
  tournament_->add_option("--workers", workers_, "games at once (threads)")->check(CLI::Range(1, 256));
  tournament_->add_option("--json", json_, "write the summary and every game as JSON");
  tournament_->add_option("--plot", plot_, "draw the goal differences (PNG, python3-matplotlib; needs --json)");
  tournament_->add_flag("--quiet", quiet_, "no progress bar");
  common(tournament_);
  mpi(tournament_);
  tune_ = app.add_subcommand("tune", "CMA-ES over a team file's keys, fitness the mean goal difference of a 2D tournament");
  tune_->add_option("--team", team_, team_help)->required();
  tune_->add_option("--against", against_, team_help)->required();
  tune_->add_option("--params", params_, "the keys and their ranges: table.key=LOW:HIGH,... (team.toml keys)")->required();
  tune_->add_option("--out", out_, "the tuned team file to write")->required();
  tune_->add_option("--games", tune_games_, "games per candidate")->check(CLI::Range(1, kMaxGamesPerCandidate));
  tune_->add_option("--final-games", final_games_, "games of the start and of the tuned team on held-out seeds, at the end")
      ->check(CLI::Range(1, 1000000));
  tune_->add_option("--generations", generations_, "CMA-ES generations")->check(CLI::Range(1, kMaxGenerations));
  tune_->add_option("--population", population_, "candidates a generation (0: CMA-ES's default; else at least 2)")->check(CLI::Range(0, 1000));
  tune_->add_option("--sigma", sigma_, "the first step size, in the unit box of the ranges")->check(CLI::Range(0.01, 1.0));
  tune_->add_option("--seed", seed_, "the search's seed");
  tune_->add_option("--workers", workers_, "games at once (threads)")->check(CLI::Range(1, 256));
  tune_->add_option("--json", json_, "write the search's record as JSON");
  tune_->add_flag("--quiet", quiet_, "no progress bar");
  common(tune_);
}

int LabCommands::Run(int& argc, char**& argv) {
  if (match_->parsed()) return Match();
  if (!tournament_->parsed() && !tune_->parsed()) return -1;
  tune::GenerationEvaluator* remote = nullptr;
  if (mpi_) {
    if (const int code = StartMpi(argc, argv, remote); code >= 0) return code;
  }
  const int code = tournament_->parsed() ? Tournament(remote) : Tune();
  return mpi_ ? StopMpi(code) : code;
}

#ifdef NOMO_WITH_MPI
int LabCommands::StartMpi(int& argc, char**& argv, tune::GenerationEvaluator*& remote) {
  auto session = std::make_shared<tune::MpiSession>(argc, argv);
  mpi_session_ = session;
  if (session->rank() == 0) {
    mpi_evaluator_ = session->MakeEvaluator(mpi_timeout_s_);
    remote = mpi_evaluator_.get();
    std::fprintf(stderr, "nomo-tactics: %d MPI ranks\n", session->size());
    return -1;
  }
  // Another rank: the same world and teams as rank 0; a game is a seed.
  const std::string who = "nomo-tactics (rank " + std::to_string(session->rank()) + ")";
  auto loaded = LoadAll(who.c_str(), config_dir_, left_, right_);
  if (!loaded) return 2;
  LabOptions lab;
  lab.decide_every_s = decide_every_s_;
  lab.noise = !no_noise_;
  lab.log_every_steps = 0;
  if (!session->ServeAsWorker(GameFitness(loaded->world, loaded->a, loaded->b, lab))) {
    mpi_session_.reset();
    std::fflush(nullptr);
    std::_Exit(0);
  }
  return 0;
}

int LabCommands::StopMpi(int code) {
  auto* session = static_cast<tune::MpiSession*>(mpi_session_.get());
  if (!session || session->rank() != 0) return code;
  for (const std::string& line : session->StopWorkers(mpi_timeout_s_)) std::fprintf(stderr, "nomo-tactics: MPI %s\n", line.c_str());
  if (session->any_unresponsive()) {
    std::fflush(nullptr);
    session->Abort(3);
  }
  return code == 0 && session->any_lost() ? 3 : code;
}
#else
int LabCommands::StartMpi(int&, char**&, tune::GenerationEvaluator*&) {
  std::fprintf(stderr, "nomo-tactics: built without MPI (install openmpi-bin libopenmpi-dev libboost-mpi-dev and rebuild)\n");
  return 2;
}
int LabCommands::StopMpi(int code) { return code; }
#endif

int LabCommands::Match() {
  auto loaded = LoadAll("nomo-tactics match", config_dir_, left_, right_);
  if (!loaded) return 2;
  const LabWorld& world = loaded->world;
  const TeamSpec &left = loaded->a, &right = loaded->b;
  LabOptions lab;
  lab.decide_every_s = decide_every_s_;
  lab.noise = !no_noise_;
  std::unique_ptr<GameLog> log;
  if (!log_.empty()) {
    auto l = GameLog::Open(log_);
    if (!l) {
      std::fprintf(stderr, "nomo-tactics match: %s\n", l.error().message.c_str());
      return 2;
    }
    log = std::move(l).value();
  }
  auto g = PlayGame(world, left, right, seed_, lab, log.get());
  if (log) {
    if (auto st = log->Close(); !st) {
      std::fprintf(stderr, "nomo-tactics match: %s %s\n", log_.c_str(), st.error().message.c_str());
      return 1;
    }
  }
  if (!g) {
    std::fprintf(stderr, "nomo-tactics match: %s\n", g.error().message.c_str());
    return 1;
  }
  const field2d::MatchResult& m = g->match;
  std::printf("%s %d:%d %s (seed %llu; passes %d:%d, kicks %d:%d, falls %d:%d; %.3f s)\n", left_.c_str(), m.score_left, m.score_right,
              right_.c_str(), static_cast<unsigned long long>(seed_), m.passes[0], m.passes[1], g->kicks[0], g->kicks[1], m.falls[0],
              m.falls[1], g->seconds);
  return 0;
}

int LabCommands::Tournament(tune::GenerationEvaluator* remote) {
  auto loaded = LoadAll("nomo-tactics tournament", config_dir_, left_, right_);
  if (!loaded) return 2;
  if (!plot_.empty() && json_.empty()) {
    std::fprintf(stderr, "nomo-tactics tournament: --plot needs --json (the plot is drawn from it)\n");
    return 2;
  }
  TournamentOptions o;
  o.games = games_;
  o.first_seed = seed_;
  o.workers = workers_;
  o.lab.decide_every_s = decide_every_s_;
  o.lab.noise = !no_noise_;
  o.lab.log_every_steps = 0;
  o.remote = remote;
  Progress bar("games", !quiet_);
  o.progress = [&](int d, int t) { bar.Update(d, t); };
  auto games = RunTournament(loaded->world, loaded->a, loaded->b, o);
  if (!games) {
    std::fprintf(stderr, "nomo-tactics tournament: %s\n", games.error().message.c_str());
    return 1;
  }
  const TournamentSummary s = Summarise(*games);
  PrintSummary(left_, right_, s);
  if (!json_.empty()) {
    nlohmann::json j = {{"left", left_}, {"right", right_}, {"first_seed", seed_}, {"decide_every_s", decide_every_s_},
                        {"noise", !no_noise_}, {"summary", ToJson(s)}};
    for (const GameResult& g : *games) j["games"].push_back(ToJson(g));
    std::ofstream f(json_);
    f << j.dump(1) << "\n";
    if (!f) {
      std::fprintf(stderr, "nomo-tactics tournament: %s: cannot write\n", json_.c_str());
      return 1;
    }
  }
  if (!plot_.empty()) {
    // python3-matplotlib's plot of the JSON, run without a shell (the paths are passed as they are).
    const std::string script = NOMO_TOOLS_DIR "/plot_tournament.py";
    std::vector<std::string> args = {"/usr/bin/python3", script, json_, plot_};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    int status = 0;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0 || waitpid(pid, &status, 0) != pid ||
        !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "nomo-tactics tournament: the plot failed (%s %s %s)\n", script.c_str(), json_.c_str(), plot_.c_str());
      return 1;
    }
  }
  return 0;
}

int LabCommands::Tune() {
  auto loaded = LoadAll("nomo-tactics tune", config_dir_, team_, against_);
  if (!loaded) return 2;
  const TeamSpec* team = &loaded->a;
  std::ifstream in(team->team_file);
  std::stringstream text;
  text << in.rdbuf();
  auto keys = ParseTunedKeys(params_, text.str(), team->team_file);
  if (!keys) {
    std::fprintf(stderr, "nomo-tactics tune: %s\n", keys.error().message.c_str());
    return 2;
  }
  // The files it will write, before hours of games.
  for (const std::string& file : {out_, json_}) {
    if (file.empty()) continue;
    std::ofstream probe(file, std::ios::app);
    if (!probe) {
      std::fprintf(stderr, "nomo-tactics tune: %s: cannot write\n", file.c_str());
      return 2;
    }
  }
  TuneOptions o;
  o.generations = generations_;
  o.population = population_;
  o.sigma = sigma_;
  o.games = tune_games_;
  o.final_games = final_games_;
  o.seed = seed_;
  o.workers = workers_;
  o.lab.decide_every_s = decide_every_s_;
  o.lab.noise = !no_noise_;
  o.lab.log_every_steps = 0;
  if (auto st = CheckTuneOptions(o); !st) {
    std::fprintf(stderr, "nomo-tactics tune: %s\n", st.error().message.c_str());
    return 2;
  }
  o.report = [](const std::string& line) { std::fprintf(stderr, "nomo-tactics tune: %s\n", line.c_str()); };
  Progress bar("games", !quiet_);
  o.progress = [&](int d, int t) { bar.Update(d, t); };
  auto r = nomo::tactics::Tune(loaded->world, team_, config_dir_, loaded->b, *keys, text.str(), o);
  if (!r) {
    std::fprintf(stderr, "nomo-tactics tune: %s\n", r.error().message.c_str());
    return 1;
  }
  std::ofstream f(out_);
  f << r->tuned_text;
  if (!f) {
    std::fprintf(stderr, "nomo-tactics tune: %s: cannot write\n", out_.c_str());
    return 1;
  }
  for (std::size_t i = 0; i < keys->size(); ++i) {
    const TunedKey& k = (*keys)[i];
    std::printf("%s%s%s: %g -> %g\n", k.table.c_str(), k.table.empty() ? "" : ".", k.key.c_str(), r->start[i], r->tuned[i]);
  }
  std::printf("held-out games, the start:\n");
  PrintSummary(team_, against_, r->start_final);
  std::printf("held-out games, the tuned team:\n");
  PrintSummary(out_, against_, r->tuned_final);
  std::printf("the tuned team's gain over its start against %s, seed by seed: %+.3f, 95 %% interval %s (percentile bootstrap), %s "
              "(Student's t)\n", against_.c_str(), r->gain.mean, Interval(r->gain.bootstrap_low, r->gain.bootstrap_high).c_str(),
              Interval(r->gain.t_low, r->gain.t_high).c_str());
  std::printf("the tuned team against its start:\n");
  PrintSummary(out_, team_, r->head_to_head);
  std::printf("wrote %s\n", out_.c_str());
  if (!json_.empty()) {
    nlohmann::json j = {{"team", team_}, {"against", against_}, {"params", params_}, {"games_per_candidate", o.games},
                        {"generations", generations_}, {"start", r->start}, {"tuned", r->tuned},
                        {"generation_best", r->generation_best}, {"generation_mean", r->generation_mean},
                        {"start_final", ToJson(r->start_final)}, {"tuned_final", ToJson(r->tuned_final)},
                        {"head_to_head", ToJson(r->head_to_head)}, {"gain", ToJson(r->gain)}};
    std::ofstream jf(json_);
    jf << j.dump(1) << "\n";
    if (!jf) {
      std::fprintf(stderr, "nomo-tactics tune: %s: cannot write\n", json_.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace nomo::tactics
