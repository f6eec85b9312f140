// SCRAM role assignment against brute force, and its hysteresis.
#include "nomo/strategy/role_assignment.h"

#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>

#include "nomo/core/rng.h"

namespace nomo::strategy {
namespace {

Eigen::MatrixXd RandomCosts(int n, Rng& rng, bool integer) {
  Eigen::MatrixXd c(n, n);
  for (int r = 0; r < n; ++r) {
    for (int k = 0; k < n; ++k) c(r, k) = integer ? std::floor(rng.Uniform(0.0, 6.0)) : rng.Uniform(0.0, 20.0);
  }
  return c;
}

// Every permutation: the least longest cost, and the least sum of squares among those.
std::pair<double, double> BruteForce(const Eigen::MatrixXd& c) {
  std::vector<int> p(static_cast<std::size_t>(c.rows()));
  std::iota(p.begin(), p.end(), 0);
  double best_max = 1e300, best_sum = 1e300;
  do {
    const Assignment a = Evaluate(c, p);
    if (a.max_cost < best_max - 1e-12 || (std::abs(a.max_cost - best_max) <= 1e-12 && a.sum_sq_cost < best_sum)) {
      best_max = a.max_cost;
      best_sum = a.sum_sq_cost;
    }
  } while (std::next_permutation(p.begin(), p.end()));
  return {best_max, best_sum};
}

TEST(RoleAssignmentTest, MatchesBruteForceOnSmallTeams) {
  Rng rng(17);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 7;
    // Integer costs make many ties at the bottleneck: the second criterion must then decide.
    const Eigen::MatrixXd c = RandomCosts(n, rng, trial % 2 == 0);
    const Assignment a = AssignRoles(c);
    std::vector<int> sorted = a.target_of;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> identity(static_cast<std::size_t>(n));
    std::iota(identity.begin(), identity.end(), 0);
    ASSERT_EQ(sorted, identity) << "not a permutation, trial " << trial;
    const auto [max_cost, sum_sq] = BruteForce(c);
    EXPECT_NEAR(a.max_cost, max_cost, 1e-9) << "trial " << trial;
    EXPECT_NEAR(a.sum_sq_cost, sum_sq, 1e-6) << "trial " << trial;
  }
}

TEST(RoleAssignmentTest, TheLongestWalkComesFirst) {
  // The least sum of squares alone would keep 0-0 and 1-1 (1 + 100 = 101 against 64 + 64 = 128), with
  // a walk of 10: SCRAM shortens the longest walk to 8.
  Eigen::MatrixXd c(2, 2);
  c << 1, 8, 8, 10;
  const Assignment a = AssignRoles(c);
  EXPECT_EQ(a.target_of, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(a.max_cost, 8.0);
  // The same for the same matrix, always: a team-mate computes the same roles.
  EXPECT_EQ(AssignRoles(c).target_of, a.target_of);
}

TEST(RoleAssignmentTest, HysteresisKeepsANearlyAsGoodAssignment) {
  Eigen::MatrixXd c(2, 2);
  c << 5.0, 5.2, 5.2, 5.0;  // best: 0-0, 1-1 (longest 5.0); swapped: 5.2
  const std::vector<int> swapped{1, 0};
  EXPECT_EQ(AssignRolesWithHysteresis(c, swapped, 0.5).target_of, swapped);  // within the margin: kept
  EXPECT_EQ(AssignRolesWithHysteresis(c, swapped, 0.1).target_of, (std::vector<int>{0, 1}));  // clearly worse: replaced
  // A previous assignment that does not fit is ignored.
  EXPECT_EQ(AssignRolesWithHysteresis(c, {0, 0}, 10.0).target_of, (std::vector<int>{0, 1}));
  EXPECT_EQ(AssignRolesWithHysteresis(c, {0}, 10.0).target_of, (std::vector<int>{0, 1}));
  EXPECT_TRUE(AssignRoles(Eigen::MatrixXd(0, 0)).target_of.empty());
}

}  // namespace
}  // namespace nomo::strategy
