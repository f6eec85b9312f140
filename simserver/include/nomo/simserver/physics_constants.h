#pragma once
// The real server's physics constants (reference sections 2, 4b, 4c). The simulator reproduces
// rcssserver3d 0.7.3 on ODE 0.16.2; changing any of these changes the behaviour the validation
// experiments in ../shared/traces/physics/ compare against.

namespace nomo::sim {

struct PhysicsConstants {
  double step_s = 0.02;          // one dWorldStep per cycle, no sub-steps
  double gravity_m_s2 = 9.81;
  double world_erp = 0.2;        // ODE default, never set by the server
  double world_cfm = 1e-5;
  double contact_surface_layer_m = 0.001;
  int max_contacts_per_pair = 4;
  // ODE auto-disable with its defaults, switched on by the server (spark.rb).
  bool auto_disable = true;
  double auto_disable_linear = 0.01;
  double auto_disable_angular = 0.01;
  int auto_disable_steps = 10;
  // Every robot body: DragController, force = -0.01 v, torque = -0.01 w.
  double body_linear_drag = 0.01;
  double body_angular_drag = 0.01;
  // Hinges (hingejoint.rsg).
  double joint_fmax_nm = 10.0;
  double joint_cfm = 1e-8;
  double joint_stop_cfm = 1e-8;
  double joint_stop_erp = 0.8;
  double joint_fudge_factor = 1e-5;
  double joint_bounce = 1.0;
  // Ball (naosoccersim.rb, ball.rsg).
  double ball_radius_m = 0.042;
  double ball_mass_kg = 0.026;
  double ball_linear_drag = 0.01;
  double ball_angular_drag = 0.00005;
};

// A collider's contact surface; a pair combines two of these (odecontactjointhandler.cpp): a mode
// enabled on both sides is averaged, on one side taken from that side, else off. mu is infinite
// everywhere, so sliding happens only through force-dependent slip.
struct ContactSurface {
  bool soft_erp_on = false;
  double soft_erp = 0.0;
  bool soft_cfm_on = false;
  double soft_cfm = 0.0;
  bool slip_on = false;
  double slip = 0.0;
  bool bounce_on = false;
  double bounce = 0.0;
  double bounce_vel_m_s = 0.0;
};

inline constexpr ContactSurface kRobotSurface{true, 0.6, true, 1e-4, true, 5e-3, false, 0.0, 0.0};
// soccer.rsg: (setContactSlip 0.1 0.1) is rejected (two args) so the default 5e-3 stays; the soft CFM
// value is set without enabling the mode.
inline constexpr ContactSurface kGroundSurface{true, 0.2, false, 0.0, true, 5e-3, false, 0.0, 0.0};
inline constexpr ContactSurface kBallSurface{true, 0.5, true, 0.05, true, 0.6, true, 0.8, 0.8};
// Colliders without a handler (goal posts, bars, walls): ODE handler defaults.
inline constexpr ContactSurface kDefaultSurface{false, 0.0, false, 0.0, false, 0.0, true, 0.8, 2.0};

ContactSurface Combine(const ContactSurface& a, const ContactSurface& b);

}  // namespace nomo::sim
