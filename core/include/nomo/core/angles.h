#pragma once
// SI inside: angles are radians everywhere except at the wire edge and in config files that say so.

#include <cmath>
#include <numbers>

namespace nomo {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle into (-pi, pi].
inline double NormalizeAngle(double rad) {
  if (rad > -kPi && rad <= kPi) return rad;
  // One turn out (most calls: the difference of two normalised angles): the subtraction is exact
  // (Sterbenz), so the result is remainder's to the bit, at a fraction of its cost.
  if (rad > kPi && rad < 3.0 * kPi) return rad - kTwoPi;
  if (rad <= -kPi && rad > -3.0 * kPi) return rad + kTwoPi;
  double wrapped = std::remainder(rad, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += kTwoPi;
  return wrapped;
}

// Signed smallest rotation from `from_rad` to `to_rad`, in (-pi, pi].
inline double AngleDifference(double to_rad, double from_rad) { return NormalizeAngle(to_rad - from_rad); }

}  // namespace nomo
