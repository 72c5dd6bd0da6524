#include "react/assignment/hungarian.hpp"

#include <algorithm>
#include <string>

namespace react::assignment {
namespace {

constexpr std::int64_t kInfinity = std::numeric_limits<std::int64_t>::max();

}  // namespace

CostMatrix::CostMatrix(int size, std::int64_t fill)
    : size_(size < 0 ? 0 : size),
      cells_(static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_), fill) {}

Result<bool> validate_costs(const CostMatrix& costs) {
  const std::int64_t limit = CostMatrix::kMaxScaledCost / (std::int64_t{costs.size()} + 1);
  for (int r = 0; r < costs.size(); ++r) {
    for (int c = 0; c < costs.size(); ++c) {
      const std::int64_t cost = costs.at(r, c);
      if (cost == CostMatrix::kForbidden) continue;
      if (cost > limit || cost < -limit) {
        return Error{"cost " + std::to_string(cost) + " at (" + std::to_string(r) + ", " +
                     std::to_string(c) + ") is out of range: |cost| must be <= " +
                     std::to_string(limit) + " for a " + std::to_string(costs.size()) + " x " +
                     std::to_string(costs.size()) + " matrix"};
      }
    }
  }
  return true;
}

Result<HungarianSolution> solve_hungarian(const CostMatrix& costs) {
  if (Result<bool> valid = validate_costs(costs); !valid) return valid.error();
  HungarianSolver solver;
  solver.reset(costs.size());
  HungarianSolution solution;
  for (int r = 0; r < costs.size(); ++r) {
    if (!solver.augment(costs, r)) return solution;  // infeasible
  }
  solution.feasible = true;
  solver.copy_to(costs, solution.assignment);
  return solution;
}

void HungarianSolver::reset(int size) {
  size_ = size < 0 ? 0 : size;
  const std::size_t n1 = static_cast<std::size_t>(size_) + 1;
  u_.assign(n1, 0);
  v_.assign(n1, 0);
  row_of_col_.assign(n1, 0);
  col_of_row_.assign(static_cast<std::size_t>(size_), -1);
  min_slack_.assign(n1, kInfinity);
  way_.assign(n1, 0);
  used_.assign(n1, 0);
  blocked_.assign(n1, 0);
}

// One phase of the Hungarian method in its shortest-augmenting-path form: a Dijkstra search over
// columns in reduced costs from `row`, updating the potentials by the distance of each column as
// it is settled, until a free column is reached; then the matching is flipped along the path.
bool HungarianSolver::augment(const CostMatrix& costs, int row, int frozen_rows,
                              std::span<const int> blocked_columns) {
  const int n = size_;
  const int start = row + 1;  // 1-based
  for (int j = 0; j <= n; ++j) {
    min_slack_[static_cast<std::size_t>(j)] = kInfinity;
    used_[static_cast<std::size_t>(j)] = 0;
  }
  for (int c : blocked_columns) blocked_[static_cast<std::size_t>(c) + 1] = 1;

  row_of_col_[0] = start;
  int j0 = 0;
  bool found = true;
  do {
    used_[static_cast<std::size_t>(j0)] = 1;
    const int i0 = row_of_col_[static_cast<std::size_t>(j0)];
    const std::span<const std::int64_t> row_costs = costs.row(i0 - 1);
    const std::int64_t u_i0 = u_[static_cast<std::size_t>(i0)];
    const bool check_blocked = i0 == start && !blocked_columns.empty();
    std::int64_t delta = kInfinity;
    int j1 = -1;
    for (int j = 1; j <= n; ++j) {
      const std::size_t sj = static_cast<std::size_t>(j);
      if (used_[sj]) continue;
      const int owner = row_of_col_[sj];
      if (owner != 0 && owner <= frozen_rows) continue;  // a frozen row's column
      const std::int64_t cost = row_costs[sj - 1];
      if (cost != CostMatrix::kForbidden && !(check_blocked && blocked_[sj])) {
        const std::int64_t slack = cost - u_i0 - v_[sj];
        if (slack < min_slack_[sj]) {
          min_slack_[sj] = slack;
          way_[sj] = j0;
        }
      }
      if (min_slack_[sj] < delta) {
        delta = min_slack_[sj];
        j1 = j;
      }
    }
    if (j1 < 0) {  // no reachable column left: no augmenting path
      found = false;
      break;
    }
    for (int j = 0; j <= n; ++j) {
      const std::size_t sj = static_cast<std::size_t>(j);
      if (used_[sj]) {
        u_[static_cast<std::size_t>(row_of_col_[sj])] += delta;
        v_[sj] -= delta;
      } else if (min_slack_[sj] != kInfinity) {
        min_slack_[sj] -= delta;
      }
    }
    j0 = j1;
  } while (row_of_col_[static_cast<std::size_t>(j0)] != 0);

  for (int c : blocked_columns) blocked_[static_cast<std::size_t>(c) + 1] = 0;
  if (!found) return false;

  // Flip the matching along the alternating path that ends in the free column j0.
  do {
    const int j1 = way_[static_cast<std::size_t>(j0)];
    const int r = row_of_col_[static_cast<std::size_t>(j1)];
    row_of_col_[static_cast<std::size_t>(j0)] = r;
    col_of_row_[static_cast<std::size_t>(r - 1)] = j0 - 1;
    j0 = j1;
  } while (j0 != 0);
  return true;
}

void HungarianSolver::unassign(int row) {
  int& col = col_of_row_[static_cast<std::size_t>(row)];
  if (col < 0) return;
  row_of_col_[static_cast<std::size_t>(col) + 1] = 0;
  col = -1;
}

std::int64_t HungarianSolver::matched_cost(const CostMatrix& costs) const {
  std::int64_t total = 0;
  for (int r = 0; r < size_; ++r) {
    const int c = col_of_row_[static_cast<std::size_t>(r)];
    if (c >= 0) total += costs.at(r, c);
  }
  return total;
}

void HungarianSolver::copy_to(const CostMatrix& costs, LinearAssignment& assignment) const {
  assignment.col_of_row.assign(col_of_row_.begin(), col_of_row_.end());
  assignment.cost = matched_cost(costs);
}

void HungarianSolver::save(std::span<std::int64_t> potentials, std::span<int> matches) const {
  const std::size_t n1 = static_cast<std::size_t>(size_) + 1;
  std::copy(u_.begin(), u_.end(), potentials.begin());
  std::copy(v_.begin(), v_.end(), potentials.begin() + static_cast<std::ptrdiff_t>(n1));
  std::copy(row_of_col_.begin(), row_of_col_.end(), matches.begin());
}

void HungarianSolver::restore(std::span<const std::int64_t> potentials,
                              std::span<const int> matches) {
  const std::size_t n1 = static_cast<std::size_t>(size_) + 1;
  std::copy(potentials.begin(), potentials.begin() + static_cast<std::ptrdiff_t>(n1), u_.begin());
  std::copy(potentials.begin() + static_cast<std::ptrdiff_t>(n1),
            potentials.begin() + static_cast<std::ptrdiff_t>(2 * n1), v_.begin());
  std::copy(matches.begin(), matches.begin() + static_cast<std::ptrdiff_t>(n1),
            row_of_col_.begin());
  std::fill(col_of_row_.begin(), col_of_row_.end(), -1);
  for (std::size_t j = 1; j < n1; ++j) {
    if (row_of_col_[j] != 0)
      col_of_row_[static_cast<std::size_t>(row_of_col_[j] - 1)] = static_cast<int>(j) - 1;
  }
}

}  // namespace react::assignment
