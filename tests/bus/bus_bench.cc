// nomo-bench-bus: the bus as a match uses it. 22 agents (one thread each) publish a belief every
// 20 ms and read their team's plan (latest value only); a coach per team hears its eleven beliefs and
// publishes a plan every 100 ms; one proxy per team. Measured: the latency from a belief's publish to
// the coach's receive and from a plan's publish to an agent's receive (each message carries its send
// time), and the process's resident memory at the start and the end of the run.
//
//   nomo-bench-bus                                                     # 10 s runs over ipc:// and tcp://127.0.0.1
//   NOMO_BENCH_BUS_SECONDS=600 nomo-bench-bus --benchmark_filter=long  # the 10-minute run (memory flat)
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "nomo/bus/bus.h"

namespace {

using Clock = std::chrono::steady_clock;
double Now() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

double ResidentMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

nomo::bus::AgentBelief TypicalBelief(int unum) {
  nomo::bus::AgentBelief b;
  b.set_team("NomoFC");
  b.set_unum(static_cast<std::uint32_t>(unum));
  b.set_play_mode("PlayOn");
  for (int i = 0; i < 9; ++i) b.add_pose_covariance(0.01);
  for (int i = 0; i < 4; ++i) b.add_ball_covariance(0.02);
  b.set_ball_known(true);
  for (int k = 0; k < 12; ++k) {
    nomo::bus::SeenPlayer* p = b.add_players();
    p->set_unum(static_cast<std::uint32_t>(k % 11 + 1));
    p->mutable_position_m()->set_x(k);
    p->mutable_position_m()->set_y(-k);
    p->set_age_s(0.1 * k);
  }
  b.set_role("spot");
  b.set_intent("goto");
  return b;
}

// Latencies in 1 µs bins up to 100 ms (the last bin holds the rest), allocated up front so that the
// measurement's own memory does not grow during the run.
class Histogram {
 public:
  Histogram() : bins_(100001, 0) {}
  void Add(double ms) {
    bins_[static_cast<std::size_t>(std::clamp(ms * 1000.0, 0.0, 100000.0))]++;
    ++count_;
    max_ = std::max(max_, ms);
  }
  void Merge(const Histogram& o) {
    for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += o.bins_[i];
    count_ += o.count_;
    max_ = std::max(max_, o.max_);
  }
  double Percentile(double q) const {
    const std::uint64_t want = static_cast<std::uint64_t>(q * static_cast<double>(count_));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      seen += bins_[i];
      if (seen > want) return static_cast<double>(i) / 1000.0;
    }
    return max_;
  }
  std::uint64_t count() const { return count_; }
  double max() const { return max_; }

