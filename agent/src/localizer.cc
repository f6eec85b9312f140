#include "nomo/agent/localizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "nomo/core/angles.h"
#include "nomo/core/config.h"

namespace nomo::agent {

LocalizerConfig ReadLocalizerConfig(ConfigTable t) {
  LocalizerConfig c;
  c.distance_sigma_fraction = t.Double("distance_sigma_percent", 0.0, 10.0, c.distance_sigma_fraction * 100.0) / 100.0;
  c.horizontal_sigma_rad = DegToRad(t.Double("horizontal_sigma_deg", 0.0, 10.0, RadToDeg(c.horizontal_sigma_rad)));
  c.vertical_sigma_rad = DegToRad(t.Double("vertical_sigma_deg", 0.0, 10.0, RadToDeg(c.vertical_sigma_rad)));
  c.calibration_sigma_m = t.Double("calibration_sigma_m", 0.0, 0.1, c.calibration_sigma_m);
  c.line_point_sigma_m = t.Double("line_point_sigma_m", 1e-4, 1.0, c.line_point_sigma_m);
  c.line_point_sigma_per_m = t.Double("line_point_sigma_per_m", 0.0, 1.0, c.line_point_sigma_per_m);
  c.line_robust_scale = t.Double("line_robust_scale", 0.1, 100.0, c.line_robust_scale);
  c.association_gate_m = t.Double("association_gate_m", 0.01, 10.0, c.association_gate_m);
  c.clip_margin_deg = t.Double("clip_margin_deg", 0.0, 30.0, c.clip_margin_deg);
  c.max_iterations = static_cast<int>(t.Int("max_iterations", 1, 1000, c.max_iterations));
  c.association_rounds = static_cast<int>(t.Int("association_rounds", 1, 10, c.association_rounds));
  c.global_heading_hypotheses = static_cast<int>(t.Int("global_heading_hypotheses", 4, 360, c.global_heading_hypotheses));
  return c;
}

Result<LocalizerConfig> LoadLocalizerConfig(const std::string& file) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  LocalizerConfig c = ReadLocalizerConfig((*doc)->Root().Table("localizer"));
  if (auto st = (*doc)->Finish(); !st) return st.error();
  return c;
}

double HeadingOfForwardY(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d f = R.col(1);
  return std::atan2(f.y(), f.x());
}

namespace {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// The fixed part of one solve: the orientation the rotation increment is applied to, and the head's
// pose on the torso. Parameters: delta (world-frame rotation increment, angle-axis) and the torso
// position t: R_world_torso = Exp(delta) R0.
struct Frames {
  Eigen::Matrix3d R0;
  Eigen::Matrix3d R_torso_head;
  Eigen::Vector3d t_torso_head;
};

template <typename T>
Vec3<T> WorldToHead(const Frames& f, const T* delta, const T* t, const Eigen::Vector3d& p_world) {
  const T q[3] = {T(p_world.x()) - t[0], T(p_world.y()) - t[1], T(p_world.z()) - t[2]};
  const T neg[3] = {-delta[0], -delta[1], -delta[2]};
  T r[3];
  ceres::AngleAxisRotatePoint(neg, q, r);
  const Vec3<T> p_torso = f.R0.transpose().cast<T>() * Vec3<T>(r[0], r[1], r[2]);
  return f.R_torso_head.transpose().cast<T>() * (p_torso - f.t_torso_head.cast<T>());
}

template <typename T>
Vec3<T> HeadToWorld(const Frames& f, const T* delta, const T* t, const Eigen::Vector3d& p_head) {
  const Eigen::Vector3d p0 = f.R0 * (f.R_torso_head * p_head + f.t_torso_head);
  const T q[3] = {T(p0.x()), T(p0.y()), T(p0.z())};
  T r[3];
  ceres::AngleAxisRotatePoint(delta, q, r);
  return {r[0] + t[0], r[1] + t[1], r[2] + t[2]};
}

struct LandmarkCost {
  const Frames* frames;
  Eigen::Vector3d landmark_in_world;
  PolarMeasurement measured;
  double sigma_d, sigma_h, sigma_v;

