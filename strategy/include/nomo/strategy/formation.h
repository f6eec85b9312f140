#pragma once
// Formations as data, the 2D league's way (config/formations/*.toml): sample ball positions, each
// with the ten field players' spots; the spots for any ball position are interpolated in the
// Delaunay triangle of samples that contains the ball (barycentric weights). A file may give only
// the left half (y >= 0) and ask for its mirror image, with the spots that swap names (left back and
// right back) listed in pairs. The triangulation is Boost.Polygon's Voronoi diagram's dual.
//
// A file is validated on load: every sample and spot inside the field, no two samples at one place
// (mirror images included), no spot in the own penalty area (that is the goalie's, who is not part of
// a formation), and the triangulation covering the whole field; each error names the sample.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"
#include "nomo/core/field.h"

namespace nomo::strategy {

inline constexpr int kFormationSpots = 10;
using FormationSpots = std::array<Eigen::Vector2d, kFormationSpots>;

struct FormationSample {
  Eigen::Vector2d ball_m = Eigen::Vector2d::Zero();  // team frame
  FormationSpots spots{};
  int source_index = 0;   // the [[sample]] of the file it comes from (0-based)
  bool mirrored = false;  // the mirror image of that sample
};

class Formation {
 public:
  // From samples (already mirrored); validated as a file is. `where` names the source in errors.
  static Result<Formation> Create(std::string name, std::vector<std::string> spot_names, std::vector<FormationSample> samples,
                                  const FieldGeometry& field, const std::string& where);

  // The spots for a ball at `ball_m` (team frame; outside the field it is clamped onto it).
  FormationSpots Spots(const Eigen::Vector2d& ball_m) const;

  const std::string& name() const { return name_; }
  const std::vector<std::string>& spot_names() const { return spot_names_; }
  const std::vector<FormationSample>& samples() const { return samples_; }
  // The Delaunay triangles, as indices into samples().
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }

 private:
  // The triangle that contains `p` and its barycentric weights (the nearest one if none does).
  int Locate(const Eigen::Vector2d& p, Eigen::Vector3d& weights) const;

  std::string name_;
  std::vector<std::string> spot_names_;
  std::vector<FormationSample> samples_;
  std::vector<std::array<int, 3>> triangles_;
  FieldGeometry field_;
};

Result<Formation> LoadFormation(const std::string& file, const FieldGeometry& field);

// The Delaunay triangulation of `points` (indices into it), from Boost.Polygon's Voronoi diagram
// (coordinates rounded to 1 mm); cocircular points give a fan of their convex polygon. Fewer than three
// points, or all on a line, give none.
std::vector<std::array<int, 3>> DelaunayTriangles(const std::vector<Eigen::Vector2d>& points);

// Which formation a moment of the game calls for.
enum class Situation : std::uint8_t { kOurKickOff, kTheirKickOff, kAttack, kDefence, kOurSetPiece, kTheirSetPiece };
inline constexpr int kSituationCount = 6;
const char* SituationName(Situation s);  // "kickoff_ours", ... (the file names in config/formations/)

// The team's formations, one per situation, from `dir`/<situation name>.toml.
struct FormationSet {
  std::vector<Formation> by_situation;  // indexed by Situation
  const Formation& Get(Situation s) const { return by_situation[static_cast<std::size_t>(s)]; }
};
Result<FormationSet> LoadFormationSet(const std::string& dir, const FieldGeometry& field);

}  // namespace nomo::strategy
