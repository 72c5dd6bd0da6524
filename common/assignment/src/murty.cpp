#include "react/assignment/murty.hpp"

#include <utility>

namespace react::assignment {

Result<MurtyRanking> MurtyRanking::create(CostMatrix costs) {
  if (Result<bool> valid = validate_costs(costs); !valid) return valid.error();
  return MurtyRanking(std::move(costs));
}

MurtyRanking::MurtyRanking(CostMatrix costs) : costs_(std::move(costs)) {
  solver_.reset(costs_.size());
}

std::optional<LinearAssignment> MurtyRanking::next() {
  LinearAssignment assignment;
  if (!next(assignment)) return std::nullopt;
  return assignment;
}

bool MurtyRanking::next(LinearAssignment& assignment) {
  const int n = costs_.size();
  if (!started_) {
    // The root: the Hungarian optimum of the whole problem.
    started_ = true;
    solver_.reset(n);
    for (int r = 0; r < n; ++r) {
      if (!solver_.augment(costs_, r)) return false;  // no perfect assignment at all
    }
    push_record(0, -1, -1, solver_.matched_cost(costs_));
  } else {
    if (to_partition_ >= 0) {
      partition(to_partition_);
      to_partition_ = -1;
    }
    if (queue_.empty()) return false;
    const Candidate best = queue_.top();
    queue_.pop();
    // Re-derive the child's optimal state from its parent (the same deterministic computation
    // that priced it in partition()).
    solve_child(best.parent, best.row);
    const int more =
        best.row == records_[static_cast<std::size_t>(best.parent)].fixed_rows ? best.parent : -1;
    push_record(best.row, blocked_.front(), more, best.cost);
  }
  to_partition_ = static_cast<int>(records_.size()) - 1;
  solver_.copy_to(costs_, assignment);
  return true;
}

bool MurtyRanking::solve_child(int parent, int row) {
  const std::size_t p = static_cast<std::size_t>(parent);
  const std::size_t potentials_stride = solver_.state_potentials_size();
  const std::size_t matches_stride = solver_.state_matches_size();
  solver_.restore(
      std::span<const std::int64_t>(potentials_.data() + p * potentials_stride, potentials_stride),
      std::span<const int>(matches_.data() + p * matches_stride, matches_stride));
  // The child's excluded columns in `row`: the parent's own column there, plus the parent's
  // exclusions when they are in the same row.
  blocked_.clear();
  blocked_.push_back(solver_.column_of(row));
  if (row == records_[p].fixed_rows) {
    for (int r = parent; r >= 0; r = records_[static_cast<std::size_t>(r)].more_excluded) {
      const int col = records_[static_cast<std::size_t>(r)].excluded_col;
      if (col >= 0) blocked_.push_back(col);
    }
  }
  solver_.unassign(row);
  // The parent's potentials stay dual-feasible (a subproblem only removes cells) and its other
  // pairs stay tight, so one augmentation of `row` restores optimality.
  return solver_.augment(costs_, row, row, blocked_);
}

void MurtyRanking::push_record(int fixed_rows, int excluded_col, int more_excluded,
                               std::int64_t cost) {
  records_.push_back({fixed_rows, excluded_col, more_excluded, cost});
  const std::size_t potentials_stride = solver_.state_potentials_size();
  const std::size_t matches_stride = solver_.state_matches_size();
  potentials_.resize(potentials_.size() + potentials_stride);
  matches_.resize(matches_.size() + matches_stride);
  solver_.save(std::span<std::int64_t>(potentials_.data() + potentials_.size() - potentials_stride,
                                       potentials_stride),
               std::span<int>(matches_.data() + matches_.size() - matches_stride, matches_stride));
}

void MurtyRanking::partition(int record) {
  const int n = costs_.size();
  // Row n - 1 never has a child: with rows 0 .. n-2 fixed its only column is the excluded one.
  for (int row = records_[static_cast<std::size_t>(record)].fixed_rows; row + 1 < n; ++row) {
    if (solve_child(record, row)) {
      queue_.push({solver_.matched_cost(costs_), next_sequence_++, record, row});
    }
  }
}

}  // namespace react::assignment
