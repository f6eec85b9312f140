#pragma once
// One robot in the embedded simulator's physics, driven in-process with exactly the timing an agent
// sees in sync mode: perceptions are formatted and decoded as on the wire (two decimals), and the
// reply to the perception after step n acts in step n+2. The referee's self-collision rule applies
// (colliding limbs freeze for 1 s), as on the server. For locomotion tests and gait tuning, where
// sockets would only add cost.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nomo/core/action.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/core/rng.h"
#include "nomo/simserver/self_collision_rule.h"
#include "nomo/simserver/simulation.h"
#include "nomo/simserver/vision.h"
#include "nomo/simserver_client/perception_codec.h"

namespace nomo::sim {

// The torso pose of a robot about to fall flat for a get-up trial: face down (front) or on its back,
// 0.25 m up, varied by `variant` k: heading 0.7 k rad, tilt 3 deg steps within +-6 deg, roll
// -4/0/+4 deg. The get-up acceptance test and the 2D calibration use the same falls.
Pose3 LyingPose(bool front, int variant);

class LockstepWorld {
 public:
  // The robot stands (zero pose, soles 15 mm above the ground) at (x, y) facing world heading
  // `heading_rad` (0 = +x), as after a beam; `field` adds goals and walls when given.
  LockstepWorld(const RobotModel& model, double x_m, double y_m, double heading_rad, const FieldGeometry* field = nullptr);

  // The perception of the state after the last step, as the agent would decode it.
  const Perception& perception() const { return perception_; }
  // The reply to the current perception: joint velocities that act two steps from now.
  void Act(const PerJoint<double>& joint_velocity_rad_s);
  // One cycle: the reply before the current one acts during this step.
  void Step();

  // From now on every third perception carries vision (the real noise model, seeded), as on the server.
  void EnableVision(const FieldGeometry& field, std::uint64_t seed);
  // Another robot, standing where it is put with its joints held (scenarios: robots in the way), seen
  // by the camera as number `unum` of `team`.
  SimRobot& AddStandingRobot(const RobotModel& model, double x_m, double y_m, double heading_rad, const std::string& team, int unum);
  struct Standing {
    int id;            // the simulation's robot id
    SimRobot* robot;   // (renewed if the simulation rebuilds it)
    std::string team;
    int unum;
  };
  const std::vector<Standing>& standing() const { return standing_; }

  // The self-collision rule's settings (default: the server's); `enabled` false turns it off.
  void SetSelfCollisionRule(bool enabled, const SelfCollisionSettings& settings = {});
  // Self-collision fouls so far: each froze the colliding limbs' joints.
  int self_collision_fouls() const { return self_collision_fouls_; }

  Simulation& simulation() { return sim_; }
  SimRobot& robot() { return *robot_; }
  double time_s() const { return sim_.clock().seconds(); }

 private:
  void Sense();

  Simulation sim_;
  SimRobot* robot_;
  int robot_id_ = 0;
  std::vector<Standing> standing_;
  PerJoint<double> pending_;  // the reply to the previous perception
  PerJoint<double> current_;  // the reply to the current perception
  Perception perception_;
  std::string wire_;
  wire::PerceptionDecoder decoder_;
  std::optional<FieldGeometry> vision_field_;
  std::unique_ptr<Rng> vision_rng_;
  std::unique_ptr<VisionSensor> vision_;
  std::int64_t perceptions_ = 0;
  bool self_collision_enabled_ = true;
  SelfCollisionSettings self_collision_settings_;
  SelfCollisionRule self_collision_;
  int self_collision_fouls_ = 0;
};

}  // namespace nomo::sim