 private:
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

void BusLatency(benchmark::State& state, const char* transport) {
  const double run_s = static_cast<double>(state.range(0));
  const std::string base = std::string(transport) == "tcp"
                               ? "tcp://127.0.0.1:" + std::to_string(47000 + (getpid() % 1000) * 4)
                               : "ipc:///tmp/nomo-bench-bus-" + std::to_string(getpid());
  std::vector<std::string> endpoints = {base + (std::string(transport) == "tcp" ? "" : "-left"), ""};
  endpoints[1] = std::string(transport) == "tcp" ? "tcp://127.0.0.1:" + std::to_string(47000 + (getpid() % 1000) * 4 + 2)
                                                  : base + "-right";
  const std::vector<std::string> teams = {"NomoFC", "Other"};
  for (auto _ : state) {
    std::vector<std::unique_ptr<nomo::bus::Proxy>> proxies;
    for (const std::string& e : endpoints) {
      auto p = nomo::bus::Proxy::Start(e);
      if (!p) {
        state.SkipWithError(p.error().message.c_str());
        return;
      }
      proxies.push_back(std::move(p).value());
    }
    std::atomic<bool> stop{false};
    std::mutex mutex;
    Histogram belief_ms, plan_ms;
    std::atomic<std::uint64_t> beliefs_sent{0}, plans_sent{0}, dropped{0};
    std::vector<std::thread> threads;
    // The coaches.
    for (int t = 0; t < 2; ++t) {
      threads.emplace_back([&, t] {
        nomo::bus::SubscriberOptions so;
        so.prefixes = {nomo::bus::BeliefPrefix(teams[static_cast<std::size_t>(t)])};
        auto sub = std::move(nomo::bus::Subscriber::Connect(endpoints[static_cast<std::size_t>(t)], so)).value();
        auto pub = std::move(nomo::bus::Publisher::Connect(endpoints[static_cast<std::size_t>(t)], teams[static_cast<std::size_t>(t)] + "/coach")).value();
        Histogram mine;
        double next_plan = Now();
        while (!stop) {
          if (auto r = sub->Receive(2, Now())) mine.Add((Now() - r->header.sim_time_s()) * 1e3);
          if (Now() >= next_plan) {
            next_plan += 0.1;
            nomo::bus::TeamPlan plan;
            for (int u = 2; u <= 11; ++u) plan.add_roles()->set_unum(static_cast<std::uint32_t>(u));
            pub->Publish(nomo::bus::PlanTopic(teams[static_cast<std::size_t>(t)]), plan, Now());
            ++plans_sent;
          }
        }
        dropped += sub->counters().dropped();
        std::lock_guard<std::mutex> lock(mutex);
        belief_ms.Merge(mine);
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the coaches' subscriptions first
    // The agents: a belief every 20 ms, the plan read each cycle.
    for (int t = 0; t < 2; ++t) {
      for (int u = 1; u <= 11; ++u) {
        threads.emplace_back([&, t, u] {
          const std::string& team = teams[static_cast<std::size_t>(t)];
          auto pub = std::move(nomo::bus::Publisher::Connect(endpoints[static_cast<std::size_t>(t)], team + "/" + std::to_string(u))).value();
          nomo::bus::SubscriberOptions so;
          so.prefixes = {nomo::bus::PlanTopic(team)};
          so.conflate = true;
          auto plans = std::move(nomo::bus::Subscriber::Connect(endpoints[static_cast<std::size_t>(t)], so)).value();
          nomo::bus::AgentBelief b = TypicalBelief(u);
          const std::string topic = nomo::bus::BeliefTopic(team, u);
          Histogram mine;
          auto next = Clock::now() + std::chrono::microseconds(900 * u);  // the agents' cycles are not in step
          while (!stop) {
            // Between cycles, waiting for the plan: a plan's latency is its arrival, not the next cycle.
            for (;;) {
              const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()).count();
              if (left <= 0) break;
              if (auto r = plans->Receive(static_cast<int>(left), Now())) mine.Add((Now() - r->header.sim_time_s()) * 1e3);
            }
            next += std::chrono::milliseconds(20);
            pub->Publish(topic, b, Now());
            ++beliefs_sent;
          }
          dropped += plans->counters().dropped() + pub->counters().publish_dropped;
          std::lock_guard<std::mutex> lock(mutex);
          plan_ms.Merge(mine);
        });
      }
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));  // warmed up
    const double mib_start = ResidentMiB();
    // The resident set every 10 % of the run: a leak grows steadily, a queue that fills once does not.
    double mib_at_10pc = mib_start, mib_max = mib_start;
    for (int k = 1; k <= 10; ++k) {
      std::this_thread::sleep_for(std::chrono::duration<double>(run_s / 10.0));
      const double now = ResidentMiB();
      if (k == 1) mib_at_10pc = now;
      mib_max = std::max(mib_max, now);
    }
    const double mib_end = ResidentMiB();
    stop = true;
    for (std::thread& th : threads) th.join();
    state.counters["belief_p50_ms"] = belief_ms.Percentile(0.5);
    state.counters["belief_p99_ms"] = belief_ms.Percentile(0.99);
    state.counters["belief_max_ms"] = belief_ms.max();
    state.counters["plan_p50_ms"] = plan_ms.Percentile(0.5);
    state.counters["plan_p99_ms"] = plan_ms.Percentile(0.99);
    state.counters["beliefs_received"] = static_cast<double>(belief_ms.count());
    state.counters["beliefs_sent"] = static_cast<double>(beliefs_sent.load());
    state.counters["plans_sent"] = static_cast<double>(plans_sent.load());
    state.counters["dropped"] = static_cast<double>(dropped.load());
    state.counters["rss_start_MiB"] = mib_start;
    state.counters["rss_end_MiB"] = mib_end;
    state.counters["rss_at_10pc_MiB"] = mib_at_10pc;
    state.counters["rss_max_MiB"] = mib_max;
  }
}
BENCHMARK_CAPTURE(BusLatency, ipc, "ipc")->Arg(10)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(BusLatency, tcp, "tcp")->Arg(10)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// One belief's encode + publish + receive + decode through a proxy, back to back (no pacing).
void BeliefRoundTrip(benchmark::State& state) {
  static int run = 0;  // the framework calls this more than once: a path per call
  const std::string e = "ipc:///tmp/nomo-bench-round-trip-" + std::to_string(getpid()) + "-" + std::to_string(run++);
  auto proxy = nomo::bus::Proxy::Start(e);
  auto pub = nomo::bus::Publisher::Connect(e, "NomoFC/7");
  auto sub = nomo::bus::Subscriber::Connect(e);
  if (!proxy || !pub || !sub) {
    state.SkipWithError((!proxy ? proxy.error() : !pub ? pub.error() : sub.error()).message.c_str());
    return;
  }
  nomo::bus::AgentBelief b = TypicalBelief(7);
  for (int i = 0; i < 200 && !(*sub)->Receive(10); ++i) (*pub)->Publish(nomo::bus::BeliefTopic("NomoFC", 7), b, 1.0);
  while ((*sub)->Receive(10)) {
  }
  for (auto _ : state) {
    (*pub)->Publish(nomo::bus::BeliefTopic("NomoFC", 7), b, 1.0);
    benchmark::DoNotOptimize((*sub)->Receive(-1, 1.0));
  }
}
BENCHMARK(BeliefRoundTrip);

}  // namespace

// NOMO_BENCH_BUS_SECONDS=600 adds a run of that length over ipc:// (memory flat over a long run);
// `make bench` runs the 10 s ones only.
int main(int argc, char** argv) {
  if (const char* s = std::getenv("NOMO_BENCH_BUS_SECONDS")) {
    const long seconds = std::strtol(s, nullptr, 10);
    if (seconds > 0) {
      benchmark::RegisterBenchmark("BusLatency/ipc/long", [](benchmark::State& st) { BusLatency(st, "ipc"); })
          ->Arg(seconds)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
