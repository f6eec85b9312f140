#pragma once
// Soccer field geometry, loaded from config/field.toml. Nothing else in the project hard-codes field
// numbers. World frame: x toward the right team's goal, origin at the centre spot, z up.
// Team frame: the own goal at negative x. The left team's frame is the world frame; the right team's is
// rotated by 180 degrees about z (the server flips both x and y for it: beams, hear directions).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/game_state.h"
#include "nomo/core/perception.h"
#include "nomo/core/pose2.h"

namespace nomo {

struct Landmark {
  LandmarkId id;
  const char* name;
  Eigen::Vector3d position_in_world_m;
};

struct LineSegment {
  Eigen::Vector2d begin_in_world_m;
  Eigen::Vector2d end_in_world_m;
};

struct FieldGeometry {
  double length_m = 0.0;
  double width_m = 0.0;
  double goal_width_m = 0.0;
  double goal_depth_m = 0.0;
  double goal_height_m = 0.0;
  double goal_bar_thickness_m = 0.04;
  double wall_x_m = 24.99;
  double wall_y_m = 25.0;
  double wall_height_m = 1.0;
  double penalty_length_m = 0.0;  // depth of the penalty area from the goal line
  double penalty_width_m = 0.0;   // added to the goal width
  double centre_circle_radius_m = 0.0;
  int centre_circle_chords = 0;

  std::array<Landmark, kLandmarkCount> landmarks{};
  std::vector<LineSegment> lines;  // halfway, goal lines, touch lines, penalty areas, centre circle

  double HalfLength() const { return length_m / 2.0; }
  double HalfWidth() const { return width_m / 2.0; }
  double PenaltyAreaHalfWidth() const { return (goal_width_m + penalty_width_m) / 2.0; }
  // Own penalty area of `side` in world coordinates: |x| in [half length - penalty length, half length].
  bool InPenaltyArea(Side side, const Eigen::Vector2d& point_in_world_m) const;
  bool InsideField(const Eigen::Vector2d& point_in_world_m) const;
};

// Builds the derived geometry (landmarks, lines) from the dimensions, which must be valid.
FieldGeometry MakeFieldGeometry(double length_m, double width_m, double goal_width_m, double goal_depth_m,
                                double goal_height_m, double penalty_length_m, double penalty_width_m,
                                double centre_circle_radius_m, int centre_circle_chords);

Result<FieldGeometry> LoadFieldGeometry(const std::string& file);

// T_world_team: maps team-frame coordinates into the world frame.
Pose2 WorldFromTeam(Side side);
Eigen::Vector2d TeamToWorld(Side side, const Eigen::Vector2d& point_in_team_m);
Eigen::Vector2d WorldToTeam(Side side, const Eigen::Vector2d& point_in_world_m);

}  // namespace nomo
