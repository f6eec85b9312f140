// Formations: the Delaunay triangulation against the empty-circle property, the interpolation at and
// between samples, mirroring, and every validation error of a file.

#include "nomo/strategy/formation.h"

#include <cstdio>
#include <fstream>
#include <random>

#include <Eigen/LU>

#include <gtest/gtest.h>

#include "strategy_fixture.h"

namespace nomo::strategy {
namespace {

using testing::StrategyFixture;

// Whether d lies strictly inside the circumcircle of (a, b, c).
bool InCircumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  Eigen::Matrix3d m;
  m << a.x() - d.x(), a.y() - d.y(), (a - d).squaredNorm(), b.x() - d.x(), b.y() - d.y(), (b - d).squaredNorm(), c.x() - d.x(),
      c.y() - d.y(), (c - d).squaredNorm();
  const double orient = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  return m.determinant() * (orient > 0 ? 1.0 : -1.0) > 1e-6;
}

double Area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

TEST(DelaunayTest, RandomPointsGiveEmptyCircumcirclesThatTileTheHull) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < 40; ++i) p.emplace_back(u(rng), u(rng));
  // The corners of the square, so the hull is known: its area is 400.
  for (const double x : {-10.0, 10.0}) {
    for (const double y : {-10.0, 10.0}) p.emplace_back(x, y);
  }
  const auto tris = DelaunayTriangles(p);
  ASSERT_FALSE(tris.empty());
  double area = 0.0;
  for (const auto& t : tris) {
    const auto &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
    area += Area(a, b, c);
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (static_cast<int>(k) == t[0] || static_cast<int>(k) == t[1] || static_cast<int>(k) == t[2]) continue;
      EXPECT_FALSE(InCircumcircle(a, b, c, p[k])) << "point " << k << " inside a triangle's circumcircle";
    }
  }
  EXPECT_NEAR(area, 400.0, 1e-3);
}

TEST(DelaunayTest, AGridOfCocircularPointsIsTiledWithoutGaps) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) p.emplace_back(2.0 * i, 3.0 * j);
  }
  double area = 0.0;
  for (const auto& t : DelaunayTriangles(p)) area += Area(p[t[0]], p[t[1]], p[t[2]]);
  EXPECT_NEAR(area, 6.0 * 6.0, 1e-6);
}

TEST(DelaunayTest, TooFewOrCollinearPointsGiveNoTriangles) {
  EXPECT_TRUE(DelaunayTriangles({}).empty());
  EXPECT_TRUE(DelaunayTriangles({{0, 0}, {1, 0}}).empty());
  EXPECT_TRUE(DelaunayTriangles({{0, 0}, {1, 0}, {2, 0}, {3, 0}}).empty());
}

class FormationTest : public StrategyFixture {
 protected:
  std::string Write(const std::string& text) {
    // One file per test: ctest runs the tests of this file side by side.
    const std::string file = ::testing::TempDir() + "/formation_test_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml";
    std::ofstream(file) << text;
    return file;
  }
  // A file whose spots are the ball's position plus a per-spot offset at every sample, so the
  // interpolation must reproduce that linear map exactly.
  static std::string LinearFile(bool mirror, const std::string& extra_samples = "") {
    std::string t = "name = \"test\"\nspots = [\"a\",\"b\",\"c\",\"d\",\"e\",\"f\",\"g\",\"h\",\"i\",\"j\"]\n";
    t += mirror ? "mirror = true\nmirror_pairs = [\"a/b\"]\n" : "";
    const std::vector<double> ys = mirror ? std::vector<double>{0.0, 10.0} : std::vector<double>{-10.0, 0.0, 10.0};
    for (const double x : {-15.0, 0.0, 15.0}) {
      for (const double y : ys) {
        t += "[[sample]]\nball = [" + std::to_string(x) + ", " + std::to_string(y) + "]\n";
        for (int k = 0; k < 10; ++k) {
          // a and b mirror each other: a sits 1 m to the left of the ball's x/2, b 1 m to the right.
          const double sx = x / 2.0, sy = y / 2.0 + (k == 0 ? 1.0 : k == 1 ? -1.0 : 0.1 * k);
          t += std::string(1, static_cast<char>('a' + k)) + " = [" + std::to_string(sx) + ", " + std::to_string(sy) + "]\n";
        }
      }
    }
    return t + extra_samples;
  }
};

TEST_F(FormationTest, InterpolatesALinearFormationExactlyAnywhere) {
  auto f = LoadFormation(Write(LinearFile(false)), field_);
  ASSERT_TRUE(f) << f.error().message;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-15, 15), uy(-10, 10);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d ball(ux(rng), uy(rng));
    const FormationSpots s = f->Spots(ball);
    EXPECT_NEAR(s[0].x(), ball.x() / 2, 1e-9);
    EXPECT_NEAR(s[0].y(), ball.y() / 2 + 1.0, 1e-9);
    EXPECT_NEAR(s[9].y(), ball.y() / 2 + 0.9, 1e-9);
  }
  // Outside the field the ball is clamped onto it.
  EXPECT_NEAR(f->Spots({20.0, 0.0})[0].x(), 7.5, 1e-9);
}

