#include "nomo/core/robot_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"

namespace nomo {

int RobotModel::BodyIndex(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const JointModel* RobotModel::Joint(JointId id) const {
  for (const auto& j : joints) {
    if (j.id == id) return &j;
  }
  return nullptr;
}

double RobotModel::TotalMassKg() const {
  double m = 0.0;
  for (const auto& b : bodies) m += b.mass_kg;
  return m;
}

double RobotModel::LowestPointBelowTorsoM() const {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& b : bodies) {
    double half_height = 0.0;
    switch (b.shape) {
      case Shape::kBox: half_height = b.box_size_m.z() / 2.0; break;
      case Shape::kSphere: half_height = b.radius_m; break;
      case Shape::kCapsule: half_height = b.length_m / 2.0 + b.radius_m; break;
    }
    lowest = std::min(lowest, b.centre_in_torso_m.z() - half_height);
  }
  return -lowest;
}

LegLengths RobotModel::Legs() const {
  const JointModel* hip = Joint(JointId::kLHipPitch);
  const JointModel* knee = Joint(JointId::kLKneePitch);
  const JointModel* ankle = Joint(JointId::kLAnklePitch);
  NOMO_CHECK(hip && knee && ankle);  // LoadRobotModel guarantees every leg joint
  LegLengths legs;
  // Vertical distances in the zero pose: the 5 mm forward offsets between the anchors (the knee sits
  // ahead of the hip) do not lengthen the leg along its axis.
  legs.thigh_m = hip->anchor_in_torso_m.z() - knee->anchor_in_torso_m.z();
  legs.shank_m = knee->anchor_in_torso_m.z() - ankle->anchor_in_torso_m.z();
  const int foot = BodyIndex("lfoot");
  legs.ankle_to_sole_m = ankle->anchor_in_torso_m.z() - (bodies[foot].centre_in_torso_m.z() - bodies[foot].box_size_m.z() / 2.0);
  return legs;
}

namespace {

std::optional<FootSensorId> FootSensorFromName(const std::string& name) {
  for (std::size_t i = 0; i < kFootSensorCount; ++i) {
    if (name == kFootSensorNames[i]) return static_cast<FootSensorId>(i);
  }
  return std::nullopt;
}

}  // namespace

Result<RobotModel> LoadRobotModel(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  RobotModel model;
  model.type = static_cast<int>(root.Int("type", 0, kRobotTypeCount - 1));
  model.description = root.String("description");
  model.scene = root.String("scene");

  for (ConfigTable t : root.TableArray("body")) {
    BodyPart b;
    b.name = t.String("name");
    const std::string shape = t.String("shape");
    if (shape == "box") {
      b.shape = Shape::kBox;
      b.box_size_m = t.Vector3("size_m", 1e-4, 10.0);
    } else if (shape == "sphere" || shape == "capsule") {
      b.shape = shape == "sphere" ? Shape::kSphere : Shape::kCapsule;
      b.radius_m = t.Double("radius_m", 1e-4, 10.0);
      if (b.shape == Shape::kCapsule) b.length_m = t.Double("length_m", 0.0, 10.0);
    } else {
      t.Fail("shape", "shape must be \"box\", \"sphere\" or \"capsule\", not \"" + shape + "\"");
    }
    b.mass_kg = t.Double("mass_kg", 1e-6, 100.0);
    b.centre_in_torso_m = t.Vector3("centre_m", -10.0, 10.0);
    b.collider = t.Bool("collider");
    if (auto frp = t.OptionalString("force_resistance")) {
      b.force_resistance = FootSensorFromName(*frp);
      if (!b.force_resistance) t.Fail("force_resistance", "unknown force resistance perceptor \"" + *frp + "\"");
    }
    if (model.BodyIndex(b.name) >= 0) t.Fail("name", "duplicate body \"" + b.name + "\"");
    model.bodies.push_back(std::move(b));
  }
  if (model.bodies.empty() || model.bodies[0].name != "torso") root.Fail("body", "the first body must be the torso");

  std::vector<int> parent_joint_count(model.bodies.size(), 0);
  for (ConfigTable t : root.TableArray("joint")) {
    JointModel j;
    const std::string perceptor = t.String("perceptor");
    const std::string effector = t.String("effector");
    const auto id = JointFromPerceptorName(perceptor);
    if (!id) {
      t.Fail("perceptor", "unknown joint perceptor \"" + perceptor + "\"");
      continue;
    }
    j.id = *id;
    if (EffectorName(*id) != effector) {
      t.Fail("effector", "effector \"" + effector + "\" does not belong to " + perceptor);
    }
    if (model.Joint(*id)) t.Fail("perceptor", "duplicate joint " + perceptor);
    const std::string child = t.String("child");
    const std::string parent = t.String("parent");
    j.child = model.BodyIndex(child);
    j.parent = model.BodyIndex(parent);
    if (j.child < 0) t.Fail("child", "unknown body \"" + child + "\"");
    if (j.parent < 0) t.Fail("parent", "unknown body \"" + parent + "\"");
    if (j.child >= 0) ++parent_joint_count[static_cast<std::size_t>(j.child)];
    j.anchor_in_torso_m = t.Vector3("anchor_m", -10.0, 10.0);
    const Eigen::Vector3d axis = t.Vector3("axis", -1.0, 1.0);
    if (axis.norm() < 0.5) t.Fail("axis", "joint axis must be (close to) unit length");
    j.axis = axis.norm() > 0.0 ? axis.normalized() : Eigen::Vector3d::UnitX();
    const double lo = t.Double("min_deg", -180.0, 180.0);
    const double hi = t.Double("max_deg", -180.0, 180.0);
    if (lo >= hi) t.Fail("max_deg", "max_deg must be greater than min_deg");
    j.min_rad = DegToRad(lo);
    j.max_rad = DegToRad(hi);
    j.max_speed_rad_s = t.Double("max_speed_rad_s", 0.01, 100.0);
    model.joints.push_back(j);
  }
  for (std::size_t i = 1; i < model.bodies.size(); ++i) {
    if (parent_joint_count[i] != 1) {
      root.Fail("joint", "body \"" + model.bodies[i].name + "\" must be the child of exactly one joint, is of " +
                             std::to_string(parent_joint_count[i]));
    }
  }
  // Every type has the 22 standard joints; the toes come as a pair.
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto id = static_cast<JointId>(i);
    if (!IsToeJoint(id) && !model.Joint(id)) root.Fail("joint", "missing joint " + std::string(PerceptorName(id)));
  }
  if ((model.Joint(JointId::kLToePitch) == nullptr) != (model.Joint(JointId::kRToePitch) == nullptr)) {
    root.Fail("joint", "toe joints must come as a pair");
  }
  if (auto status = (*doc)->Finish(); !status) return status.error();
  return model;
}

Result<RobotModel> LoadRobotModel(const std::string& config_dir, int robot_type) {
  if (robot_type < 0 || robot_type >= kRobotTypeCount) {
    return Error{"robot type " + std::to_string(robot_type) + " is not one of 0-4"};
  }
  const std::string file = config_dir + "/robots/type" + std::to_string(robot_type) + ".toml";
  auto model = LoadRobotModel(file);
  if (model && model->type != robot_type) {
    return Error{file + ": declares type " + std::to_string(model->type) + ", expected " + std::to_string(robot_type)};
  }
  return model;
}

}  // namespace nomo
