#pragma once
// The NAO's RestrictedVisionPerceptor (reference section 4a, "Vision"): polar coordinates relative to
// the head, +-60 deg cones, no occlusion, field lines clipped to the view frustum, the real noise
// (distance sigma 0.0965 % of the distance, horizontal 0.1480 deg, vertical 0.1225 deg, applied after
// the visibility test) and one fixed calibration offset per robot (uniform +-5 mm per axis, head frame).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/field.h"
#include "nomo/core/perception.h"
#include "nomo/core/pose3.h"
#include "nomo/core/rng.h"

namespace nomo::sim {

struct VisionNoise {
  bool enabled = true;
  double distance_sigma_fraction = 0.0965 / 100.0;
  double horizontal_sigma_deg = 0.1480;
  double vertical_sigma_deg = 0.1225;
  double calibration_max_m = 0.005;
};

struct VisionLimits {
  double half_cone_deg = kViewHalfConeDeg;
  double min_distance_m = 0.1;
};

// A robot as other cameras see it: its team, uniform and the world positions of the seen parts.
struct VisibleRobot {
  std::string team;
  int unum = 0;
  std::array<Eigen::Vector3d, kSeenBodyPartCount> parts_in_world_m;  // head, rlowerarm, llowerarm, rfoot, lfoot
};

class VisionSensor {
 public:
  // Draws the robot's fixed calibration offset from `rng`.
  VisionSensor(const VisionNoise& noise, const VisionLimits& limits, Rng& rng);

  // What a camera at `T_world_head` sees. `rng` supplies the per-reading noise.
  void See(const Pose3& T_world_head, const FieldGeometry& field, const std::optional<Eigen::Vector3d>& ball_in_world_m,
           const std::vector<VisibleRobot>& robots, Rng& rng, Vision& out) const;

  const Eigen::Vector3d& calibration_offset() const { return calibration_; }

  // Exposed for tests: polar coordinates of a head-frame point, and the frustum clip of a segment.
  static PolarMeasurement ToPolar(const Eigen::Vector3d& rel_in_head_m);
  bool InView(const Eigen::Vector3d& rel_in_head_m) const;
  // Clips the head-frame segment [a, b] to the view pyramid; false if nothing of it is visible.
  bool ClipToFrustum(Eigen::Vector3d& a, Eigen::Vector3d& b) const;

 private:
  PolarMeasurement Measure(const Eigen::Vector3d& rel, Rng& rng) const;

  VisionNoise noise_;
  VisionLimits limits_;
  Eigen::Vector3d calibration_ = Eigen::Vector3d::Zero();
};

}  // namespace nomo::sim
