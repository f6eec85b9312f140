// nomo-tactics: the 2D tactics lab on field2d. Subcommands: match, tournament and tune play the real
// strategy in 2D (lab_commands.h); formation prints a formation's spots;
//   nomo-tactics calibrate [--config DIR] [--out FILE] [--matches match.json ...]
// measures the 2D field's dynamics in the embedded simulator (balls launched at 1-10 m/s; each robot
// type's walk limits and footprint; its kick skill from 1 m and its get-ups) and writes
// config/field2d.toml; with --matches, the share of robot contacts that end in a fall, from nomo-match
// records of games in nomo-sim (without, the config's is kept).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <Eigen/Dense>

#include "nomo/core/angles.h"
#include "nomo/core/field.h"
#include "nomo/core/robot_model.h"
#include "nomo/core/sim_clock.h"
#include "nomo/field2d/model.h"
#include "nomo/locomotion/cpg_walk.h"
#include "nomo/locomotion/motion_controller.h"
#include "nomo/simserver/simulation.h"
#include "nomo/strategy/formation.h"
#include "lab_commands.h"
#include "skill_trials.h"

namespace {

// A ball launched along the field from near one corner, on the ground, rolls until it rests.
double MeasureRoll(const nomo::FieldGeometry& field, double speed_m_s) {
  nomo::sim::Simulation sim;
  sim.AddFieldObjects(field);
  const double r = sim.physics().constants().ball_radius_m;
  const Eigen::Vector3d start(-field.HalfLength() + 0.5, -field.HalfWidth() + 1.0, r);
  sim.ball().SetPosition(start);
  sim.ball().SetVelocity(Eigen::Vector3d(speed_m_s, 0.0, 0.0));
  for (int n = 0; n < static_cast<int>(120.0 / nomo::kCycleSeconds); ++n) {
    sim.Step();
    if (n > 10 && sim.ball().Velocity().norm() < 1e-4) break;
  }
  return (sim.ball().Position() - start).head<2>().norm();
}

// dv/dt = -a - b v fitted to the roll distances (Gauss-Newton on a, b).
void FitRoll(nomo::field2d::BallModel& ball) {
  double a = 0.5, b = 0.5;
  for (int it = 0; it < 100; ++it) {
    Eigen::MatrixXd J(static_cast<Eigen::Index>(ball.measured_stop_m.size()), 2);
    Eigen::VectorXd res(J.rows());
    for (Eigen::Index i = 0; i < J.rows(); ++i) {
      const auto [v, d] = ball.measured_stop_m[static_cast<std::size_t>(i)];
      auto model = [&](double aa, double bb) {
        nomo::field2d::BallModel m = ball;
        m.decel_m_s2 = aa;
        m.drag_per_s = bb;
        return nomo::field2d::RollDistance(m, v);
      };
      // Relative residuals: every launch counts alike.
      res[i] = (model(a, b) - d) / d;
      const double ha = 1e-6 * std::max(1.0, a), hb = 1e-6 * std::max(1.0, b);
      J(i, 0) = (model(a + ha, b) - model(a - ha, b)) / (2 * ha) / d;
      J(i, 1) = (model(a, b + hb) - model(a, b - hb)) / (2 * hb) / d;
    }
    const Eigen::Vector2d step = (J.transpose() * J + 1e-9 * Eigen::Matrix2d::Identity()).ldlt().solve(-J.transpose() * res);
    a = std::max(1e-6, a + step[0]);
    b = std::max(0.0, b + step[1]);
    if (step.norm() < 1e-12) break;
  }
  ball.decel_m_s2 = a;
  ball.drag_per_s = b;
}

// The disc a robot stands in: the farthest horizontal extent of its torso and legs in the zero pose.
double Footprint(const nomo::RobotModel& m) {
  double r = 0.0;
  for (const nomo::BodyPart& b : m.bodies) {
    if (!b.collider || b.name.find("arm") != std::string::npos) continue;
    const double half = b.shape == nomo::Shape::kBox ? 0.5 * b.box_size_m.head<2>().norm() : b.radius_m;
    r = std::max(r, b.centre_in_torso_m.head<2>().norm() + half);
  }
  return r;
}

// Mean and standard deviation.
std::pair<double, double> MeanSd(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  double m = 0.0, s = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) s += (x - m) * (x - m);
  return {m, v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0.0};
}

