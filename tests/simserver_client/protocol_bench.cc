// nomo-bench-protocol: decode throughput on the recorded traces and encode throughput of a full
// 22-joint action message. Run with --benchmark_format=json for machine-readable counters.

#include <benchmark/benchmark.h>

#include <fstream>
#include <string>
#include <vector>

#include "nomo/simserver_client/action_codec.h"
#include "nomo/simserver_client/monitor_scene.h"
#include "nomo/simserver_client/perception_codec.h"

namespace nomo::wire {
namespace {

std::vector<std::string> ReadTrace(const std::string& name) {
  std::ifstream in(std::string(NOMO_SHARED_DIR) + "/traces/" + name);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

void DecodeTrace(benchmark::State& state, const char* trace) {
  const auto msgs = ReadTrace(trace);
  if (msgs.empty()) {
    state.SkipWithError("trace not found");
    return;
  }
  std::size_t bytes = 0;
  for (const auto& m : msgs) bytes += m.size();
  PerceptionDecoder decoder;
  Perception p;
  for (auto _ : state) {
    for (const auto& m : msgs) {
      if (!decoder.Decode(m, p).ok()) state.SkipWithError("decode failed");
      benchmark::DoNotOptimize(p.joint_angle_rad.value[0]);
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * msgs.size()));
  state.counters["messages_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * msgs.size()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(DecodeTrace, agent_trace, "agent_trace.txt");
BENCHMARK_CAPTURE(DecodeTrace, agent2_trace, "agent2_trace.txt");

void MonitorStream(benchmark::State& state) {
  const auto msgs = ReadTrace("monitor_trace.txt");
  std::size_t bytes = 0;
  for (const auto& m : msgs) bytes += m.size();
  for (auto _ : state) {
    MonitorScene scene;
    for (const auto& m : msgs) {
      if (!scene.Apply(m).ok()) state.SkipWithError("monitor apply failed");
    }
    benchmark::DoNotOptimize(scene.partial_updates());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * msgs.size()));
}
BENCHMARK(MonitorStream);

void EncodeFullActions(benchmark::State& state) {
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, 0);
  if (!model) {
    state.SkipWithError("robot model not found");
    return;
  }
  Actions a;
  for (const auto& j : model->joints) a.joint_velocity_rad_s.Set(j.id, 0.123 * static_cast<double>(Index(j.id)) - 1.0);
  a.syn = true;
  std::string out;
  out.reserve(1024);
  std::size_t bytes = 0;
  for (auto _ : state) {
    out.clear();
    if (!EncodeActions(a, *model, out).ok()) state.SkipWithError("encode failed");
    bytes += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["messages_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(EncodeFullActions);

void FormatPerceptionMessage(benchmark::State& state) {
  auto model = LoadRobotModel(NOMO_CONFIG_DIR, 0);
  const auto msgs = ReadTrace("agent_trace.txt");
  if (!model || msgs.empty()) {
    state.SkipWithError("inputs not found");
    return;
  }
  PerceptionDecoder decoder;
  Perception p;
  (void)decoder.Decode(msgs[0], p);  // a vision cycle
  std::string out;
  for (auto _ : state) {
    out.clear();
    FormatPerception(p, *model, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(FormatPerceptionMessage);

}  // namespace
}  // namespace nomo::wire

BENCHMARK_MAIN();
