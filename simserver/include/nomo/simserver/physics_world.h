#pragma once
// One ODE world stepped exactly like rcssserver3d: collide (up to 4 contacts per geom pair, no
// contacts inside a robot, none between bodies joined by a joint), one dWorldStep(0.02), then the
// contact group is emptied. Each world has its own ODE threading implementation, so several worlds
// can be stepped in parallel threads (Debian's ODE is built without thread-local storage).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <ode/ode.h>

#include "nomo/simserver/physics_constants.h"

namespace nomo::sim {

// What a geom is, for contact parameters and for contact bookkeeping (FRP, ball touches).
struct GeomInfo {
  enum class Kind : std::uint8_t { kGround, kRobotPart, kBall, kStatic } kind = Kind::kStatic;
  int robot = -1;        // robot id for robot parts
  int body_index = -1;   // index into the robot model's bodies
  int sensor = -1;       // FootSensorId of a foot/toe with an FRP perceptor, else -1
  ContactSurface surface = kDefaultSurface;
};

// A contact of a foot (or toe) with anything, after the step: force on that body in world frame.
struct SensorContact {
  int robot = -1;
  int sensor = -1;
  dBodyID body = nullptr;
  dVector3 position{};
  dJointFeedback* feedback = nullptr;  // valid until the next step
  bool foot_is_body1 = true;
};

// Two robots in contact in the last step through at least one collider that is not a foot or toe:
// rcssserver3d's AgentCollisionHandler sits on every collider but those, so foot-to-foot contact
// counts neither for touch groups nor for charging (reference 4h). `point_sum_m / points` is the mean
// of the contact points, as the handler keeps it.
struct RobotContact {
  int robot_a = -1;  // robot_a < robot_b
  int robot_b = -1;
  std::array<double, 3> point_sum_m{};
  int points = 0;
};

// A ball-robot contact in the last step (for the referee's touch tracking).
struct BallTouch {
  int robot = -1;
  int body_index = -1;
};

class PhysicsWorld {
 public:
  // `island_threads` > 1 steps independent islands (robots apart from each other, the ball) in
  // parallel with ODE's built-in thread pool. Faster with many robots, but ODE then also splits work
  // inside an island across threads, so results are no longer bit-reproducible run to run.
  explicit PhysicsWorld(const PhysicsConstants& constants = {}, int island_threads = 1);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  dWorldID world() const { return world_; }
  dSpaceID space() const { return space_; }
  const PhysicsConstants& constants() const { return constants_; }

  // A space for one robot: its geoms never collide with each other.
  dSpaceID CreateRobotSpace();
  // Registers what a geom is; the info must stay alive while the geom exists.
  void SetGeomInfo(dGeomID geom, GeomInfo* info) { dGeomSetData(geom, info); }

  // Collision detection plus one world step.
  void Step();

  const std::vector<SensorContact>& sensor_contacts() const { return sensor_contacts_; }
  const std::vector<BallTouch>& ball_touches() const { return ball_touches_; }
  // Pairs of different robots in contact during the last step, one entry per pair.
  const std::vector<RobotContact>& robot_contacts() const { return robot_contacts_; }

 private:
  static void NearCallback(void* data, dGeomID a, dGeomID b);
  void Collide(dGeomID a, dGeomID b);

  PhysicsConstants constants_;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID ground_ = nullptr;
  GeomInfo ground_info_;
  dThreadingImplementationID threading_ = nullptr;
  dThreadingThreadPoolID pool_ = nullptr;
  std::vector<SensorContact> sensor_contacts_;
  std::vector<BallTouch> ball_touches_;
  std::vector<RobotContact> robot_contacts_;
  std::vector<std::unique_ptr<dJointFeedback>> feedback_pool_;
  std::size_t feedback_used_ = 0;
};

}  // namespace nomo::sim
