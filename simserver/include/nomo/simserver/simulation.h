#pragma once
// The simulated world of one match: the ODE world, the robots, the ball, and the cycle in the real
// server's order (effectors realised, drag and accelerometer, collide + one step, perceptors).

#include <map>
#include <memory>
#include <optional>

#include "nomo/core/field.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/core/sim_clock.h"
#include "nomo/simserver/physics_world.h"
#include "nomo/simserver/sim_ball.h"
#include "nomo/simserver/sim_robot.h"

namespace nomo::sim {

class Simulation {
 public:
  explicit Simulation(const PhysicsConstants& constants = {}, int island_threads = 1);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // (scene ...): the robot appears in its zero pose at the model's start position (0, -1, 1.5).
  SimRobot& AddRobot(const RobotModel& model, const Eigen::Vector3d& torso_in_world_m = {0.0, -1.0, 1.5});
  void RemoveRobot(int id);
  SimRobot* Robot(int id);
  const SimRobot* Robot(int id) const;
  const std::map<int, std::unique_ptr<SimRobot>>& robots() const { return robots_; }

  // The goals (posts, back bar, roof) and the outer walls as static colliders (goal.rsg, soccer.rsg).
  void AddFieldObjects(const FieldGeometry& field);

  SimBall& ball() { return *ball_; }
  const SimBall& ball() const { return *ball_; }
  PhysicsWorld& physics() { return physics_; }
  const SimClock& clock() const { return clock_; }

  // One 20 ms cycle of physics. Joint commands set before the call act during this step.
  // A robot (or the ball) whose state became non-finite is rebuilt upright where it was, so the next
  // step cannot abort inside ODE; rebuilt robot ids are reported by recovered().
  void Step();
  const std::vector<int>& recovered() const { return recovered_; }
  std::int64_t recoveries() const { return recoveries_; }

 private:
  PhysicsWorld physics_;
  std::map<int, std::unique_ptr<SimRobot>> robots_;
  std::unique_ptr<SimBall> ball_;
  std::vector<dGeomID> static_geoms_;
  GeomInfo static_info_;
  SimClock clock_;
  int next_robot_id_ = 0;
  std::vector<int> recovered_;
  std::int64_t recoveries_ = 0;
  std::map<int, Eigen::Vector3d> last_good_torso_;

  void RepairNonFinite();
};

}  // namespace nomo::sim
