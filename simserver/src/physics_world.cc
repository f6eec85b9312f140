#include "nomo/simserver/physics_world.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <mutex>

#include "nomo/core/check.h"

namespace nomo::sim {

ContactSurface Combine(const ContactSurface& a, const ContactSurface& b) {
  ContactSurface c;
  auto mix = [](bool on_a, double va, bool on_b, double vb, bool& on, double& v) {
    on = on_a || on_b;
    v = on_a && on_b ? (va + vb) / 2.0 : (on_a ? va : (on_b ? vb : 0.0));
  };
  mix(a.soft_erp_on, a.soft_erp, b.soft_erp_on, b.soft_erp, c.soft_erp_on, c.soft_erp);
  mix(a.soft_cfm_on, a.soft_cfm, b.soft_cfm_on, b.soft_cfm, c.soft_cfm_on, c.soft_cfm);
  mix(a.slip_on, a.slip, b.slip_on, b.slip, c.slip_on, c.slip);
  mix(a.bounce_on, a.bounce, b.bounce_on, b.bounce, c.bounce_on, c.bounce);
  double unused = 0.0;
  bool unused_on = false;
  mix(a.bounce_on, a.bounce_vel_m_s, b.bounce_on, b.bounce_vel_m_s, unused_on, unused);
  c.bounce_vel_m_s = unused;
  return c;
}

namespace {

std::atomic<long> g_ode_messages{0};

// ODE's non-fatal messages (e.g. "LCP internal error, s <= 0" on a degenerate contact configuration)
// are counted, and printed once per 1000, instead of flooding stderr.
void OdeMessage(int num, const char* msg, va_list ap) {
  const long n = ++g_ode_messages;
  if (n == 1 || n % 1000 == 0) {
    std::fprintf(stderr, "nomo-sim: ODE message %d (%ld so far): ", num, n);
    std::vfprintf(stderr, msg, ap);
    std::fprintf(stderr, "\n");
  }
}

void InitOdeOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    dSetMessageHandler(&OdeMessage);
  });
}

}  // namespace

PhysicsWorld::PhysicsWorld(const PhysicsConstants& constants, int island_threads) : constants_(constants) {
  InitOdeOnce();
  // Each thread that steps a world needs ODE's per-thread data; harmless when already allocated.
  dAllocateODEDataForThread(dAllocateMaskAll);
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -constants_.gravity_m_s2);
  dWorldSetERP(world_, constants_.world_erp);
  dWorldSetCFM(world_, constants_.world_cfm);
  dWorldSetContactSurfaceLayer(world_, constants_.contact_surface_layer_m);
  dWorldSetAutoDisableFlag(world_, constants_.auto_disable ? 1 : 0);
  dWorldSetAutoDisableLinearThreshold(world_, constants_.auto_disable_linear);
  dWorldSetAutoDisableAngularThreshold(world_, constants_.auto_disable_angular);
  dWorldSetAutoDisableSteps(world_, constants_.auto_disable_steps);
  dWorldSetAutoDisableTime(world_, 0);
  dWorldSetAutoDisableAverageSamplesCount(world_, 1);
  if (island_threads > 1) {
    threading_ = dThreadingAllocateMultiThreadedImplementation();
    pool_ = dThreadingAllocateThreadPool(static_cast<unsigned>(island_threads), 0, dAllocateFlagBasicData, nullptr);
    dThreadingThreadPoolServeMultiThreadedImplementation(pool_, threading_);
    dWorldSetStepIslandsProcessingMaxThreadCount(world_, static_cast<unsigned>(island_threads));
  } else {
    threading_ = dThreadingAllocateSelfThreadedImplementation();
  }
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);
  space_ = dHashSpaceCreate(nullptr);
  contacts_ = dJointGroupCreate(0);
  ground_ = dCreatePlane(space_, 0, 0, 1, 0);
  ground_info_.kind = GeomInfo::Kind::kGround;
  ground_info_.surface = kGroundSurface;
  dGeomSetData(ground_, &ground_info_);
}

PhysicsWorld::~PhysicsWorld() {
  dJointGroupDestroy(contacts_);
  // Robots and the ball destroy their own geoms and spaces before the world goes.
  dGeomDestroy(ground_);
  dSpaceDestroy(space_);
  if (pool_) {
    dThreadingImplementationShutdownProcessing(threading_);
    dThreadingFreeThreadPool(pool_);
  }
  dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
  dThreadingFreeImplementation(threading_);
  dWorldDestroy(world_);
}

dSpaceID PhysicsWorld::CreateRobotSpace() {
  dSpaceID s = dSimpleSpaceCreate(space_);
  dSpaceSetCleanup(s, 0);  // the robot destroys its geoms itself
  return s;
}

void PhysicsWorld::NearCallback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<PhysicsWorld*>(data);
  if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
    // Robot spaces collide with everything else, never with themselves (disableInnerCollision).
    dSpaceCollide2(a, b, data, &PhysicsWorld::NearCallback);
    return;
  }
  self->Collide(a, b);
}

