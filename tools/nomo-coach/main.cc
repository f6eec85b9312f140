// nomo-coach: a team's coach on its bus. Hears the agents' beliefs, fuses them and publishes the
// team's plan at a rate in simulation time (the agents' clock), until SIGINT/SIGTERM.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "nomo/bus/bus.h"
#include "nomo/coach/coach.h"

namespace {
// Beliefs queued at most: about 3.6 s of eleven agents at 50 Hz (the backlog is read before each plan).
constexpr int kBeliefQueue = 2000;
// This many beliefs in a row far from the coach's clock: a new game (or a bad clock): start over.
constexpr int kStartOverAfterDrops = 200;
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nomo-coach: fuses a team's beliefs from the bus and publishes its plan"};
  std::string team = "NomoFC", endpoint, config_dir = NOMO_DEFAULT_CONFIG_DIR;
  app.add_option("--team", team, "the team's name (its agents' --team)");
  app.add_option("--bus", endpoint, "the team's bus endpoint (tcp://127.0.0.1:PORT, ipc://PATH; default: the team's in CONFIG/bus.toml)");
  app.add_option("--config", config_dir, "config folder (coach.toml, team.toml, formations/, setplays.toml, field2d.toml, bus.toml)")->check(CLI::ExistingDirectory);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (endpoint.empty()) {
    auto e = nomo::bus::TeamEndpoint(config_dir + "/bus.toml", team);
    if (!e) {
      std::fprintf(stderr, "nomo-coach: %s\n", e.error().message.c_str());
      return 2;
    }
    endpoint = *e;
  }
  auto created = nomo::coach::Coach::Create(config_dir, team);
  if (!created) {
    std::fprintf(stderr, "nomo-coach: %s\n", created.error().message.c_str());
    return 2;
  }
  std::unique_ptr<nomo::coach::Coach> coach = std::move(created).value();
  nomo::bus::SubscriberOptions so;
  so.prefixes = {nomo::bus::BeliefPrefix(team)};
  so.high_water_mark = kBeliefQueue;
  auto subscribed = nomo::bus::Subscriber::Connect(endpoint, so);
  auto publisher = nomo::bus::Publisher::Connect(endpoint, team + "/coach");
  if (!subscribed || !publisher) {
    std::fprintf(stderr, "nomo-coach: %s\n", (!subscribed ? subscribed.error() : publisher.error()).message.c_str());
    return 2;
  }
  std::unique_ptr<nomo::bus::Subscriber> beliefs = std::move(subscribed).value();
  std::unique_ptr<nomo::bus::Publisher> plans = std::move(publisher).value();
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  double now = std::nan("");  // the newest belief's time: the coach's clock
  double last_plan = -1e9;
  std::uint64_t published = 0, time_drops_seen = 0;
  int time_drops_in_row = 0;
  while (!g_stop) {
    const std::optional<nomo::bus::Received> r = beliefs->Receive(5, now);
    const std::uint64_t drops = beliefs->counters().dropped_time;
    if (drops > time_drops_seen) {
      time_drops_in_row += static_cast<int>(drops - time_drops_seen);
      time_drops_seen = drops;
      // Every belief far from our clock: a new game started (or our clock was a bad message's). Start over.
      if (time_drops_in_row > kStartOverAfterDrops) {
        std::fprintf(stderr, "nomo-coach %s: the agents' clock is far from ours: starting over\n", team.c_str());
        auto fresh = nomo::coach::Coach::Create(config_dir, team);
        if (fresh) coach = std::move(fresh).value();
        now = std::nan("");
        last_plan = -1e9;
        time_drops_in_row = 0;
      }
    }
    if (!r) continue;
    time_drops_in_row = 0;
    coach->OnBelief(static_cast<const nomo::bus::AgentBelief&>(*r->message));
    // Everything that is waiting, then one plan at the newest time: a coach that fell behind (the
    // game runs faster than real time in sync mode) catches up instead of planning on old beliefs.
    while (std::optional<nomo::bus::Received> more = beliefs->Receive(0, now)) {
      coach->OnBelief(static_cast<const nomo::bus::AgentBelief&>(*more->message));
    }
    now = coach->latest_time_s();
    if (now - last_plan < 1.0 / coach->config().rate_hz - 1e-9) continue;
    last_plan = now;
    if (std::optional<nomo::bus::TeamPlan> plan = coach->Plan(now)) {
      plans->Publish(nomo::bus::PlanTopic(team), *plan, now);
      ++published;
    }
  }
  std::fprintf(stderr, "nomo-coach %s: %llu plans; beliefs: %s, %llu with unusable numbers\n", team.c_str(),
               static_cast<unsigned long long>(published), nomo::bus::CountersText(beliefs->counters()).c_str(),
               static_cast<unsigned long long>(coach->unusable_beliefs()));
  return 0;
}
