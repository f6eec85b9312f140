#include "nomo/agent/ball_filter.h"

#include <cmath>

#include <Eigen/LU>

namespace nomo::agent {

void BallFilter::Predict(double dt) {
  if (!known_) return;
  const double k = config_.rolling_decay_per_s;
  const double decay = std::exp(-k * dt);
  const double travel = (1.0 - decay) / k;  // integral of exp(-k t) over dt
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = travel;
  F(2, 2) = F(3, 3) = decay;
  x_ = F * x_;
  if (x_.tail<2>().norm() < config_.rest_speed_m_s) x_.tail<2>().setZero();
  const double q = config_.process_accel_sigma_m_s2 * config_.process_accel_sigma_m_s2;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt;
  for (int i = 0; i < 2; ++i) {
    Q(i, i) = q * dt4 / 4.0;
    Q(i, i + 2) = Q(i + 2, i) = q * dt3 / 2.0;
    Q(i + 2, i + 2) = q * dt2;
  }
  P_ = F * P_ * F.transpose() + Q;
}

void BallFilter::Update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  if (!known_ || (z - x_.head<2>()).norm() > config_.jump_gate_m + config_.jump_gate_sigmas * std::sqrt(P_.topLeftCorner<2, 2>().trace())) {
    known_ = true;
    x_ << z, 0.0, 0.0;
    P_.setZero();
    P_.topLeftCorner<2, 2>() = R;
    P_(2, 2) = P_(3, 3) = config_.new_track_speed_sigma_m_s * config_.new_track_speed_sigma_m_s;
    return;
  }
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  const Eigen::Matrix2d S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 4, 2> K = P_ * H.transpose() * S.inverse();
  x_ += K * (z - H * x_);
  P_ = (Eigen::Matrix4d::Identity() - K * H) * P_;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

void BallFilter::Reset(const Eigen::Vector2d& position, double sigma) {
  known_ = true;
  x_ << position, 0.0, 0.0;
  P_.setZero();
  P_(0, 0) = P_(1, 1) = sigma * sigma;
  P_(2, 2) = P_(3, 3) = 0.01;
}

Eigen::Vector2d BallFilter::RestPosition() const { return x_.head<2>() + x_.tail<2>() / config_.rolling_decay_per_s; }

}  // namespace nomo::agent
