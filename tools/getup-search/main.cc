// nomo-getup-search: finds get-up motions (from the front and from the back) by CMA-ES in nomo-sim's
// physics. A motion is a fixed lie-flat frame, four symmetric keyframes (shoulder pitch and roll, elbow
// roll, hip roll, pitch and yaw-pitch, knee, ankle pitch, each within the joint's limits, plus a duration) and a
// fixed final frame (legs straight, arms down and rolled out of the thighs' way). Fitness: from several perturbed lying poses, upright and
// at the walk stance's height after the motion, the motion controller's takeover into the stance and
// 1.5 s of the walk's PD holding it, faster is better; the referee's self-collision rule applies (the
// colliding limbs freeze for 1 s), and each such foul costs score as well. Writes the best motion as
// a config/motions/*.toml file; --evaluate measures one on poses of its choosing.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include "common/parallel_map.h"
#include "getup_search/motion_encoding.h"
#include "nomo/optim/cmaes.h"
#include "nomo/core/angles.h"
#include "nomo/core/rng.h"
#include "nomo/core/sim_clock.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/keyframe_motion.h"
#include "nomo/locomotion/kinematics.h"
#include "nomo/simserver/lockstep_world.h"

namespace {

using nomo::JointId;

using namespace nomo::getup;  // the motion encoding: kFrames, kLeft, BuildGetUp, ...

constexpr double kDt = nomo::kCycleSeconds;
// Standing, as the acceptance test counts it (loco::StoodUp).
bool Standing(const nomo::Pose3& torso, double stand_z) { return nomo::loco::StoodUp(torso, stand_z); }

// One control cycle: track the targets, step the world.
void Tick(nomo::sim::LockstepWorld& world, nomo::loco::PdController& pd, const nomo::PerJoint<double>& targets, nomo::PerJoint<double>& v) {
  pd.Command(targets, world.perception().joint_angle_rad, kDt, v);
  world.Act(v);
  world.Step();
}

struct Trial {
  bool up = false;
  double up_after_s = 0.0;  // from the start of the motion until upright and high (up only)
  double score = 0.0;
  double duration_s = 0.0;
  int self_collisions = 0;  // self-collision fouls (each froze the colliding limbs for 1 s)
};

// Drops the robot onto its front (face down) or back, perturbed by trial `k` (any heading, tilt +-6 deg,
// roll +-8 deg), with the joints where a fall from the walk leaves them: the walk's stance (knees bent,
// arms down), each joint off by up to 0.12 rad from trial 1 on, and lets it settle for 0.8-1.4 s.
// `targets` ends as the settled pose's targets.
void LieDown(nomo::sim::LockstepWorld& world, nomo::loco::PdController& pd, const nomo::PerJoint<double>& fallen_pose, bool front, int k,
             nomo::PerJoint<double>& targets) {
  // Headings by the golden angle: ODE's friction (the real server's too) acts along the world axes, so a
  // motion's outcome depends on the heading modulo 90 deg, and consecutive trials should cover it.
  const double yaw = 2.399963 * k, tilt = nomo::DegToRad(front ? -90.0 : 90.0) + nomo::DegToRad(6.0 * ((k % 3) - 1));
  const double roll = nomo::DegToRad(8.0 * ((k % 2) ? 1 : -1));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitY()).toRotationMatrix();
  world.robot().Place(nomo::Pose3(R, Eigen::Vector3d(0, 0, 0.25)));
  targets = fallen_pose;
  nomo::loco::RollArmsOut(targets, nomo::loco::kLyingArmsOutRad);  // as the motion controller holds a lying robot's arms
  nomo::Rng rng(static_cast<std::uint64_t>(1000 + k));
  for (std::size_t i = 0; i < nomo::kJointCount; ++i) {
    if (targets.present[i]) targets.value[i] += rng.Uniform(-0.12, 0.12) * (k > 0 ? 1.0 : 0.0);
  }
  nomo::PerJoint<double> v;
  const int settle = 40 + 10 * (k % 4);
  for (int n = 0; n < settle; ++n) {
    Tick(world, pd, targets, v);
  }
}

