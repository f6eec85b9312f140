#pragma once
// One robot in the embedded simulator's physics, driven in-process with exactly the timing an agent
// sees in sync mode: perceptions are formatted and decoded as on the wire (two decimals), and the
// reply to the perception after step n acts in step n+2. For locomotion tests and gait tuning, where
// sockets would only add cost.

#include <memory>
#include <string>

#include "nomo/core/action.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/simserver/simulation.h"
#include "nomo/simserver_client/perception_codec.h"

namespace nomo::sim {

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

  Simulation& simulation() { return sim_; }
  SimRobot& robot() { return *robot_; }
  double time_s() const { return sim_.clock().seconds(); }

 private:
  void Sense();

  Simulation sim_;
  SimRobot* robot_;
  PerJoint<double> pending_;  // the reply to the previous perception
  PerJoint<double> current_;  // the reply to the current perception
  Perception perception_;
  std::string wire_;
  wire::PerceptionDecoder decoder_;
};

}  // namespace nomo::sim
