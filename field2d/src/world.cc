#include "nomo/field2d/world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <set>
#include <cmath>

#include "nomo/core/angles.h"

namespace nomo::field2d {
namespace {

// Box2D holds bodies as rigid discs; a robot's mass only decides who pushes whom.
constexpr float kRobotMassKg = 5.0f;
constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;

b2Vec2 ToB2(const Eigen::Vector2d& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }
Eigen::Vector2d FromB2(const b2Vec2& v) { return Eigen::Vector2d(v.x, v.y); }

bool Finite(const Command2d& c) {
  return std::isfinite(c.forward_m_s) && std::isfinite(c.side_m_s) && std::isfinite(c.turn_rad_s) &&
         (!c.kick_velocity_m_s || c.kick_velocity_m_s->allFinite());
}

}  // namespace

LineCrossing CrossLines(const FieldGeometry& field, const Eigen::Vector2d& before, const Eigen::Vector2d& after) {
  LineCrossing c;
  c.crossing = after;
  const double hl = field.HalfLength(), hw = field.HalfWidth();
  for (double s : {-1.0, 1.0}) {
    if (!(s * before.x() < hl && s * after.x() >= hl)) continue;
    const double u = (s * hl - before.x()) / (after.x() - before.x());
    c.crossing = before + u * (after - before);
    if (std::abs(c.crossing.y()) < field.goal_width_m / 2.0) {
      c.goal_for = s > 0 ? Side::kLeft : Side::kRight;  // into the right goal: the left team scores
    } else {
      c.out = true;
    }
    return c;
  }
  if (std::abs(after.y()) >= hw && std::abs(before.y()) < hw) {
    c.out = true;
    const double u = ((after.y() > 0 ? hw : -hw) - before.y()) / (after.y() - before.y());
    c.crossing = before + u * (after - before);
  }
  return c;
}

struct World2d::Impl {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* ball = nullptr;
  std::vector<b2Body*> robots;
  std::vector<Robot2d> meta;  // side, unum, type and fall timer of each robot body
  double time_s = 0.0;
  Rng rng{1};
  std::set<std::pair<std::size_t, std::size_t>> touching;  // robot pairs in contact after the last step

  void AddStaticBox(double cx, double cy, double hx, double hy) {
    b2BodyDef def;
    def.position.Set(static_cast<float>(cx), static_cast<float>(cy));
    b2Body* body = world.CreateBody(&def);
    b2PolygonShape box;
    box.SetAsBox(static_cast<float>(hx), static_cast<float>(hy));
    body->CreateFixture(&box, 0.0f);
  }
};

World2d::World2d(const FieldGeometry& field, const Field2dModel& model)
    : field_(field), model_(model), impl_(std::make_unique<Impl>()) {
  // The 3D world's static objects, seen from above: each goal's two sides and back (boxes of the bar
  // thickness), and the outer walls.
  const double t = field_.goal_bar_thickness_m;
  const double depth = field_.goal_depth_m;
  for (double s : {-1.0, 1.0}) {
    const double cx = s * (field_.HalfLength() + depth / 2.0);
    for (double side : {-1.0, 1.0}) impl_->AddStaticBox(cx, side * (field_.goal_width_m / 2.0 + t / 2.0), depth / 2.0, t / 2.0);
    impl_->AddStaticBox(cx + s * (depth / 2.0 - t / 2.0), 0.0, t / 2.0, field_.goal_width_m / 2.0 + t);
    impl_->AddStaticBox(s * field_.wall_x_m, 0.0, 0.5, field_.wall_y_m + 0.5);
    impl_->AddStaticBox(0.0, s * field_.wall_y_m, field_.wall_x_m + 0.5, 0.5);
  }
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.bullet = true;  // a fast ball must not tunnel through a post
  impl_->ball = impl_->world.CreateBody(&def);
  b2CircleShape disc;
  disc.m_radius = static_cast<float>(model_.ball.radius_m);
  b2FixtureDef fd;
  fd.shape = &disc;
  fd.density = static_cast<float>(model_.ball.mass_kg / (kPi * model_.ball.radius_m * model_.ball.radius_m));
  fd.restitution = static_cast<float>(model_.ball.restitution);
  fd.friction = 0.0f;
  impl_->ball->CreateFixture(&fd);
}

World2d::~World2d() = default;

void World2d::Reset(const State2d& s) {
  Impl& w = *impl_;
  for (b2Body* b : w.robots) w.world.DestroyBody(b);
  w.robots.clear();
  w.meta = s.robots;
  for (const Robot2d& r : s.robots) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.fixedRotation = true;  // the walk turns the robot, collisions do not
    def.position = ToB2(r.pose.translation());
    def.angle = static_cast<float>(r.pose.heading());
    b2Body* body = w.world.CreateBody(&def);
    b2CircleShape disc;
    const double radius = TypeOf(model_, r.type).radius_m;
    disc.m_radius = static_cast<float>(radius);
    b2FixtureDef fd;
    fd.shape = &disc;
    fd.density = kRobotMassKg / static_cast<float>(kPi * radius * radius);
    fd.restitution = static_cast<float>(model_.ball.restitution);
    fd.friction = 0.0f;
    body->CreateFixture(&fd);
    body->SetLinearVelocity(ToB2(r.velocity_m_s));
    w.robots.push_back(body);
  }
  w.ball->SetTransform(ToB2(s.ball.position_m), 0.0f);
  w.ball->SetLinearVelocity(ToB2(s.ball.velocity_m_s));
  w.ball->SetAwake(true);
  w.time_s = s.time_s;
  w.touching.clear();
}

