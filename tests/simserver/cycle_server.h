#pragma once
// Cycle-driven server tests: an AgentServer in the test's own thread, advanced only by Cycle(), with
// agents and monitors driven from the same thread between cycles. What a test sees then depends on
// cycles, never on how busy the machine is: every byte a receive waits for was sent before it is
// called, and a receive's timeout only bounds a failure.

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nomo/simserver/agent_server.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/monitor_client.h"
#include "server_thread.h"

namespace nomo::sim::testing {

// A failure's bound: the bytes are there long before it runs out.
inline constexpr std::chrono::milliseconds kReceiveBound{5000};

class CycleServer {
 public:
  explicit CycleServer(bool vision_noise = false) : CycleServer(SyncOptions(vision_noise)) {}
  explicit CycleServer(AgentServerOptions options) {
    options.port = 0;
    options.monitor_port = 0;
    options.config_dir = NOMO_CONFIG_DIR;
    options.sync_mode = true;
    options.real_time = false;
    auto server = AgentServer::Create(options, [this](LogLevel, const std::string& m) { log_.push_back(m); });
    if (!server) {
      ADD_FAILURE() << server.error().message;
      return;
    }
    server_ = std::move(server).value();
  }
  static AgentServerOptions SyncOptions(bool vision_noise) {
    AgentServerOptions o;
    o.vision_noise = vision_noise;
    o.sync_timeout = std::chrono::milliseconds(5000);  // no agent of these tests is ever late
    return o;
  }

  AgentServer& get() { return *server_; }
  void Cycle(int n = 1) {
    for (int i = 0; i < n; ++i) server_->RunCycle();
  }
  const std::vector<std::string>& log() const { return log_; }
  bool LogContains(const std::string& s) const {
    for (const auto& l : log_) {
      if (l.find(s) != std::string::npos) return true;
    }
    return false;
  }

 private:
  std::unique_ptr<AgentServer> server_;
  std::vector<std::string> log_;
};

// One agent driven by the test: Join() creates its robot; then each cycle the test sends its reply,
// cycles the server, and receives the next perception (Agents::Step does that for several at once).
class SteppedAgent {
 public:
  SteppedAgent(CycleServer& server, int unum, std::string team, int robot_type)
      : server_(server), unum_(unum), team_(std::move(team)),
        link_(Connect(server.get().port()), *LoadRobotModel(NOMO_CONFIG_DIR, robot_type), wire::ServerMode::kSync) {}

  // Scene, server cycles until the first perception (at most max_cycles), init: the robot exists and
  // its first reply is sent. The next Receive is its first cycle. Several at once: JoinAll.
  ::testing::AssertionResult Join(int max_cycles = 10);
  bool joined() const { return joined_; }
  // This cycle's perception, sent by the server's last cycle.
  Result<const Perception*> Receive() { return link_.ReceivePerception(kReceiveBound); }
  Status Send(const Actions& actions) { return link_.SendActions(actions); }
  wire::AgentLink& link() { return link_; }

 private:
  CycleServer& server_;
  int unum_;
  std::string team_;
  wire::AgentLink link_;
  bool joined_ = false;
  friend ::testing::AssertionResult JoinAll(CycleServer&, const std::vector<SteppedAgent*>&, int);
};

// The agents' scenes in this order, then server cycles until each has its first perception (answered
// with its init); those already in reply {} each cycle, so the lock step never waits.
inline ::testing::AssertionResult JoinAll(CycleServer& server, const std::vector<SteppedAgent*>& agents, int max_cycles = 20) {
  for (SteppedAgent* a : agents) {
    if (!a->link_.SendScene().ok()) return ::testing::AssertionFailure() << "scene not sent";
  }
  for (int i = 0; i < max_cycles; ++i) {
    server.Cycle();
    bool all = true;
    for (SteppedAgent* a : agents) {
      if (a->joined_) {
        if (auto p = a->Receive(); !p) return ::testing::AssertionFailure() << p.error().message;
        if (!a->Send({}).ok()) return ::testing::AssertionFailure() << "send failed";
        continue;
      }
      const auto r = a->link_.Receive(std::chrono::milliseconds(0));
      if (r.event == wire::AgentLink::Event::kPerception) {
        if (!a->link_.SendInit(a->unum_, a->team_).ok()) return ::testing::AssertionFailure() << "init not sent";
        a->joined_ = true;
      } else if (r.event != wire::AgentLink::Event::kTimeout) {
        return ::testing::AssertionFailure() << r.error;
      }
      all = all && a->joined_;
    }
    if (all) return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "not every agent had its first perception in " << max_cycles << " cycles";
}

inline ::testing::AssertionResult SteppedAgent::Join(int max_cycles) { return JoinAll(server_, {this}, max_cycles); }

// Several joined agents in lock step: `step(agent, cycle, perception, actions)` fills each reply;
// every agent replies, the server cycles once, every agent receives.
inline ::testing::AssertionResult RunCycles(CycleServer& server, std::vector<SteppedAgent*> agents, int cycles,
                                            const std::function<void(std::size_t, int, const Perception&, Actions&)>& step) {
  for (int n = 0; n < cycles; ++n) {
    server.Cycle();
    for (std::size_t i = 0; i < agents.size(); ++i) {
      auto p = agents[i]->Receive();
      if (!p) return ::testing::AssertionFailure() << "agent " << i << ", cycle " << n << ": " << p.error().message;
      Actions a;
      step(i, n, **p, a);
      if (!agents[i]->Send(a).ok()) return ::testing::AssertionFailure() << "agent " << i << ": send failed";
    }
  }
  return ::testing::AssertionSuccess();
}

// Everything the monitor has been sent so far.
inline int DrainMonitor(wire::MonitorClient& monitor) {
  int messages = 0;
  while (monitor.Poll(std::chrono::milliseconds(0)).ok()) ++messages;
  return messages;
}

}  // namespace nomo::sim::testing
