// A scenario in field2d: the tactics lab's players (the agents' strategy on their own noisy views,
// the 2D skill layer) from the scenario's set-up, judged by the same predicates. What 2D cannot show
// is not judged (fouls other than touching and illegal defence); what it cannot play is not run
// (Why2dCannot).
#include <chrono>
#include <filesystem>

#include "lab/game2d.h"
#include "lab/team_spec.h"
#include "nomo/field2d/model.h"
#include "scenario/frames.h"
#include "scenario/run.h"

namespace nomo::scenario {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

std::string Why2dCannot(const Scenario& sc) {
  if (sc.needs_processes()) return "it kills processes or asks for the run's exit record: the 2d engine runs no processes";
  for (const PlayerSetup& p : sc.players) {
    const std::size_t s = p.side == Side::kLeft ? 0 : 1;
    const std::string who = SideWord(p.side) + " " + std::to_string(p.unum);
    if (p.behavior != "play" && p.behavior != "stand") return "the 2d engine plays the behaviours play and stand only (" + who + ": " + p.behavior + ")";
    if (!p.strategy.empty() && p.strategy != sc.team_strategy[s]) {
      return "the 2d engine plays one strategy per team (" + who + ": " + p.strategy + ", its team: " + sc.team_strategy[s] + ")";
    }
  }
  return "";
}

RunResult Run2d(const Scenario& sc, const RunOptions& o, const match::RecorderSettings& recorder) {
  const auto wall0 = Clock::now();
  RunResult out;
  out.scenario = sc.name;
  out.seed = o.seed;
  out.out_dir = o.out_dir;
  std::filesystem::create_directories(o.out_dir);
  const auto fail = [&](std::string why) {
    out.error = std::move(why);
    out.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
    WriteResult(out);
    return out;
  };
  auto world = tactics::LoadLabWorld(o.config_dir);
  if (!world) return fail(world.error().message);
  if (const std::string why = Why2dCannot(sc); !why.empty()) return fail(why);
  const std::array<std::string, 2>& strategy = sc.team_strategy;
  std::array<tactics::TeamSpec, 2> teams;
  for (std::size_t s = 0; s < 2; ++s) {
    auto t = tactics::LoadTeam(strategy[s] == "play" ? "nomo" : strategy[s], o.config_dir, world->field);
    if (!t) return fail(t.error().message);
    teams[s] = std::move(t).value();
  }
  field2d::State2d start;
  start.ball.position_m = sc.ball_m.head<2>();
  start.ball.velocity_m_s = sc.ball_vel_m_s.head<2>();
  for (const PlayerSetup& p : sc.players) {
    const std::size_t s = p.side == Side::kLeft ? 0 : 1;
    field2d::Robot2d r;
    r.side = p.side;
    r.unum = p.unum;
    r.type = p.robot_type.value_or(teams[s].team.players[static_cast<std::size_t>(p.unum)].robot_type);
    r.pose = Pose2(p.pose.x(), p.pose.y(), p.pose.z());
    if (p.lying) r.fallen_s = field2d::TypeOf(world->model, r.type).getup_s;
    start.robots.push_back(r);
  }
  EngineAbilities abilities;
  for (bool& k : abilities.foul_kinds) k = false;
  abilities.foul_kinds[1] = abilities.foul_kinds[2] = true;  // touching, illegal defence
  abilities.processes = false;
  Judge judge(sc, abilities, recorder.contact_distance_m);
  FrameBuilder frames(recorder.fallen_torso_m);
  std::unique_ptr<tactics::GameLog> log;
  if (auto l = tactics::GameLog::Open(o.out_dir + "/game2d.jsonl")) log = std::move(l).value();
  tactics::LabOptions lab;
  for (const PlayerSetup& p : sc.players) {
    if (p.behavior == "stand") lab.standing[p.side == Side::kLeft ? 0 : 1].push_back(p.unum);
  }
  double t = 0.0;
  Frame last;
  const auto step = [&](const field2d::Match2d& m) {
    t = m.game().game_time_s;  // the match starts at the set-up
    last = frames.From2d(m, t);
    judge.Observe(last);
    return !(judge.AllDecided() || t >= sc.duration_s || (o.interrupted && o.interrupted->load()));
  };
  if (auto st = tactics::PlayFrom(*world, teams[0], teams[1], start, sc.play_mode, o.seed, lab, step, log.get()); !st) return fail(st.error().message);
  if (log) (void)log->Close();
  judge.Finish(t, {});
  out.results = judge.results();
  out.lines = judge.Lines();
  out.passed = judge.Passed();
  out.scenario_s = t;
  out.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  out.record = nlohmann::json{{"engine", "2d"}, {"log", o.out_dir + "/game2d.jsonl"}, {"end", FrameJson(last)}};
  WriteResult(out);
  return out;
}

}  // namespace nomo::scenario