void World2d::Seed(std::uint64_t seed) { impl_->rng.Seed(seed); }

void World2d::MoveRobot(std::size_t index, const Eigen::Vector2d& position_m) {
  Impl& w = *impl_;
  if (index >= w.robots.size()) return;
  b2Body* body = w.robots[index];
  body->SetTransform(ToB2(position_m), body->GetAngle());
  body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  body->SetAngularVelocity(0.0f);
  body->SetAwake(true);
}

Result<StepEvents> World2d::Step(double dt, const std::vector<Command2d>& commands) {
  Impl& w = *impl_;
  if (commands.size() != w.robots.size()) {
    return Error{"field2d step: " + std::to_string(commands.size()) + " commands for " + std::to_string(w.robots.size()) + " robots"};
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) return Error{"field2d step: dt must be a positive number"};
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (!Finite(commands[i])) return Error{"field2d step: robot " + std::to_string(i) + ": a command is not a finite number; not stepped"};
  }
  StepEvents events;
  const Eigen::Vector2d ball_before = FromB2(w.ball->GetPosition());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    Robot2d& meta = w.meta[i];
    const bool down = meta.fallen_s > 0.0;
    meta.fallen_s = std::max(0.0, meta.fallen_s - dt);
    static const Command2d kIdle{};
    const Command2d& c = down ? kIdle : commands[i];  // a robot on the ground does nothing
    const RobotTypeModel& t = TypeOf(model_, meta.type);
    b2Body* body = w.robots[i];
    const double heading = body->GetAngle();
    const double fwd = std::clamp(c.forward_m_s, -t.max_backward_m_s, t.max_forward_m_s);
    const double side = std::clamp(c.side_m_s, -t.max_side_m_s, t.max_side_m_s);
    const Eigen::Vector2d want(fwd * std::cos(heading) - side * std::sin(heading), fwd * std::sin(heading) + side * std::cos(heading));
    Eigen::Vector2d v = FromB2(body->GetLinearVelocity());
    const Eigen::Vector2d dv = want - v;
    const double max_dv = t.accel_m_s2 * dt;
    v += dv.norm() > max_dv ? Eigen::Vector2d(dv.normalized() * max_dv) : dv;
    body->SetLinearVelocity(ToB2(v));
    const double turn = std::clamp(c.turn_rad_s, -t.max_turn_rad_s, t.max_turn_rad_s);
    // Not turning: the same transform again would only cost Box2D a fixture sync (the angle is a float
    // already in range, so it would come back the same).
    if (turn != 0.0) body->SetTransform(body->GetPosition(), static_cast<float>(NormalizeAngle(heading + turn * dt)));
    if (c.kick_velocity_m_s && (FromB2(w.ball->GetPosition()) - FromB2(body->GetPosition())).norm() <= t.kick_reach_m) {
      w.ball->SetLinearVelocity(ToB2(*c.kick_velocity_m_s));
      w.ball->SetAwake(true);
      events.ball_touched_by.push_back(static_cast<int>(i));
    }
  }
  // The rolling ball slows as the measured roll says over the step, and never reverses.
  const Eigen::Vector2d bv = FromB2(w.ball->GetLinearVelocity());
  const double speed = bv.norm();
  const double next = speed > 0.0 ? Roll(model_.ball, speed, dt).speed_m_s : 0.0;
  w.ball->SetLinearVelocity(next > 0.0 ? ToB2(bv * (next / speed)) : b2Vec2(0.0f, 0.0f));
  w.world.Step(static_cast<float>(dt), kVelocityIterations, kPositionIterations);
  for (b2ContactEdge* e = w.ball->GetContactList(); e; e = e->next) {
    if (!e->contact->IsTouching()) continue;
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      if (e->other == w.robots[i] && std::find(events.ball_touched_by.begin(), events.ball_touched_by.end(), static_cast<int>(i)) ==
                                         events.ball_touched_by.end()) {
        events.ball_touched_by.push_back(static_cast<int>(i));
      }
    }
  }
  // A new contact between two robots fells each of them at the measured rate.
  std::set<std::pair<std::size_t, std::size_t>> touching;
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    for (b2ContactEdge* e = w.robots[i]->GetContactList(); e; e = e->next) {
      if (!e->contact->IsTouching()) continue;
      const auto j = static_cast<std::size_t>(std::find(w.robots.begin(), w.robots.end(), e->other) - w.robots.begin());
      if (j < w.robots.size() && i < j) touching.emplace(i, j);
    }
  }
  for (const auto& [i, j] : touching) {
    if (w.touching.count({i, j})) continue;
    for (std::size_t k : {i, j}) {
      if (w.meta[k].fallen_s <= 0.0 && w.rng.Uniform01() < model_.contacts.fall_rate) {
        w.meta[k].fallen_s = TypeOf(model_, w.meta[k].type).getup_s;
        events.fell.push_back(static_cast<int>(k));
      }
    }
  }
  for (const auto& [i, j] : touching) events.robot_contacts.emplace_back(static_cast<int>(i), static_cast<int>(j));
  w.touching = std::move(touching);
  const LineCrossing crossed = CrossLines(field_, ball_before, FromB2(w.ball->GetPosition()));
  events.goal_for = crossed.goal_for;
  events.ball_out = crossed.out;
  w.time_s += dt;
  return events;
}

