#pragma once
// NAO robot models of types 0-4, loaded from config/robots/typeT.toml: the single source of truth for
// the embedded simulator and for the kinematics. Model frame: x right, y forward, z up; all positions
// are relative to the torso centre in the zero pose (arms stretched forward, legs straight).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/joint_id.h"
#include "nomo/core/perception.h"

namespace nomo {

inline constexpr int kRobotTypeCount = 5;

enum class Shape { kBox, kSphere, kCapsule };

struct BodyPart {
  std::string name;
  Shape shape = Shape::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  // boxes
  double radius_m = 0.0;                                  // spheres and capsules
  double length_m = 0.0;                                  // capsules (cylinder part, along z)
  double mass_kg = 0.0;
  Eigen::Vector3d centre_in_torso_m = Eigen::Vector3d::Zero();
  bool collider = false;
  std::optional<FootSensorId> force_resistance;  // FRP perceptor on this part
};

struct JointModel {
  JointId id{};
  int child = -1;   // index into RobotModel::bodies (ODE body1)
  int parent = -1;  // index into RobotModel::bodies (ODE body2)
  Eigen::Vector3d anchor_in_torso_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit length, model frame
  double min_rad = 0.0;
  double max_rad = 0.0;
  double max_speed_rad_s = 0.0;
};

struct LegLengths {
  double thigh_m = 0.0;  // hip pitch axis to knee axis
  double shank_m = 0.0;  // knee axis to ankle pitch axis
  double ankle_to_sole_m = 0.0;
};

struct RobotModel {
  int type = 0;
  std::string description;
  std::string scene;  // rsg path for `(scene ...)`
  std::vector<BodyPart> bodies;  // bodies[0] is the torso
  std::vector<JointModel> joints;

  int BodyIndex(const std::string& name) const;  // -1 if absent
  const JointModel* Joint(JointId id) const;     // nullptr if this type has no such joint
  bool HasToes() const { return Joint(JointId::kLToePitch) != nullptr; }
  double TotalMassKg() const;
  // Distance from the torso centre down to the lowest point of any body in the zero pose.
  double LowestPointBelowTorsoM() const;
  // From the left leg's joint anchors (both legs are mirror images).
  LegLengths Legs() const;
};

Result<RobotModel> LoadRobotModel(const std::string& file);
// config_dir/robots/type<T>.toml
Result<RobotModel> LoadRobotModel(const std::string& config_dir, int robot_type);

}  // namespace nomo
