#include <array>

#include "nomo/core/angles.h"
#include "nomo/simserver_client/perception_codec.h"

namespace nomo::wire {
namespace {

void AppendVec(std::string& out, const Eigen::Vector3d& v) {
  AppendFixed2(out, v.x());
  out += ' ';
  AppendFixed2(out, v.y());
  out += ' ';
  AppendFixed2(out, v.z());
}

void AppendPolar(std::string& out, const PolarMeasurement& p) {
  out += "(pol ";
  AppendFixed2(out, p.distance_m);
  out += ' ';
  AppendFixed2(out, RadToDeg(p.horizontal_rad));
  out += ' ';
  AppendFixed2(out, RadToDeg(p.vertical_rad));
  out += ')';
}

void AppendJoint(std::string& out, const Perception& p, JointId id) {
  out += "(HJ (n ";
  out += PerceptorName(id);
  out += ") (ax ";
  AppendFixed2(out, p.joint_angle_rad.Has(id) ? RadToDeg(p.joint_angle_rad[id]) : 0.0);
  out += "))";
}

void AppendFrp(std::string& out, const Perception& p, FootSensorId id) {
  const auto& frp = p.force_resistance[static_cast<std::size_t>(id)];
  if (!frp) return;  // only while in contact
  out += "(FRP (n ";
  out += kFootSensorNames[static_cast<std::size_t>(id)];
  out += ") (c ";
  AppendVec(out, frp->centre_in_foot_m);
  out += ") (f ";
  AppendVec(out, frp->force_in_foot_n);
  out += "))";
}

void AppendVision(std::string& out, const Vision& v) {
  out += "(See";
  for (std::size_t i = 0; i < kLandmarkCount; ++i) {
    if (!v.landmarks[i]) continue;
    out += " (";
    out += kLandmarkNames[i];
    out += ' ';
    AppendPolar(out, *v.landmarks[i]);
    out += ')';
  }
  if (v.ball) {
    out += " (B ";
    AppendPolar(out, *v.ball);
    out += ')';
  }
  for (const auto& pl : v.players) {
    out += " (P (team ";
    out += pl.team;
    out += ") (id ";
    out += std::to_string(pl.id);
    out += ')';
    for (std::size_t i = 0; i < kSeenBodyPartCount; ++i) {
      if (!pl.parts[i]) continue;
      out += " (";
      out += kSeenBodyPartNames[i];
      out += ' ';
      AppendPolar(out, *pl.parts[i]);
      out += ')';
    }
    out += ')';
  }
  for (const auto& l : v.lines) {
    out += " (L ";
    AppendPolar(out, l.begin);
    out += ' ';
    AppendPolar(out, l.end);
    out += ')';
  }
  out += ')';
}

}  // namespace

void FormatPerception(const Perception& p, const RobotModel& model, std::string& out) {
  using J = JointId;
  // Scene-graph order of the real server (reference section 4a, "Perceptors").
  out += "(time (now ";
  AppendFixed2(out, p.server_time_s);
  out += "))(GS ";
  if (p.game.unum && p.game.side) {
    out += "(unum ";
    out += std::to_string(*p.game.unum);
    out += ") (team ";
    out += ToWireString(*p.game.side);
    out += ") ";
  }
  out += "(sl ";
  out += std::to_string(p.game.score_left);
  out += ") (sr ";
  out += std::to_string(p.game.score_right);
  out += ") (t ";
  AppendFixed2(out, p.game.game_time_s);
  out += ") (pm ";
  out += ToWireString(p.game.play_mode);
  out += "))";
  for (const auto& h : p.heard) {
    out += "(hear ";
    out += h.team;
    out += ' ';
    AppendFixed2(out, h.game_time_s);
    out += ' ';
    if (h.self) {
      out += "self";
    } else {
      AppendFixed2(out, RadToDeg(h.direction_rad));
    }
    out += ' ';
    out += h.message;
    out += ')';
  }
  if (p.gyro_in_torso_rad_s) {
    out += "(GYR (n torso) (rt ";
    AppendVec(out, *p.gyro_in_torso_rad_s * RadToDeg(1.0));
    out += "))";
  }
  if (p.accel_in_torso_m_s2) {
    out += "(ACC (n torso) (a ";
    AppendVec(out, *p.accel_in_torso_m_s2);
    out += "))";
  }
  AppendJoint(out, p, J::kHeadYaw);
  AppendJoint(out, p, J::kHeadPitch);
  if (p.vision) AppendVision(out, *p.vision);
  for (J j : {J::kRShoulderPitch, J::kRShoulderRoll, J::kRElbowYaw, J::kRElbowRoll, J::kLShoulderPitch,
              J::kLShoulderRoll, J::kLElbowYaw, J::kLElbowRoll}) {
    AppendJoint(out, p, j);
  }
  const bool toes = model.HasToes();
  const std::array<std::array<J, 7>, 2> legs = {{
      {J::kRHipYawPitch, J::kRHipRoll, J::kRHipPitch, J::kRKneePitch, J::kRAnklePitch, J::kRAnkleRoll, J::kRToePitch},
      {J::kLHipYawPitch, J::kLHipRoll, J::kLHipPitch, J::kLKneePitch, J::kLAnklePitch, J::kLAnkleRoll, J::kLToePitch}}};
  const std::array<std::array<FootSensorId, 2>, 2> sensors = {{{FootSensorId::kRightFoot, FootSensorId::kRightToe},
                                                               {FootSensorId::kLeftFoot, FootSensorId::kLeftToe}}};
  for (std::size_t side = 0; side < 2; ++side) {
    for (std::size_t k = 0; k < 5; ++k) AppendJoint(out, p, legs[side][k]);
    AppendFrp(out, p, sensors[side][0]);
    AppendJoint(out, p, legs[side][5]);
    if (toes) {
      AppendFrp(out, p, sensors[side][1]);
      AppendJoint(out, p, legs[side][6]);
    }
  }
}

}  // namespace nomo::wire