// The kick skill from 1 m at bearings 0, +-30, +-60 and +-90 deg from straight behind the ball.
nomo::Status MeasureKicks(const std::string& config_dir, const nomo::RobotModel& model, nomo::field2d::RobotTypeModel& r) {
  std::vector<double> lineup, motion, distance, direction_sq;
  r.kicks.clear();
  int tried = 0;
  for (double bearing_deg : {0.0, 30.0, -30.0, 60.0, -60.0, 90.0, -90.0}) {
    auto t = nomo::tactics::RunKickTrial(config_dir, model, nomo::DegToRad(bearing_deg), 1.0);
    if (!t) return t.error();
    ++tried;
    std::fprintf(stderr, "type %d kick from %+4.0f deg: %s line-up %5.2f s, motion %4.2f s, %5.2f m, %+5.1f deg%s\n", model.type, bearing_deg,
                 t->kicked ? "kicked," : "no kick", t->lineup_s, t->motion_s, t->distance_m, nomo::RadToDeg(t->direction_error_rad),
                 t->fell ? ", fell" : "");
    if (!t->kicked) continue;
    lineup.push_back(t->lineup_s);
    motion.push_back(t->motion_s);
    r.kicks.push_back({t->distance_m, t->direction_error_rad});
    distance.push_back(t->distance_m);
    direction_sq.push_back(t->direction_error_rad * t->direction_error_rad);
  }
  if (r.kicks.empty()) {  // a finding, not an error: the 2D robot of this type cannot kick either
    std::fprintf(stderr, "type %d: no kick started in %d trials\n", model.type, tried);
    r.kick_lineup_s = r.kick_motion_s = r.kick_distance_m = r.kick_distance_sd_m = r.kick_direction_sd_rad = 0.0;
    return nomo::Ok{};
  }
  const auto [d, sd] = MeanSd(distance);
  r.kick_distance_m = d;
  r.kick_distance_sd_m = sd;
  r.kick_lineup_s = MeanSd(lineup).first;
  r.kick_motion_s = MeanSd(motion).first;
  r.kick_direction_sd_rad = std::sqrt(MeanSd(direction_sq).first);  // about the aim, bias included
  return nomo::Ok{};
}

// Five falls on the front and five on the back.
nomo::Status MeasureGetUps(const std::string& config_dir, const nomo::RobotModel& model, nomo::field2d::RobotTypeModel& r) {
  std::vector<double> seconds;
  int trials = 0;
  for (bool front : {true, false}) {
    for (int k = 0; k < 5; ++k) {
      auto t = nomo::tactics::RunGetUpTrial(config_dir, model, front, k);
      if (!t) return t.error();
      ++trials;
      if (t->up) seconds.push_back(t->seconds);
    }
  }
  r.getup_s = MeanSd(seconds).first;
  r.getup_success = static_cast<double>(seconds.size()) / trials;
  std::fprintf(stderr, "type %d get-ups: %zu of %d up, mean %.2f s\n", model.type, seconds.size(), trials, r.getup_s);
  return nomo::Ok{};
}

// The contacts of nomo-match records: robot contacts in play and the falls that followed them.
nomo::Status CountContacts(const std::vector<std::string>& records, nomo::field2d::ContactModel& c) {
  long contacts = 0, falls = 0;
  for (const std::string& file : records) {
    std::ifstream in(file);
    nlohmann::json j;
    try {
      in >> j;
      contacts += j.at("contacts").at("robot_contacts").get<long>();
      falls += j.at("contacts").at("falls_after_contact").get<long>();
    } catch (const std::exception& e) {
      return nomo::Error{file + ": not a match record with contacts: " + e.what()};
    }
  }
  if (contacts == 0) return nomo::Error{"no robot contacts in the " + std::to_string(records.size()) + " match records"};
  c.fall_rate = static_cast<double>(falls) / static_cast<double>(contacts);
  c.contacts_measured = static_cast<int>(contacts);
  std::fprintf(stderr, "contacts: %ld falls after %ld robot contacts (%zu records): %.3f\n", falls, contacts, records.size(), c.fall_rate);
  return nomo::Ok{};
}

