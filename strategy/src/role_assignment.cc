#include "nomo/strategy/role_assignment.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>

#include "nomo/core/check.h"

namespace nomo::strategy {
namespace {

// Kuhn's augmenting paths: whether every row can be matched to a column with cost <= threshold. Each
// row's allowed columns are a bit mask, since every player solves this for every decision.
bool PerfectMatching(const Eigen::MatrixXd& cost, double threshold) {
  const auto n = static_cast<int>(cost.rows());
  std::array<std::uint64_t, kMaxAssignmentSize> allowed{};
  for (int r = 0; r < n; ++r) {
    std::uint64_t m = 0;
    for (int c = 0; c < n; ++c) m |= static_cast<std::uint64_t>(cost(r, c) <= threshold) << c;
    if (m == 0) return false;
    allowed[static_cast<std::size_t>(r)] = m;
  }
  std::array<int, kMaxAssignmentSize> row_of;
  row_of.fill(-1);
  std::uint64_t seen = 0;
  const auto augment = [&](auto&& self, int r) -> bool {
    for (std::uint64_t free = allowed[static_cast<std::size_t>(r)] & ~seen; free != 0; free &= free - 1) {
      const int c = std::countr_zero(free);
      if (seen >> c & 1U) continue;  // taken by a deeper call since `free` was read
      seen |= std::uint64_t{1} << c;
      int& owner = row_of[static_cast<std::size_t>(c)];
      if (owner < 0 || self(self, owner)) {
        owner = r;
        return true;
      }
    }
    return false;
  };
  for (int r = 0; r < n; ++r) {
    seen = 0;
    if (!augment(augment, r)) return false;
  }
  return true;
}

// The Hungarian algorithm (shortest augmenting paths with potentials, O(n^3)) for the minimum sum.
std::vector<int> MinimumSum(const Eigen::MatrixXd& w) {
  const auto n = static_cast<int>(w.rows());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based rows and columns, column 0 the virtual start.
  std::vector<double> u(static_cast<std::size_t>(n + 1), 0.0), v(static_cast<std::size_t>(n + 1), 0.0);
  std::vector<int> p(static_cast<std::size_t>(n + 1), 0), way(static_cast<std::size_t>(n + 1), 0);
  std::vector<double> minv(static_cast<std::size_t>(n + 1));
  std::vector<char> used(static_cast<std::size_t>(n + 1));
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[static_cast<std::size_t>(j)]) continue;
        const double cur = w(i0 - 1, j - 1) - u[static_cast<std::size_t>(i0)] - v[static_cast<std::size_t>(j)];
        if (cur < minv[static_cast<std::size_t>(j)]) {
          minv[static_cast<std::size_t>(j)] = cur;
          way[static_cast<std::size_t>(j)] = j0;
        }
        if (minv[static_cast<std::size_t>(j)] < delta) {
          delta = minv[static_cast<std::size_t>(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[static_cast<std::size_t>(j)]) {
          u[static_cast<std::size_t>(p[static_cast<std::size_t>(j)])] += delta;
          v[static_cast<std::size_t>(j)] -= delta;
        } else {
          minv[static_cast<std::size_t>(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> target_of(static_cast<std::size_t>(n), -1);
  for (int j = 1; j <= n; ++j) target_of[static_cast<std::size_t>(p[static_cast<std::size_t>(j)] - 1)] = j - 1;
  return target_of;
}

bool IsPermutation(const std::vector<int>& a, std::size_t n) {
  if (a.size() != n) return false;
  std::vector<char> seen(n, 0);
  for (int t : a) {
    if (t < 0 || static_cast<std::size_t>(t) >= n || seen[static_cast<std::size_t>(t)]) return false;
    seen[static_cast<std::size_t>(t)] = 1;
  }
  return true;
}

}  // namespace

Assignment Evaluate(const Eigen::MatrixXd& cost, const std::vector<int>& target_of) {
  Assignment a;
  a.target_of = target_of;
  for (std::size_t r = 0; r < target_of.size(); ++r) {
    const double c = cost(static_cast<Eigen::Index>(r), target_of[r]);
    a.max_cost = std::max(a.max_cost, c);
    a.sum_sq_cost += c * c;
  }
  return a;
}

namespace {

// The bottleneck: the smallest of the costs at which a perfect matching exists. No perfect matching has
// one below the dearest of the rows' (or columns') cheapest edges, and it is mostly that bound itself;
// else gallop up the costs above it in order, then bisect.
double Bottleneck(const Eigen::MatrixXd& cost) {
  double bound = -std::numeric_limits<double>::infinity();
  for (Eigen::Index r = 0; r < cost.rows(); ++r) bound = std::max(bound, cost.row(r).minCoeff());
  for (Eigen::Index c = 0; c < cost.cols(); ++c) bound = std::max(bound, cost.col(c).minCoeff());
  if (PerfectMatching(cost, bound)) return bound;
  // The smallest cost above the bound at which a matching exists (the largest always has one).
  std::vector<double> c;
  c.reserve(static_cast<std::size_t>(cost.size()));
  for (Eigen::Index i = 0; i < cost.size(); ++i) {
    if (cost.data()[i] > bound) c.push_back(cost.data()[i]);
  }
  std::size_t lo = 0, hi = c.size();
  // Gallop up from the smallest (the bottleneck is mostly just above the bound), then bisect; the
  // candidates are only ever partitioned around the one probed.
  const auto probe = [&](std::size_t rank) {
    std::nth_element(c.begin() + static_cast<std::ptrdiff_t>(lo), c.begin() + static_cast<std::ptrdiff_t>(rank),
                     c.begin() + static_cast<std::ptrdiff_t>(hi));
    if (PerfectMatching(cost, c[rank])) {
      hi = rank + 1;  // the answer is among [lo, rank], all <= c[rank]
      return true;
    }
    lo = rank + 1;  // among (rank, hi), all >= c[rank], which failed
    return false;
  };
  for (std::size_t step = 1; hi - lo > 1; step *= 2) {
    if (probe(std::min(hi - 1, lo + step - 1))) break;
  }
  while (hi - lo > 1) probe(lo + (hi - lo - 1) / 2);
  return c[lo];
}

// Among the assignments within the bottleneck, the least sum of squares: an edge above the bottleneck
// costs more than any assignment within it could. A tiny index term breaks exact ties, the same way on
// every team-mate.
Assignment MinimumSumWithin(const Eigen::MatrixXd& cost, double bottleneck) {
  const auto n = static_cast<std::size_t>(cost.rows());
  const double forbidden = 1.0 + static_cast<double>(n) * bottleneck * bottleneck * 4.0 + 1e6;
  Eigen::MatrixXd w(cost.rows(), cost.cols());
  for (Eigen::Index r = 0; r < cost.rows(); ++r) {
    for (Eigen::Index c = 0; c < cost.cols(); ++c) {
      w(r, c) = cost(r, c) > bottleneck ? forbidden : cost(r, c) * cost(r, c) + 1e-12 * static_cast<double>(r * cost.cols() + c);
    }
  }
  return Evaluate(cost, MinimumSum(w));
}

}  // namespace

Assignment AssignRoles(const Eigen::MatrixXd& cost) {
  NOMO_CHECK(cost.rows() == cost.cols() && cost.rows() <= kMaxAssignmentSize);
  if (cost.rows() == 0) return {};
  return MinimumSumWithin(cost, Bottleneck(cost));
}

Assignment AssignRolesWithHysteresis(const Eigen::MatrixXd& cost, const std::vector<int>& previous, double margin) {
  NOMO_CHECK(cost.rows() == cost.cols() && cost.rows() <= kMaxAssignmentSize);
  if (cost.rows() == 0) return {};
  const double bottleneck = Bottleneck(cost);  // the best assignment's longest walk
  if (IsPermutation(previous, static_cast<std::size_t>(cost.rows()))) {
    // The roles stay while the longest walk they ask is within the margin of the best one's; the
    // minimum sum is only worked out when they change.
    Assignment kept = Evaluate(cost, previous);
    if (kept.max_cost <= bottleneck + margin) return kept;
  }
  return MinimumSumWithin(cost, bottleneck);
}

}  // namespace nomo::strategy
