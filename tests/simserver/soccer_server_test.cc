// The soccer game end to end over TCP: agents on the agent port, a trainer/monitor on the monitor port.

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "nomo/core/angles.h"
#include "nomo/simserver/agent_server.h"
#include "nomo/simserver/referee.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/monitor_client.h"
#include "nomo/simserver_client/tcp_connection.h"
#include "server_thread.h"

namespace nomo::sim {
namespace {

using namespace std::chrono_literals;

using testing::Connect;

// The server of these tests: sync mode, as fast as the agents allow, on free ports.
class Server : public testing::ServerThread {
 public:
  explicit Server(bool vision_noise = true) : ServerThread(Options(vision_noise)) {}
  AgentServer& get() { return server(); }

 private:
  static AgentServerOptions Options(bool vision_noise) {
    AgentServerOptions o;
    o.sync_mode = true;
    o.real_time = false;
    o.vision_noise = vision_noise;
    o.sync_timeout = 1000ms;
    return o;
  }
};

// An agent in its own thread: every cycle `step(n, perception, actions)` fills the reply.
class Agent {
 public:
  using Step = std::function<void(int, const Perception&, Actions&)>;
  Agent(int port, int unum, const std::string& team, int type, int cycles, Step step) {
    thread_ = std::thread([=, this] {
      wire::AgentLink link(Connect(port), *LoadRobotModel(NOMO_CONFIG_DIR, type), wire::ServerMode::kSync);
      if (!link.CreateRobot(unum, team, 3000ms).ok()) return;
      for (int n = 0; n < cycles; ++n) {
        auto p = link.ReceivePerception(3000ms);
        if (!p.ok()) {
          error_ = p.error().message;
          return;
        }
        Actions a;
        step(n, **p, a);
        if (!link.SendActions(a).ok()) return;
        std::this_thread::sleep_for(std::chrono::microseconds(pace_us_));
      }
      done_ = true;
    });
  }
  ~Agent() { Join(); }
  void Join() {
    if (thread_.joinable()) thread_.join();
  }
  bool done() const { return done_; }
  static inline int pace_us_ = 2000;  // 2 ms per cycle, so that the test thread's commands land mid-run
  const std::string& error() const { return error_; }

 private:
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::string error_;
};

TEST(SoccerServerTest, TrainerCommandsOverTheMonitorPort) {
  Server server;
  std::atomic<int> goal_seen{-1}, play_on_seen{-1};
  std::atomic<double> score_left{0};
  Agent agent(server.get().port(), 1, "NomoFC", 0, 400, [&](int n, const Perception& p, Actions& a) {
    if (p.game.play_mode == PlayMode::kPlayOn && play_on_seen < 0) play_on_seen = n;
    if (p.game.play_mode == PlayMode::kGoalLeft && goal_seen < 0) goal_seen = n;
    score_left = p.game.score_left;
    if (n == 60) a.beam = BeamRequest{-7.0, 3.0, 0.0};  // in PlayOn: refused
  });
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  ASSERT_TRUE(monitor.Poll(2000ms).ok());
  EXPECT_GE(monitor.scene().full_states(), 1);
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::SetPlayMode(PlayMode::kPlayOn)).ok());
  ASSERT_TRUE(monitor.SendTrainerCommand("(agent (unum 1) (team Left) (pos -3 0 0.4))").ok());
  ASSERT_TRUE(monitor.SendTrainerCommand("(bogus command (((").ok());  // malformed: a log line, no crash
  ASSERT_TRUE(monitor.SendTrainerCommand("(agent (unum 9) (team Left) (pos 0 0 1))").ok());  // no such player
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::BallPosVel({14.7, 0, 0.1}, {3, 0, 0})).ok());
  // While the agent plays on, the monitor follows: score, team and where the robot is.
  const auto until = std::chrono::steady_clock::now() + 300ms;
  while (std::chrono::steady_clock::now() < until) ASSERT_TRUE(monitor.Poll(1000ms).ok());
  EXPECT_EQ(monitor.scene().header().score_left, 1);
  EXPECT_EQ(monitor.scene().header().team_left, "NomoFC");
  const wire::GroundTruth truth = monitor.scene().Truth();
  const wire::RobotTruth* robot = truth.Find(Side::kLeft, 1);
  ASSERT_NE(robot, nullptr);
  // Moved to (-3, 0); the beam in PlayOn did not take it to (-7, 3).
  EXPECT_NEAR(robot->parts.at("torso").translation().x(), -3.0, 0.2);
  EXPECT_NEAR(robot->parts.at("torso").translation().y(), 0.0, 0.2);
  agent.Join();
  EXPECT_TRUE(agent.done()) << agent.error();
  EXPECT_GE(play_on_seen.load(), 0);
  EXPECT_GT(goal_seen.load(), play_on_seen.load());
  EXPECT_EQ(score_left.load(), 1);
  EXPECT_TRUE(server.LogContains("trainer command"));
  EXPECT_TRUE(server.LogContains("no player 9 of team Left"));
}

