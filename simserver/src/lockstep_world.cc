#include "nomo/simserver/lockstep_world.h"

#include <Eigen/Geometry>

#include "nomo/core/angles.h"

namespace nomo::sim {

Pose3 LyingPose(bool front, int k) {
  constexpr double kDropHeightM = 0.25;
  const double tilt_deg = (front ? -90.0 : 90.0) + 3.0 * (k % 5 - 2);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            Eigen::AngleAxisd(DegToRad(tilt_deg), Eigen::Vector3d::UnitX()).toRotationMatrix() *
                            Eigen::AngleAxisd(DegToRad(4.0 * (k % 3 - 1)), Eigen::Vector3d::UnitY()).toRotationMatrix();
  return Pose3(R, Eigen::Vector3d(0, 0, kDropHeightM));
}

LockstepWorld::LockstepWorld(const RobotModel& model, double x, double y, double heading, const FieldGeometry* field) {
  if (field) sim_.AddFieldObjects(*field);
  robot_ = &sim_.AddRobot(model);
  robot_id_ = sim_.robots().rbegin()->first;
  // The model's forward axis is +y: a world heading of 0 (+x) is a rotation by -90 deg.
  robot_->Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(heading - 1.5707963267948966, Eigen::Vector3d::UnitZ())),
                      Eigen::Vector3d(x, y, model.LowestPointBelowTorsoM() + 0.015)));
  sim_.ball().SetPosition(Eigen::Vector3d(x + 50.0, y, 0.042));  // far away unless a test moves it
  Sense();
}

void LockstepWorld::Act(const PerJoint<double>& v) { current_ = v; }

SimRobot& LockstepWorld::AddStandingRobot(const RobotModel& model, double x, double y, double heading, const std::string& team, int unum) {
  SimRobot& r = sim_.AddRobot(model);
  const int id = sim_.robots().rbegin()->first;
  r.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(heading - 1.5707963267948966, Eigen::Vector3d::UnitZ())),
                Eigen::Vector3d(x, y, model.LowestPointBelowTorsoM() + 0.015)));
  standing_.push_back({id, &r, team, unum});
  robot_ = sim_.Robot(robot_id_);  // adding may move the map's nodes, never the robots
  return r;
}

void LockstepWorld::SetSelfCollisionRule(bool enabled, const SelfCollisionSettings& settings) {
  self_collision_enabled_ = enabled;
  self_collision_settings_ = settings;
}

void LockstepWorld::Step() {
  const double t = sim_.clock().seconds();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto id = static_cast<JointId>(i);
    // As the server's effectors: a joint frozen by the self-collision rule takes no command.
    if (pending_.present[i]) robot_->SetJointVelocity(id, self_collision_enabled_ && self_collision_.Frozen(id, t) ? 0.0 : pending_.value[i]);
  }
  pending_ = current_;
  for (const Standing& st : standing_) {
    for (std::size_t i = 0; i < kJointCount; ++i) st.robot->SetJointVelocity(static_cast<JointId>(i), 0.0);
  }
  sim_.Step();
  if (!sim_.recovered().empty()) {
    robot_ = sim_.Robot(robot_id_);
    for (Standing& st : standing_) st.robot = sim_.Robot(st.id);
  }
  if (self_collision_enabled_ && self_collision_.Update(*robot_, sim_.clock().seconds(), self_collision_settings_)) ++self_collision_fouls_;
  Sense();
}

void LockstepWorld::EnableVision(const FieldGeometry& field, std::uint64_t seed) {
  vision_field_ = field;
  vision_rng_ = std::make_unique<Rng>(seed);
  vision_ = std::make_unique<VisionSensor>(VisionNoise{}, VisionLimits{}, *vision_rng_);
  perceptions_ = 0;
}

void LockstepWorld::Sense() {
  Perception p;
  p.server_time_s = sim_.clock().seconds();
  p.game.play_mode = PlayMode::kPlayOn;
  robot_->Sense(p);
  if (vision_ && perceptions_++ % 3 == 0) {
    p.vision.emplace();
    const Pose3 head = robot_->BodyPose(robot_->model().BodyIndex("head"));
    std::vector<VisibleRobot> others;
    static const std::array<const char*, kSeenBodyPartCount> kParts = {"head", "rlowerarm", "llowerarm", "rfoot", "lfoot"};
    for (const Standing& st : standing_) {
      VisibleRobot v;
      v.team = st.team;
      v.unum = st.unum;
      for (std::size_t k = 0; k < kSeenBodyPartCount; ++k) v.parts_in_world_m[k] = st.robot->BodyPose(st.robot->model().BodyIndex(kParts[k])).translation();
      others.push_back(std::move(v));
    }
    vision_->See(head, *vision_field_, sim_.ball().Position(), others, *vision_rng_, *p.vision);
  }
  wire_.clear();
  wire::FormatPerception(p, robot_->model(), wire_);
  (void)decoder_.Decode(wire_, perception_);
}

}  // namespace nomo::sim
