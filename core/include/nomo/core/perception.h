#pragma once
// One perception message from the server, decoded into SI units (rad, rad/s, m, m/s^2, N).
// Frames: the torso frame for GYR/ACC (x right, y forward, z up, as the server's model frame),
// the foot frame for FRP, the head (camera) frame for vision.

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/game_state.h"
#include "nomo/core/joint_id.h"

namespace nomo {

// Vision measurement of a point relative to the head. Horizontal angle: 0 straight ahead along the
// head's forward axis, positive to the left. Vertical angle: positive up.
struct PolarMeasurement {
  double distance_m = 0.0;
  double horizontal_rad = 0.0;
  double vertical_rad = 0.0;
};

// The NAO camera's view cone, either side of straight ahead, horizontally and vertically
// (naoneckhead.rsg: setViewCones 120 120, halved).
inline constexpr double kViewHalfConeDeg = 60.0;

// The server's polar convention (RestrictedVisionPerceptor), the one definition of it: the head frame
// is the model frame, x right, y forward, z up; horizontal 0 along +y, positive towards -x (left);
// vertical positive up. A template so that the localiser's automatic derivatives use it too;
// `planar_eps` keeps the derivative finite straight above or below the head.
template <typename T>
void HeadToPolar(const T& x, const T& y, const T& z, T& distance, T& horizontal, T& vertical, double planar_eps = 0.0) {
  using std::atan2;
  using std::sqrt;
  const T planar = sqrt(x * x + y * y + T(planar_eps));
  distance = sqrt(planar * planar + z * z);
  horizontal = atan2(-x, y);
  vertical = atan2(z, planar);
}

inline PolarMeasurement HeadToPolar(const Eigen::Vector3d& p_in_head_m) {
  PolarMeasurement m;
  HeadToPolar(p_in_head_m.x(), p_in_head_m.y(), p_in_head_m.z(), m.distance_m, m.horizontal_rad, m.vertical_rad);
  return m;
}

// The inverse: the point in the head frame.
inline Eigen::Vector3d PolarToHead(const PolarMeasurement& m) {
  const double c = std::cos(m.vertical_rad);
  return {-m.distance_m * c * std::sin(m.horizontal_rad), m.distance_m * c * std::cos(m.horizontal_rad),
          m.distance_m * std::sin(m.vertical_rad)};
}

// The 8 fixed landmarks, in the order of FieldGeometry::landmarks.
enum class LandmarkId : std::uint8_t { kF1L, kF2L, kF1R, kF2R, kG1L, kG2L, kG1R, kG2R };
inline constexpr std::size_t kLandmarkCount = 8;
inline constexpr std::array<const char*, kLandmarkCount> kLandmarkNames = {"F1L", "F2L", "F1R", "F2R",
                                                                           "G1L", "G2L", "G1R", "G2R"};

// The body parts a robot is seen by.
enum class BodyPartId : std::uint8_t { kHead, kRLowerArm, kLLowerArm, kRFoot, kLFoot };
inline constexpr std::size_t kSeenBodyPartCount = 5;
inline constexpr std::array<const char*, kSeenBodyPartCount> kSeenBodyPartNames = {"head", "rlowerarm", "llowerarm",
                                                                                   "rfoot", "lfoot"};

struct SeenPlayer {
  std::string team;  // team name as sent by the server
  int id = 0;        // uniform number
  std::array<std::optional<PolarMeasurement>, kSeenBodyPartCount> parts;
};

struct SeenLine {
  PolarMeasurement begin;
  PolarMeasurement end;
};

struct Vision {
  std::array<std::optional<PolarMeasurement>, kLandmarkCount> landmarks;
  std::optional<PolarMeasurement> ball;
  std::vector<SeenPlayer> players;
  std::vector<SeenLine> lines;
};

struct HeardMessage {
  std::string team;                        // team label of the speaker
  double game_time_s = 0.0;
  bool self = false;                       // our own message echoed back
  double direction_rad = 0.0;              // speaker direction in the listener's team frame (if !self)
  std::string message;
};

// Force resistance perceptors: lf, rf and the type-4 toes lf1, rf1.
enum class FootSensorId : std::uint8_t { kLeftFoot, kRightFoot, kLeftToe, kRightToe };
inline constexpr std::size_t kFootSensorCount = 4;
inline constexpr std::array<const char*, kFootSensorCount> kFootSensorNames = {"lf", "rf", "lf1", "rf1"};

struct ForceResistance {
  Eigen::Vector3d centre_in_foot_m = Eigen::Vector3d::Zero();  // force-weighted contact point
  Eigen::Vector3d force_in_foot_n = Eigen::Vector3d::Zero();
};

struct Perception {
  double server_time_s = 0.0;  // `time now`: server time since its start, not game time
  GameState game;
  std::optional<Eigen::Vector3d> gyro_in_torso_rad_s;
  std::optional<Eigen::Vector3d> accel_in_torso_m_s2;  // includes the +9.81 reaction to gravity at rest
  PerJoint<double> joint_angle_rad;
  // Present only while the foot (toe) has ground contact.
  std::array<std::optional<ForceResistance>, kFootSensorCount> force_resistance;
  std::optional<Vision> vision;  // every third cycle
  std::vector<HeardMessage> heard;
  int unknown_perceptors = 0;  // skipped, counted; not an error
};

}  // namespace nomo
