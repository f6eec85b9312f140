#include "nomo/core/field.h"

#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/core/check.h"
#include "nomo/core/config.h"

namespace nomo {

FieldGeometry MakeFieldGeometry(double length_m, double width_m, double goal_width_m, double goal_depth_m,
                                double goal_height_m, double penalty_length_m, double penalty_width_m,
                                double centre_circle_radius_m, int centre_circle_chords) {
  NOMO_CHECK(length_m > 0.0 && width_m > 0.0 && centre_circle_chords >= 3);
  FieldGeometry f;
  f.length_m = length_m;
  f.width_m = width_m;
  f.goal_width_m = goal_width_m;
  f.goal_depth_m = goal_depth_m;
  f.goal_height_m = goal_height_m;
  f.penalty_length_m = penalty_length_m;
  f.penalty_width_m = penalty_width_m;
  f.centre_circle_radius_m = centre_circle_radius_m;
  f.centre_circle_chords = centre_circle_chords;

  const double hl = f.HalfLength();
  const double hw = f.HalfWidth();
  const double gw = goal_width_m / 2.0;
  // Flags at the corners; goal-post markers at the inner post edge, top of the goal (soccer.rsg, goal.rsg).
  const std::array<Eigen::Vector3d, kLandmarkCount> positions = {
      Eigen::Vector3d(-hl, hw, 0.0),  Eigen::Vector3d(-hl, -hw, 0.0),
      Eigen::Vector3d(hl, hw, 0.0),   Eigen::Vector3d(hl, -hw, 0.0),
      Eigen::Vector3d(-hl, gw, goal_height_m), Eigen::Vector3d(-hl, -gw, goal_height_m),
      Eigen::Vector3d(hl, gw, goal_height_m),  Eigen::Vector3d(hl, -gw, goal_height_m)};
  for (std::size_t i = 0; i < kLandmarkCount; ++i) {
    f.landmarks[i] = Landmark{static_cast<LandmarkId>(i), kLandmarkNames[i], positions[i]};
  }

  using V = Eigen::Vector2d;
  auto add = [&f](V a, V b) { f.lines.push_back(LineSegment{a, b}); };
  add(V(0, -hw), V(0, hw));                        // halfway line
  add(V(-hl, -hw), V(-hl, hw));                    // goal lines
  add(V(hl, -hw), V(hl, hw));
  add(V(hl, hw), V(-hl, hw));                      // touch lines
  add(V(hl, -hw), V(-hl, -hw));
  const double px = hl - penalty_length_m;         // penalty areas
  const double py = f.PenaltyAreaHalfWidth();
  for (double s : {-1.0, 1.0}) {
    add(V(s * px, py), V(s * px, -py));
    add(V(s * px, py), V(s * hl, py));
    add(V(s * px, -py), V(s * hl, -py));
  }
  for (int i = 0; i < centre_circle_chords; ++i) {  // centre circle as chords from angle 0
    const double a0 = kTwoPi * i / centre_circle_chords;
    const double a1 = kTwoPi * (i + 1) / centre_circle_chords;
    add(centre_circle_radius_m * V(std::cos(a0), std::sin(a0)), centre_circle_radius_m * V(std::cos(a1), std::sin(a1)));
  }
  return f;
}

bool FieldGeometry::InPenaltyArea(Side side, const Eigen::Vector2d& p) const {
  const double sign = side == Side::kLeft ? -1.0 : 1.0;
  const double x = sign * p.x();
  return x >= HalfLength() - penalty_length_m && x <= HalfLength() && std::abs(p.y()) <= PenaltyAreaHalfWidth();
}

bool FieldGeometry::InsideField(const Eigen::Vector2d& p) const {
  return std::abs(p.x()) <= HalfLength() && std::abs(p.y()) <= HalfWidth();
}

Result<FieldGeometry> LoadFieldGeometry(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  ConfigTable field = root.Table("field");
  const double length = field.Double("length_m", 1.0, 200.0, 30.0);
  const double width = field.Double("width_m", 1.0, 200.0, 20.0);
  ConfigTable goal = root.Table("goal");
  const double goal_width = goal.Double("width_m", 0.1, width, 2.1);
  const double goal_depth = goal.Double("depth_m", 0.0, 10.0, 0.6);
  const double goal_height = goal.Double("height_m", 0.1, 10.0, 0.8);
  const double bar = goal.Double("bar_thickness_m", 0.001, 1.0, 0.04);
  ConfigTable penalty = root.Table("penalty_area");
  const double penalty_length = penalty.Double("length_m", 0.0, length / 2.0, 1.8);
  const double penalty_width = penalty.Double("width_m", 0.0, width, 3.9);
  if (goal_width + penalty_width > width) penalty.Fail("width_m", "penalty area is wider than the field");
  ConfigTable circle = root.Table("centre_circle");
  const double radius = circle.Double("radius_m", 0.0, std::min(length, width) / 2.0, 2.0);
  const auto chords = static_cast<int>(circle.Int("chords", 3, 360, 10));
  ConfigTable walls = root.Table("walls");
  const double wall_x = walls.Double("x_m", length / 2.0, 1000.0, 24.99);
  const double wall_y = walls.Double("y_m", width / 2.0, 1000.0, 25.0);
  const double wall_h = walls.Double("height_m", 0.01, 100.0, 1.0);
  if (auto status = (*doc)->Finish(); !status) return status.error();
  FieldGeometry f = MakeFieldGeometry(length, width, goal_width, goal_depth, goal_height, penalty_length, penalty_width,
                                      radius, chords);
  f.goal_bar_thickness_m = bar;
  f.wall_x_m = wall_x;
  f.wall_y_m = wall_y;
  f.wall_height_m = wall_h;
  return f;
}

Pose2 WorldFromTeam(Side side) { return side == Side::kLeft ? Pose2() : Pose2(0.0, 0.0, kPi); }

Eigen::Vector2d TeamToWorld(Side side, const Eigen::Vector2d& p) { return side == Side::kLeft ? p : Eigen::Vector2d(-p); }

Eigen::Vector2d WorldToTeam(Side side, const Eigen::Vector2d& p) { return TeamToWorld(side, p); }

}  // namespace nomo