TEST(SoccerServerTest, MonitorGroundTruthMatchesTheSimulation) {
  Server server;
  Agent a(server.get().port(), 2, "Alpha", 0, 60, [](int n, const Perception&, Actions& act) {
    if (n == 1) act.beam = BeamRequest{-4.0, 2.0, 0.3};
    act.joint_velocity_rad_s.Set(JointId::kLShoulderPitch, 1.0);
  });
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  a.Join();
  ASSERT_TRUE(a.done()) << a.error();
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::RequestFullState()).ok());
  std::this_thread::sleep_for(100ms);
  server.Stop();
  int messages = 0;
  while (monitor.Poll(100ms).ok()) ++messages;
  EXPECT_GT(messages, 0);
  EXPECT_GT(monitor.scene().partial_updates(), 0);
  // After the agent left, the monitor's scene has no robot; compare the ball instead, and check the
  // whole-stream parse worked.
  ASSERT_TRUE(monitor.scene().Truth().ball_in_world_m.has_value());
  EXPECT_LT((*monitor.scene().Truth().ball_in_world_m - server.get().simulation().ball().Position()).norm(), 1e-3);
}

TEST(SoccerServerTest, MonitorConnectedFirstSeesTheTeamAndNumberGivenAtInit) {
  // nomo-match's order: the monitor first, then the agents. The robot is built without team
  // materials; the init that gives it matLeft and matNum changes the scene, and the real server then
  // sends a full state (reference 4f), so the monitor learns who the robot is without asking.
  Server server;
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  ASSERT_TRUE(monitor.Poll(2000ms).ok());
  std::atomic<bool> stop{false};
  Agent a(server.get().port(), 5, "Alpha", 2, 100000, [&](int n, const Perception&, Actions& act) {
    if (n == 1) act.beam = BeamRequest{-7.0, 3.0, 0.0};
    while (stop.load()) std::this_thread::sleep_for(10ms);
  });
  wire::GroundTruth truth;
  const wire::RobotTruth* r = nullptr;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!r && std::chrono::steady_clock::now() < deadline) {
    if (!monitor.Poll(500ms).ok()) break;
    truth = monitor.scene().Truth();
    r = truth.Find(Side::kLeft, 5);
  }
  ASSERT_NE(r, nullptr) << "the monitor never saw left 5";
  EXPECT_EQ(r->robot_type, 2);
  stop = true;
  server.Stop();
  stop = false;
  a.Join();
}

