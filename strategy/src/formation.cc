#include "nomo/strategy/formation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>

#include <boost/polygon/voronoi.hpp>

#include "nomo/core/config.h"

namespace nomo::strategy {
namespace {

constexpr double kMillimetres = 1000.0;
constexpr double kSamePlaceM = 0.01;  // two samples closer than this are one place

// Barycentric weights of `p` in triangle (a, b, c); a degenerate triangle gives NaNs.
Eigen::Vector3d Barycentric(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d v0 = b - a, v1 = c - a, v2 = p - a;
  const double det = v0.x() * v1.y() - v1.x() * v0.y();
  const double wb = (v2.x() * v1.y() - v1.x() * v2.y()) / det;
  const double wc = (v0.x() * v2.y() - v2.x() * v0.y()) / det;
  return {1.0 - wb - wc, wb, wc};
}

std::string SampleName(const FormationSample& s) {
  return "sample " + std::to_string(s.source_index + 1) + (s.mirrored ? " (its mirror image)" : "");
}

bool InField(const FieldGeometry& field, const Eigen::Vector2d& p) {
  return std::abs(p.x()) <= field.HalfLength() + 1e-9 && std::abs(p.y()) <= field.HalfWidth() + 1e-9;
}

bool InOwnPenaltyArea(const FieldGeometry& field, const Eigen::Vector2d& p) {
  return p.x() < -field.HalfLength() + field.penalty_length_m && std::abs(p.y()) < field.PenaltyAreaHalfWidth();
}

}  // namespace

std::vector<std::array<int, 3>> DelaunayTriangles(const std::vector<Eigen::Vector2d>& points) {
  namespace bp = boost::polygon;
  std::vector<bp::point_data<std::int64_t>> sites;
  sites.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    sites.emplace_back(static_cast<std::int64_t>(std::lround(p.x() * kMillimetres)), static_cast<std::int64_t>(std::lround(p.y() * kMillimetres)));
  }
  bp::voronoi_diagram<double> diagram;
  bp::construct_voronoi(sites.begin(), sites.end(), &diagram);
  // Each Voronoi vertex is equidistant from the sites of the cells around it: those sites are a
  // Delaunay triangle (or, when more than three are cocircular, a convex polygon, fanned).
  std::vector<std::array<int, 3>> triangles;
  for (const auto& vertex : diagram.vertices()) {
    std::vector<int> around;
    const auto* edge = vertex.incident_edge();
    do {
      around.push_back(static_cast<int>(edge->cell()->source_index()));
      edge = edge->rot_next();
    } while (edge != vertex.incident_edge());
    for (std::size_t i = 1; i + 1 < around.size(); ++i) triangles.push_back({around[0], around[i], around[i + 1]});
  }
  return triangles;
}

const char* SituationName(Situation s) {
  switch (s) {
    case Situation::kOurKickOff: return "kickoff_ours";
    case Situation::kTheirKickOff: return "kickoff_theirs";
    case Situation::kAttack: return "attack";
    case Situation::kDefence: return "defence";
    case Situation::kOurSetPiece: return "setpiece_ours";
    case Situation::kTheirSetPiece: return "setpiece_theirs";
  }
  return "?";
}

Result<Formation> Formation::Create(std::string name, std::vector<std::string> spot_names, std::vector<FormationSample> samples,
                                    const FieldGeometry& field, const std::string& where) {
  std::vector<std::string> errors;
  if (spot_names.size() != static_cast<std::size_t>(kFormationSpots)) {
    errors.push_back(where + ": a formation has " + std::to_string(kFormationSpots) + " spots, not " + std::to_string(spot_names.size()));
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const FormationSample& s = samples[i];
    if (!InField(field, s.ball_m)) errors.push_back(where + ": " + SampleName(s) + ": the ball is outside the field");
    for (std::size_t j = 0; j < i; ++j) {
      if ((samples[j].ball_m - s.ball_m).norm() < kSamePlaceM) {
        errors.push_back(where + ": " + SampleName(s) + ": the same ball position as " + SampleName(samples[j]));
      }
    }
    for (int k = 0; k < kFormationSpots && k < static_cast<int>(spot_names.size()); ++k) {
      const Eigen::Vector2d& p = s.spots[static_cast<std::size_t>(k)];
      if (!InField(field, p)) errors.push_back(where + ": " + SampleName(s) + ": spot " + spot_names[static_cast<std::size_t>(k)] + " is outside the field");
      if (InOwnPenaltyArea(field, p)) {
        errors.push_back(where + ": " + SampleName(s) + ": spot " + spot_names[static_cast<std::size_t>(k)] + " is in the own penalty area (the goalie's)");
      }
    }
  }
  Formation f;
  f.name_ = std::move(name);
  f.spot_names_ = std::move(spot_names);
  f.samples_ = std::move(samples);
  f.field_ = field;
  if (errors.empty()) {
    std::vector<Eigen::Vector2d> balls;
    for (const FormationSample& s : f.samples_) balls.push_back(s.ball_m);
    f.triangles_ = DelaunayTriangles(balls);
    // The triangles cover the field if they cover its corners (they tile the samples' convex hull).
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) {
        const Eigen::Vector2d corner(sx * field.HalfLength(), sy * field.HalfWidth());
        Eigen::Vector3d w;
        const int t = f.Locate(corner, w);
        if (t < 0 || w.minCoeff() < -1e-6) {
          char at[64];
          std::snprintf(at, sizeof at, "(%.1f, %.1f)", corner.x(), corner.y());
          errors.push_back(where + ": the samples do not cover the field: no triangle holds the corner " + std::string(at) + "; add a sample there");
        }
      }
    }
  }
  if (!errors.empty()) {
    std::string message;
    for (const std::string& e : errors) message += (message.empty() ? "" : "\n") + e;
    return Error{message};
  }
  return f;
}

