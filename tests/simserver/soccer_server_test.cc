// The soccer game end to end over TCP: agents on the agent port, a trainer/monitor on the monitor port.
// Cycle-driven (cycle_server.h): the server runs in the test's thread, one RunCycle at a time.

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "cycle_server.h"
#include "nomo/core/angles.h"
#include "nomo/simserver/agent_server.h"
#include "nomo/simserver/referee.h"
#include "nomo/simserver_client/agent_link.h"
#include "nomo/simserver_client/monitor_client.h"
#include "nomo/simserver_client/perception_codec.h"
#include "nomo/simserver_client/tcp_connection.h"
#include "nomo/simserver_client/trainer_command.h"

namespace nomo::sim {
namespace {

using testing::Connect;
using testing::CycleServer;
using testing::DrainMonitor;
using testing::JoinAll;
using testing::RunCycles;
using testing::SteppedAgent;

using Step = std::function<void(std::size_t, int, const Perception&, Actions&)>;
const Step kIdle = [](std::size_t, int, const Perception&, Actions&) {};

TEST(SoccerServerTest, TrainerCommandsOverTheMonitorPort) {
  CycleServer server;
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  SteppedAgent agent(server, 1, "NomoFC", 0);
  ASSERT_TRUE(agent.Join());
  int cycle = 0, goal_seen = -1, play_on_seen = -1;
  double score_left = 0;
  const Step watch = [&](std::size_t, int, const Perception& p, Actions&) {
    if (p.game.play_mode == PlayMode::kPlayOn && play_on_seen < 0) play_on_seen = cycle;
    if (p.game.play_mode == PlayMode::kGoalLeft && goal_seen < 0) goal_seen = cycle;
    score_left = p.game.score_left;
    ++cycle;
  };
  ASSERT_TRUE(RunCycles(server, {&agent}, 10, watch));
  DrainMonitor(monitor);
  EXPECT_GE(monitor.scene().full_states(), 1);
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::SetPlayMode(PlayMode::kPlayOn)).ok());
  ASSERT_TRUE(monitor.SendTrainerCommand("(agent (unum 1) (team Left) (pos -3 0 0.4))").ok());
  ASSERT_TRUE(monitor.SendTrainerCommand("(bogus command (((").ok());  // malformed: a log line, no crash
  ASSERT_TRUE(monitor.SendTrainerCommand("(agent (unum 9) (team Left) (pos 0 0 1))").ok());  // no such player
  ASSERT_TRUE(RunCycles(server, {&agent}, 10, watch));
  // In PlayOn a beam is refused: the robot stays where the trainer put it.
  ASSERT_TRUE(RunCycles(server, {&agent}, 1, [&](std::size_t i, int n, const Perception& p, Actions& a) {
    watch(i, n, p, a);
    a.beam = BeamRequest{-7.0, 3.0, 0.0};
  }));
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::BallPosVel({14.7, 0, 0.1}, {3, 0, 0})).ok());
  ASSERT_TRUE(RunCycles(server, {&agent}, 40, watch));
  // While the agent plays on, the monitor follows: score, team and where the robot is.
  EXPECT_GT(DrainMonitor(monitor), 0);
  EXPECT_EQ(monitor.scene().header().score_left, 1);
  EXPECT_EQ(monitor.scene().header().team_left, "NomoFC");
  const wire::GroundTruth truth = monitor.scene().Truth();
  const wire::RobotTruth* robot = truth.Find(Side::kLeft, 1);
  ASSERT_NE(robot, nullptr);
  EXPECT_NEAR(robot->parts.at("torso").translation().x(), -3.0, 0.2);
  EXPECT_NEAR(robot->parts.at("torso").translation().y(), 0.0, 0.2);
  EXPECT_GE(play_on_seen, 10);  // the command took effect in the cycle it was read
  EXPECT_LE(play_on_seen, 12);
  EXPECT_GT(goal_seen, play_on_seen);
  EXPECT_EQ(score_left, 1);
  EXPECT_TRUE(server.LogContains("trainer command"));
  EXPECT_TRUE(server.LogContains("no player 9 of team Left"));
}

TEST(SoccerServerTest, MonitorGroundTruthMatchesTheSimulation) {
  CycleServer server;
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  {
    SteppedAgent a(server, 2, "Alpha", 0);
    ASSERT_TRUE(a.Join());
    ASSERT_TRUE(RunCycles(server, {&a}, 60, [](std::size_t, int n, const Perception&, Actions& act) {
      if (n == 1) act.beam = BeamRequest{-4.0, 2.0, 0.3};
      act.joint_velocity_rad_s.Set(JointId::kLShoulderPitch, 1.0);
    }));
  }
  server.Cycle();  // the agent's EOF: its robot goes
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::RequestFullState()).ok());
  server.Cycle();
  EXPECT_GT(DrainMonitor(monitor), 0);
  EXPECT_GT(monitor.scene().partial_updates(), 0);
  // After the agent left, the monitor's scene has no robot; compare the ball instead, and check the
  // whole-stream parse worked.
  EXPECT_EQ(monitor.scene().Truth().Find(Side::kLeft, 2), nullptr);
  ASSERT_TRUE(monitor.scene().Truth().ball_in_world_m.has_value());
  EXPECT_LT((*monitor.scene().Truth().ball_in_world_m - server.get().simulation().ball().Position()).norm(), 1e-3);
}

