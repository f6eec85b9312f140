// nomo-scenario: scripted match scenarios. `run FILE|FOLDER...` plays each scenario's seeds on
// nomo-sim (or a running server, or field2d), prints a table, writes JUnit XML, keeps the logs of
// every failing seed; `check FILE|FOLDER...` only validates the files. Exit code: 0 all passed,
// 1 one failed, 2 bad arguments or a bad scenario file, 130 interrupted.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "match/match_recorder.h"
#include "nomo/core/field.h"
#include "scenario/junit.h"
#include "scenario/run.h"
#include "scenario/scenario.h"

namespace {

namespace fs = std::filesystem;
using nomo::scenario::RunResult;
using nomo::scenario::Scenario;
using nomo::scenario::ScenarioOutcome;

std::atomic<bool> g_interrupted{false};
void OnSignal(int) { g_interrupted = true; }

struct Options {
  std::vector<std::string> inputs;
  std::string engine = "sim";
  std::string server;  // HOST:PORT
  int monitor_port = 3200;
  int seeds = 0;       // 0: each file's
  std::string junit;
  int workers = 1;
  std::string out = "scenario-out";
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR;
  std::string bin_dir;
  bool keep = false;
  bool all_seeds = false;
  double connect_timeout_s = 20.0;
  std::vector<std::string> agent_args;
};

// The scenario files of the arguments: files as given, folders' *.toml in name order.
std::optional<std::vector<std::string>> Files(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> here;
      for (const auto& e : fs::directory_iterator(in, ec)) {
        if (e.path().extension() == ".toml") here.push_back(e.path().string());
      }
      std::sort(here.begin(), here.end());
      if (here.empty()) {
        std::fprintf(stderr, "nomo-scenario: %s: no .toml scenario in the folder\n", in.c_str());
        return std::nullopt;
      }
      files.insert(files.end(), here.begin(), here.end());
    } else if (fs::is_regular_file(in, ec)) {
      files.push_back(in);
    } else {
      std::fprintf(stderr, "nomo-scenario: %s: no such file or folder\n", in.c_str());
      return std::nullopt;
    }
  }
  return files;
}

std::optional<std::vector<Scenario>> LoadAll(const std::vector<std::string>& files, const nomo::FieldGeometry& field) {
  std::vector<Scenario> out;
  bool bad = false;
  for (const std::string& f : files) {
    auto s = nomo::scenario::LoadScenario(f, field);
    if (!s) {
      std::fprintf(stderr, "nomo-scenario: %s\n", s.error().message.c_str());
      bad = true;
      continue;
    }
    for (const Scenario& o : out) {
      if (o.name == s->name) {
        std::fprintf(stderr, "nomo-scenario: %s: the name \"%s\" is also %s's\n", f.c_str(), s->name.c_str(), o.file.c_str());
        bad = true;
      }
    }
    out.push_back(std::move(s).value());
  }
  if (bad) return std::nullopt;
  return out;
}