int Formation::Locate(const Eigen::Vector2d& p, Eigen::Vector3d& weights) const {
  int best = -1;
  double best_min = -std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto& tri = triangles_[t];
    const Eigen::Vector3d w = Barycentric(p, samples_[static_cast<std::size_t>(tri[0])].ball_m, samples_[static_cast<std::size_t>(tri[1])].ball_m,
                                          samples_[static_cast<std::size_t>(tri[2])].ball_m);
    if (!w.allFinite()) continue;
    if (w.minCoeff() >= 0.0) {
      weights = w;
      return static_cast<int>(t);
    }
    if (w.minCoeff() > best_min) {
      best_min = w.minCoeff();
      best = static_cast<int>(t);
      weights = w;
    }
  }
  return best;
}

FormationSpots Formation::Spots(const Eigen::Vector2d& ball_m) const {
  const Eigen::Vector2d p(std::clamp(ball_m.x(), -field_.HalfLength(), field_.HalfLength()),
                          std::clamp(ball_m.y(), -field_.HalfWidth(), field_.HalfWidth()));
  Eigen::Vector3d w;
  const int t = Locate(p, w);
  FormationSpots out{};
  if (t < 0) return samples_.empty() ? out : samples_.front().spots;
  // Outside every triangle (only by rounding: the field is covered): the nearest, its weights clamped.
  w = w.cwiseMax(0.0);
  w /= w.sum();
  const auto& tri = triangles_[static_cast<std::size_t>(t)];
  for (int k = 0; k < kFormationSpots; ++k) {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    for (int v = 0; v < 3; ++v) s += w[v] * samples_[static_cast<std::size_t>(tri[static_cast<std::size_t>(v)])].spots[static_cast<std::size_t>(k)];
    out[static_cast<std::size_t>(k)] = s;
  }
  return out;
}

Result<Formation> LoadFormation(const std::string& file, const FieldGeometry& field) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  const std::string name = root.String("name");
  const std::vector<std::string> spot_names = root.StringArray("spots");
  const bool mirror = root.Has("mirror") && root.Bool("mirror");
  std::map<std::string, int> index;
  for (std::size_t k = 0; k < spot_names.size(); ++k) {
    if (!index.emplace(spot_names[k], static_cast<int>(k)).second) root.Fail("spots", "spot \"" + spot_names[k] + "\" is named twice");
  }
  if (spot_names.size() != static_cast<std::size_t>(kFormationSpots)) {
    root.Fail("spots", "a formation has " + std::to_string(kFormationSpots) + " spots, not " + std::to_string(spot_names.size()));
  }
  // The mirror image of spot k is spot mirror_of[k] reflected (itself unless paired).
  std::vector<int> mirror_of(spot_names.size());
  for (std::size_t k = 0; k < mirror_of.size(); ++k) mirror_of[k] = static_cast<int>(k);
  if (root.Has("mirror_pairs")) {
    for (const std::string& pair : root.StringArray("mirror_pairs")) {
      const std::size_t slash = pair.find('/');
      const auto a = index.find(pair.substr(0, slash));
      const auto b = slash == std::string::npos ? index.end() : index.find(pair.substr(slash + 1));
      if (a == index.end() || b == index.end()) {
        root.Fail("mirror_pairs", "\"" + pair + "\" is not two spot names as \"left/right\"");
        continue;
      }
      mirror_of[static_cast<std::size_t>(a->second)] = b->second;
      mirror_of[static_cast<std::size_t>(b->second)] = a->second;
    }
  }
  std::vector<FormationSample> samples;
  int source = 0;
  for (ConfigTable t : root.TableArray("sample")) {
    FormationSample s;
    s.source_index = source++;
    s.ball_m = t.Vector2("ball");
    for (std::size_t k = 0; k < spot_names.size() && k < static_cast<std::size_t>(kFormationSpots); ++k) s.spots[k] = t.Vector2(spot_names[k]);
    if (mirror && s.ball_m.y() < 0.0) t.Fail("ball", "with mirror = true the samples are the left half's (y >= 0); the right half is their mirror image");
    samples.push_back(s);
    if (mirror && s.ball_m.y() > kSamePlaceM / 2 && spot_names.size() == static_cast<std::size_t>(kFormationSpots)) {
      FormationSample m = s;
      m.mirrored = true;
      m.ball_m.y() = -s.ball_m.y();
      for (std::size_t k = 0; k < spot_names.size() && k < static_cast<std::size_t>(kFormationSpots); ++k) {
        const Eigen::Vector2d& from = s.spots[static_cast<std::size_t>(mirror_of[k])];
        m.spots[k] = Eigen::Vector2d(from.x(), -from.y());
      }
      samples.push_back(m);
    }
  }
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return Formation::Create(name, spot_names, std::move(samples), field, file);
}

Result<FormationSet> LoadFormationSet(const std::string& dir, const FieldGeometry& field) {
  FormationSet set;
  std::string errors;
  for (int s = 0; s < kSituationCount; ++s) {
    auto f = LoadFormation(dir + "/" + SituationName(static_cast<Situation>(s)) + ".toml", field);
    if (!f) {
      errors += (errors.empty() ? "" : "\n") + f.error().message;
      continue;
    }
    set.by_situation.push_back(std::move(f).value());
  }
  if (!errors.empty()) return Error{errors};
  return set;
}

}  // namespace nomo::strategy