TEST(SoccerServerTest, MonitorConnectedFirstSeesTheTeamAndNumberGivenAtInit) {
  // nomo-match's order: the monitor first, then the agents. The robot is built without team
  // materials; the init that gives it matLeft and matNum changes the scene, and the real server then
  // sends a full state (reference 4f), so the monitor learns who the robot is without asking.
  CycleServer server;
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  server.Cycle();
  SteppedAgent a(server, 5, "Alpha", 2);
  ASSERT_TRUE(a.Join());
  const int full_states_before = (DrainMonitor(monitor), monitor.scene().full_states());
  const wire::RobotTruth* r = nullptr;
  wire::GroundTruth truth;
  for (int n = 0; n < 10 && !r; ++n) {
    ASSERT_TRUE(RunCycles(server, {&a}, 1, kIdle));
    DrainMonitor(monitor);
    truth = monitor.scene().Truth();
    r = truth.Find(Side::kLeft, 5);
  }
  ASSERT_NE(r, nullptr) << "the monitor never saw left 5";
  EXPECT_EQ(r->robot_type, 2);
  EXPECT_GT(monitor.scene().full_states(), full_states_before);  // sent because of the init, not asked for
}

TEST(SoccerServerTest, MonitorTruthOfALiveRobot) {
  CycleServer server;
  SteppedAgent a(server, 3, "Alpha", 4);
  ASSERT_TRUE(a.Join());
  ASSERT_TRUE(RunCycles(server, {&a}, 15, [](std::size_t, int n, const Perception&, Actions& act) {
    if (n == 1) act.beam = BeamRequest{-6.0, -2.0, 0.0};
  }));
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));  // joins a live game
  ASSERT_TRUE(RunCycles(server, {&a}, 10, kIdle));
  EXPECT_GE(DrainMonitor(monitor), 5);  // a message every second cycle
  const wire::GroundTruth truth = monitor.scene().Truth();
  const wire::RobotTruth* r = truth.Find(Side::kLeft, 3);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->robot_type, 4);
  EXPECT_EQ(r->parts.size(), 14u);  // with toes
  EXPECT_NEAR(r->parts.at("torso").translation().x(), -6.0, 0.1);
  EXPECT_NEAR(r->parts.at("torso").translation().y(), -2.0, 0.1);
}

TEST(SoccerServerTest, SayAndHearLimits) {
  CycleServer server;
  SteppedAgent a(server, 1, "Team", 0), b(server, 2, "Team", 1);
  ASSERT_TRUE(JoinAll(server, {&a, &b}));
  std::vector<std::pair<int, HeardMessage>> heard_by_b, heard_by_a;
  ASSERT_TRUE(RunCycles(server, {&a, &b}, 40, [&](std::size_t i, int n, const Perception& p, Actions& act) {
    if (i == 0) act.say = "a" + std::to_string(n);
    for (const auto& h : p.heard) (i == 0 ? heard_by_a : heard_by_b).emplace_back(n, h);
  }));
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
  CycleServer server(true);
  SteppedAgent b(server, 1, "Probe", 0);
  ASSERT_TRUE(b.Join());
  std::set<std::string> ours;
  ASSERT_TRUE(RunCycles(server, {&b}, 10, [&](std::size_t, int n, const Perception& p, Actions& act) {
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
  }));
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
  CycleServer server;
  wire::MonitorClient monitor(Connect(server.get().monitor_port()));
  // A second agent keeps the lock step after the kill (the server no longer waits for the killed one).
  SteppedAgent a(server, 1, "NomoFC", 0), keeper(server, 2, "NomoFC", 0);
  ASSERT_TRUE(JoinAll(server, {&a, &keeper}));
  std::vector<double> times;
  const Step record = [&](std::size_t i, int, const Perception& p, Actions&) {
    if (i == 0) times.push_back(p.server_time_s);
  };
  ASSERT_TRUE(RunCycles(server, {&a, &keeper}, 20, record));
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::Kill(Side::kLeft, 1)).ok());
  ASSERT_TRUE(RunCycles(server, {&a, &keeper}, 20, record));
  // Before the kill a new time each cycle; after it, the last perception again, the same time stamp.
  ASSERT_EQ(times.size(), 40u);
  EXPECT_LT(times[10], times[11]);
  EXPECT_EQ(times[38], times[39]);
  EXPECT_EQ(times[25], times[39]);
  ASSERT_TRUE(monitor.SendTrainerCommand(wire::trainer::KillSim()).ok());
  ASSERT_TRUE(RunCycles(server, {&keeper}, 1, kIdle));
  EXPECT_TRUE(server.get().kill_requested());
  EXPECT_EQ(server.get().simulation().robots().size(), 1u);  // the killed robot is gone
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
