#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "react/core/result.hpp"

// The linear assignment problem and the Hungarian algorithm (Kuhn-Munkres with potentials,
// O(n^3)): the assignment step of the Hungarian-based baseline the paper compares TCF-R2T with
// (Sec. V "Formation Generation Efficiency", ref. cai2023formation), and the building block of
// Murty's ranking (murty.hpp).
namespace react::assignment {

// A square matrix of integer costs, row-major: at(row, col) is the cost of giving column `col`
// to row `row`. A cell may be forbidden (cost "infinity"): no assignment may use it.
class CostMatrix {
 public:
  // The value of a forbidden cell.
  static constexpr std::int64_t kForbidden = std::numeric_limits<std::int64_t>::max();
  // Bound on (size + 1) * |finite cost|, so that potentials and sums of costs cannot overflow.
  static constexpr std::int64_t kMaxScaledCost = std::int64_t{1} << 58;

  CostMatrix() = default;
  // A size x size matrix with every cell equal to `fill`. size >= 0.
  explicit CostMatrix(int size, std::int64_t fill = 0);

  int size() const { return size_; }
  std::int64_t at(int row, int col) const { return cells_[offset(row, col)]; }
  void set(int row, int col, std::int64_t cost) { cells_[offset(row, col)] = cost; }
  void forbid(int row, int col) { set(row, col, kForbidden); }
  bool forbidden(int row, int col) const { return at(row, col) == kForbidden; }
  // The `size` cells of one row.
  std::span<const std::int64_t> row(int row) const {
    return {cells_.data() + offset(row, 0), static_cast<std::size_t>(size_)};
  }

 private:
  std::size_t offset(int row, int col) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(size_) +
           static_cast<std::size_t>(col);
  }

  int size_ = 0;
  std::vector<std::int64_t> cells_;
};

// Checks that every finite cost c satisfies (size + 1) * |c| <= CostMatrix::kMaxScaledCost.
Result<bool> validate_costs(const CostMatrix& costs);

// A perfect assignment: row r gets column col_of_row[r], all columns distinct.
struct LinearAssignment {
  std::vector<int> col_of_row;
  std::int64_t cost = 0;  // sum of the assigned cells

  bool operator==(const LinearAssignment&) const = default;
};

// The result of solve_hungarian: `feasible` is false when every perfect assignment uses a
// forbidden cell, and then `assignment` is empty.
struct HungarianSolution {
  bool feasible = false;
  LinearAssignment assignment;
};

// A minimum-cost perfect assignment of `costs` avoiding forbidden cells, in O(n^3). Errors: costs
// out of range (validate_costs). A 0 x 0 matrix has the empty assignment of cost 0. Among several
// optimal assignments the result is a deterministic function of the matrix.
Result<HungarianSolution> solve_hungarian(const CostMatrix& costs);

// The primal-dual state of the Hungarian method, exposed so that Murty's ranking can re-optimise
// a parent solution after one change with a single augmentation, O(n^2), instead of solving from
// scratch (Miller, Stone & Cox 1997). The state is a partial matching plus potentials u (rows)
// and v (columns) with reduced costs at(r, c) - u[r] - v[c] >= 0 on every allowed cell and = 0 on
// every matched one; a perfect matching in that state is optimal (LP duality).
//
// The costs are not copied: every call takes the matrix, which must be the same (and valid, see
// validate_costs) for the whole life of a state.
class HungarianSolver {
 public:
  // Empty matching, zero potentials, for a size x size matrix.
  void reset(int size);
  int size() const { return size_; }

  // Matches the unmatched `row` along a shortest augmenting path in reduced costs, keeping the
  // invariants. Rows 0 .. frozen_rows - 1 are frozen: they keep their columns, which no other row
  // may take (Murty's forced pairs; they must be matched, and `row` >= frozen_rows). `row` may not
  // take a column listed in `blocked_columns` (Murty's excluded pairs). Returns false when no
  // augmenting path exists, i.e. the restricted problem has no perfect matching; the state is
  // then unusable until reset() or restore().
  bool augment(const CostMatrix& costs, int row, int frozen_rows = 0,
               std::span<const int> blocked_columns = {});

  // Makes `row` unmatched (its column becomes free); the invariants still hold.
  void unassign(int row);

  // The column of `row`, or -1 when unmatched.
  int column_of(int row) const { return col_of_row_[static_cast<std::size_t>(row)]; }
  // Sum of the matched cells.
  std::int64_t matched_cost(const CostMatrix& costs) const;
  // Copies the matching into `assignment` (col_of_row, cost), reusing its storage.
  void copy_to(const CostMatrix& costs, LinearAssignment& assignment) const;

  // Snapshot support: the state is state_potentials_size() potentials and state_matches_size()
  // matches; save() writes them, restore() reads them back (for a state of the same size).
  std::size_t state_potentials_size() const { return 2 * (static_cast<std::size_t>(size_) + 1); }
  std::size_t state_matches_size() const { return static_cast<std::size_t>(size_) + 1; }
  void save(std::span<std::int64_t> potentials, std::span<int> matches) const;
  void restore(std::span<const std::int64_t> potentials, std::span<const int> matches);

 private:
  int size_ = 0;
  // 1-based arrays of the classical formulation; index 0 is the virtual column that holds the
  // row being augmented.
  std::vector<std::int64_t> u_;  // row potentials, u_[r + 1]
  std::vector<std::int64_t> v_;  // column potentials, v_[c + 1]
  std::vector<int> row_of_col_;  // row_of_col_[c + 1] = matched row + 1, or 0
  std::vector<int> col_of_row_;  // 0-based, -1 when unmatched
  // Workspace of augment().
  std::vector<std::int64_t> min_slack_;
  std::vector<int> way_;
  std::vector<char> used_;
  std::vector<char> blocked_;
};

}  // namespace react::assignment