void PhysicsWorld::Collide(dGeomID a, dGeomID b) {
  const dBodyID ba = dGeomGetBody(a);
  const dBodyID bb = dGeomGetBody(b);
  if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
  const auto* ia = static_cast<const GeomInfo*>(dGeomGetData(a));
  const auto* ib = static_cast<const GeomInfo*>(dGeomGetData(b));
  if (!ia || !ib) return;
  if (ia->kind == GeomInfo::Kind::kRobotPart && ib->kind == GeomInfo::Kind::kRobotPart && ia->robot == ib->robot) {
    return;
  }
  std::array<dContact, 4> contact{};
  const int max_contacts = std::min<int>(constants_.max_contacts_per_pair, static_cast<int>(contact.size()));
  const int n = dCollide(a, b, max_contacts, &contact[0].geom, sizeof(dContact));
  if (n <= 0) return;
  const ContactSurface s = Combine(ia->surface, ib->surface);
  const bool ball_robot = (ia->kind == GeomInfo::Kind::kBall && ib->kind == GeomInfo::Kind::kRobotPart) ||
                          (ib->kind == GeomInfo::Kind::kBall && ia->kind == GeomInfo::Kind::kRobotPart);
  if (ia->kind == GeomInfo::Kind::kRobotPart && ib->kind == GeomInfo::Kind::kRobotPart && (ia->sensor < 0 || ib->sensor < 0)) {
    const int lo = std::min(ia->robot, ib->robot);
    const int hi = std::max(ia->robot, ib->robot);
    auto it = std::find_if(robot_contacts_.begin(), robot_contacts_.end(),
                           [&](const RobotContact& c) { return c.robot_a == lo && c.robot_b == hi; });
    if (it == robot_contacts_.end()) it = robot_contacts_.insert(robot_contacts_.end(), RobotContact{lo, hi, {}, 0});
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) it->point_sum_m[static_cast<std::size_t>(k)] += contact[static_cast<std::size_t>(i)].geom.pos[k];
    }
    it->points += n;
  }
  if (ball_robot) {
    const GeomInfo* robot_geom = ia->kind == GeomInfo::Kind::kRobotPart ? ia : ib;
    ball_touches_.push_back(BallTouch{robot_geom->robot, robot_geom->body_index});
  }
  for (int i = 0; i < n; ++i) {
    dContact& c = contact[static_cast<std::size_t>(i)];
    c.surface.mode = 0;
    c.surface.mu = dInfinity;
    if (s.soft_erp_on) {
      c.surface.mode |= dContactSoftERP;
      c.surface.soft_erp = s.soft_erp;
    }
    if (s.soft_cfm_on) {
      c.surface.mode |= dContactSoftCFM;
      c.surface.soft_cfm = s.soft_cfm;
    }
    if (s.slip_on) {
      c.surface.mode |= dContactSlip1 | dContactSlip2;
      c.surface.slip1 = s.slip;
      c.surface.slip2 = s.slip;
    }
    if (s.bounce_on) {
      c.surface.mode |= dContactBounce;
      c.surface.bounce = s.bounce;
      c.surface.bounce_vel = s.bounce_vel_m_s;
    }
    dJointID j = dJointCreateContact(world_, contacts_, &c);
    dJointAttach(j, ba, bb);
    // Foot and toe contacts carry force feedback for the FRP perceptors.
    const bool a_sensor = ia->sensor >= 0;
    const bool b_sensor = ib->sensor >= 0;
    if (a_sensor || b_sensor) {
      if (feedback_used_ == feedback_pool_.size()) feedback_pool_.push_back(std::make_unique<dJointFeedback>());
      dJointFeedback* fb = feedback_pool_[feedback_used_++].get();
      *fb = dJointFeedback{};  // a joint of a disabled island is not stepped and leaves it untouched
      dJointSetFeedback(j, fb);
      for (int side = 0; side < 2; ++side) {
        const GeomInfo* info = side == 0 ? ia : ib;
        if (info->sensor < 0) continue;
        SensorContact sc;
        sc.robot = info->robot;
        sc.sensor = info->sensor;
        sc.body = side == 0 ? ba : bb;
        sc.position[0] = c.geom.pos[0];
        sc.position[1] = c.geom.pos[1];
        sc.position[2] = c.geom.pos[2];
        sc.feedback = fb;
        sc.foot_is_body1 = side == 0;
        sensor_contacts_.push_back(sc);
      }
    }
  }
}

void PhysicsWorld::Step() {
  sensor_contacts_.clear();
  ball_touches_.clear();
  robot_contacts_.clear();
  feedback_used_ = 0;
  dSpaceCollide(space_, this, &PhysicsWorld::NearCallback);
  dWorldStep(world_, constants_.step_s);
  // Feedback is read by the caller (FRP) before the next Step; the joints themselves can go now.
  dJointGroupEmpty(contacts_);
}

}  // namespace nomo::sim