  template <typename T>
  bool operator()(const T* delta, const T* t, T* r) const {
    const Vec3<T> p = WorldToHead(*frames, delta, t, landmark_in_world);
    using std::atan2, std::sin, std::cos;
    T d, h, v;
    HeadToPolar(p.x(), p.y(), p.z(), d, h, v, 1e-12);
    const T dh = h - T(measured.horizontal_rad);
    r[0] = (d - T(measured.distance_m)) / T(sigma_d);
    r[1] = atan2(sin(dh), cos(dh)) / T(sigma_h);
    r[2] = (v - T(measured.vertical_rad)) / T(sigma_v);
    return true;
  }
};

// A seen line point on the ground somewhere along a known segment's line (clipped end points).
struct LinePointCost {
  const Frames* frames;
  Eigen::Vector3d point_in_head;
  Eigen::Vector2d line_point, line_normal;
  double sigma;

  template <typename T>
  bool operator()(const T* delta, const T* t, T* r) const {
    const Vec3<T> w = HeadToWorld(*frames, delta, t, point_in_head);
    r[0] = ((w.x() - T(line_point.x())) * T(line_normal.x()) + (w.y() - T(line_point.y())) * T(line_normal.y())) / T(sigma);
    r[1] = w.z() / T(sigma);
    return true;
  }
};

// A seen true end point of a segment.
struct LineEndCost {
  const Frames* frames;
  Eigen::Vector3d point_in_head;
  Eigen::Vector2d end;
  double sigma;

  template <typename T>
  bool operator()(const T* delta, const T* t, T* r) const {
    const Vec3<T> w = HeadToWorld(*frames, delta, t, point_in_head);
    r[0] = (w.x() - T(end.x())) / T(sigma);
    r[1] = (w.y() - T(end.y())) / T(sigma);
    r[2] = w.z() / T(sigma);
    return true;
  }
};

struct PriorCost {
  Eigen::Vector3d t0;
  Eigen::Matrix3d sqrt_info_xy_yaw;  // L^T with L L^T = covariance^-1
  double tilt_sigma, height_sigma;

  template <typename T>
  bool operator()(const T* delta, const T* t, T* r) const {
    const Vec3<T> e(t[0] - T(t0.x()), t[1] - T(t0.y()), delta[2]);
    const Vec3<T> w = sqrt_info_xy_yaw.cast<T>() * e;
    r[0] = w[0];
    r[1] = w[1];
    r[2] = w[2];
    r[3] = delta[0] / T(tilt_sigma);
    r[4] = delta[1] / T(tilt_sigma);
    r[5] = (t[2] - T(t0.z())) / T(height_sigma);
    return true;
  }
};

double SegmentDistance(const Eigen::Vector2d& p, const LineSegment& s) {
  const Eigen::Vector2d ab = s.end_in_world_m - s.begin_in_world_m;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - s.begin_in_world_m).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (s.begin_in_world_m + u * ab - p).norm();
}

Eigen::Matrix3d RotationFromAngleAxis(const double* delta) {
  Eigen::Matrix3d R;
  ceres::AngleAxisToRotationMatrix(delta, ceres::ColumnMajorAdapter3x3(R.data()));
  return R;
}

struct LineMatch {
  int segment = -1;
  bool use_begin = false, use_end = false;
  bool operator==(const LineMatch&) const = default;
};

struct SolveState {
  Frames frames;
  double delta[3] = {0, 0, 0};
  double t[3] = {0, 0, 0};
};

}  // namespace

Localizer::Localizer(const FieldGeometry& field, const LocalizerConfig& config) : field_(field), config_(config) {}

namespace {

class Solver {
 public:
  Solver(const FieldGeometry& field, const LocalizerConfig& c, const Vision& vision) : field_(field), c_(c), vision_(vision) {}