State2d World2d::state() const {
  const Impl& w = *impl_;
  State2d s;
  s.time_s = w.time_s;
  s.ball.position_m = FromB2(w.ball->GetPosition());
  s.ball.velocity_m_s = FromB2(w.ball->GetLinearVelocity());
  s.robots.reserve(w.robots.size());
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    Robot2d r = w.meta[i];
    r.pose = Pose2(FromB2(w.robots[i]->GetPosition()), w.robots[i]->GetAngle());
    r.velocity_m_s = FromB2(w.robots[i]->GetLinearVelocity());
    s.robots.push_back(r);
  }
  return s;
}

double World2d::KineticEnergy() const {
  const Impl& w = *impl_;
  double e = 0.5 * model_.ball.mass_kg * FromB2(w.ball->GetLinearVelocity()).squaredNorm();
  for (b2Body* r : w.robots) e += 0.5 * static_cast<double>(r->GetMass()) * FromB2(r->GetLinearVelocity()).squaredNorm();
  return e;
}

}  // namespace nomo::field2d

// Box2D times every b2World::Step for its b2Profile (it reads the clock about eight times a step).
// field2d never reads the profile, and on the VMs this project runs on a clock read costs enough that
// those reads were an eighth of a whole 2D game's time (perf). These definitions take the place of
// the shared library's own: libbox2d calls b2Timer through the PLT, so a program's definitions win at
// load time (ELF symbol interposition) and the profile reads 0 ms. Nothing else in Box2D depends on
// the timer. They live here, beside the world that steps Box2D, so that every program using the
// world links them.
b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }
