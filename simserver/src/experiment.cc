#include "nomo/simserver/experiment.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "nomo/core/angles.h"
#include "nomo/simserver/simulation.h"
#include "nomo/simserver_client/action_codec.h"

namespace nomo::sim {
namespace {

using json = nlohmann::json;

Eigen::Vector3d Vec(const json& j) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error("expected [x, y, z]");
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

json ToJson(const Eigen::Vector3d& v, int decimals) {
  if (decimals < 0) return json::array({v.x(), v.y(), v.z()});
  const double s = std::pow(10.0, decimals);
  return json::array({std::round(v.x() * s) / s, std::round(v.y() * s) / s, std::round(v.z() * s) / s});
}

double Round(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

ExperimentRecord FromJson(const json& j) {
  ExperimentRecord r;
  r.cycle = j.at("cycle").get<int>();
  r.t_s = j.at("t").get<double>();
  if (j.contains("cmd")) r.cmd = j.at("cmd").get<std::string>();
  for (const auto& [name, value] : j.at("hj").items()) {
    const auto id = JointFromPerceptorName(name);
    if (!id) throw std::runtime_error("unknown joint \"" + name + "\"");
    r.joint_deg.Set(*id, value.get<double>());
  }
  if (j.contains("gyr")) r.gyro_deg_s = Vec(j.at("gyr"));
  if (j.contains("acc")) r.accel_m_s2 = Vec(j.at("acc"));
  if (j.contains("frp")) {
    for (const auto& [name, value] : j.at("frp").items()) {
      for (std::size_t s = 0; s < kFootSensorCount; ++s) {
        if (name == kFootSensorNames[s]) r.frp[s] = ForceResistance{Vec(value.at("c")), Vec(value.at("f"))};
      }
    }
  }
  r.torso_m = Vec(j.at("torso").at("p"));
  const json& R = j.at("torso").at("R");
  if (!R.is_array() || R.size() != 9) throw std::runtime_error("torso.R needs 9 numbers");
  for (int k = 0; k < 9; ++k) r.torso_rotation(k / 3, k % 3) = R.at(static_cast<std::size_t>(k)).get<double>();
  if (j.contains("ball")) r.ball_m = Vec(j.at("ball"));
  if (j.contains("ball_vel")) r.ball_velocity_m_s = Vec(j.at("ball_vel"));
  if (j.contains("parts")) {
    for (const auto& [name, value] : j.at("parts").items()) r.parts[name] = Vec(value);
  }
  return r;
}

}  // namespace

Result<std::vector<ExperimentRecord>> LoadExperiment(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open experiment"};
  std::vector<ExperimentRecord> records;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    try {
      records.push_back(FromJson(json::parse(line)));
    } catch (const std::exception& e) {
      return Error{path + ":" + std::to_string(lineno) + ": " + e.what()};
    }
    if (records.back().cycle != static_cast<int>(records.size()) - 1) {
      return Error{path + ":" + std::to_string(lineno) + ": records must be numbered 0, 1, 2, ..."};
    }
  }
  if (records.empty()) return Error{path + ": no records"};
  return records;
}

std::string ToJsonLine(const ExperimentRecord& r) {
  json j;
  j["cycle"] = r.cycle;
  j["t"] = Round(r.t_s, 2);
  if (!r.cmd.empty()) j["cmd"] = r.cmd;
  json hj = json::object();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (r.joint_deg.present[i]) hj[std::string(kJointPerceptorNames[i])] = Round(r.joint_deg.value[i], 2);
  }
  j["hj"] = hj;
  if (r.gyro_deg_s) j["gyr"] = ToJson(*r.gyro_deg_s, 2);
  if (r.accel_m_s2) j["acc"] = ToJson(*r.accel_m_s2, 2);
  if (r.cycle > 0) {
    json frp = json::object();
    for (std::size_t s = 0; s < kFootSensorCount; ++s) {
      if (r.frp[s]) frp[kFootSensorNames[s]] = {{"c", ToJson(r.frp[s]->centre_in_foot_m, 2)}, {"f", ToJson(r.frp[s]->force_in_foot_n, 2)}};
    }
    j["frp"] = frp;
  }
  json R = json::array();
  for (int k = 0; k < 9; ++k) R.push_back(r.torso_rotation(k / 3, k % 3));
  j["torso"] = {{"p", ToJson(r.torso_m, -1)}, {"R", R}};
  if (r.ball_m) j["ball"] = ToJson(*r.ball_m, -1);
  if (!r.parts.empty()) {
    json parts = json::object();
    for (const auto& [name, p] : r.parts) parts[name] = ToJson(p, -1);
    j["parts"] = parts;
  }
  return j.dump();
}