  // Refines `s` in place; returns nullopt if there was nothing to solve with.
  std::optional<Localization> Run(SolveState& s, const PosePrior& prior) {
    const Eigen::Vector3d t0 = prior.T_world_torso.translation();
    Eigen::Matrix3d info = prior.covariance_xy_yaw.inverse();
    if (!info.allFinite()) info = Eigen::Matrix3d::Identity() * 1e-6;
    const Eigen::Matrix3d sqrt_info = Eigen::LLT<Eigen::Matrix3d>(info).matrixL().transpose();

    std::vector<LineMatch> association;
    Localization out;
    for (int round = 0; round < c_.association_rounds; ++round) {
      std::vector<LineMatch> next = Associate(s, round > 1);
      const bool same = next == association;
      association = std::move(next);
      if (round > 0 && same) break;

      ceres::Problem::Options po;
      po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
      po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
      ceres::Problem problem(po);
      problem.AddParameterBlock(s.delta, 3);
      problem.AddParameterBlock(s.t, 3);
      std::vector<ceres::ResidualBlockId> measurement_blocks, line_blocks;
      out.landmarks = AddLandmarks(problem, s, measurement_blocks);
      out.line_points = AddLines(problem, s, association, measurement_blocks, line_blocks);
      if (out.landmarks == 0 && out.line_points < 3) return std::nullopt;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 6, 3, 3>(
                                   new PriorCost{t0, sqrt_info, prior.tilt_sigma_rad, prior.height_sigma_m}),
                               nullptr, s.delta, s.t);

      ceres::Solver::Options so;
      so.linear_solver_type = ceres::DENSE_QR;
      so.max_num_iterations = c_.max_iterations;
      so.function_tolerance = 1e-8;
      so.gradient_tolerance = 1e-10;
      so.parameter_tolerance = 1e-9;
      so.num_threads = 1;
      so.logging_type = ceres::SILENT;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      out.iterations += static_cast<int>(summary.iterations.size());

      if (round + 1 == c_.association_rounds || Associate(s, round > 0) == association) {
        Finish(problem, s, measurement_blocks, line_blocks, out);
        break;
      }
    }
    return out;
  }

