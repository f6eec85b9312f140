#include "nomo/locomotion/phase_oscillators.h"

#include <cmath>

namespace nomo::loco {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

PhaseOscillators::PhaseOscillators(double omega_rad_s, double w12, double w23) : omega_(omega_rad_s), w12_(w12), w23_(w23) {}

double PhaseOscillators::Wrap(double a) {
  const double w = std::fmod(a, 2.0 * kPi);
  return w < 0 ? w + 2.0 * kPi : w;
}

std::array<double, 3> PhaseOscillators::Derivative(const std::array<double, 3>& p) const {
  // Desired offsets dtheta_ij: the fixed point phi_j - phi_i = -dtheta_ij is stable for w > 0.
  // Left = roll + pi, right = roll, left = right + pi.
  const double d12 = -kPi, d13 = 0.0, d23 = kPi;
  return {omega_ + w12_ * std::sin(p[1] - p[0] + d12) + w12_ * std::sin(p[2] - p[0] + d13),
          omega_ + w12_ * std::sin(p[0] - p[1] - d12) + w23_ * std::sin(p[2] - p[1] + d23),
          omega_ + w12_ * std::sin(p[0] - p[2] - d13) + w23_ * std::sin(p[1] - p[2] - d23)};
}

void PhaseOscillators::Step(double dt) {
  auto add = [](const std::array<double, 3>& a, const std::array<double, 3>& b, double s) {
    return std::array<double, 3>{a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
  };
  const auto k1 = Derivative(phi_);
  const auto k2 = Derivative(add(phi_, k1, dt / 2));
  const auto k3 = Derivative(add(phi_, k2, dt / 2));
  const auto k4 = Derivative(add(phi_, k3, dt));
  for (std::size_t i = 0; i < 3; ++i) phi_[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

}  // namespace nomo::loco