// One robot type: its walk's limits and footprint, and its kicks and get-ups measured.
nomo::Status MeasureType(const std::string& config_dir, int type, double accel_m_s2, nomo::field2d::RobotTypeModel& r) {
  auto model = nomo::LoadRobotModel(config_dir, type);
  if (!model) return model.error();
  auto mc = nomo::loco::MotionController::Create(*model, config_dir);
  if (!mc) return mc.error();
  const nomo::LocomotionLimits l = (*mc)->Limits();
  r.radius_m = Footprint(*model);
  r.max_forward_m_s = l.max_forward_m_s;
  r.max_backward_m_s = l.max_backward_m_s;
  r.max_side_m_s = l.max_side_m_s;
  r.max_turn_rad_s = l.max_turn_rad_s;
  r.accel_m_s2 = accel_m_s2;
  // The kick's reach: from the torso to the kick spot, plus how far off it the kick still meets the ball.
  r.kick_reach_m = std::hypot(l.kick_spot_forward_m, l.kick_spot_left_m) + l.kick_reach_m;
  auto walk = nomo::tactics::RunWalkTrial(config_dir, *model);
  if (!walk) return walk.error();
  r.measured_walk_5m_s = walk->walk_5m_s;
  r.measured_turn_180_s = walk->turn_180_s;
  // The 2D robot's top speeds from these times (the published limits leave out the sprint gear and the
  // walk's own ramps): from standing at accel a to v, d = 5 m takes d / v + v / (2 a) (when v^2 / 2a < d).
  if (walk->walk_5m_s > 0.0) {
    const double t = walk->walk_5m_s, a = accel_m_s2, d = 5.0;
    if (t * t > 2.0 * d / a) r.max_forward_m_s = a * (t - std::sqrt(t * t - 2.0 * d / a));
  }
  if (walk->turn_180_s > 0.0) r.max_turn_rad_s = nomo::kPi / walk->turn_180_s;
  std::fprintf(stderr, "type %d walk: 5 m in %.2f s, 180 deg in %.2f s\n", type, walk->walk_5m_s, walk->turn_180_s);
  if (auto s = MeasureKicks(config_dir, *model, r); !s) return s;
  return MeasureGetUps(config_dir, *model, r);
}

// The whole model: what this tool does not measure kept from the config's, the ball, every type.
nomo::Result<nomo::field2d::Field2dModel> Calibrate(const std::string& config_dir, const std::vector<std::string>& matches) {
  auto field = nomo::LoadFieldGeometry(config_dir + "/field.toml");
  if (!field) return field.error();
  auto steering = nomo::loco::LoadWalkSteering(config_dir + "/locomotion.toml");
  if (!steering) return steering.error();
  nomo::field2d::Field2dModel m;
  // The observation model is not measured here, nor the contacts without match records: kept from the
  // config's model, when it has one.
  if (auto previous = nomo::field2d::LoadField2dModel(config_dir + "/field2d.toml")) {
    m.observation = previous->observation;
    m.contacts = previous->contacts;
  }
  if (!matches.empty()) {
    if (auto s = CountContacts(matches, m.contacts); !s) return s.error();
  }
  const nomo::sim::PhysicsConstants physics;
  m.ball.radius_m = physics.ball_radius_m;
  m.ball.mass_kg = physics.ball_mass_kg;
  for (double v = 1.0; v <= 10.0 + 1e-9; v += 1.0) {
    const double d = MeasureRoll(*field, v);
    m.ball.measured_stop_m.emplace_back(v, d);
    std::fprintf(stderr, "ball at %4.1f m/s rolls %6.3f m\n", v, d);
  }
  FitRoll(m.ball);
  for (int t = 0; t < nomo::kRobotTypeCount; ++t) {
    if (auto s = MeasureType(config_dir, t, steering->forward_accel_m_s2, m.types[static_cast<std::size_t>(t)]); !s) return s.error();
  }
  return m;
}

constexpr const char* kHeader =
    "# The 2D field's dynamics, measured in nomo-sim by `nomo-tactics calibrate` (do not edit by hand: run it\n"
    "# again after a change of the walk, the ball or the physics). The ball slows as dv/dt = -decel - drag v,\n"
    "# fitted to the roll distances of launches at 1-10 m/s ([[ball.roll]], kept for the calibration test);\n"
    "# each robot type steps back and sideways within its locomotion's published limits, walks and turns at\n"
    "# the top speeds that match its 3D walk of 5 m and turn of 180 deg from standing (measured_*), accelerates\n"
    "# as the walk's steering allows, and is a disc of its torso and legs' footprint. Kicks: the agent's kick\n"
    "# skill from 1 m at 7 bearings about the ball (line-up time, motion time, roll distance and its spread,\n"
    "# direction spread; [[robot.kick]] keeps each kick: a 2D kick draws one of them); get-ups: 5 falls on\n"
    "# the front and 5 on the back (mean time to standing, share up within 8 s). [observation] is the world\n"
    "# model's measured accuracy (docs/results/localisation.md), kept as found; [contacts] from nomo-match\n"
    "# records given with --matches (else kept as found).\n";