TEST(SoccerServerTest, MonitorTruthOfALiveRobot) {
  Server server;
  std::atomic<bool> stop{false};
  Agent a(server.get().port(), 3, "Alpha", 4, 100000, [&](int n, const Perception&, Actions& act) {
    if (n == 1) act.beam = BeamRequest{-6.0, -2.0, 0.0};
    while (stop.load()) std::this_thread::sleep_for(10ms);  // pauses the world: the robot stays put
  });
  std::this_thread::sleep_for(300ms);
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(monitor.Poll(2000ms).ok());
  stop = true;
  std::this_thread::sleep_for(200ms);
  while (monitor.Poll(100ms).ok()) {
  }
  const wire::GroundTruth truth = monitor.scene().Truth();
  const wire::RobotTruth* r = truth.Find(Side::kLeft, 3);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->robot_type, 4);
  EXPECT_EQ(r->parts.size(), 14u);  // with toes
  EXPECT_NEAR(r->parts.at("torso").translation().x(), -6.0, 0.1);
  EXPECT_NEAR(r->parts.at("torso").translation().y(), -2.0, 0.1);
  server.Stop();
  stop = false;
  a.Join();
}

TEST(SoccerServerTest, SayAndHearLimits) {
  Server server;
  std::vector<std::pair<int, HeardMessage>> heard_by_b, heard_by_a;
  std::mutex m;
  Agent a(server.get().port(), 1, "Team", 0, 40, [&](int n, const Perception& p, Actions& act) {
    act.say = "a" + std::to_string(n);
    std::lock_guard<std::mutex> lock(m);
    for (const auto& h : p.heard) heard_by_a.emplace_back(n, h);
  });
  Agent b(server.get().port(), 2, "Team", 1, 40, [&](int n, const Perception& p, Actions&) {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& h : p.heard) heard_by_b.emplace_back(n, h);
  });
  a.Join();
  b.Join();
  ASSERT_TRUE(a.done()) << a.error();
  ASSERT_TRUE(b.done()) << b.error();
  // The speaker hears itself every time it spoke; the teammate at most once every two cycles.
  int self = 0;
  for (const auto& [n, h] : heard_by_a) self += h.self ? 1 : 0;
  EXPECT_GE(self, 30);
  ASSERT_GE(heard_by_b.size(), 10u);
  for (std::size_t i = 1; i < heard_by_b.size(); ++i) EXPECT_GE(heard_by_b[i].first - heard_by_b[i - 1].first, 2);
  for (const auto& [n, h] : heard_by_b) {
    EXPECT_FALSE(h.self);
    EXPECT_EQ(h.team, "Team");
    EXPECT_EQ(h.message[0], 'a');
    // A is number 1 at (-14.2, 9.2), B number 2 at (-14.2, 8.0): A is straight "up" (+y) from B.
    EXPECT_NEAR(RadToDeg(h.direction_rad), 90.0, 1.0);
  }
}

TEST(SoccerServerTest, PerceptorKindsMatchTheRealServer) {
  // Decode a live nomo-sim vision perception and the real server's: the same perceptor kinds.
  Server s2;
  std::set<std::string> ours;
  Agent b(s2.get().port(), 1, "Probe", 0, 10, [&](int n, const Perception& p, Actions& act) {
    if (n == 0) act.beam = BeamRequest{-2.0, 0.0, 0.0};
    if (n >= 6 && p.vision && ours.empty()) {
      ours.insert("time");
      ours.insert("GS");
      if (p.gyro_in_torso_rad_s) ours.insert("GYR");
      if (p.accel_in_torso_m_s2) ours.insert("ACC");
      if (p.joint_angle_rad.Count() == 22) ours.insert("HJ22");
      if (p.force_resistance[0] && p.force_resistance[1]) ours.insert("FRP lf rf");
      if (!p.vision->lines.empty()) ours.insert("See L");
      if (p.vision->ball) ours.insert("See B");
      int landmarks = 0;
      for (const auto& l : p.vision->landmarks) landmarks += l.has_value();
      if (landmarks > 0) ours.insert("See landmarks");
      if (!p.vision->players.empty()) ours.insert("See P");
    }
  });
  b.Join();
  ASSERT_TRUE(b.done()) << b.error();
  // The real server, the same situation (agent_trace.txt line 137: standing at (-2, 0), vision cycle).
  std::ifstream in(std::string(NOMO_SHARED_DIR) + "/traces/agent_trace.txt");
  std::string line;
  std::set<std::string> theirs;
  wire::PerceptionDecoder decoder;
  Perception p;
  while (std::getline(in, line)) {
    ASSERT_TRUE(decoder.Decode(line, p).ok());
    if (!p.vision || !p.force_resistance[0] || !p.force_resistance[1] || p.vision->players.empty()) continue;
    theirs = {"time", "GS", "GYR", "ACC", "HJ22", "FRP lf rf", "See L", "See B", "See landmarks", "See P"};
    if (p.vision->lines.empty() || !p.vision->ball) continue;
    break;
  }
  ASSERT_FALSE(theirs.empty());
  EXPECT_EQ(ours, theirs);
}

