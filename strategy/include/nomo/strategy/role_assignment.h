#pragma once
// Assigning n players to n targets (formation spots, ball roles) by the SCRAM criterion (MacAlpine,
// Price and Stone, "SCRAM: Scalable Collision-avoiding Role Assignment with Minimal-makespan for
// formational positioning", AAAI 2015): first minimise the longest cost (the time the slowest player
// needs to reach its target), then, among the assignments that achieve it, the sum of squared costs.
// Exact: the bottleneck is the smallest cost threshold that still admits a perfect matching (first the
// dearest of the rows' and columns' cheapest costs, a lower bound that mostly is it; else galloping and
// bisection over the sorted costs above it, a matching check each), then the Hungarian algorithm on the squared costs with
// the edges above the threshold forbidden. A pure function: every team-mate that computes it from the
// same beliefs gets the same assignment.

#include <vector>

#include <Eigen/Core>

namespace nomo::strategy {

struct Assignment {
  std::vector<int> target_of;  // per player (row): its target (column)
  double max_cost = 0.0;       // the longest of the assigned costs
  double sum_sq_cost = 0.0;    // the sum of their squares
};

inline constexpr int kMaxAssignmentSize = 64;  // players (a team is 11)

// `cost`: players x targets, square (at most kMaxAssignmentSize), finite and not negative (time to
// reach, s). Exact ties are broken by the indices, so the result is a function of the matrix alone.
Assignment AssignRoles(const Eigen::MatrixXd& cost);

// The costs of a given assignment (target_of a permutation of the columns).
Assignment Evaluate(const Eigen::MatrixXd& cost, const std::vector<int>& target_of);

// With hysteresis: `previous` is kept (its costs re-evaluated on this matrix) unless the best one is
// shorter at the longest by more than `margin`, so roles do not flicker between near-equal choices.
// A `previous` of the wrong size or not a permutation is ignored.
Assignment AssignRolesWithHysteresis(const Eigen::MatrixXd& cost, const std::vector<int>& previous, double margin);

}  // namespace nomo::strategy
