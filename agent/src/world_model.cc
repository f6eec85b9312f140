#include "nomo/agent/world_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"
#include "nomo/core/sim_clock.h"
#include "nomo/locomotion/kinematics.h"

namespace nomo::agent {

Result<WorldModelConfig> LoadWorldModelConfig(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  WorldModelConfig c;
  c.localizer = ReadLocalizerConfig((*doc)->Root().Table("localizer"));
  ConfigTable b = (*doc)->Root().Table("ball");
  c.ball.rolling_decay_per_s = b.Double("rolling_decay_per_s", 0.0, 100.0, c.ball.rolling_decay_per_s);
  c.ball.rest_speed_m_s = b.Double("rest_speed_m_s", 0.0, 1.0, c.ball.rest_speed_m_s);
  c.ball.process_accel_sigma_m_s2 = b.Double("process_accel_sigma_m_s2", 0.0, 100.0, c.ball.process_accel_sigma_m_s2);
  c.ball.measurement_sigma_m = b.Double("measurement_sigma_m", 1e-4, 1.0, c.ball.measurement_sigma_m);
  c.ball.measurement_sigma_per_m = b.Double("measurement_sigma_per_m", 0.0, 1.0, c.ball.measurement_sigma_per_m);
  c.ball.jump_gate_m = b.Double("jump_gate_m", 0.01, 100.0, c.ball.jump_gate_m);
  c.ball.jump_gate_sigmas = b.Double("jump_gate_sigmas", 0.0, 100.0, c.ball.jump_gate_sigmas);
  c.ball.new_track_speed_sigma_m_s = b.Double("new_track_speed_sigma_m_s", 0.01, 100.0, c.ball.new_track_speed_sigma_m_s);
  ConfigTable team = (*doc)->Root().Table("team");
  c.team.max_age_s = team.Double("max_age_s", 0.0, 60.0, c.team.max_age_s);
  c.team.ball_margin_s = team.Double("ball_margin_s", 0.0, 60.0, c.team.ball_margin_s);
  c.team.ball_sigma_m = team.Double("ball_sigma_m", 0.0, 10.0, c.team.ball_sigma_m);
  ConfigTable q = (*doc)->Root().Table("players");
  c.players.fallen_head_height_m = q.Double("fallen_head_height_m", 0.0, 1.0, c.players.fallen_head_height_m);
  c.players.forget_after_s = q.Double("forget_after_s", 0.1, 600.0, c.players.forget_after_s);
  c.players.velocity_weight = q.Double("velocity_weight", 0.0, 1.0, c.players.velocity_weight);
  ConfigTable s = (*doc)->Root().Table("self");
  c.odometry_sigma_fraction = s.Double("odometry_sigma_fraction", 0.0, 10.0, c.odometry_sigma_fraction);
  c.odometry_sigma_m_per_s = s.Double("odometry_sigma_m_per_s", 0.0, 10.0, c.odometry_sigma_m_per_s);
  c.heading_sigma_rad_per_s = DegToRad(s.Double("heading_sigma_deg_per_s", 0.0, 100.0, RadToDeg(c.heading_sigma_rad_per_s)));
  c.imu_tilt_pull_per_s = s.Double("imu_tilt_pull_per_s", 0.0, 50.0, c.imu_tilt_pull_per_s);
  c.tilt_prior_sigma_rad = DegToRad(s.Double("tilt_prior_sigma_deg", 0.01, 90.0, RadToDeg(c.tilt_prior_sigma_rad)));
  c.height_prior_sigma_m = s.Double("height_prior_sigma_m", 1e-4, 1.0, c.height_prior_sigma_m);
  c.fallen_tilt_prior_sigma_rad = DegToRad(s.Double("fallen_tilt_prior_sigma_deg", 0.01, 90.0, RadToDeg(c.fallen_tilt_prior_sigma_rad)));
  c.fallen_height_prior_sigma_m = s.Double("fallen_height_prior_sigma_m", 0.001, 1.0, c.fallen_height_prior_sigma_m);
  c.fix_max_cost = s.Double("fix_max_cost", 0.1, 1e6, c.fix_max_cost);
  c.kickoff_ball_sigma_m = s.Double("kickoff_ball_sigma_m", 0.0, 5.0, c.kickoff_ball_sigma_m);
  c.lost_position_sigma_m = s.Double("lost_position_sigma_m", 0.01, 100.0, c.lost_position_sigma_m);
  c.lost_heading_sigma_rad = DegToRad(s.Double("lost_heading_sigma_deg", 0.1, 180.0, RadToDeg(c.lost_heading_sigma_rad)));
  c.fix_gate_sigmas = s.Double("fix_gate_sigmas", 1.0, 100.0, c.fix_gate_sigmas);
  c.suspect_fixes_to_relocalise = static_cast<int>(s.Int("suspect_fixes_to_relocalise", 1, 100, c.suspect_fixes_to_relocalise));
  c.beam_position_sigma_m = s.Double("beam_position_sigma_m", 0.0, 10.0, c.beam_position_sigma_m);
  c.beam_heading_sigma_rad = DegToRad(s.Double("beam_heading_sigma_deg", 0.0, 180.0, RadToDeg(c.beam_heading_sigma_rad)));
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return c;
}

namespace {

Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

double Tilt(const Eigen::Matrix3d& R) { return std::acos(std::clamp(R(2, 2), -1.0, 1.0)); }

// Upright torso facing world heading `h` (its +y axis along h).
Eigen::Matrix3d Upright(double h) { return Eigen::AngleAxisd(h - kPi / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

}  // namespace

WorldModel::WorldModel(const FieldGeometry& field, const RobotModel& model, const WorldModelConfig& config, std::string team)
    : field_(field), model_(model), config_(config), team_(std::move(team)), localizer_(field, config.localizer),
      ball_(config.ball),
      players_(config.players) {
  for (std::size_t i = 0; i < model_.bodies.size(); ++i) {
    const std::string& n = model_.bodies[i].name;
    if (n.find("foot") != std::string::npos || n.find("toe") != std::string::npos) foot_bodies_.push_back(static_cast<int>(i));
  }
  head_body_ = model_.BodyIndex("head");
  T_world_torso_ = Pose3(Upright(0.0), Eigen::Vector3d(0, 0, model_.LowestPointBelowTorsoM()));
}

void WorldModel::OnBeam(const Pose2& pose_in_team) {
  const Pose2 w = WorldFromTeam(state_.side) * pose_in_team;
  const double z = T_world_torso_.translation().z() > 0.1 ? T_world_torso_.translation().z() : model_.LowestPointBelowTorsoM();
  T_world_torso_ = Pose3(Upright(w.heading()), Eigen::Vector3d(w.x(), w.y(), z));
  const double sp = config_.beam_position_sigma_m, sh = config_.beam_heading_sigma_rad;
  covariance_ = Eigen::Vector3d(sp * sp, sp * sp, sh * sh).asDiagonal();
  have_pose_ = true;
  suspect_fixes_ = 0;
}

void WorldModel::ForgetPose() {
  have_pose_ = false;
  covariance_ = Eigen::Matrix3d::Identity() * 100.0;
  state_.self.localized = false;
}

double WorldModel::KinematicHeight(const std::vector<Pose3>& bodies) const {
  // The lowest sole corner, with the current tilt: how high the torso stands above the ground.
  const Eigen::Matrix3d R = T_world_torso_.RotationMatrix();
  double lowest = 0.0;
  for (int i : foot_bodies_) {
    const BodyPart& b = model_.bodies[static_cast<std::size_t>(i)];
    const Pose3& T = bodies[static_cast<std::size_t>(i)];
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d c((corner & 1 ? 0.5 : -0.5) * b.box_size_m.x(), (corner & 2 ? 0.5 : -0.5) * b.box_size_m.y(),
                              (corner & 4 ? 0.5 : -0.5) * b.box_size_m.z());
      lowest = std::min(lowest, (R * (T * c)).z());
    }
  }
  return -lowest;
}

void WorldModel::Predict(const Attitude& attitude, const Odometry& odometry, double dt) {
  Eigen::Matrix3d R = T_world_torso_.RotationMatrix();
  if (attitude.valid) {
    // The gyro turns the whole torso (heading included); then the tilt moves towards the attitude's
    // (the smallest rotation that brings its gravity direction to the world's up) at imu_tilt_pull_per_s.
    // Not all the way: the tilt the vision fixes solve for (with the camera's calibration error in it)
    // is the one the next fix is compared with.
    R = R * Exp(attitude.gyro_rad_s * dt);
    const Eigen::Vector3d up = R * attitude.up_in_torso;
    const Eigen::Vector3d axis = up.cross(Eigen::Vector3d::UnitZ());
    const double s = axis.norm();
    if (s > 1e-9) R = Exp(axis / s * std::atan2(s, up.z()) * std::min(1.0, config_.imu_tilt_pull_per_s * dt)) * R;
  }
  const double h = HeadingOfForwardY(R);
  const Eigen::Vector2d fwd(std::cos(h), std::sin(h)), left(-std::sin(h), std::cos(h));
  const Eigen::Vector2d d = (odometry.forward_m_s * fwd + odometry.side_m_s * left) * dt;
  Eigen::Vector3d t = T_world_torso_.translation();
  t.head<2>() += d;
  T_world_torso_ = Pose3(R, t);

  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -d.y();
  F(1, 2) = d.x();
  const double sf = config_.odometry_sigma_fraction * d.norm();
  const double sr = config_.odometry_sigma_m_per_s * dt;
  const double sh = config_.heading_sigma_rad_per_s * dt;
  Eigen::Matrix3d Q = Eigen::Vector3d(sf * sf + sr * sr, sf * sf + sr * sr, sh * sh).asDiagonal();
  covariance_ = F * covariance_ * F.transpose() + Q;
}

void WorldModel::Correct(const Vision& vision, const Pose3& T_torso_head, bool fallen, double time_s) {
  const double height_sigma = fallen ? config_.fallen_height_prior_sigma_m : config_.height_prior_sigma_m;
  const double tilt_sigma = fallen ? config_.fallen_tilt_prior_sigma_rad : config_.tilt_prior_sigma_rad;
  std::optional<Localization> fix;
  if (have_pose_ && !state_.self.lost) {
    PosePrior prior{T_world_torso_, covariance_, height_sigma, tilt_sigma};
    fix = localizer_.Solve(vision, T_torso_head, prior);
    if (fix) {
      // Compare the fix with the prediction: far off repeatedly means the prediction is wrong (pushed,
      // kidnapped, mis-associated lines): relocalise globally.
      const Eigen::Vector3d e(fix->T_world_torso.translation().x() - T_world_torso_.translation().x(),
                              fix->T_world_torso.translation().y() - T_world_torso_.translation().y(),
                              AngleDifference(HeadingOfForwardY(fix->T_world_torso.RotationMatrix()),
                                              HeadingOfForwardY(T_world_torso_.RotationMatrix())));
      const double m2 = e.dot((covariance_ + fix->covariance_xy_yaw).ldlt().solve(e));
      const bool suspect = m2 > config_.fix_gate_sigmas * config_.fix_gate_sigmas || fix->cost > config_.fix_max_cost;
      suspect_fixes_ = suspect ? suspect_fixes_ + 1 : 0;
      if (suspect && suspect_fixes_ < config_.suspect_fixes_to_relocalise) fix.reset();
    }
  }
  if (!have_pose_ || state_.self.lost || suspect_fixes_ >= config_.suspect_fixes_to_relocalise) {
    auto global = localizer_.SolveGlobal(vision, T_torso_head, T_world_torso_, tilt_sigma, height_sigma);
    if (global) {
      fix = global;
      ++relocalisations_;
      suspect_fixes_ = 0;
    }
  }
  if (!fix) return;
  T_world_torso_ = fix->T_world_torso;
  covariance_ = fix->covariance_xy_yaw;
  have_pose_ = true;
  state_.self.localized = true;
  state_.self.last_fix_s = time_s;
  last_fix_ = fix;
}

void WorldModel::TrackBall(const Vision& vision, const Pose3& T_world_head) {
  if (!vision.ball) return;
  const Eigen::Vector3d rel = PolarToHead(*vision.ball);
  const Eigen::Vector2d p = (T_world_head * rel).head<2>();
  const double d = rel.norm();
  const double sm = config_.ball.measurement_sigma_m + config_.ball.measurement_sigma_per_m * d;
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sm * sm + covariance_.topLeftCorner<2, 2>();
  // Our heading's uncertainty moves the ball sideways by d * sigma_heading.
  const Eigen::Vector2d u = (p - T_world_head.translation().head<2>()).normalized();
  const Eigen::Vector2d n(-u.y(), u.x());
  R += covariance_(2, 2) * d * d * n * n.transpose();
  ball_.Update(p, R);
  ball_last_seen_s_ = state_.server_time_s;
}

void WorldModel::TrackPlayers(const Vision& vision, const Pose3& T_world_head, double time_s) {
  for (const SeenPlayer& sp : vision.players) {
    const bool teammate = sp.team == team_;
    if (teammate && sp.id == state_.unum) continue;  // our own arms and feet
    std::array<std::optional<Eigen::Vector3d>, kSeenBodyPartCount> parts;
    for (std::size_t k = 0; k < kSeenBodyPartCount; ++k) {
      if (sp.parts[k]) parts[k] = T_world_head * PolarToHead(*sp.parts[k]);
    }
    players_.Observe(teammate, sp.id, parts, time_s);
  }
  players_.Age(time_s);
}

void WorldModel::OnPlayMode(PlayMode previous, PlayMode now) {
  if (previous == now) return;
  // Where the rules put the ball: the centre for kick-offs (and after goals, before the kick-off).
  switch (now) {
    case PlayMode::kBeforeKickOff:
    case PlayMode::kKickOffLeft:
    case PlayMode::kKickOffRight:
    case PlayMode::kGoalLeft:
    case PlayMode::kGoalRight:
      ball_.Reset(Eigen::Vector2d::Zero(), config_.kickoff_ball_sigma_m);
      break;
    default:
      break;
  }
}

const WorldState& WorldModel::Update(const Perception& p, const Attitude& attitude, const Odometry& odometry) {
  const double dt = last_time_s_ < 0 ? kCycleSeconds : std::clamp(p.server_time_s - last_time_s_, 0.0, 1.0);
  last_time_s_ = p.server_time_s;
  state_.server_time_s = p.server_time_s;
  if (p.game.side) state_.side = *p.game.side;
  if (p.game.unum) state_.unum = *p.game.unum;
  const PlayMode previous = state_.game.play_mode;
  const std::optional<int> unum = state_.game.unum;
  const std::optional<Side> side = state_.game.side;
  state_.game = p.game;
  if (!state_.game.unum) state_.game.unum = unum;
  if (!state_.game.side) state_.game.side = side;
  OnPlayMode(previous, p.game.play_mode);

  const std::vector<Pose3> bodies = loco::ForwardKinematics(model_, p.joint_angle_rad);
  Predict(attitude, odometry, dt);
  const bool fallen = attitude.fallen;
  if (!fallen) {
    Eigen::Vector3d t = T_world_torso_.translation();
    t.z() = KinematicHeight(bodies);
    T_world_torso_ = Pose3(T_world_torso_.rotation(), t);
  }
  ball_.Predict(dt);

  const Pose3 T_torso_head = bodies[static_cast<std::size_t>(head_body_)];
  if (p.vision) {
    Correct(*p.vision, T_torso_head, fallen, p.server_time_s);
    const Pose3 T_world_head = T_world_torso_ * T_torso_head;
    TrackBall(*p.vision, T_world_head);
    TrackPlayers(*p.vision, T_world_head, p.server_time_s);
  }
  state_.self.fallen = fallen;
  HearTeam(p.heard, p.server_time_s);
  Publish(p.server_time_s);
  MergeTeam(p.server_time_s);
  return state_;
}

void WorldModel::HearTeam(const std::vector<HeardMessage>& heard, double time_s) {
  for (const HeardMessage& h : heard) {
    if (h.self || h.team != team_) continue;
    const std::optional<strategy::TeamMessage> m = strategy::DecodeTeamMessage(h.message);
    if (!m) {
      ++bad_team_messages_;
      continue;
    }
    if (state_.unum != 0 && m->unum == state_.unum) continue;
    ++team_messages_heard_;
    heard_[m->unum] = Heard{*m, time_s};
  }
  for (auto it = heard_.begin(); it != heard_.end();) it = time_s - it->second.time_s > config_.team.max_age_s ? heard_.erase(it) : std::next(it);
}

// What team-mates said, where it is newer than what we see: their positions, and the ball when ours is
// unknown or much older than theirs.
void WorldModel::MergeTeam(double time_s) {
  const Heard* freshest_ball = nullptr;
  double freshest_ball_age = 1e9;
  for (const auto& [unum, h] : heard_) {
    const double age = time_s - h.time_s + kCycleSeconds;  // said last cycle
    auto seen = std::find_if(state_.teammates.begin(), state_.teammates.end(), [&](const PlayerState& p) { return p.unum == unum; });
    const double claim_age = h.message.plays_ball ? age : 1e9;
    if (seen != state_.teammates.end()) seen->ball_claim_age_s = claim_age;
    if (seen == state_.teammates.end() || seen->age_s > age) {
      PlayerState p;
      p.unum = unum;
      p.teammate = true;
      p.position_in_team_m = h.message.position_in_team_m;
      p.heading_in_team_rad = h.message.heading_in_team_rad;
      p.fallen = h.message.fallen;
      p.age_s = age;
      p.ball_claim_age_s = claim_age;
      if (seen == state_.teammates.end()) {
        state_.teammates.push_back(p);
      } else {
        *seen = p;
      }
    }
    if (h.message.ball_known && h.message.ball_age_s + age < freshest_ball_age) {
      freshest_ball = &h;
      freshest_ball_age = h.message.ball_age_s + age;
    }
  }
  BallState& b = state_.ball;
  if (freshest_ball && (!b.known || b.age_s > freshest_ball_age + config_.team.ball_margin_s)) {
    b.known = true;
    b.position_in_team_m = freshest_ball->message.ball_in_team_m;
    b.velocity_in_team_m_s.setZero();
    b.position_covariance = Eigen::Matrix2d::Identity() * config_.team.ball_sigma_m * config_.team.ball_sigma_m;
    b.age_s = freshest_ball_age;
    b.distance_m = (b.position_in_team_m - state_.self.pose_in_team.translation()).norm();
  }
}

void WorldModel::Publish(double time_s) {
  const Pose2 T_team_world = WorldFromTeam(state_.side).Inverse();
  const Pose2 self_world = T_world_torso_.ToPose2(Eigen::Vector3d::UnitY());
  SelfState& s = state_.self;
  s.pose_in_team = T_team_world * self_world;
  s.covariance = covariance_;  // a rotation by 0 or 180 deg leaves it unchanged
  s.torso_height_m = T_world_torso_.translation().z();
  s.tilt_rad = Tilt(T_world_torso_.RotationMatrix());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(covariance_.topLeftCorner<2, 2>());
  const double sigma_xy = std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
  s.lost = !have_pose_ || sigma_xy > config_.lost_position_sigma_m ||
           std::sqrt(std::max(0.0, covariance_(2, 2))) > config_.lost_heading_sigma_rad;

  BallState& b = state_.ball;
  b.known = ball_.known();
  if (b.known) {
    b.position_in_team_m = T_team_world * ball_.position();
    b.velocity_in_team_m_s = T_team_world.Rotate(ball_.velocity());
    b.position_covariance = ball_.position_covariance();
    b.age_s = time_s - ball_last_seen_s_;
    b.distance_m = (ball_.position() - self_world.translation()).norm();
  }

  state_.teammates.clear();
  state_.opponents.clear();
  for (const auto& [key, t] : players_.tracks()) {
    PlayerState ps;
    ps.unum = t.unum;
    ps.teammate = t.teammate;
    ps.position_in_team_m = T_team_world * t.position_m;
    ps.velocity_in_team_m_s = T_team_world.Rotate(t.velocity_m_s);
    if (t.heading_rad) ps.heading_in_team_rad = NormalizeAngle(*t.heading_rad + T_team_world.heading());
    ps.fallen = t.fallen;
    ps.age_s = time_s - t.last_seen_s;
    (t.teammate ? state_.teammates : state_.opponents).push_back(ps);
  }
}

}  // namespace nomo::agent