// What the motion controller does after a get-up: the motion, then over takeover_s into the walk's
// stance (held 0.2 s), then the walk's PD holds the stance. The search and --evaluate do the same, and
// count standing against the stance's height.
struct Handover {
  nomo::PerJoint<double> stance;
  double stance_height_m = 0.0;
  double takeover_s = 0.0;
  nomo::loco::PdController walk_pd;
};

// --trace: the torso's axes in the world (their z components) and height after n cycles.
void Trace(int n, const nomo::Pose3& torso) {
  const Eigen::Matrix3d r = torso.RotationMatrix();
  std::printf("  %.2f s: world z of the torso's right %+.2f, forward %+.2f, up %+.2f; height %.3f m\n", n * kDt, r(2, 0), r(2, 1), r(2, 2),
              torso.translation().z());
}

// Each self-collision foul costs this much score beyond what the frozen limbs cost the motion: a
// motion that collides but happens to stand up anyway is a foul in every match and a risk elsewhere.
constexpr double kSelfCollisionCost = 2.0;

// --trace: a self-collision foul after n cycles of the motion, with the limbs it froze.
void TraceSelfCollision(int n, nomo::sim::LockstepWorld& world) {
  std::vector<nomo::sim::SimRobot::SelfContact> pairs;
  world.robot().SelfCollisionJoints(0.0, &pairs);  // every overlap, not only those past the tolerance
  std::printf("  %.2f s: self-collision foul:", n * kDt);
  for (const auto& c : pairs) std::printf(" %s-%s %.3f m", c.body_a.c_str(), c.body_b.c_str(), c.depth_m);
  std::printf("\n");
}

// Lying on the front or the back (LieDown), then the motion with the takeover, then 1.5 s of the walk's
// PD holding the stance.
Trial Run(const nomo::RobotModel& model, const nomo::PerJoint<double>& fallen_pose, const nomo::loco::KeyframeMotion& motion,
          bool front, int k, const Handover& handover, bool trace = false) {
  nomo::sim::LockstepWorld world(model, 0.0, 0.0, 0.0);
  nomo::loco::PdController pd(model, motion.p_gain, 0.0);
  nomo::PerJoint<double> targets, v;
  LieDown(world, pd, fallen_pose, front, k, targets);
  nomo::loco::MotionPlayer player;
  const nomo::loco::KeyframeMotion played = nomo::loco::WithTakeover(motion, handover.stance, handover.takeover_s);
  player.Start(played, world.perception().joint_angle_rad);
  Trial t;
  const double stance_z = handover.stance_height_m;
  double best_height = 0.0, best_pose = 0.0;
  int n = 0;
  while (player.Step(kDt, targets) && n < 400) {
    Tick(world, pd, targets, v);
    ++n;
    const nomo::Pose3 T = world.robot().TorsoPose();
    if (trace && n % 5 == 0) Trace(n, T);
    if (trace && world.self_collision_fouls() > t.self_collisions) TraceSelfCollision(n, world);
    t.self_collisions = world.self_collision_fouls();
    if (t.up_after_s == 0.0 && Standing(T, stance_z)) t.up_after_s = n * kDt;
    best_height = std::max(best_height, T.translation().z());
    // How far towards standing it got: upright and high at the same time.
    best_pose = std::max(best_pose, std::max(0.0, T.RotationMatrix()(2, 2)) * std::min(1.0, T.translation().z() / stance_z));
  }
  t.duration_s = n * kDt;
  double upright_sum = 0.0, z_sum = 0.0;
  bool up = true;
  nomo::loco::PdController walk_pd = handover.walk_pd;
  for (int m = 0; m < 75; ++m) {
    Tick(world, walk_pd, handover.stance, v);
    const nomo::Pose3 T = world.robot().TorsoPose();
    const double upright = T.RotationMatrix()(2, 2), z = T.translation().z();
    upright_sum += upright;
    z_sum += z;
    if (m >= 50 && !Standing(T, stance_z)) up = false;
    if (t.up_after_s == 0.0 && Standing(T, stance_z)) t.up_after_s = (n + m + 1) * kDt;
  }
  t.up = up;
  t.self_collisions = world.self_collision_fouls();
  t.score = (up ? 10.0 : 0.0) + 2.0 * upright_sum / 75.0 + 2.0 * (z_sum / 75.0) / stance_z + 4.0 * best_pose +
            0.5 * best_height / stance_z - 0.3 * t.duration_s - kSelfCollisionCost * t.self_collisions;
  return t;
}