// `formation`: a formation file's samples, triangles and the spots at the given ball positions, as JSON
// (tools/plot_formation.py draws it).
int PrintFormation(const std::string& config_dir, const std::string& file, const std::vector<std::string>& balls) {
  auto field = nomo::LoadFieldGeometry(config_dir + "/field.toml");
  if (!field) {
    std::fprintf(stderr, "nomo-tactics formation: %s\n", field.error().message.c_str());
    return 1;
  }
  auto f = nomo::strategy::LoadFormation(file, *field);
  if (!f) {
    std::fprintf(stderr, "nomo-tactics formation: %s\n", f.error().message.c_str());
    return 1;
  }
  nlohmann::json out;
  out["name"] = f->name();
  out["spots"] = f->spot_names();
  out["field"] = {{"length_m", field->length_m}, {"width_m", field->width_m}, {"goal_width_m", field->goal_width_m},
                  {"penalty_length_m", field->penalty_length_m}, {"penalty_width_m", field->PenaltyAreaHalfWidth() * 2.0}};
  const auto xy = [](const Eigen::Vector2d& p) { return nlohmann::json::array({p.x(), p.y()}); };
  for (const auto& s : f->samples()) out["samples"].push_back({{"ball", xy(s.ball_m)}, {"mirrored", s.mirrored}});
  for (const auto& t : f->triangles()) out["triangles"].push_back(t);
  for (const std::string& b : balls) {
    double x = 0.0, y = 0.0;
    char rest = 0;
    if (std::sscanf(b.c_str(), "%lf,%lf%c", &x, &y, &rest) != 2) {
      std::fprintf(stderr, "nomo-tactics formation: --ball \"%s\": expected X,Y in metres (team frame)\n", b.c_str());
      return 2;
    }
    nlohmann::json at = {{"ball", {x, y}}};
    for (const Eigen::Vector2d& p : f->Spots({x, y})) at["spots"].push_back(xy(p));
    out["at"].push_back(at);
  }
  std::printf("%s\n", out.dump(1).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nomo-tactics: the 2D tactics lab on field2d"};
  app.require_subcommand(1);
  std::string config_dir = NOMO_DEFAULT_CONFIG_DIR;
  std::string out;
  auto* calibrate = app.add_subcommand("calibrate", "measure the 2D field's dynamics in nomo-sim and write the data file");
  calibrate->add_option("--config", config_dir, "config folder (field.toml, robots/, walk/, locomotion.toml)")->check(CLI::ExistingDirectory);
  calibrate->add_option("--out", out, "the data file to write (default: CONFIG/field2d.toml)");
  std::vector<std::string> matches;
  calibrate->add_option("--matches", matches, "nomo-match records (match.json) to measure the contact falls from")->check(CLI::ExistingFile);
  auto* formation = app.add_subcommand("formation", "a formation's triangulation and its spots at chosen ball positions, as JSON");
  std::string formation_file;
  std::vector<std::string> balls;
  formation->add_option("file", formation_file, "the formation (config/formations/*.toml)")->required()->check(CLI::ExistingFile);
  formation->add_option("--ball", balls, "a ball position X,Y (team frame, m); repeatable");
  formation->add_option("--config", config_dir, "config folder (field.toml)")->check(CLI::ExistingDirectory);
  nomo::tactics::LabCommands lab(app, NOMO_DEFAULT_CONFIG_DIR);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (formation->parsed()) return PrintFormation(config_dir, formation_file, balls);
  if (const int code = lab.Run(argc, argv); code >= 0) return code;
  if (out.empty()) out = config_dir + "/field2d.toml";
  auto m = Calibrate(config_dir, matches);
  if (!m) {
    std::fprintf(stderr, "nomo-tactics calibrate: %s\n", m.error().message.c_str());
    return 1;
  }
  std::ofstream f(out);
  f << nomo::field2d::FormatField2dModel(*m, kHeader);
  if (!f) {
    std::fprintf(stderr, "nomo-tactics calibrate: %s: cannot write\n", out.c_str());
    return 1;
  }
  std::printf("nomo-tactics calibrate: ball decel %.4f m/s^2, drag %.4f /s; wrote %s\n", m->ball.decel_m_s2, m->ball.drag_per_s, out.c_str());
  return 0;
}
