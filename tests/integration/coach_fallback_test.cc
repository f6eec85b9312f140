// An agent on a coach's plan, then the coach gone (no more plans), then back: the agent follows a
// fresh plan, is back on its own decisions within 0.5 s of simulated time after the last one (and
// does not stand still), and follows the plan again as soon as one comes.
#include <gtest/gtest.h>

#include "nomo/agent/agent.h"
#include "nomo/core/field.h"
#include "nomo/simserver/lockstep_world.h"

namespace nomo {
namespace {

using agent::Agent;
using agent::AgentOptions;

CoachPlan PlanFor(int unum, double time_s, const Eigen::Vector2d& target) {
  CoachPlan p;
  p.time_s = time_s;
  p.situation = "defence";
  p.ball_player = 9;  // someone else
  p.role[static_cast<std::size_t>(unum)] = "spot";
  p.target_m[static_cast<std::size_t>(unum)] = target;
  return p;
}

TEST(CoachFallback, AnAgentFollowsAFreshPlanAndDecidesAloneSoonAfterTheLastOne) {
  AgentOptions o;
  o.config_dir = NOMO_CONFIG_DIR;
  o.unum = 7;
  auto created = Agent::Create(o);
  ASSERT_TRUE(created) << created.error().message;
  Agent& agent = *created.value();
  const FieldGeometry field = *LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  sim::LockstepWorld world(agent.model(), -3.0, 0.0, 0.0, &field);
  world.EnableVision(field, 7);
  world.simulation().ball().SetPosition(Eigen::Vector3d(-1.0, 0.0, 0.042));
  bool first = true;
  const auto step = [&] {
    Perception p = world.perception();
    if (first) {
      // The server names the number and the side in the first game state after the init.
      p.game.unum = 7;
      p.game.side = Side::kLeft;
      first = false;
    }
    const Actions& a = agent.Step(p);
    world.Act(a.joint_velocity_rad_s);
    world.Step();
  };
  for (int n = 0; n < 150; ++n) step();  // localised, the ball seen
  ASSERT_EQ(agent.world().unum, 7);
  ASSERT_TRUE(agent.world().ball.known);

  // On the plan: its target, not the ball (the only field player on the field would play it).
  const Eigen::Vector2d target(-6.0, 4.0);
  for (int n = 0; n < 50; ++n) {
    agent.SetCoachPlan(PlanFor(7, world.perception().server_time_s, target));
    step();
    ASSERT_TRUE(agent.follows_plan()) << "cycle " << n;
    EXPECT_EQ(agent.intent().kind, Intent::Kind::kGoTo);
    EXPECT_TRUE(agent.intent().target_in_team.translation().isApprox(target, 1e-9));
    EXPECT_FALSE(agent.intent().plays_ball);
  }
  // The coach gone: back on its own within 0.5 s, and playing the ball (nobody else is there).
  const double last_plan_s = world.perception().server_time_s - 0.02;
  double back_s = -1.0;
  for (int n = 0; n < 100 && back_s < 0.0; ++n) {
    step();
    if (!agent.follows_plan() && agent.intent().kind != Intent::Kind::kStand) back_s = world.perception().server_time_s;
  }
  ASSERT_GT(back_s, 0.0) << "still on the old plan, or standing, 2 s after it";
  EXPECT_LE(back_s - last_plan_s, 0.5);
  EXPECT_TRUE(agent.intent().plays_ball);
  // The coach back: the next plan is followed at once.
  agent.SetCoachPlan(PlanFor(7, world.perception().server_time_s, target));
  step();
  EXPECT_TRUE(agent.follows_plan());
  // A plan from the future (another game's coach) is not.
  agent.SetCoachPlan(PlanFor(7, world.perception().server_time_s + 100.0, target));
  step();
  EXPECT_FALSE(agent.follows_plan());
}

}  // namespace
}  // namespace nomo