Result<std::vector<ExperimentRecord>> ReplayExperiment(const std::vector<ExperimentRecord>& input,
                                                       const RobotModel& model, const ReplayOptions& options) {
  if (input.empty()) return Error{"experiment has no records"};
  // Decode every command first, so a bad one is reported before anything runs.
  std::vector<Actions> commands(input.size());
  wire::ActionDecoder decoder;
  wire::DecodedActions decoded;
  for (std::size_t n = 0; n < input.size(); ++n) {
    if (input[n].cmd.empty()) continue;
    decoder.Decode(input[n].cmd, decoded);
    if (decoded.parse_error || !decoded.warnings.empty()) {
      return Error{"record " + std::to_string(n) + ": bad cmd: " +
                   (decoded.parse_error ? decoded.parse_error->ToString() : decoded.warnings.front())};
    }
    commands[n] = decoded.actions;
  }

  Simulation sim;
  SimRobot& robot = sim.AddRobot(model);
  const ExperimentRecord& start = input.front();
  robot.Place(Pose3(start.torso_rotation, start.torso_m));
  if (start.ball_m) sim.ball().SetPosition(*start.ball_m);
  const auto ball_velocity = options.ball_velocity_m_s ? options.ball_velocity_m_s : start.ball_velocity_m_s;
  if (ball_velocity) sim.ball().SetVelocity(*ball_velocity);

  auto record = [&](int cycle) {
    ExperimentRecord r;
    r.cycle = cycle;
    r.t_s = cycle * kCycleSeconds;
    r.cmd = input[static_cast<std::size_t>(cycle)].cmd;
    Perception p;
    robot.Sense(p);
    for (const auto& j : model.joints) r.joint_deg.Set(j.id, RadToDeg(p.joint_angle_rad[j.id]));
    if (cycle > 0) {
      r.gyro_deg_s = *p.gyro_in_torso_rad_s * RadToDeg(1.0);
      r.accel_m_s2 = *p.accel_in_torso_m_s2;
      r.frp = p.force_resistance;
    }
    const Pose3 torso = robot.TorsoPose();
    r.torso_m = torso.translation();
    r.torso_rotation = torso.RotationMatrix();
    r.ball_m = sim.ball().Position();
    for (std::size_t b = 1; b < model.bodies.size(); ++b) {
      r.parts[model.bodies[b].name] = robot.BodyPose(static_cast<int>(b)).translation();
    }
    return r;
  };

  std::vector<ExperimentRecord> out;
  out.push_back(record(0));
  for (std::size_t n = 1; n < input.size(); ++n) {
    // The cmd of record n-2 acts in step n (steps 1 and 2 run with zero commands).
    if (n >= 2) {
      const Actions& a = commands[n - 2];
      for (std::size_t i = 0; i < kJointCount; ++i) {
        if (a.joint_velocity_rad_s.present[i]) robot.SetJointVelocity(static_cast<JointId>(i), a.joint_velocity_rad_s.value[i]);
      }
    }
    sim.Step();
    out.push_back(record(static_cast<int>(n)));
  }
  return out;
}

}  // namespace nomo::sim
