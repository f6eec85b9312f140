// Walking round robots in the embedded simulator's physics: the kick challenge's player 6 m from the
// ball with three opponents standing in a line across the way, from ten start poses (each with its own
// vision noise). With path planning it reaches the kick behind the ball without touching any of them
// in 9 of the 10 within 55 s (measured: 10 of 10, 26-50 s); walking straight, for comparison, runs into
// them (measured: all 10, and 6 of them never kick). The figures print for docs/results/path_planning.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "nomo/agent/agent.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo::agent {
namespace {

constexpr double kContactM = 0.35;  // torso centres this close: a contact (two robots' bodies touch)
constexpr int kCycles = 3000;       // 60 s
constexpr double kWithinS = 55.0;   // the goal: a kick without a contact within this

// A copy of the shipped config with [path] enabled = false.
std::string ConfigWithoutPaths() {
  const std::string dir = ::testing::TempDir() + "/config_no_paths";
  std::filesystem::remove_all(dir);
  std::filesystem::copy(NOMO_CONFIG_DIR, dir, std::filesystem::copy_options::recursive);
  std::ifstream in(dir + "/skills.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string on = "[path]                     # walking round robots (strategy/path_planner.h): go-tos and the walk to the ball\nenabled = true";
  const auto at = s.find(on);
  EXPECT_NE(at, std::string::npos) << "skills.toml's [path] table has changed";
  if (at != std::string::npos) s.replace(at, on.size(), "[path]\nenabled = false");
  std::ofstream(dir + "/skills.toml") << s;
  return dir;
}

struct Trial {
  bool kicked = false;
  double kick_s = 0.0;
  bool contact = false;
};

Trial RunTrial(const std::string& config_dir, int k) {
  AgentOptions o;
  o.config_dir = config_dir;
  o.unum = 10;
  o.behavior = Behavior::kKick;
  auto agent = std::move(Agent::Create(o)).value();
  const FieldGeometry field = *LoadFieldGeometry(config_dir + "/field.toml");
  // 6 m behind the ball, a little to either side and turned a little.
  sim::LockstepWorld world(agent->model(), -6.0, 0.25 * ((k % 5) - 2), 0.15 * ((k % 3) - 1), &field);
  world.EnableVision(field, 40 + static_cast<std::uint64_t>(k));
  world.simulation().ball().SetPosition(Eigen::Vector3d(0.0, 0.0, 0.042));
  const auto opp = LoadRobotModel(config_dir, 0);
  for (int i = 0; i < 3; ++i) world.AddStandingRobot(*opp, -3.0, 0.55 * (i - 1), kPi, "Opp", i + 2);
  Trial t;
  for (int n = 0; n < kCycles && agent->motion().kicks_started() == 0; ++n) {
    const Actions& a = agent->Step(world.perception());
    world.Act(a.joint_velocity_rad_s);
    world.Step();
    const Eigen::Vector2d me = world.robot().TorsoPose().translation().head<2>();
    for (const auto& s : world.standing()) t.contact |= (s.robot->TorsoPose().translation().head<2>() - me).norm() < kContactM;
  }
  t.kicked = agent->motion().kicks_started() > 0;
  t.kick_s = world.time_s();
  return t;
}

TEST(PathScenario, ThreeOpponentsInTheWayAreWalkedRound) {
  const std::string no_paths = ConfigWithoutPaths();
  int ok_planned = 0, contacts_planned = 0, contacts_straight = 0;
  double worst_s = 0.0;
  for (int k = 0; k < 10; ++k) {
    const Trial p = RunTrial(NOMO_CONFIG_DIR, k);
    const Trial s = RunTrial(no_paths, k);
    std::printf("start %d: planned %s at %.1f s%s; straight %s at %.1f s%s\n", k, p.kicked ? "kicked" : "no kick", p.kick_s,
                p.contact ? ", touched an opponent" : "", s.kicked ? "kicked" : "no kick", s.kick_s, s.contact ? ", touched an opponent" : "");
    if (p.kicked && !p.contact && p.kick_s <= kWithinS) {
      ++ok_planned;
      worst_s = std::max(worst_s, p.kick_s);
    }
    contacts_planned += p.contact;
    contacts_straight += s.contact;
  }
  std::printf("planned: %d of 10 kicked without a contact (the slowest at %.1f s), %d touched; straight: %d of 10 touched\n", ok_planned,
              worst_s, contacts_planned, contacts_straight);
  EXPECT_GE(ok_planned, 9);
  EXPECT_GE(contacts_straight, 6);
}

}  // namespace
}  // namespace nomo::agent