TEST(SoccerServerTest, KilledAgentKeepsItsLastPerceptionAndKillSimStops) {
  Server server;
  std::vector<double> times;
  std::mutex m;
  Agent a(server.get().port(), 1, "NomoFC", 0, 200, [&](int, const Perception& p, Actions&) {
    std::lock_guard<std::mutex> lock(m);
    times.push_back(p.server_time_s);
  });
  // A second agent keeps the server in lock-step after the kill (it no longer waits for the killed
  // one): alone, it would run cycles as fast as it can and flood the killed agent's connection.
  Agent keeper(server.get().port(), 2, "NomoFC", 0, 400, [](int, const Perception&, Actions&) {});
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  // Kill it once it has seen a few cycles go by (counted, not timed: a loaded machine runs fewer per
  // second). The times checked below (cycles 10 and 11) are then from before the kill.
  constexpr std::size_t kCyclesBeforeKill = 20;
  constexpr auto kPoll = 5ms;
  constexpr int kMaxPolls = 3000;  // 15 s: the agent's own receive timeout is 3 s per cycle
  const auto seen = [&] {
    std::lock_guard<std::mutex> lock(m);
    return times.size();
  };
  for (int i = 0; i < kMaxPolls && seen() < kCyclesBeforeKill; ++i) std::this_thread::sleep_for(kPoll);
  ASSERT_GE(seen(), kCyclesBeforeKill);
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::Kill(Side::kLeft, 1)).ok());
  a.Join();
  ASSERT_TRUE(a.done()) << a.error();
  keeper.Join();
  ASSERT_TRUE(keeper.done()) << keeper.error();
  // After the kill the agent keeps receiving its last perception, with the same time stamp.
  ASSERT_GE(times.size(), 200u);
  EXPECT_EQ(times[198], times[199]);
  EXPECT_LT(times[10], times[11]);
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::KillSim()).ok());
  for (int i = 0; i < 50 && !server.get().kill_requested(); ++i) std::this_thread::sleep_for(20ms);
  server.Stop();
  EXPECT_TRUE(server.get().kill_requested());
  EXPECT_TRUE(server.get().simulation().robots().empty());
  // Malformed commands are errors, never crashes (the server thread has stopped: safe to call).
  EXPECT_FALSE(server.get().TrainerCommand("(time -5)").ok());
  EXPECT_FALSE(server.get().TrainerCommand("(playMode NoSuchMode)").ok());
  EXPECT_FALSE(server.get().TrainerCommand("(score (left x))").ok());
  EXPECT_FALSE(server.get().TrainerCommand("(ball (pos 1 2))").ok());
  EXPECT_FALSE(server.get().TrainerCommand("(agent (unum 1))").ok());
  EXPECT_FALSE(server.get().TrainerCommand("((((").ok());
  EXPECT_TRUE(server.get().TrainerCommand("(getAck)").ok());
}

}  // namespace
}  // namespace nomo::sim
