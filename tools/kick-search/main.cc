// nomo-kick-search: a long kick per robot type by CMA-ES in nomo-sim's physics (kick_search/ holds the
// kick's shape and one trial). Fitness: over several trials (the ball up to 2 cm off its spot, the
// stance's joints off a little), the ball's travel along the robot's facing, less half its sideways
// travel, less penalties for a fall, not standing at the end, a self-collision foul, a contact
// later than --max-contact-s after the motion starts, and one before the swing (a push). `--evaluate FILE` measures a kick on held-out
// trials, both feet, and prints (or writes with --json) its row of the kick table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/parallel_map.h"
#include "kick_search/kick_encoding.h"
#include "nomo/core/angles.h"
#include "nomo/locomotion/keyframe_motion.h"
#include "nomo/optim/cmaes.h"

namespace {

struct Options {
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR, out, evaluate, from, json;
  int type = 0, generations = 60, trials = 3, lambda = 16, workers = 2;
  std::uint64_t seed = 1;
  double sigma = 0.25, max_contact_s = 1.2, fall_cost = 10.0;
  bool fresh = false;
};

std::vector<nomo::kick::Trial> Parallel(int n, int workers, const std::function<nomo::kick::Trial(int)>& run) {
  return nomo::tools::ParallelMap<nomo::kick::Trial>(n, workers, run);
}

// A trial's score (higher is better), in metres of forward travel: the costs below are what a kick
// that goes sideways, fouls, never meets the ball, meets it late or pushes it is worth less.
constexpr double kSidewaysCost = 0.5;         // per metre of sideways travel
constexpr double kSelfCollisionCost = 2.0;    // per self-collision foul (the limbs freeze for 1 s)
constexpr double kNoContactCost = 5.0;        // the ball never moved
constexpr double kLateCostPerS = 5.0;         // per second of contact after --max-contact-s
constexpr double kPushCost = 3.0;             // the ball met before the swing began
constexpr double kPushToleranceS = 0.02;      // one cycle: a contact this close to the swing's start is the swing's
constexpr double kWorstTrialWeight = 0.5;     // how far a candidate's score leans from its mean to its worst trial

double Score(const nomo::kick::Trial& t, double max_contact_s, double fall_cost) {
  double s = t.forward_m - kSidewaysCost * std::abs(t.lateral_m);
  if (t.fell) s -= fall_cost;
  if (!t.standing) s -= fall_cost;
  s -= kSelfCollisionCost * t.self_collisions;
  if (t.contact_s < 0) s -= kNoContactCost;
  else s -= kLateCostPerS * std::max(0.0, t.contact_s - max_contact_s);
  if (t.contact_s >= 0 && t.contact_s < t.swing_start_s - kPushToleranceS) s -= kPushCost;
  return s;
}

void Write(const std::string& file, const nomo::loco::KeyframeMotion& m, const std::string& comment, double distance_m) {
  std::ofstream out(file);
  out << "# " << comment << "\n# Found by nomo-kick-search (tools/kick-search): CMA-ES over its keyframes in nomo-sim's physics.\n"
      << "# Joint targets in degrees; each frame is reached over duration_s (cosine interpolation), then held\n"
      << "# for hold_s. The left kick is this motion mirrored.\nname = \"" << m.name << "\"\n";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", m.p_gain);
  out << "p_gain = " << buf << "\n\n[ball]\n";
  std::snprintf(buf, sizeof buf, "%.4f", m.ball_in_foot_m->x());
  out << "forward_m = " << buf << "\n";
  std::snprintf(buf, sizeof buf, "%.4f", m.ball_in_foot_m->y());
  out << "left_m = " << buf << "\n";
  std::snprintf(buf, sizeof buf, "%.2f", distance_m);
  out << "kick_distance_m = " << buf << "\n";
  if (m.balance) {
    out << "\n[balance]  # the support ankle holds the torso's attitude at the kick's start\n";
    for (const auto& [key, v] : {std::pair<const char*, double>{"pitch_gain", m.balance->pitch_gain}, {"pitch_rate_gain", m.balance->pitch_rate_gain},
                                 {"roll_gain", m.balance->roll_gain}, {"roll_rate_gain", m.balance->roll_rate_gain}}) {
      std::snprintf(buf, sizeof buf, "%.4f", v);
      out << key << " = " << buf << "\n";
    }
    out << "support = \"" << (m.balance->support_left ? "left" : "right") << "\"\n";
  }
  for (const auto& f : m.frames) {
    std::snprintf(buf, sizeof buf, "%.4f", f.duration_s);
    out << "\n[[frame]]\nduration_s = " << buf << "\n";
    if (f.hold_s > 0) {
      std::snprintf(buf, sizeof buf, "%.4f", f.hold_s);
      out << "hold_s = " << buf << "\n";
    }
    out << "[frame.joints_deg]\n";
    for (std::size_t i = 0; i < nomo::kJointCount; ++i) {
      if (!f.target_rad.present[i]) continue;
      std::snprintf(buf, sizeof buf, "%.4f", nomo::RadToDeg(f.target_rad.value[i]));
      out << nomo::kJointPerceptorNames[i] << " = " << buf << "\n";
    }
  }
}

struct Summary {
  int trials = 0, falls = 0, not_standing = 0, self_collisions = 0, no_contact = 0;
  double forward_mean = 0, forward_sd = 0, forward_min = 1e9, lateral_abs_mean = 0, direction_sd_deg = 0, direction_mean_deg = 0;
  double contact_mean_s = 0, contact_max_s = 0;
};

Summary Summarise(const std::vector<nomo::kick::Trial>& ts) {
  Summary s;
  s.trials = static_cast<int>(ts.size());
  std::vector<double> f, dir;
  for (const auto& t : ts) {
    f.push_back(t.forward_m);
    dir.push_back(nomo::RadToDeg(t.DirectionRad()));
    s.falls += t.fell;
    s.not_standing += !t.standing;
    s.self_collisions += t.self_collisions;
    if (t.contact_s < 0) ++s.no_contact;
    else {
      s.contact_mean_s += t.contact_s;
      s.contact_max_s = std::max(s.contact_max_s, t.contact_s);
    }
    s.lateral_abs_mean += std::abs(t.lateral_m);
    s.forward_min = std::min(s.forward_min, t.forward_m);
  }
  const double n = std::max(1, s.trials);
  const auto mean = [&](const std::vector<double>& v) { double a = 0; for (double x : v) a += x; return a / n; };
  const auto sd = [&](const std::vector<double>& v, double m) { double a = 0; for (double x : v) a += (x - m) * (x - m); return std::sqrt(a / std::max(1.0, n - 1)); };
  s.forward_mean = mean(f);
  s.forward_sd = sd(f, s.forward_mean);
  s.direction_mean_deg = mean(dir);
  s.direction_sd_deg = sd(dir, s.direction_mean_deg);
  s.lateral_abs_mean /= n;
  if (s.trials > s.no_contact) s.contact_mean_s /= (s.trials - s.no_contact);
  return s;
}

int Evaluate(const Options& o, const nomo::RobotModel& model) {
  auto m = nomo::loco::LoadKeyframeMotion(o.evaluate, model);
  if (!m) {
    std::fprintf(stderr, "nomo-kick-search: %s\n", m.error().message.c_str());
    return 2;
  }
  if (!m->ball_in_foot_m) {
    std::fprintf(stderr, "nomo-kick-search: %s: no [ball] spot, not a kick\n", o.evaluate.c_str());
    return 2;
  }
  // Held-out trials: seeds the search never used (it uses --seed; these 1000 + --seed), both feet.
  const std::vector<nomo::kick::Trial> ts = Parallel(2 * o.trials, o.workers, [&](int j) {
    return nomo::kick::RunTrial(model, *m, j % 2 == 1, 1 + j / 2, 1000 + o.seed);
  });
  const Summary s = Summarise(ts);
  std::printf("%s, type %d, %d trials (both feet): forward %.2f m mean (sd %.2f, min %.2f), |sideways| %.2f m, direction %.1f deg (sd %.1f),"
              " contact %.2f s mean (max %.2f, none %d), falls %d, not standing %d, self-collisions %d\n",
              o.evaluate.c_str(), o.type, s.trials, s.forward_mean, s.forward_sd, s.forward_min, s.lateral_abs_mean, s.direction_mean_deg,
              s.direction_sd_deg, s.contact_mean_s, s.contact_max_s, s.no_contact, s.falls, s.not_standing, s.self_collisions);
  if (!o.json.empty()) {
    nlohmann::json j = {{"motion", o.evaluate}, {"type", o.type}, {"trials", s.trials}, {"forward_mean_m", s.forward_mean},
                        {"forward_sd_m", s.forward_sd}, {"forward_min_m", s.forward_min}, {"sideways_abs_mean_m", s.lateral_abs_mean},
                        {"direction_mean_deg", s.direction_mean_deg}, {"direction_sd_deg", s.direction_sd_deg},
                        {"contact_mean_s", s.contact_mean_s}, {"contact_max_s", s.contact_max_s}, {"no_contact", s.no_contact},
                        {"falls", s.falls}, {"not_standing", s.not_standing}, {"self_collisions", s.self_collisions}};
    std::ofstream(o.json) << j.dump(2) << "\n";
  }
  return 0;
}

int Search(const Options& o, const nomo::RobotModel& model) {
  Eigen::VectorXd start = nomo::kick::StartPoint();
  if (!o.from.empty()) {
    auto m = nomo::loco::LoadKeyframeMotion(o.from, model);
    if (!m) {
      std::fprintf(stderr, "nomo-kick-search: %s\n", m.error().message.c_str());
      return 2;
    }
    auto u = nomo::kick::EncodeKick(*m);
    if (!u) {
      std::fprintf(stderr, "nomo-kick-search: %s: %s\n", o.from.c_str(), u.error().message.c_str());
      return 2;
    }
    start = *u;
  }
  nomo::tune::CmaEsOptions co;
  co.lambda = o.lambda;
  co.sigma0 = o.sigma;
  co.seed = o.seed;
  nomo::tune::CmaEs cma(nomo::tune::CmaEs::FromUnitBox(start), co);
  double best = -1e9;
  const std::string name = "kick_long_type" + std::to_string(o.type);
  for (int g = 0; g < o.generations; ++g) {
    const Eigen::MatrixXd pop = cma.Ask();
    std::vector<nomo::loco::KeyframeMotion> motions;
    for (int c = 0; c < pop.cols(); ++c) motions.push_back(nomo::kick::BuildKick(model, nomo::tune::CmaEs::ToUnitBox(pop.col(c)), name));
    const std::vector<nomo::kick::Trial> ts = Parallel(static_cast<int>(motions.size()) * o.trials, o.workers, [&](int j) {
      // --fresh: new perturbations every generation (trial 0, the exact spot, stays), so that the search
      // cannot fit a handful of fixed trials.
      return nomo::kick::RunTrial(model, motions[static_cast<std::size_t>(j / o.trials)], false, j % o.trials,
                                  o.fresh ? o.seed + 7 * static_cast<std::uint64_t>(g + 1) : o.seed);
    });
    std::vector<double> fitness;
    for (int c = 0; c < pop.cols(); ++c) {
      double sum = 0, lo = 1e9;
      std::vector<nomo::kick::Trial> mine(ts.begin() + c * o.trials, ts.begin() + (c + 1) * o.trials);
      for (const auto& t : mine) {
        const double sc = Score(t, o.max_contact_s, o.fall_cost);
        sum += sc;
        lo = std::min(lo, sc);
      }
      const double mean = sum / o.trials;
      const double score = mean - kWorstTrialWeight * (mean - lo);  // a kick must be reliable
      fitness.push_back(-score);
      if (score > best) {
        best = score;
        const Summary s = Summarise(mine);
        std::printf("gen %d: score %.3f, forward %.2f m (min %.2f), contact %.2f s, falls %d, not standing %d\n", g, score, s.forward_mean,
                    s.forward_min, s.contact_max_s, s.falls, s.not_standing);
        std::fflush(stdout);
        if (!o.out.empty()) {
          Write(o.out, motions[static_cast<std::size_t>(c)], "A long kick with the right foot, robot type " + std::to_string(o.type) + ".",
                s.forward_mean);
        }
      }
    }
    cma.Tell(fitness);
  }
  std::printf("best score %.3f%s%s\n", best, o.out.empty() ? "" : " written to ", o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"nomo-kick-search: a long kick per robot type by CMA-ES in nomo-sim's physics; --evaluate measures one"};
  app.add_option("--type", o.type, "robot type 0-4")->check(CLI::Range(0, 4));
  app.add_option("--config", o.config_dir, "config folder (robots/)")->check(CLI::ExistingDirectory);
  app.add_option("--out", o.out, "the kick to write (toml), rewritten at every better candidate");
  app.add_option("--from", o.from, "start from this kick (a file this tool wrote) instead of the configured kick's shape")->check(CLI::ExistingFile);
  app.add_option("--evaluate", o.evaluate, "measure this kick on held-out trials, both feet, instead of searching")->check(CLI::ExistingFile);
  app.add_option("--json", o.json, "with --evaluate: also write its row of the kick table here");
  app.add_option("--generations", o.generations, "CMA-ES generations")->check(CLI::Range(1, 100000));
  app.add_option("--lambda", o.lambda, "candidates per generation")->check(CLI::Range(4, 1000));
  app.add_option("--trials", o.trials, "trials per candidate (search) or per foot (evaluate)")->check(CLI::Range(1, 1000));
  app.add_option("--workers", o.workers, "threads")->check(CLI::Range(1, 64));
  app.add_option("--seed", o.seed, "seed of the search and its trials");
  app.add_option("--sigma", o.sigma, "initial step size (unit box)")->check(CLI::Range(0.001, 1.0));
  app.add_flag("--fresh", o.fresh, "new trial perturbations every generation");
  app.add_option("--fall-cost", o.fall_cost, "score lost by a trial that falls, and again by one not standing at the end (default 10; lower lets a first search through far kicks that fall)")->check(CLI::Range(0.0, 1000.0));
  app.add_option("--max-contact-s", o.max_contact_s, "a contact later than this after the motion starts costs score")->check(CLI::Range(0.1, 5.0));
  CLI11_PARSE(app, argc, argv);
  auto model = nomo::LoadRobotModel(o.config_dir, o.type);
  if (!model) {
    std::fprintf(stderr, "nomo-kick-search: %s\n", model.error().message.c_str());
    return 2;
  }
  if (o.evaluate.empty() && o.out.empty()) {
    std::fprintf(stderr, "nomo-kick-search: --out FILE (search) or --evaluate FILE\n");
    return 2;
  }
  return o.evaluate.empty() ? Search(o, *model) : Evaluate(o, *model);
}
