#include "flat_foot_stride.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "nomo/core/angles.h"

namespace nomo::tune {
namespace {

constexpr std::size_t kSearched = 4;  // H, alpha_max (fraction of its range), h, r; unit coordinates

loco::WalkParameters Candidate(const loco::WalkParameterRanges& ranges, const std::array<double, kSearched>& u) {
  loco::WalkParameters p;
  p.omega_rad_s = 10.0;
  p.w12 = 0.5;
  p.w23 = 0.5;
  p.roll_max_rad = 0.0;
  p.H_m = ranges.leg_m * (0.5 + 0.5 * u[0]);
  p.alpha_max_m = u[1] * ranges.Upper(p)[3];
  p.alpha0_m = 0.0;
  p.step_increment_m = p.alpha_max_m;
  p.h_m = u[2] * ranges.leg_m / 2.0;
  p.r_rad = DegToRad(30.0) * u[3];
  return p;
}

}  // namespace

FlatFootStride SearchFastestFlatFootStride(const RobotModel& model, int steps) {
  steps = std::max(steps, 2);
  const loco::WalkParameterRanges ranges(model.Legs());
  FlatFootStride out;
  std::array<double, kSearched> centre{0.5, 0.5, 0.5, 0.5};
  double half_width = 0.5;
  out.kinematics.trackable_speed_m_s = -1.0;  // below any stride's
  for (int pass = 0; pass < 3; ++pass) {
    std::array<double, kSearched> best_u = centre;
    // Every grid point of the box centre +- half_width (clipped to [0,1]).
    long total = 1;
    for (std::size_t d = 0; d < kSearched; ++d) total *= steps;
    for (long index = 0; index < total; ++index) {
      std::array<double, kSearched> u{};
      long rest = index;
      for (std::size_t d = 0; d < kSearched; ++d) {
        const double t = static_cast<double>(rest % steps) / (steps - 1);
        rest /= steps;
        u[d] = std::clamp(centre[d] - half_width + 2.0 * half_width * t, 0.0, 1.0);
      }
      const loco::WalkParameters p = Candidate(ranges, u);
      const loco::GaitKinematics g = loco::AnalyseGaitKinematics(model, p);
      ++out.candidates;
      out.reach_only_m_s = std::max(out.reach_only_m_s, g.sweep_speed_m_s);
      if (g.trackable_speed_m_s > out.kinematics.trackable_speed_m_s) {
        best_u = u;
        out.best = p;
        out.kinematics = g;
      }
    }
    centre = best_u;
    half_width = 2.0 * half_width / (steps - 1);  // the neighbouring grid points
  }
  return out;
}

}  // namespace nomo::tune
