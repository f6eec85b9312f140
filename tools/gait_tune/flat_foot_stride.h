#pragma once
// The fastest flat-foot stride the design's gait family offers a robot type within its Table 1
// ranges, from kinematics alone (loco::AnalyseGaitKinematics): the largest speed the support foot's
// sweep gives the body with every leg joint inside its speed limit. Not a bound on the walk itself:
// tuned walks beat it by up to 1.29x, their joints swinging wider than their targets
// (docs/results/gait_tuning.md has the figures).
//
// Only five of the twelve parameters shape the full-speed stride. omega is taken at its upper bound:
// the trackable speed min(s1 omega, s1 limit / p1) never falls with omega (s1, p1 the sweep speed and
// peak joint rate per unit omega). roll_max is 0: the sway only adds to the roll joints' rates. The
// couplings keep the locked pattern the oscillators start in; alpha0, St and the PD gains only shape the
// start and the tracking. H, alpha_max, h and r are searched on a grid, refined twice around its best.

#include "nomo/core/robot_model.h"
#include "nomo/locomotion/gait_kinematics.h"
#include "nomo/locomotion/walk_parameters.h"

namespace nomo::tune {

struct FlatFootStride {
  loco::WalkParameters best;        // the fastest trackable stride found
  loco::GaitKinematics kinematics;  // of `best`
  double reach_only_m_s = 0.0;  // the same search ignoring the joints' speed limits (largest sweep speed)
  int candidates = 0;           // analysed strides
};

// `steps` grid points per searched parameter (>= 2).
FlatFootStride SearchFastestFlatFootStride(const RobotModel& model, int steps = 12);

}  // namespace nomo::tune