 private:
  int AddLandmarks(ceres::Problem& problem, const SolveState& s, std::vector<ceres::ResidualBlockId>& blocks) {
    int n = 0;
    for (std::size_t i = 0; i < kLandmarkCount; ++i) {
      const auto& m = vision_.landmarks[i];
      if (!m) continue;
      const double d = m->distance_m;
      const double rounding = 0.01 / std::sqrt(12.0);
      const double sd = std::hypot(c_.distance_sigma_fraction * d, rounding, c_.calibration_sigma_m);
      const double angular_calibration = c_.calibration_sigma_m / std::max(d, 0.1);
      const double angular_rounding = DegToRad(0.01) / std::sqrt(12.0);
      const double sh = std::hypot(c_.horizontal_sigma_rad, angular_calibration, angular_rounding);
      const double sv = std::hypot(c_.vertical_sigma_rad, angular_calibration, angular_rounding);
      blocks.push_back(problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<LandmarkCost, 3, 3, 3>(
              new LandmarkCost{&s.frames, field_.landmarks[i].position_in_world_m, *m, sd, sh, sv}),
          nullptr, const_cast<double*>(s.delta), const_cast<double*>(s.t)));
      ++n;
    }
    return n;
  }

  double PointSigma(const Eigen::Vector3d& p_head) const { return c_.line_point_sigma_m + c_.line_point_sigma_per_m * p_head.norm(); }

  // An end point near the edge of the view pyramid was (probably) produced by the frustum clip.
  bool Clipped(const PolarMeasurement& m) const {
    const Eigen::Vector3d p = PolarToHead(m);
    const double limit = std::tan(DegToRad(kViewHalfConeDeg - c_.clip_margin_deg));
    if (p.y() <= 1e-6) return true;
    return std::abs(p.x()) / p.y() > limit || std::abs(p.z()) / p.y() > limit;
  }

  int AddLines(ceres::Problem& problem, const SolveState& s, const std::vector<LineMatch>& association,
               std::vector<ceres::ResidualBlockId>& blocks, std::vector<ceres::ResidualBlockId>& line_blocks) {
    int n = 0;
    for (std::size_t i = 0; i < vision_.lines.size(); ++i) {
      const LineMatch& match = association[i];
      if (match.segment < 0) continue;
      const LineSegment& seg = field_.lines[static_cast<std::size_t>(match.segment)];
      const Eigen::Vector2d dir = (seg.end_in_world_m - seg.begin_in_world_m).normalized();
      const Eigen::Vector2d normal(-dir.y(), dir.x());
      for (int k = 0; k < 2; ++k) {
        if (!(k == 0 ? match.use_begin : match.use_end)) continue;
        const PolarMeasurement* m = k == 0 ? &vision_.lines[i].begin : &vision_.lines[i].end;
        const Eigen::Vector3d p_head = PolarToHead(*m);
        const double sigma = PointSigma(p_head);
        auto* loss = new ceres::CauchyLoss(c_.line_robust_scale);
        ceres::ResidualBlockId id;
        std::optional<Eigen::Vector2d> end;
        if (!Clipped(*m)) {
          const Eigen::Vector2d w = HeadToWorld(s.frames, s.delta, s.t, p_head).head<2>();
          for (const Eigen::Vector2d& e : {seg.begin_in_world_m, seg.end_in_world_m}) {
            if ((w - e).norm() < c_.association_gate_m) end = e;
          }
        }
        if (end) {
          id = problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineEndCost, 3, 3, 3>(
                                            new LineEndCost{&s.frames, p_head, *end, sigma}),
                                        loss, const_cast<double*>(s.delta), const_cast<double*>(s.t));
        } else {
          id = problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LinePointCost, 2, 3, 3>(
                                            new LinePointCost{&s.frames, p_head, seg.begin_in_world_m, normal, sigma}),
                                        loss, const_cast<double*>(s.delta), const_cast<double*>(s.t));
        }
        blocks.push_back(id);
        line_blocks.push_back(id);
        ++n;
      }
    }
    return n;
  }

  // Each seen line against the segment its end points lie closest to under the current pose; then each
  // end point on its own: in the first round within the association gate (the prior may be off by
  // decimetres), later within a few sigmas of the solved pose, so that a stray point is dropped rather
  // than argued with.
  std::vector<LineMatch> Associate(const SolveState& s, bool refined) const {
    std::vector<LineMatch> out(vision_.lines.size());
    for (std::size_t i = 0; i < vision_.lines.size(); ++i) {
      const Eigen::Vector3d a_head = PolarToHead(vision_.lines[i].begin);
      const Eigen::Vector3d b_head = PolarToHead(vision_.lines[i].end);
      const Eigen::Vector2d a = HeadToWorld(s.frames, s.delta, s.t, a_head).head<2>();
      const Eigen::Vector2d b = HeadToWorld(s.frames, s.delta, s.t, b_head).head<2>();
      const double gate_a = Gate(a_head, refined), gate_b = Gate(b_head, refined);
      double best = std::numeric_limits<double>::infinity();
      LineMatch m;
      for (std::size_t j = 0; j < field_.lines.size(); ++j) {
        const double da = SegmentDistance(a, field_.lines[j]), db = SegmentDistance(b, field_.lines[j]);
        // Both ends on the segment, or one clearly on it and the other stray.
        const bool both = refined ? da <= gate_a && db <= gate_b : da + db <= gate_a + gate_b;
        const double cost = both ? da + db : std::min(da, db) + 4.0 * std::max(gate_a, gate_b);
        if (cost < best && (both || da <= gate_a || db <= gate_b)) {
          best = cost;
          m.segment = static_cast<int>(j);
          m.use_begin = both || da <= gate_a;
          m.use_end = both || db <= gate_b;
        }
      }
      out[i] = m;
    }
    return out;
  }

  double Gate(const Eigen::Vector3d& p_head, bool refined) const {
    if (refined) return std::max(6.0 * PointSigma(p_head), 0.15);
    return c_.association_gate_m + 0.05 * p_head.norm();
  }

  void Finish(ceres::Problem& problem, const SolveState& s, const std::vector<ceres::ResidualBlockId>& measurement_blocks,
              const std::vector<ceres::ResidualBlockId>& line_blocks, Localization& out) const {
    const Eigen::Matrix3d R = RotationFromAngleAxis(s.delta) * s.frames.R0;
    out.T_world_torso = Pose3(R, Eigen::Vector3d(s.t[0], s.t[1], s.t[2]));

    // Covariance from the Gauss-Newton normal matrix of everything (prior included).
    ceres::Problem::EvaluateOptions all;
    all.parameter_blocks = {const_cast<double*>(s.delta), const_cast<double*>(s.t)};
    ceres::CRSMatrix jac;
    problem.Evaluate(all, nullptr, nullptr, nullptr, &jac);
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    for (int row = 0; row < jac.num_rows; ++row) {
      for (int a = jac.rows[static_cast<std::size_t>(row)]; a < jac.rows[static_cast<std::size_t>(row) + 1]; ++a) {
        for (int b = jac.rows[static_cast<std::size_t>(row)]; b < jac.rows[static_cast<std::size_t>(row) + 1]; ++b) {
          JtJ(jac.cols[static_cast<std::size_t>(a)], jac.cols[static_cast<std::size_t>(b)]) +=
              jac.values[static_cast<std::size_t>(a)] * jac.values[static_cast<std::size_t>(b)];
        }
      }
    }
    const Eigen::Matrix<double, 6, 6> cov = JtJ.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
    const int idx[3] = {3, 4, 2};  // x, y, yaw (delta z)
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) out.covariance_xy_yaw(i, j) = cov(idx[i], idx[j]);
    }

    ceres::Problem::EvaluateOptions meas;
    meas.residual_blocks = measurement_blocks;
    meas.apply_loss_function = false;
    std::vector<double> residuals;
    double cost = 0.0;
    problem.Evaluate(meas, &cost, &residuals, nullptr, nullptr);
    out.cost = residuals.empty() ? 0.0 : 2.0 * cost / static_cast<double>(residuals.size());

    out.line_outliers = 0;
    for (ceres::ResidualBlockId id : line_blocks) {
      double r[3] = {0, 0, 0};
      const ceres::CostFunction* f = problem.GetCostFunctionForResidualBlock(id);
      double block_cost = 0.0;
      problem.EvaluateResidualBlock(id, false, &block_cost, r, nullptr);
      double worst = 0.0;
      for (int k = 0; k < f->num_residuals(); ++k) worst = std::max(worst, std::abs(r[k]));
      if (worst > 4.0) ++out.line_outliers;
    }
  }

  const FieldGeometry& field_;
  const LocalizerConfig& c_;
  const Vision& vision_;
};

