#pragma once
// Self-localisation from one vision frame: a Ceres nonlinear least-squares solve for the torso's pose
// in the world from the named landmarks (flags, goal posts: polar measurements weighted by the real
// noise model, reference section 4a) and the field lines (each seen end point against its associated
// segment), with a prior from the previous estimate and odometry, and a robust loss on the lines.
//
// Why the full 6-DoF torso pose and not x, y, heading alone: the camera sits 0.5-0.6 m above the
// ground on a torso that sways by several degrees while walking and has any orientation after a fall.
// A fixed tilt from kinematics would put every near line point off by tilt x range (1 deg at 3 m is
// 5 cm), which is more than the whole error budget. So height and tilt are solved too, but with soft
// priors (kinematic height, gyro-propagated tilt): with few observations the priors hold them and the
// problem stays well posed; with many, vision corrects them. The rotation is parameterised as a small
// world-frame rotation about the prior orientation, so there is no gimbal singularity when the robot
// lies on its back and looks at the sky.

#include <optional>

#include <Eigen/Core>

#include "nomo/core/config.h"
#include "nomo/core/error.h"
#include "nomo/core/field.h"
#include "nomo/core/perception.h"
#include "nomo/core/pose2.h"
#include "nomo/core/pose3.h"

namespace nomo::agent {

struct LocalizerConfig {
  // Vision noise (reference 4a) plus the wire's two-decimal rounding and the fixed calibration offset.
  double distance_sigma_fraction = 0.0965 / 100.0;
  double horizontal_sigma_rad = 0.1480 * 0.017453292519943295;
  double vertical_sigma_rad = 0.1225 * 0.017453292519943295;
  double calibration_sigma_m = 0.003;          // U(-5, 5) mm per axis
  double line_point_sigma_m = 0.01;            // a line end point on the field, constant part
  double line_point_sigma_per_m = 0.004;       // ... growing with distance
  double line_robust_scale = 2.0;              // Cauchy loss scale, in sigmas
  double association_gate_m = 0.8;             // mean end point distance to accept a line match
  double clip_margin_deg = 1.5;                // end points this close to the view cone's edge are clipped
  int max_iterations = 25;
  int association_rounds = 4;
  int global_heading_hypotheses = 36;          // one landmark and no usable prior
};

// The [localizer] table of a config file (config/worldmodel.toml); errors are recorded in its document.
LocalizerConfig ReadLocalizerConfig(ConfigTable table);
Result<LocalizerConfig> LoadLocalizerConfig(const std::string& file);

// What the solve starts from: the predicted torso pose and how sure we are of it.
struct PosePrior {
  Pose3 T_world_torso;
  Eigen::Matrix3d covariance_xy_yaw = Eigen::Matrix3d::Identity();  // world x, y, heading
  double height_sigma_m = 0.03;
  double tilt_sigma_rad = 0.05;
};

struct Localization {
  Pose3 T_world_torso;
  Eigen::Matrix3d covariance_xy_yaw = Eigen::Matrix3d::Identity();
  int landmarks = 0;
  int line_points = 0;      // end points used (associated)
  int line_outliers = 0;    // associated end points with a residual > 4 sigma after the solve
  double cost = 0.0;        // final cost without the prior, per measurement residual
  int iterations = 0;
};

class Localizer {
 public:
  explicit Localizer(const FieldGeometry& field, const LocalizerConfig& config = {});

  // `T_torso_head` from the head joints (FK). Needs at least one landmark or two lines; else nullopt.
  std::optional<Localization> Solve(const Vision& vision, const Pose3& T_torso_head, const PosePrior& prior) const;

  // Without a usable x, y, heading prior (start, lost): only tilt and height are trusted. Hypotheses
  // from the landmarks (two or more fix the heading; one gives a ring of headings) are each refined and
  // the cheapest wins; nullopt if nothing is seen or two far-apart hypotheses explain the view
  // equally well (then the caller keeps its prior).
  std::optional<Localization> SolveGlobal(const Vision& vision, const Pose3& T_torso_head, const Pose3& tilt_and_height_prior,
                                          double tilt_sigma_rad, double height_sigma_m) const;

  const FieldGeometry& field() const { return field_; }
  const LocalizerConfig& config() const { return config_; }

 private:
  FieldGeometry field_;
  LocalizerConfig config_;
};

// World heading of a frame whose forward axis is +y (the torso's and the head's).
double HeadingOfForwardY(const Eigen::Matrix3d& R_world_frame);

}  // namespace nomo::agent