// The seeds of each scenario as jobs over `workers` threads; a scenario stops taking seeds once its
// outcome is settled (enough passed, or too many failed), unless all seeds are asked for.
std::vector<ScenarioOutcome> RunAll(std::vector<Scenario>& scenarios, const Options& o, const nomo::match::RecorderSettings& recorder) {
  std::vector<ScenarioOutcome> outcomes(scenarios.size());
  struct Job {
    std::size_t scenario;
    int seed;
  };
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    Scenario& s = scenarios[i];
    if (o.seeds > 0) {
      s.must_pass = std::max(1, static_cast<int>(std::ceil(static_cast<double>(s.must_pass) * o.seeds / s.seeds - 1e-9)));
      s.seeds = o.seeds;
    }
    outcomes[i].name = s.name;
    outcomes[i].file = s.file;
    outcomes[i].seeds = s.seeds;
    outcomes[i].must_pass = s.must_pass;
    if (o.engine == "2d") {
      outcomes[i].skipped = nomo::scenario::Why2dCannot(s);
      if (!outcomes[i].skipped.empty()) continue;
    }
    for (int k = 1; k <= s.seeds; ++k) jobs.push_back({i, k});
  }
  std::mutex mu;
  std::size_t next = 0;
  std::vector<int> in_flight(scenarios.size(), 0);
  const auto settled = [&](std::size_t i) {
    if (o.all_seeds) return false;
    const int passes = outcomes[i].passes();
    const int left = scenarios[i].seeds - static_cast<int>(outcomes[i].runs.size()) - in_flight[i];
    return passes >= scenarios[i].must_pass || passes + left + in_flight[i] < scenarios[i].must_pass;
  };
  const auto worker = [&] {
    while (!g_interrupted) {
      Job job{};
      {
        std::lock_guard<std::mutex> lock(mu);
        while (next < jobs.size() && settled(jobs[next].scenario)) ++next;
        if (next >= jobs.size()) return;
        job = jobs[next++];
        ++in_flight[job.scenario];
      }
      const Scenario& s = scenarios[job.scenario];
      nomo::scenario::RunOptions ro;
      ro.bin_dir = o.bin_dir;
      ro.config_dir = o.config_dir;
      ro.out_dir = o.out + "/" + s.name + "/seed_" + std::to_string(job.seed);
      ro.seed = static_cast<std::uint64_t>(job.seed);
      ro.connect_timeout_s = o.connect_timeout_s;
      ro.interrupted = &g_interrupted;
      ro.agent_args = o.agent_args;
      if (!o.server.empty()) {
        const auto colon = o.server.rfind(':');
        ro.server_host = o.server.substr(0, colon);
        ro.agent_port = std::stoi(o.server.substr(colon + 1));
        ro.monitor_port = o.monitor_port;
      }
      std::error_code ec;
      fs::remove_all(ro.out_dir, ec);
      RunResult r = o.engine == "2d" ? nomo::scenario::Run2d(s, ro, recorder) : nomo::scenario::RunOnServer(s, ro, recorder);
      if (r.passed && !o.keep) fs::remove_all(ro.out_dir, ec);
      std::lock_guard<std::mutex> lock(mu);
      --in_flight[job.scenario];
      std::printf("  %-34s seed %-3d %s  %5.1f s of play, %5.1f s wall%s%s\n", s.name.c_str(), job.seed, r.passed ? "pass" : "FAIL", r.scenario_s,
                  r.wall_s, r.passed ? "" : "  -> ", r.passed ? "" : ro.out_dir.c_str());
      if (!r.passed) {
        if (!r.error.empty()) std::printf("      %s\n", r.error.c_str());
        for (const std::string& l : r.lines) std::printf("      %s\n", l.c_str());
      }
      std::fflush(stdout);
      outcomes[job.scenario].wall_s += r.wall_s;
      outcomes[job.scenario].runs.push_back(std::move(r));
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < o.workers; ++k) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  for (ScenarioOutcome& oc : outcomes) {
    std::sort(oc.runs.begin(), oc.runs.end(), [](const RunResult& a, const RunResult& b) { return a.seed < b.seed; });
  }
  return outcomes;
}