// On the back (perturbed by `k`), the roll, 1 s of holding: lying on the front at the end, faster is
// better; how far the chest turned at best counts a little, so that part rolls can be told apart.
double RunRoll(const nomo::RobotModel& model, const nomo::PerJoint<double>& fallen_pose, const nomo::loco::KeyframeMotion& motion, int k,
               bool* on_front, bool trace = false) {
  nomo::sim::LockstepWorld world(model, 0.0, 0.0, 0.0);
  nomo::loco::PdController pd(model, motion.p_gain, 0.0);
  nomo::PerJoint<double> targets, v;
  LieDown(world, pd, fallen_pose, false, k, targets);
  nomo::loco::MotionPlayer player;
  player.Start(motion, world.perception().joint_angle_rad);
  int n = 0;
  double most_turned = -1.0;  // partial credit: how far the chest turned towards the ground at best
  while (player.Step(kDt, targets) && n < 300) {
    Tick(world, pd, targets, v);
    ++n;
    most_turned = std::max(most_turned, -world.robot().TorsoPose().RotationMatrix()(2, 1));
    if (trace && n % 5 == 0) Trace(n, world.robot().TorsoPose());
  }
  double facing_down = 0.0;  // -(world z of the torso's forward axis): 1 when lying on the front
  bool front = true;
  for (int m = 0; m < 50; ++m) {
    Tick(world, pd, targets, v);
    const double f = -world.robot().TorsoPose().RotationMatrix()(2, 1);
    facing_down += f / 50.0;
    if (m >= 25 && f < 0.85) front = false;
  }
  *on_front = front;
  return (front ? 10.0 : 0.0) + 5.0 * facing_down + 3.0 * most_turned - 0.3 * n * kDt;
}

// Runs score(c) for c in [0, n) on `workers` threads (each trial builds its own simulator world).
std::vector<double> Parallel(int n, int workers, const std::function<double(int)>& score) {
  return nomo::tools::ParallelMap<double>(n, workers, score);
}

void Write(const std::string& file, const nomo::loco::KeyframeMotion& m, const std::string& comment) {
  std::ofstream out(file);
  out.precision(10);
  out << "# " << comment << "\n# Found by nomo-getup-search (tools/getup-search): CMA-ES over its keyframes in nomo-sim's\n"
      << "# physics, starting from the walk's stance as a fall leaves it. Joint targets in degrees; each frame is reached over duration_s (cosine\n"
      << "# interpolation), then held for hold_s.\nname = \"" << m.name << "\"\np_gain = " << m.p_gain << "\n";
  for (const auto& f : m.frames) {
    out << "\n[[frame]]\nduration_s = " << f.duration_s << "\n";
    if (f.hold_s > 0) out << "hold_s = " << f.hold_s << "\n";
    out << "[frame.joints_deg]\n";
    for (std::size_t i = 0; i < nomo::kJointCount; ++i) {
      if (!f.target_rad.present[i]) continue;
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.4f", nomo::RadToDeg(f.target_rad.value[i]));
      out << nomo::kJointPerceptorNames[i] << " = " << buf << "\n";
    }
  }
}

