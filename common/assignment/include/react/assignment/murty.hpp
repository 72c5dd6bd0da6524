#pragma once

#include <cstdint>
#include <optional>
#include <queue>
#include <vector>

#include "react/assignment/hungarian.hpp"
#include "react/core/result.hpp"

// Murty's ranking of assignments (K. G. Murty, "An algorithm for ranking all the assignments in
// order of increasing cost", 1968): the "next-best assignment" step of the Hungarian-based
// baseline (paper Sec. V, ref. cai2023formation), which tries assignments in order of cost until
// one has conflict-free paths.
namespace react::assignment {

// A lazy generator of the perfect assignments of a cost matrix in non-decreasing cost order.
//
// Every assignment that avoids forbidden cells is yielded exactly once; equal costs come in a
// deterministic order. The search space is partitioned as in Murty's method: the subproblem of a
// yielded assignment s with rows 0 .. f-1 fixed is split, for each row r = f .. n-2, into "rows
// 0 .. r-1 fixed to s, row r may not take s(r)". Fixing rows in index order keeps every
// subproblem's fixed rows a prefix and its excluded cells in one row, so a subproblem is a
// (parent, row) pair. Each child is solved from its parent's optimal primal-dual state by one
// augmentation, O(n^2) (Miller, Stone & Cox 1997), so yielding k assignments costs O(k n^3)
// time; only the yielded assignments keep their O(n) state, the queue holds 24-byte entries
// (a child is re-derived from its parent, deterministically, when it is popped).
class MurtyRanking {
 public:
  // Ranks the assignments of `costs` (copied). Errors: costs out of range (validate_costs).
  static Result<MurtyRanking> create(CostMatrix costs);

  // The next assignment, or nullopt once all have been yielded.
  std::optional<LinearAssignment> next();
  // As next(), writing into `assignment` (reusing its storage); false once exhausted.
  bool next(LinearAssignment& assignment);

  // Number of assignments yielded so far.
  int yielded() const { return static_cast<int>(records_.size()); }
  // Number of solved subproblems waiting in the queue.
  std::size_t queued() const { return queue_.size(); }
  const CostMatrix& costs() const { return costs_; }

 private:
  // A yielded assignment: the subproblem it solved and its primal-dual state (in the flat
  // potentials_/matches_ arrays at index * stride).
  struct Record {
    int fixed_rows = 0;      // rows 0 .. fixed_rows - 1 are fixed
    int excluded_col = -1;   // a column row `fixed_rows` may not take, or -1
    int more_excluded = -1;  // record whose exclusions (same row) also apply, or -1
    std::int64_t cost = 0;
  };
  // A solved, not yet yielded subproblem: `parent`'s solution with rows 0 .. row-1 fixed and
  // row `row` barred from its parent column.
  struct Candidate {
    std::int64_t cost = 0;
    std::int64_t sequence = 0;  // creation order, the tie-break among equal costs
    int parent = 0;
    int row = 0;
    // Orders the priority queue so that top() is the cheapest, then the oldest.
    bool operator>(const Candidate& other) const {
      return cost != other.cost ? cost > other.cost : sequence > other.sequence;
    }
  };

  explicit MurtyRanking(CostMatrix costs);

  // Loads `parent`'s state and solves its child at `row` into solver_; false when infeasible.
  bool solve_child(int parent, int row);
  // Appends the solver_'s state as a new record.
  void push_record(int fixed_rows, int excluded_col, int more_excluded, std::int64_t cost);
  // Queues the feasible children of a record.
  void partition(int record);

  CostMatrix costs_;
  HungarianSolver solver_;
  std::vector<Record> records_;
  std::vector<std::int64_t> potentials_;
  std::vector<int> matches_;
  std::vector<int> blocked_;  // scratch: the excluded columns of a child's row
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue_;
  std::int64_t next_sequence_ = 0;
  int to_partition_ = -1;  // the last yielded record, partitioned on the next call
  bool started_ = false;
};

}  // namespace react::assignment