void PrintTable(const std::vector<ScenarioOutcome>& outcomes, const std::string& engine, double wall_s) {
  std::printf("\n%-36s %-6s %-12s %-6s %8s\n", "scenario", "engine", "passed/run", "result", "time");
  int failed = 0, skipped = 0;
  for (const ScenarioOutcome& o : outcomes) {
    char runs[48];
    std::snprintf(runs, sizeof runs, "%d/%zu (need %d)", o.passes(), o.runs.size(), o.must_pass);
    const char* result = !o.skipped.empty() ? "skip" : o.passed() ? "pass" : "FAIL";
    failed += o.skipped.empty() && !o.passed();
    skipped += !o.skipped.empty();
    std::printf("%-36s %-6s %-12s %-6s %7.1fs\n", o.name.c_str(), engine.c_str(), o.skipped.empty() ? runs : "-", result, o.wall_s);
  }
  std::printf("%zu scenario%s: %zu passed, %d failed, %d skipped, in %.1f s\n", outcomes.size(), outcomes.size() == 1 ? "" : "s",
              outcomes.size() - failed - skipped, failed, skipped, wall_s);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"nomo-scenario: scripted match scenarios on nomo-sim, a running rcssserver3d or field2d"};
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "play the scenarios' seeds and judge them");
  CLI::App* check = app.add_subcommand("check", "validate the scenario files only");
  for (CLI::App* c : {run, check}) {
    c->add_option("files", o.inputs, "scenario files or folders of them")->required();
    c->add_option("--config", o.config_dir, "config folder for the agents, nomo-sim and field2d")->check(CLI::ExistingDirectory);
  }
  run->add_option("--engine", o.engine, "sim (nomo-sim or --server) | 2d (field2d)")->check(CLI::IsMember({"sim", "2d"}));
  run->add_option("--server", o.server, "a running rcssserver3d or nomo-sim at HOST:PORT (its agent port); one seed at a time");
  run->add_option("--monitor-port", o.monitor_port, "the monitor/trainer port of --server")->check(CLI::Range(1, 65535));
  run->add_option("--seeds", o.seeds, "seeds per scenario (default: each file's; its must_pass scaled)")->check(CLI::Range(1, 1000));
  run->add_option("--junit", o.junit, "write JUnit XML here");
  run->add_option("--workers", o.workers, "runs at once (each its own nomo-sim)")->check(CLI::Range(1, 64));
  run->add_option("--out", o.out, "folder for the runs' logs (a failing seed's are kept)");
  run->add_option("--bin-dir", o.bin_dir, "where nomo-sim, nomo-agent and nomo-coach are (default: next to nomo-scenario)");
  run->add_option("--connect-timeout", o.connect_timeout_s, "seconds to wait for each agent to appear")->check(CLI::Range(1.0, 600.0));
  run->add_option("--agent-arg", o.agent_args, "an extra argument for every nomo-agent (repeatable)")->allow_extra_args(false);
  run->add_flag("--keep", o.keep, "keep the logs of passing seeds too");
  run->add_flag("--all-seeds", o.all_seeds, "run every seed even when the outcome is settled");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!o.server.empty()) {
    const auto colon = o.server.rfind(':');
    bool ok = colon != std::string::npos && colon > 0;
    if (ok) {
      try {
        const int port = std::stoi(o.server.substr(colon + 1));
        ok = port > 0 && port < 65536;
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      std::fprintf(stderr, "nomo-scenario: --server wants HOST:PORT, got \"%s\"\n", o.server.c_str());
      return 2;
    }
    if (o.engine != "sim") {
      std::fprintf(stderr, "nomo-scenario: --server plays on that server: leave out --engine 2d\n");
      return 2;
    }
    o.workers = 1;
  }
  auto field = nomo::LoadFieldGeometry(o.config_dir + "/field.toml");
  auto recorder = nomo::match::LoadRecorderSettings(o.config_dir + "/match.toml");
  if (!field || !recorder) {
    std::fprintf(stderr, "nomo-scenario: %s\n", (!field ? field.error() : recorder.error()).message.c_str());
    return 2;
  }
  const auto files = Files(o.inputs);
  if (!files) return 2;
  auto scenarios = LoadAll(*files, *field);
  if (!scenarios) return 2;
  if (check->parsed()) {
    for (const Scenario& s : *scenarios) {
      std::printf("%s: %s, %zu players, %zu predicates, %d seeds (need %d)\n", s.file.c_str(), s.name.c_str(), s.players.size(), s.expect.size(),
                  s.seeds, s.must_pass);
    }
    return 0;
  }
  if (o.bin_dir.empty()) o.bin_dir = fs::canonical("/proc/self/exe").parent_path().string();
  struct sigaction sa{};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
  const auto t0 = std::chrono::steady_clock::now();
  std::printf("nomo-scenario: %zu scenario%s on %s, %d worker%s; logs in %s\n", scenarios->size(), scenarios->size() == 1 ? "" : "s",
              o.engine == "2d" ? "field2d" : o.server.empty() ? "nomo-sim" : o.server.c_str(), o.workers, o.workers == 1 ? "" : "s", o.out.c_str());
  std::fflush(stdout);
  const std::vector<ScenarioOutcome> outcomes = RunAll(*scenarios, o, *recorder);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PrintTable(outcomes, o.engine, wall);
  if (!o.junit.empty()) {
    std::ofstream f(o.junit);
    f << nomo::scenario::JUnitXml("scenarios." + o.engine, outcomes);
    if (!f) {
      std::fprintf(stderr, "nomo-scenario: %s: cannot write the JUnit file\n", o.junit.c_str());
      return 1;
    }
  }
  if (g_interrupted) return 130;
  const bool all = std::all_of(outcomes.begin(), outcomes.end(), [](const ScenarioOutcome& x) { return !x.skipped.empty() || x.passed(); });
  return all ? 0 : 1;
}
