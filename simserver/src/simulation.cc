#include "nomo/simserver/simulation.h"

namespace nomo::sim {

Simulation::Simulation(const PhysicsConstants& constants, int island_threads) : physics_(constants, island_threads) {
  ball_ = std::make_unique<SimBall>(physics_, Eigen::Vector3d(0.0, 0.0, constants.ball_radius_m));
}

Simulation::~Simulation() {
  for (dGeomID g : static_geoms_) dGeomDestroy(g);
}

void Simulation::AddFieldObjects(const FieldGeometry& f) {
  static_info_.kind = GeomInfo::Kind::kStatic;
  static_info_.surface = kDefaultSurface;  // no contact handler on goals and walls
  auto box = [&](double lx, double ly, double lz, double x, double y, double z) {
    dGeomID g = dCreateBox(physics_.space(), lx, ly, lz);
    dGeomSetPosition(g, x, y, z);
    physics_.SetGeomInfo(g, &static_info_);
    static_geoms_.push_back(g);
  };
  const double t = f.goal_bar_thickness_m;
  const double depth = f.goal_depth_m;
  const double h = f.goal_height_m;
  for (double s : {-1.0, 1.0}) {
    const double cx = s * (f.HalfLength() + depth / 2.0);
    for (double side : {-1.0, 1.0}) box(depth, t, h, cx, side * (f.goal_width_m / 2.0 + t / 2.0), h / 2.0);
    box(t, f.goal_width_m + 2 * t, h, cx + s * (depth / 2.0 - t / 2.0), 0.0, h / 2.0);  // back
    box(depth, f.goal_width_m + 2 * t, t, cx, 0.0, h + t / 2.0);                       // roof
  }
  const double wl = 2 * f.wall_y_m + 1.0;
  for (double s : {-1.0, 1.0}) {
    box(1.0, wl, f.wall_height_m, s * f.wall_x_m, 0.0, 0.0);
    box(wl, 1.0, f.wall_height_m, 0.0, s * f.wall_y_m, 0.0);
  }
}

SimRobot& Simulation::AddRobot(const RobotModel& model, const Eigen::Vector3d& torso) {
  const int id = next_robot_id_++;
  auto robot = std::make_unique<SimRobot>(physics_, model, id, torso);
  SimRobot& ref = *robot;
  robots_.emplace(id, std::move(robot));
  return ref;
}

void Simulation::RemoveRobot(int id) {
  robots_.erase(id);
  last_good_torso_.erase(id);
}

SimRobot* Simulation::Robot(int id) {
  auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : it->second.get();
}

const SimRobot* Simulation::Robot(int id) const {
  auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : it->second.get();
}

void Simulation::RepairNonFinite() {
  for (auto& [id, robot] : robots_) {
    if (robot->Healthy()) {
      last_good_torso_[id] = robot->TorsoPose().translation();
      continue;
    }
    // Rebuild: a fresh robot in the zero pose, upright at its last good position.
    const RobotModel model = robot->model();
    const Eigen::Vector3d at = last_good_torso_.count(id) ? last_good_torso_[id] : Eigen::Vector3d(0, 0, 0.4);
    robot.reset();
    robot = std::make_unique<SimRobot>(physics_, model, id, Eigen::Vector3d(at.x(), at.y(), 1.0));
    robot->Place(Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(at.x(), at.y(), model.LowestPointBelowTorsoM() + 0.02)));
    recovered_.push_back(id);
    ++recoveries_;
  }
  const Eigen::Vector3d b = ball_->Position();
  const Eigen::Vector3d bv = ball_->Velocity();
  if (!b.allFinite() || !bv.allFinite() || bv.norm() > 1000.0) {
    ball_->SetPosition(Eigen::Vector3d(0.0, 0.0, physics_.constants().ball_radius_m));
    ball_->SetVelocity(Eigen::Vector3d::Zero());
    ++recoveries_;
  }
}

void Simulation::Step() {
  const PhysicsConstants& c = physics_.constants();
  recovered_.clear();
  // Before the step too: ODE's collision space asserts on a non-finite position.
  RepairNonFinite();
  for (auto& [id, robot] : robots_) robot->PrePhysics(c.gravity_m_s2, c.step_s);
  ball_->PrePhysics();
  physics_.Step();
  for (auto& [id, robot] : robots_) {
    if (robot->Healthy()) robot->PostPhysics(physics_.sensor_contacts());
  }
  RepairNonFinite();
  clock_.Advance();
}

}  // namespace nomo::sim