// The command line.
struct Options {
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR, out, evaluate, from;
  bool back = false, roll = false, fresh = false, trace = false;
  int type = 0, generations = 200, trials = 4, lambda = 16, workers = 1, first_trial = 0;
  std::uint64_t seed = 1;
  double sigma = 0.25;

  // A get-up from lying on the front (neither --back nor --roll).
  bool front() const { return !back && !roll; }
};

// The exit code when the program ends here (--help, bad arguments), nullopt to go on.
std::optional<int> ParseOptions(int argc, char** argv, Options& o) {
  CLI::App app{"nomo-getup-search: CMA-ES for get-up motions in nomo-sim's physics"};
  app.add_flag("--back", o.back, "lying on the back (default: on the front)");
  app.add_flag("--roll", o.roll, "search a roll from the back onto the front (the back get-up = roll + front get-up)");
  app.add_option("--type", o.type, "robot type")->check(CLI::Range(0, 4));
  app.add_option("--generations", o.generations, "CMA-ES generations")->check(CLI::Range(1, 100000));
  app.add_option("--trials", o.trials, "perturbed lying poses per evaluation")->check(CLI::Range(1, 50));
  app.add_option("--lambda", o.lambda, "population")->check(CLI::Range(4, 1000));
  app.add_option("--sigma", o.sigma, "initial step size (unit box)")->check(CLI::Range(0.01, 1.0));
  app.add_option("--seed", o.seed, "seed");
  app.add_option("--workers", o.workers, "parallel evaluations (threads, one simulator world each)")->check(CLI::Range(1, 256));
  app.add_option("--config", o.config_dir, "config folder")->check(CLI::ExistingDirectory);
  auto* out_opt = app.add_option("--out", o.out, "motion file to write (toml)");
  app.add_option("--evaluate", o.evaluate, "no search: run this motion file in --trials perturbed lying poses and report each")
      ->check(CLI::ExistingFile)
      ->excludes(out_opt);
  app.add_flag("--fresh", o.fresh, "new perturbed poses every generation (robust search; without it the same --trials poses each time)");
  app.add_option("--first-trial", o.first_trial, "with --evaluate: the first perturbed pose (the search uses 0 .. trials-1)")->check(CLI::Range(0, 100000));
  app.add_flag("--trace", o.trace, "with --evaluate (and --workers 1): print the torso's orientation every 0.1 s");
  app.add_option("--from", o.from, "start from this motion file (one written by this tool, e.g. another type's)")->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
    if (o.evaluate.empty() && o.out.empty()) throw CLI::RequiredError("--out (or --evaluate)");
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

// What the search and --evaluate both need: the robot, the walk's stance as a fall leaves it, and the
// motion controller's handover into that stance.
struct Setup {
  nomo::RobotModel model;
  nomo::PerJoint<double> fallen_pose;
  Handover handover;
};

nomo::Result<Setup> LoadSetup(const Options& o) {
  auto model = nomo::LoadRobotModel(o.config_dir, o.type);
  if (!model) return model.error();
  auto params = nomo::loco::LoadWalkParameters(o.config_dir, o.type, *model);
  auto steering = nomo::loco::LoadWalkSteering(o.config_dir + "/locomotion.toml");
  if (!params || !steering) return !params ? params.error() : steering.error();
  nomo::PerJoint<double> fallen_pose;
  nomo::loco::CpgWalk(*model, *params, *steering).StandPose(fallen_pose);
  Handover handover{fallen_pose, nomo::loco::SoleDepthBelowTorsoM(*model, fallen_pose), steering->takeover_s,
                    nomo::loco::PdController::ForWalk(*model, *params)};
  return Setup{*model, fallen_pose, std::move(handover)};
}

// --evaluate: the motion in --trials perturbed lying poses from --first-trial on, each reported. Exit
// code 0 when it got up (with --roll: onto the front) in every one, 1 when not, 2 on a bad file.
int Evaluate(const Options& o, const Setup& s) {
  auto m = nomo::loco::LoadKeyframeMotion(o.evaluate, s.model);
  if (!m) {
    std::fprintf(stderr, "nomo-getup-search: %s\n", m.error().message.c_str());
    return 2;
  }
  const auto trials = static_cast<std::size_t>(o.trials);
  std::vector<Trial> results(trials);
  std::vector<int> fronts(trials, 0);
  std::vector<double> roll_scores(trials, 0.0);
  Parallel(o.trials, o.workers, [&](int k) {
    bool f = false;
    if (o.roll) {
      roll_scores[static_cast<std::size_t>(k)] = RunRoll(s.model, s.fallen_pose, *m, o.first_trial + k, &f, o.trace);
      fronts[static_cast<std::size_t>(k)] = f;
    } else {
      results[static_cast<std::size_t>(k)] =
          Run(s.model, s.fallen_pose, *m, o.front(), o.first_trial + k, s.handover, o.trace);
    }
    return 0.0;
  });
  int ok = 0;
  for (int k = 0; k < o.trials; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (o.roll) {
      ok += fronts[i];
      std::printf("trial %d: %s, score %.3f\n", o.first_trial + k, fronts[i] ? "on the front" : "not on the front",
                  roll_scores[i]);
    } else {
      ok += results[i].up;
      std::printf("trial %d: %s, %.2f s, score %.3f, %d self-collision fouls\n", o.first_trial + k,
                  results[i].up ? "up" : "down", results[i].up ? results[i].up_after_s : results[i].duration_s,
                  results[i].score, results[i].self_collisions);
    }
  }
  std::printf("%s %d of %d (motion %.2f s)\n", o.roll ? "on the front in" : "up in", ok, o.trials, m->Duration());
  return ok == o.trials ? 0 : 1;
}

// The unit-box point the search starts from: a plausible sequence (config/motions/seeds/getup_front.toml
// or getup_back.toml), or a motion of this tool's shape (--from); a roll without --from starts from the
// box's centre.
nomo::Result<Eigen::VectorXd> StartPoint(const Options& o, const Setup& s, const std::string& name) {
  if (o.roll && o.from.empty()) return Eigen::VectorXd(Eigen::VectorXd::Constant(kRollParams, 0.5));
  const std::string start_file = !o.from.empty() ? o.from : o.config_dir + "/motions/seeds/" + name + ".toml";
  auto m = nomo::loco::LoadKeyframeMotion(start_file, s.model);
  if (!m) return m.error();
  // A seed stays off the box's faces (CMA-ES moves from a face only one way); a motion given is taken as it is.
  const double lo = o.from.empty() ? 0.02 : 0.0, hi = o.from.empty() ? 0.98 : 1.0;
  auto u = o.roll ? EncodeRoll(s.model, *m, lo, hi) : EncodeGetUp(s.model, *m, lo, hi);
  if (!u) return nomo::Error{start_file + ": " + u.error().message};
  return u;
}

// The motion a unit-box point encodes: a roll, or the get-up `name`.
nomo::loco::KeyframeMotion Build(const Options& o, const Setup& s, const std::string& name,
                                 const Eigen::VectorXd& unit) {
  return o.roll ? BuildRoll(s.model, unit, s.fallen_pose) : BuildGetUp(s.model, unit, name, s.fallen_pose);
}

// Every (candidate, trial) of generation g: its score and whether it succeeded (up, or on the front),
// at index candidate * trials + trial.
struct Jobs {
  std::vector<double> scores;
  std::vector<int> successes;
};

Jobs RunJobs(const Options& o, const Setup& s, const std::vector<nomo::loco::KeyframeMotion>& motions, int g) {
  // One job per (candidate, trial); a candidate's score is the mean over its trials.
  const int jobs = static_cast<int>(motions.size()) * o.trials;
  Jobs j;
  j.successes.assign(static_cast<std::size_t>(jobs), 0);
  j.scores = Parallel(jobs, o.workers, [&](int job) {
    const auto& motion = motions[static_cast<std::size_t>(job / o.trials)];
    const int k = job % o.trials + (o.fresh ? g * o.trials : 0);
    if (o.roll) {
      bool f = false;
      const double score = RunRoll(s.model, s.fallen_pose, motion, k, &f);
      j.successes[static_cast<std::size_t>(job)] = f;
      return score;
    }
    const Trial t = Run(s.model, s.fallen_pose, motion, o.front(), k, s.handover);
    j.successes[static_cast<std::size_t>(job)] = t.up;
    return t.score;
  });
  return j;
}

// One CMA-ES generation; each candidate that beats `best` is reported and written to --out at once.
void RunGeneration(const Options& o, const Setup& s, const std::string& name, int g, nomo::tune::CmaEs& cma,
                   double& best) {
  const Eigen::MatrixXd pop = cma.Ask();
  std::vector<nomo::loco::KeyframeMotion> motions;
  for (int c = 0; c < pop.cols(); ++c) motions.push_back(Build(o, s, name, nomo::tune::CmaEs::ToUnitBox(pop.col(c))));
  const Jobs jobs = RunJobs(o, s, motions, g);
  std::vector<double> fitness;
  for (int c = 0; c < pop.cols(); ++c) {
    double score = 0.0;
    int ok = 0;
    for (int k = 0; k < o.trials; ++k) {
      score += jobs.scores[static_cast<std::size_t>(c * o.trials + k)];
      ok += jobs.successes[static_cast<std::size_t>(c * o.trials + k)];
    }
    score /= o.trials;
    fitness.push_back(-score);
    if (score > best) {
      best = score;
      const auto& motion = motions[static_cast<std::size_t>(c)];
      std::printf("gen %d: score %.3f, %s %d/%d, %.2f s\n", g, score, o.roll ? "on the front in" : "up in", ok,
                  o.trials, motion.Duration());
      std::fflush(stdout);
      Write(o.out, motion,
            o.roll ? "Roll over from the back onto the front, robot type " + std::to_string(o.type) + "."
                   : std::string("Get up from lying on the ") + (o.front() ? "front" : "back") + ", robot type " +
                         std::to_string(o.type) + ".");
    }
  }
  cma.Tell(fitness);
}

// The search: --generations of CMA-ES from the start point, the best motion written to --out.
int Search(const Options& o, const Setup& s) {
  const std::string name = o.front() ? "getup_front" : "getup_back";
  const nomo::Result<Eigen::VectorXd> start = StartPoint(o, s, name);
  if (!start) {
    std::fprintf(stderr, "nomo-getup-search: %s\n", start.error().message.c_str());
    return 2;
  }
  nomo::tune::CmaEsOptions co;
  co.lambda = o.lambda;
  co.sigma0 = o.sigma;
  co.seed = o.seed;
  nomo::tune::CmaEs cma(nomo::tune::CmaEs::FromUnitBox(*start), co);
  double best = -1e9;
  for (int g = 0; g < o.generations; ++g) RunGeneration(o, s, name, g, cma, best);
  if (o.fresh) {
    // With new poses every generation the best single score is partly luck; the distribution's mean is
    // the robust estimate. Written beside --out as <out>.mean.toml.
    const auto motion = Build(o, s, name, nomo::tune::CmaEs::ToUnitBox(cma.mean()));
    Write(o.out + ".mean.toml", motion,
          "The search distribution's mean after " + std::to_string(o.generations) + " generations, robot type " +
              std::to_string(o.type) + ".");
    std::printf("mean motion written to %s.mean.toml\n", o.out.c_str());
  }
  std::printf("best score %.3f written to %s\n", best, o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (const std::optional<int> exit_code = ParseOptions(argc, argv, options)) return *exit_code;
  const nomo::Result<Setup> setup = LoadSetup(options);
  if (!setup) {
    std::fprintf(stderr, "nomo-getup-search: %s\n", setup.error().message.c_str());
    return 2;
  }
  return !options.evaluate.empty() ? Evaluate(options, *setup) : Search(options, *setup);
}
