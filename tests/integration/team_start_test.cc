// The league's way to start a team, end to end: tools/start.sh starts eleven nomo-agent processes
// one after the other against a real-time nomo-sim. Every robot must be registered under its
// uniform number and beamed to its kick-off spot within the set-up time. An agent that sends
// (init ...) with its (scene ...) never gets a number (rcssserver3d ignores that init, and so does
// nomo-sim), so this fails for it.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "nomo/simserver/agent_server.h"
#include "nomo/simserver_client/monitor_client.h"
#include "nomo/simserver_client/tcp_connection.h"
#include "nomo/strategy/decision.h"
#include "nomo/strategy/team_config.h"

namespace nomo {
namespace {

using namespace std::chrono_literals;

TEST(TeamStartTest, StartShRegistersAndBeamsAllElevenWithinTheSetUpTime) {
  sim::AgentServerOptions o;
  o.port = 0;
  o.monitor_port = 0;
  o.config_dir = NOMO_CONFIG_DIR;
  o.real_time = true;  // as a league server runs by default
  auto server = sim::AgentServer::Create(o);
  ASSERT_TRUE(server.ok()) << server.error().message;
  std::atomic<bool> stop{false};
  std::thread loop([&] { (*server)->Run([&] { return stop.load(); }); });

  wire::ConnectOptions co;
  co.port = (*server)->monitor_port();
  auto monitor_conn = wire::TcpConnection::Connect(co);
  ASSERT_TRUE(monitor_conn.ok()) << monitor_conn.error().message;
  wire::MonitorClient monitor(std::move(monitor_conn).value());

  const std::filesystem::path run_dir = std::filesystem::temp_directory_path() /
                                        ("nomo-team-start-" + std::to_string(::getpid()));
  const double delay_s = 0.3;
  const std::string start = "NOMO_AGENT=" NOMO_AGENT_BIN " NOMO_CONFIG=" NOMO_CONFIG_DIR " NOMO_DELAY=0.3 NOMO_RUN_DIR=" +
                            run_dir.string() + " bash " NOMO_SOURCE_DIR "/tools/start.sh 127.0.0.1 " +
                            std::to_string((*server)->port()) + " StartTest > /dev/null";
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(std::system(start.c_str()), 0);

  auto team = strategy::LoadTeamConfig(std::string(NOMO_CONFIG_DIR) + "/team.toml");
  ASSERT_TRUE(team.ok()) << team.error().message;
  // The set-up time: the script's pauses, then a few seconds to connect, init and beam.
  const auto deadline = started + std::chrono::duration<double>(11 * delay_s + 6.0);
  int placed = 0;
  std::string missing;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!monitor.Poll(500ms).ok()) continue;
    const wire::GroundTruth truth = monitor.scene().Truth();
    placed = 0;
    missing.clear();
    for (int unum = 1; unum <= 11; ++unum) {
      const wire::RobotTruth* r = truth.Find(Side::kLeft, unum);
      bool ok = false;
      if (r && r->parts.count("torso")) {
        const Eigen::Vector2d at = r->parts.at("torso").translation().head<2>();
        if (unum == team->kickoff_taker) {
          ok = at.x() < 0.0 && at.x() > -1.5 && std::abs(at.y()) < 0.5;  // lined up behind the ball
        } else {
          ok = (at - strategy::KickOffPose(*team, unum).translation()).norm() < 0.35;  // 5 cm of beam noise, settling
        }
      }
      placed += ok ? 1 : 0;
      if (!ok) missing += " " + std::to_string(unum) + (r ? "" : "(not registered)");
    }
    if (placed == 11) break;
  }
  EXPECT_EQ(placed, 11) << "not on their kick-off spots:" << missing;
  EXPECT_EQ(std::system(("NOMO_RUN_DIR=" + run_dir.string() + " bash " NOMO_SOURCE_DIR "/tools/kill.sh StartTest > /dev/null").c_str()), 0);
  stop = true;
  loop.join();
  std::filesystem::remove_all(run_dir);
}

}  // namespace
}  // namespace nomo