SolveState StartFrom(const Pose3& T_world_torso, const Pose3& T_torso_head) {
  SolveState s;
  s.frames.R0 = T_world_torso.RotationMatrix();
  s.frames.R_torso_head = T_torso_head.RotationMatrix();
  s.frames.t_torso_head = T_torso_head.translation();
  const Eigen::Vector3d t = T_world_torso.translation();
  s.t[0] = t.x();
  s.t[1] = t.y();
  s.t[2] = t.z();
  return s;
}

}  // namespace

std::optional<Localization> Localizer::Solve(const Vision& vision, const Pose3& T_torso_head, const PosePrior& prior) const {
  SolveState s = StartFrom(prior.T_world_torso, T_torso_head);
  Solver solver(field_, config_, vision);
  return solver.Run(s, prior);
}

std::optional<Localization> Localizer::SolveGlobal(const Vision& vision, const Pose3& T_torso_head, const Pose3& tilt_and_height,
                                                   double tilt_sigma_rad, double height_sigma_m) const {
  const Eigen::Matrix3d R_tilt = tilt_and_height.RotationMatrix();
  const double yaw_now = HeadingOfForwardY(R_tilt);
  const double z = tilt_and_height.translation().z();
  auto yaw_rotation = [&](double heading) -> Eigen::Matrix3d {
    return Eigen::AngleAxisd(heading - yaw_now, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_tilt;
  };

  // Seen landmarks as (world position, position relative to the torso rotated by the tilt only).
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> seen;
  for (std::size_t i = 0; i < kLandmarkCount; ++i) {
    if (!vision.landmarks[i]) continue;
    const Eigen::Vector3d p_torso = T_torso_head * PolarToHead(*vision.landmarks[i]);
    const Eigen::Vector3d v = yaw_rotation(0.0) * p_torso;
    seen.emplace_back(field_.landmarks[i].position_in_world_m.head<2>(), v.head<2>());
  }
  if (seen.empty()) return std::nullopt;

  std::vector<Pose3> hypotheses;
  if (seen.size() >= 2) {
    // 2-D Procrustes: the heading that best rotates the relative vectors onto the world offsets.
    Eigen::Vector2d mw = Eigen::Vector2d::Zero(), mv = Eigen::Vector2d::Zero();
    for (const auto& [w, v] : seen) {
      mw += w;
      mv += v;
    }
    mw /= static_cast<double>(seen.size());
    mv /= static_cast<double>(seen.size());
    double dot = 0.0, cross = 0.0;
    for (const auto& [w, v] : seen) {
      const Eigen::Vector2d a = v - mv, b = w - mw;
      dot += a.dot(b);
      cross += a.x() * b.y() - a.y() * b.x();
    }
    const double heading = std::atan2(cross, dot);
    const Eigen::Vector2d t = mw - Eigen::Rotation2Dd(heading) * mv;
    hypotheses.emplace_back(yaw_rotation(heading), Eigen::Vector3d(t.x(), t.y(), z));
  } else {
    for (int k = 0; k < config_.global_heading_hypotheses; ++k) {
      const double heading = kTwoPi * k / config_.global_heading_hypotheses;
      const Eigen::Vector2d t = seen[0].first - Eigen::Rotation2Dd(heading) * seen[0].second;
      hypotheses.emplace_back(yaw_rotation(heading), Eigen::Vector3d(t.x(), t.y(), z));
    }
  }

  std::vector<Localization> results;
  for (const Pose3& h : hypotheses) {
    PosePrior prior;
    prior.T_world_torso = h;
    prior.covariance_xy_yaw = Eigen::Vector3d(100.0, 100.0, 100.0).asDiagonal();
    prior.tilt_sigma_rad = tilt_sigma_rad;
    prior.height_sigma_m = height_sigma_m;
    SolveState s = StartFrom(h, T_torso_head);
    Solver solver(field_, config_, vision);
    auto r = solver.Run(s, prior);
    if (r && field_.InsideField(r->T_world_torso.translation().head<2>() * 0.9)) results.push_back(*r);
  }
  if (results.empty()) return std::nullopt;
  // Explaining more measurements counts: the cost per residual plus a penalty per unexplained line.
  auto score = [&](const Localization& l) {
    const int unexplained = 2 * static_cast<int>(vision.lines.size()) - (l.line_points - l.line_outliers);
    return l.cost + 5.0 * unexplained;
  };
  std::sort(results.begin(), results.end(), [&](const Localization& a, const Localization& b) { return score(a) < score(b); });
  const Localization& best = results.front();
  for (std::size_t k = 1; k < results.size(); ++k) {
    const double apart = (results[k].T_world_torso.translation() - best.T_world_torso.translation()).head<2>().norm();
    if (apart > 0.5 && score(results[k]) < 1.5 * score(best) + 1.0) return std::nullopt;  // ambiguous
  }
  if (seen.size() == 1 && best.line_points - best.line_outliers < 2) return std::nullopt;
  return best;
}

}  // namespace nomo::agent