TEST_F(FormationTest, AtASampleTheSpotsAreTheSamples) {
  auto f = LoadFormation(std::string(NOMO_CONFIG_DIR) + "/formations/attack.toml", field_);
  ASSERT_TRUE(f) << f.error().message;
  for (const FormationSample& s : f->samples()) {
    const FormationSpots spots = f->Spots(s.ball_m);
    for (int k = 0; k < kFormationSpots; ++k) EXPECT_LT((spots[k] - s.spots[k]).norm(), 1e-9) << f->spot_names()[k];
  }
}

TEST_F(FormationTest, MirroringSwapsThePairedSpots) {
  auto f = LoadFormation(Write(LinearFile(true)), field_);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->samples().size(), 9u);  // six given (three on the axis), three mirror images
  // a and b swap: a at ball y = -10 is the reflection of b at y = +10, -(5 - 1) = -4 (which the
  // linear map's a gives too, -5 + 1), and b there is a's reflection, -(5 + 1).
  const FormationSpots s = f->Spots({0.0, -10.0});
  EXPECT_NEAR(s[0].y(), -4.0, 1e-9);
  EXPECT_NEAR(s[1].y(), -6.0, 1e-9);
  // An unpaired spot is its own mirror: c at y = -10 is the reflection of c at +10, -(5 + 0.2).
  EXPECT_NEAR(s[2].y(), -5.2, 1e-9);
}

TEST_F(FormationTest, EveryShippedFormationLoads) {
  auto set = LoadFormationSet(std::string(NOMO_CONFIG_DIR) + "/formations", field_);
  ASSERT_TRUE(set) << set.error().message;
  EXPECT_EQ(set->by_situation.size(), static_cast<std::size_t>(kSituationCount));
}

struct BadFile {
  const char* what;
  std::string extra;     // appended samples
  bool mirror;
  const char* message;   // part of the expected error
};

TEST_F(FormationTest, ABadFileIsRefusedNamingTheSample) {
  const std::string spots = "a = [0,0]\nb = [0,1]\nc = [0,2]\nd = [0,3]\ne = [0,4]\nf = [0,5]\ng = [0,6]\nh = [0,7]\ni = [0,8]\nj = [0,9]\n";
  const std::vector<BadFile> cases = {
      {"ball off the field", "[[sample]]\nball = [16.0, 0.0]\n" + spots, false, "sample 10: the ball is outside the field"},
      {"duplicate", "[[sample]]\nball = [0.0, 0.0]\n" + spots, false, "sample 10: the same ball position as sample 5"},
      {"spot in the own area", "[[sample]]\nball = [5.0, 5.0]\n" + std::string("a = [-14.0, 0.0]\n") + spots.substr(10), false,
       "sample 10: spot a is in the own penalty area"},
      {"spot off the field", "[[sample]]\nball = [5.0, 5.0]\n" + std::string("a = [0.0, 12.0]\n") + spots.substr(10), false,
       "sample 10: spot a is outside the field"},
      {"mirror with y < 0", "[[sample]]\nball = [5.0, -5.0]\n" + spots, true, "with mirror = true"},
      {"missing spot", "[[sample]]\nball = [5.0, 5.0]\n" + spots.substr(10), false, "sample[9].a"},
  };
  for (const BadFile& c : cases) {
    auto f = LoadFormation(Write(LinearFile(c.mirror, c.extra)), field_);
    ASSERT_FALSE(f) << c.what;
    EXPECT_NE(f.error().message.find(c.message), std::string::npos) << c.what << ": " << f.error().message;
  }
}

TEST_F(FormationTest, SamplesThatLeaveACornerUncoveredAreRefused) {
  std::string t = "name = \"x\"\nspots = [\"a\",\"b\",\"c\",\"d\",\"e\",\"f\",\"g\",\"h\",\"i\",\"j\"]\n";
  for (const auto& b : {std::pair{-15.0, -10.0}, std::pair{15.0, -10.0}, std::pair{-15.0, 10.0}}) {
    t += "[[sample]]\nball = [" + std::to_string(b.first) + ", " + std::to_string(b.second) + "]\n";
    for (int k = 0; k < 10; ++k) t += std::string(1, static_cast<char>('a' + k)) + " = [0, 0]\n";
  }
  auto f = LoadFormation(Write(t), field_);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("do not cover the field"), std::string::npos) << f.error().message;
  EXPECT_NE(f.error().message.find("(15.0, 10.0)"), std::string::npos) << f.error().message;
}

}  // namespace
}  // namespace nomo::strategy
