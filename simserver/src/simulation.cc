#include "nomo/simserver/simulation.h"

namespace nomo::sim {

Simulation::Simulation(const PhysicsConstants& constants, int island_threads) : physics_(constants, island_threads) {
  ball_ = std::make_unique<SimBall>(physics_, Eigen::Vector3d(0.0, 0.0, constants.ball_radius_m));
}

SimRobot& Simulation::AddRobot(const RobotModel& model, const Eigen::Vector3d& torso) {
  const int id = next_robot_id_++;
  auto robot = std::make_unique<SimRobot>(physics_, model, id, torso);
  SimRobot& ref = *robot;
  robots_.emplace(id, std::move(robot));
  return ref;
}

void Simulation::RemoveRobot(int id) { robots_.erase(id); }

SimRobot* Simulation::Robot(int id) {
  auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : it->second.get();
}

void Simulation::Step() {
  const PhysicsConstants& c = physics_.constants();
  for (auto& [id, robot] : robots_) robot->PrePhysics(c.gravity_m_s2, c.step_s);
  ball_->PrePhysics();
  physics_.Step();
  for (auto& [id, robot] : robots_) robot->PostPhysics(physics_.sensor_contacts());
  clock_.Advance();
}

}  // namespace nomo::sim
