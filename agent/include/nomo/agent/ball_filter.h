#pragma once
// The ball in world coordinates: a Kalman filter over (x, y, vx, vy) whose motion model is the rolling
// ball of the simulator: the speed decays exponentially, v(t) = v0 exp(-k t), and a ball slower than a
// few cm/s is at rest (ODE auto-disables it). k = 1.06 /s was measured in nomo-sim (a ball rolled at
// 1, 3 and 6 m/s loses 47 % of its speed every 0.6 s, independent of the speed); the test
// BallFilter.PredictsTheSimulatorsRollingBall measures it again.

#include <Eigen/Core>

namespace nomo::agent {

struct BallFilterConfig {
  double rolling_decay_per_s = 1.06;
  double rest_speed_m_s = 0.02;
  double process_accel_sigma_m_s2 = 1.5;   // unmodelled pushes (kicks, robots)
  double measurement_sigma_m = 0.02;       // plus 1 % of the distance
  double measurement_sigma_per_m = 0.01;
  double jump_gate_m = 1.0;                // a measurement this far from the prediction restarts the track
  double jump_gate_sigmas = 3.0;           // ... plus this many of the position's sigmas
  double new_track_speed_sigma_m_s = 2.0;  // a new track's velocity is unknown: this sigma
};

class BallFilter {
 public:
  explicit BallFilter(const BallFilterConfig& config = {}) : config_(config) {}

  void Predict(double dt_s);
  // A measured position with its 2x2 covariance (vision noise and our own pose's uncertainty).
  void Update(const Eigen::Vector2d& position_m, const Eigen::Matrix2d& covariance);
  // Trainer moves, set pieces: the ball is where the rules put it, at rest.
  void Reset(const Eigen::Vector2d& position_m, double sigma_m);
  void Forget() { known_ = false; }

  bool known() const { return known_; }
  Eigen::Vector2d position() const { return x_.head<2>(); }
  Eigen::Vector2d velocity() const { return x_.tail<2>(); }
  Eigen::Matrix2d position_covariance() const { return P_.topLeftCorner<2, 2>(); }
  // Where the ball comes to rest if nothing touches it.
  Eigen::Vector2d RestPosition() const;
  const BallFilterConfig& config() const { return config_; }

 private:
  BallFilterConfig config_;
  bool known_ = false;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
};

}  // namespace nomo::agent
