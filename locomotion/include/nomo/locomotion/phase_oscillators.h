#pragma once
// The three coupled phase oscillators of the NomoFC walk (eq. 1 with the symmetries of eq. 2):
//   dphi_i/dt = omega + sum_j w_ij sin(phi_j - phi_i + dtheta_ij),  i = 1 roll, 2 left leg, 3 right leg,
// with w12 = w21 = w13 = w31, w23 = w32, and the desired offsets: legs in anti-phase, the roll
// oscillator in phase with the right leg (the initial conditions of eq. 5, phi = (0, pi, 0)).
//
// Integrator: classic Runge-Kutta 4 at the 20 ms control step. The right-hand side is smooth and the
// step is a sizeable fraction of a gait period (omega up to 10 rad/s in Table 1, 20 extended: 0.2-0.4 rad per step), where Euler's
// phase error would shift the legs' relative timing; RK4's local error is O(dt^5) for four cheap
// evaluations.

#include <array>

namespace nomo::loco {

class PhaseOscillators {
 public:
  PhaseOscillators(double omega_rad_s, double w12, double w23);
  void Reset(const std::array<double, 3>& phases = {0.0, 3.14159265358979323846, 0.0}) { phi_ = phases; }
  void SetFrequency(double omega_rad_s) { omega_ = omega_rad_s; }
  void SetCouplings(double w12, double w23) {
    w12_ = w12;
    w23_ = w23;
  }
  void Step(double dt_s);
  // Phases wrapped into [0, 2 pi).
  double roll() const { return Wrap(phi_[0]); }
  double left() const { return Wrap(phi_[1]); }
  double right() const { return Wrap(phi_[2]); }
  const std::array<double, 3>& unwrapped() const { return phi_; }
  std::array<double, 3> Derivative(const std::array<double, 3>& phi) const;
  // An angle wrapped into [0, 2 pi).
  static double Wrap(double a);

 private:
  double omega_;
  double w12_, w23_;
  std::array<double, 3> phi_{0.0, 3.14159265358979323846, 0.0};
};

}  // namespace nomo::loco
