// nomo-bench-agent: the per-cycle think time (CPU time of Agent::Step on its own thread, so what one
// core spends, not the wall time under contention) of agents playing a 3-vs-3 match on an in-process
// nomo-sim over TCP in sync mode. Counters: p50, p99 and max in microseconds, for the left team's
// kick-off taker (#10) and over all six agents.
#include <time.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "nomo/agent/agent.h"
#include "nomo/simserver/agent_server.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/tcp_connection.h"

namespace {

double ThreadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void BM_AgentThinkTimeInAMatch(benchmark::State& state) {
  const int cycles = static_cast<int>(state.range(0));
  for (auto _ : state) {
    nomo::sim::AgentServerOptions o;
    o.port = 0;
    o.monitor_port = -1;
    o.sync_mode = true;
    o.real_time = false;
    o.config_dir = NOMO_CONFIG_DIR;
    auto server = nomo::sim::AgentServer::Create(o);
    if (!server) {
      state.SkipWithError(server.error().message.c_str());
      return;
    }
    std::atomic<bool> stop{false};
    std::thread world([&] {
      bool kicked_off = false;
      while (!stop) {
        (*server)->RunCycle();
        if (!kicked_off && (*server)->agent_count() == 6) {
          (void)(*server)->TrainerCommand("(kickOff Left)");
          kicked_off = true;
        }
      }
    });
    const int unums[] = {1, 10, 11};
    std::vector<std::vector<double>> think(6);
    std::vector<std::thread> agents;
    for (int k = 0; k < 6; ++k) {
      agents.emplace_back([&, k] {
        nomo::agent::AgentOptions ao;
        ao.config_dir = NOMO_CONFIG_DIR;
        ao.team_name = k < 3 ? "Bench" : "BenchChase";
        ao.unum = unums[k % 3];
        ao.strategy = k < 3 ? nomo::strategy::StrategyKind::kPlay : nomo::strategy::StrategyKind::kChase;
        auto agent = std::move(nomo::agent::Agent::Create(ao)).value();
        nomo::wire::ConnectOptions co;
        co.port = (*server)->port();
        auto c = nomo::wire::TcpConnection::Connect(co);
        if (!c) return;
        nomo::wire::AgentLink link(std::move(c).value(), agent->model(), nomo::wire::ServerMode::kSync);
        if (!link.CreateRobot(ao.unum, ao.team_name, std::chrono::seconds(10))) return;
        for (int n = 0; n < cycles; ++n) {
          auto p = link.ReceivePerception(std::chrono::seconds(10));
          if (!p) break;
          const double t0 = ThreadCpuUs();
          const nomo::Actions& a = agent->Step(**p);
          think[static_cast<std::size_t>(k)].push_back(ThreadCpuUs() - t0);
          if (!link.SendActions(a)) break;
        }
      });
    }
    for (auto& t : agents) t.join();
    stop = true;
    world.join();
    std::vector<double> all;
    for (const auto& v : think) all.insert(all.end(), v.begin(), v.end());
    const std::vector<double>& taker = think[1];
    state.counters["taker_p50_us"] = Percentile(taker, 0.5);
    state.counters["taker_p99_us"] = Percentile(taker, 0.99);
    state.counters["taker_max_us"] = Percentile(taker, 1.0);
    state.counters["all_p50_us"] = Percentile(all, 0.5);
    state.counters["all_p99_us"] = Percentile(all, 0.99);
    state.counters["all_max_us"] = Percentile(all, 1.0);
    state.counters["cycles"] = static_cast<double>(taker.size());
  }
}
BENCHMARK(BM_AgentThinkTimeInAMatch)->Arg(3000)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
