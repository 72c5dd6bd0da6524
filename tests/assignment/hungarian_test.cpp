#include "react/assignment/hungarian.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "react/assignment/grid_astar.hpp"
#include "react/assignment/murty.hpp"

namespace react::assignment {
namespace {

CostMatrix random_matrix(std::mt19937& rng, int n, int low, int high, double forbidden = 0.0) {
  std::uniform_int_distribution<int> cost(low, high);
  std::bernoulli_distribution forbid(forbidden);
  CostMatrix m(n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const int value = cost(rng);  // drawn for every cell so forbidding keeps the sequence
      if (forbid(rng)) {
        m.forbid(r, c);
      } else {
        m.set(r, c, value);
      }
    }
  }
  return m;
}

// Every permutation that avoids forbidden cells, with its cost, sorted by cost (stable in
// lexicographic permutation order).
struct Permutation {
  std::vector<int> cols;
  std::int64_t cost = 0;
};

std::vector<Permutation> all_assignments(const CostMatrix& m) {
  std::vector<int> perm(static_cast<std::size_t>(m.size()));
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<Permutation> out;
  do {
    std::int64_t cost = 0;
    bool allowed = true;
    for (int r = 0; r < m.size() && allowed; ++r) {
      allowed = !m.forbidden(r, perm[static_cast<std::size_t>(r)]);
      if (allowed) cost += m.at(r, perm[static_cast<std::size_t>(r)]);
    }
    if (allowed) out.push_back({perm, cost});
  } while (std::next_permutation(perm.begin(), perm.end()));
  std::stable_sort(out.begin(), out.end(),
                   [](const Permutation& a, const Permutation& b) { return a.cost < b.cost; });
  return out;
}

// The assignment is a permutation avoiding forbidden cells and its cost is the sum of its cells.
void expect_consistent(const CostMatrix& m, const LinearAssignment& a) {
  ASSERT_EQ(a.col_of_row.size(), static_cast<std::size_t>(m.size()));
  std::vector<int> sorted = a.col_of_row;
  std::sort(sorted.begin(), sorted.end());
  for (int c = 0; c < m.size(); ++c) ASSERT_EQ(sorted[static_cast<std::size_t>(c)], c);
  std::int64_t cost = 0;
  for (int r = 0; r < m.size(); ++r) {
    ASSERT_FALSE(m.forbidden(r, a.col_of_row[static_cast<std::size_t>(r)]));
    cost += m.at(r, a.col_of_row[static_cast<std::size_t>(r)]);
  }
  EXPECT_EQ(a.cost, cost);
}

TEST(Hungarian, MatchesBruteForceOnRandomMatrices) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    for (int n = 1; n <= 7; ++n) {
      // Wide costs (few ties, negative entries allowed) and narrow costs (many ties).
      for (const auto& [low, high] : {std::pair{-40, 100}, std::pair{0, 3}}) {
        const CostMatrix m = random_matrix(rng, n, low, high);
        const Result<HungarianSolution> solved = solve_hungarian(m);
        ASSERT_TRUE(solved.ok()) << solved.error().message;
        ASSERT_TRUE(solved->feasible);
        expect_consistent(m, solved->assignment);
        EXPECT_EQ(solved->assignment.cost, all_assignments(m).front().cost)
            << "seed " << seed << " n " << n;
      }
    }
  }
}

TEST(Hungarian, ForbiddenCellsMatchBruteForce) {
  int infeasible = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed);
    for (int n = 1; n <= 7; ++n) {
      const CostMatrix m = random_matrix(rng, n, -10, 50, 0.45);
      const std::vector<Permutation> brute = all_assignments(m);
      const Result<HungarianSolution> solved = solve_hungarian(m);
      ASSERT_TRUE(solved.ok()) << solved.error().message;
      ASSERT_EQ(solved->feasible, !brute.empty()) << "seed " << seed << " n " << n;
      if (brute.empty()) {
        ++infeasible;
        EXPECT_TRUE(solved->assignment.col_of_row.empty());
        continue;
      }
      expect_consistent(m, solved->assignment);
      EXPECT_EQ(solved->assignment.cost, brute.front().cost) << "seed " << seed << " n " << n;
    }
  }
  EXPECT_GT(infeasible, 0);  // the random cases include infeasible ones
}

TEST(Hungarian, ReportsInfeasibility) {
  // Row 1 is entirely forbidden.
  CostMatrix row_forbidden(3, 1);
  for (int c = 0; c < 3; ++c) row_forbidden.forbid(1, c);
  ASSERT_TRUE(solve_hungarian(row_forbidden).ok());
  EXPECT_FALSE(solve_hungarian(row_forbidden)->feasible);

  // Hall's condition fails: rows 0 and 1 may only take column 0.
  CostMatrix hall(3, 5);
  for (int r = 0; r < 2; ++r) {
    hall.forbid(r, 1);
    hall.forbid(r, 2);
  }
  EXPECT_FALSE(solve_hungarian(hall)->feasible);

  // One more allowed cell makes it feasible, and forces the assignment.
  hall.set(1, 2, 7);
  const Result<HungarianSolution> solved = solve_hungarian(hall);
  ASSERT_TRUE(solved->feasible);
  EXPECT_EQ(solved->assignment.col_of_row, (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(solved->assignment.cost, 5 + 7 + 5);
}

TEST(Hungarian, EmptyAndSingleMatrices) {
  const Result<HungarianSolution> empty = solve_hungarian(CostMatrix(0));
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->feasible);
  EXPECT_TRUE(empty->assignment.col_of_row.empty());
  EXPECT_EQ(empty->assignment.cost, 0);

  const Result<HungarianSolution> single = solve_hungarian(CostMatrix(1, -4));
  ASSERT_TRUE(single->feasible);
  EXPECT_EQ(single->assignment.col_of_row, (std::vector<int>{0}));
  EXPECT_EQ(single->assignment.cost, -4);
}

TEST(Hungarian, RejectsCostsThatCouldOverflow) {
  CostMatrix m(4, 1);
  const std::int64_t limit = CostMatrix::kMaxScaledCost / 5;
  m.set(2, 3, limit);
  EXPECT_TRUE(solve_hungarian(m).ok());
  m.set(2, 3, limit + 1);
  const Result<HungarianSolution> too_large = solve_hungarian(m);
  ASSERT_FALSE(too_large.ok());
  EXPECT_NE(too_large.error().message.find("(2, 3)"), std::string::npos)
      << too_large.error().message;
  m.set(2, 3, -limit - 1);
  EXPECT_FALSE(solve_hungarian(m).ok());
  EXPECT_FALSE(MurtyRanking::create(m).ok());
}

// The building block of Murty's ranking: re-optimising a solved state after barring one cell,
// with some rows frozen, by one augmentation equals solving the restricted problem from scratch.
TEST(HungarianSolver, OneAugmentationReoptimisesAfterAnExclusion) {
  for (unsigned seed = 1; seed <= 15; ++seed) {
    std::mt19937 rng(seed);
    for (int n = 2; n <= 6; ++n) {
      const CostMatrix m = random_matrix(rng, n, 0, 30);
      HungarianSolver solver;
      solver.reset(n);
      for (int r = 0; r < n; ++r) ASSERT_TRUE(solver.augment(m, r));
      std::vector<int> best(static_cast<std::size_t>(n));
      for (int r = 0; r < n; ++r) best[static_cast<std::size_t>(r)] = solver.column_of(r);

      const int frozen = static_cast<int>(seed % static_cast<unsigned>(n - 1));  // < n - 1
      const int row = frozen;
      const int barred = best[static_cast<std::size_t>(row)];
      std::vector<std::int64_t> potentials(solver.state_potentials_size());
      std::vector<int> matches(solver.state_matches_size());
      solver.save(potentials, matches);
      HungarianSolver child;
      child.reset(n);
      child.restore(potentials, matches);
      child.unassign(row);
      const std::vector<int> blocked{barred};
      const bool feasible = child.augment(m, row, frozen, blocked);

      // Brute force over the restricted problem: rows < frozen keep their columns, `row` avoids
      // `barred`.
      std::int64_t brute = -1;
      for (const Permutation& p : all_assignments(m)) {
        bool ok = p.cols[static_cast<std::size_t>(row)] != barred;
        for (int r = 0; r < frozen && ok; ++r) {
          ok = p.cols[static_cast<std::size_t>(r)] == best[static_cast<std::size_t>(r)];
        }
        if (ok) {
          brute = p.cost;
          break;
        }
      }
      ASSERT_EQ(feasible, brute >= 0);
      if (!feasible) continue;
      LinearAssignment a;
      child.copy_to(m, a);
      expect_consistent(m, a);
      EXPECT_EQ(a.cost, brute) << "seed " << seed << " n " << n;
      EXPECT_NE(a.col_of_row[static_cast<std::size_t>(row)], barred);
      for (int r = 0; r < frozen; ++r) {
        EXPECT_EQ(a.col_of_row[static_cast<std::size_t>(r)], best[static_cast<std::size_t>(r)]);
      }
    }
  }
}

// Drains a ranking; checks order, consistency and distinctness on the way.
std::vector<LinearAssignment> drain(MurtyRanking& ranking, std::size_t limit) {
  std::vector<LinearAssignment> out;
  while (out.size() < limit) {
    std::optional<LinearAssignment> next = ranking.next();
    if (!next) break;
    out.push_back(std::move(*next));
  }
  return out;
}

TEST(Murty, RanksAllAssignmentsInBruteForceOrder) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    for (int n = 1; n <= 6; ++n) {
      const CostMatrix m = random_matrix(rng, n, 0, seed % 2 == 0 ? 4 : 60);
      const std::vector<Permutation> brute = all_assignments(m);
      Result<MurtyRanking> ranking = MurtyRanking::create(m);
      ASSERT_TRUE(ranking.ok());
      const std::vector<LinearAssignment> ranked = drain(ranking.value(), brute.size() + 5);
      ASSERT_EQ(ranked.size(), brute.size()) << "seed " << seed << " n " << n;  // all n!, no more
      EXPECT_EQ(ranking->yielded(), static_cast<int>(brute.size()));
      std::set<std::vector<int>> seen;
      for (std::size_t k = 0; k < ranked.size(); ++k) {
        expect_consistent(m, ranked[k]);
        EXPECT_EQ(ranked[k].cost, brute[k].cost) << "rank " << k << " seed " << seed;
        if (k > 0) {
          EXPECT_LE(ranked[k - 1].cost, ranked[k].cost);
        }
        EXPECT_TRUE(seen.insert(ranked[k].col_of_row).second) << "duplicate at rank " << k;
      }
      EXPECT_FALSE(ranking.value().next().has_value());  // stays exhausted
    }
  }
}

TEST(Murty, FirstAssignmentsOfALargerMatrix) {
  std::mt19937 rng(99);
  const CostMatrix m = random_matrix(rng, 8, 0, 20);
  const std::vector<Permutation> brute = all_assignments(m);  // 40320
  Result<MurtyRanking> ranking = MurtyRanking::create(m);
  const std::vector<LinearAssignment> ranked = drain(ranking.value(), 300);
  ASSERT_EQ(ranked.size(), 300U);
  std::set<std::vector<int>> seen;
  for (std::size_t k = 0; k < ranked.size(); ++k) {
    EXPECT_EQ(ranked[k].cost, brute[k].cost) << "rank " << k;
    EXPECT_TRUE(seen.insert(ranked[k].col_of_row).second);
  }
}

TEST(Murty, SkipsForbiddenCellsAndEnumeratesExactlyTheAllowedAssignments) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    const int n = 3 + static_cast<int>(seed % 4);
    const CostMatrix m = random_matrix(rng, n, -5, 25, 0.35);
    const std::vector<Permutation> brute = all_assignments(m);
    Result<MurtyRanking> ranking = MurtyRanking::create(m);
    const std::vector<LinearAssignment> ranked = drain(ranking.value(), brute.size() + 5);
    ASSERT_EQ(ranked.size(), brute.size()) << "seed " << seed;
    std::set<std::vector<int>> expected;
    std::set<std::vector<int>> got;
    for (std::size_t k = 0; k < ranked.size(); ++k) {
      expect_consistent(m, ranked[k]);
      EXPECT_EQ(ranked[k].cost, brute[k].cost);
      expected.insert(brute[k].cols);
      got.insert(ranked[k].col_of_row);
    }
    EXPECT_EQ(got, expected);
  }
}

TEST(Murty, InfeasibleMatrixYieldsNothingAndOrderIsDeterministic) {
  CostMatrix infeasible(3, 1);
  for (int c = 0; c < 3; ++c) infeasible.forbid(0, c);
  Result<MurtyRanking> none = MurtyRanking::create(infeasible);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none.value().next().has_value());
  EXPECT_FALSE(none.value().next().has_value());
  EXPECT_EQ(none->yielded(), 0);

  // All-equal costs: every order is valid, but two rankings must agree exactly.
  const CostMatrix ties(5, 2);
  Result<MurtyRanking> a = MurtyRanking::create(ties);
  Result<MurtyRanking> b = MurtyRanking::create(ties);
  const std::vector<LinearAssignment> first = drain(a.value(), 1000);
  const std::vector<LinearAssignment> second = drain(b.value(), 1000);
  EXPECT_EQ(first.size(), 120U);
  EXPECT_EQ(first, second);

  // The reusing overload yields the same sequence.
  Result<MurtyRanking> c = MurtyRanking::create(ties);
  LinearAssignment reused;
  for (const LinearAssignment& expected : first) {
    ASSERT_TRUE(c.value().next(reused));
    EXPECT_EQ(reused, expected);
  }
  EXPECT_FALSE(c.value().next(reused));
}

// --- A* -------------------------------------------------------------------------------------

void expect_valid_path(const GridProblem& p, const GridPath& path, GridPoint start,
                       GridPoint goal) {
  ASSERT_FALSE(path.vertices.empty());
  EXPECT_EQ(path.vertices.front(), start);
  EXPECT_EQ(path.vertices.back(), goal);
  std::int64_t cost = 0;
  for (std::size_t k = 0; k < path.vertices.size(); ++k) {
    EXPECT_TRUE(p.grid.contains(path.vertices[k]));
    if (k == 0) continue;
    EXPECT_TRUE(GridGraph::adjacent(path.vertices[k - 1], path.vertices[k]));
    cost += move_cost(p, path.vertices[k - 1], path.vertices[k]);
  }
  EXPECT_EQ(cost, path.cost);
}

TEST(GridAStar, OptimalCostIsTheFreePathCostOnTheOpenGrid) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    GridProblem p;
    const int width = 1 + static_cast<int>(rng() % 9);
    const int height = 1 + static_cast<int>(rng() % 6);
    p.grid = GridGraph(width, height);
    p.dx_max = std::max(1, width - 1) + static_cast<int>(rng() % 2);  // also dx_max = 1
    GridAStarOptions options;
    options.lateral_moves = trial % 2 == 0 ? LateralMoves::kFirst : LateralMoves::kLast;
    GridAStar astar(p, options);
    for (int k = 0; k < 5; ++k) {  // several searches on one object reuse its workspace
      const GridPoint start{static_cast<int>(rng() % static_cast<unsigned>(width)),
                            static_cast<int>(rng() % static_cast<unsigned>(height))};
      const GridPoint goal{static_cast<int>(rng() % static_cast<unsigned>(width)),
                           static_cast<int>(rng() % static_cast<unsigned>(height))};
      const Result<GridPath> path = astar.find_path(start, goal);
      ASSERT_TRUE(path.ok()) << path.error().message;
      EXPECT_EQ(path->cost, free_path_cost(p, start, goal));
      // A cheapest path never leaves the bounding box: exactly manhattan moves.
      EXPECT_EQ(path->vertices.size(), static_cast<std::size_t>(manhattan(start, goal)) + 1);
      expect_valid_path(p, *path, start, goal);
    }
  }
}

TEST(GridAStar, TieBreakingMakesLateralMovesFirst) {
  GridProblem p;
  p.grid = GridGraph(5, 3);
  p.dx_max = 4;
  GridAStar astar(p);
  const Result<GridPath> path = astar.find_path({0, 0}, {3, 2});
  ASSERT_TRUE(path.ok());
  EXPECT_EQ(path->vertices,
            (std::vector<GridPoint>{{0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 2}, {3, 2}}));
  EXPECT_EQ(path->cost, 2 * 4 + 3);
  EXPECT_EQ(astar.expansions(), 6);  // the exact heuristic expands the path only

  const Result<GridPath> back = astar.find_path({4, 2}, {1, 1});
  EXPECT_EQ(back->vertices, (std::vector<GridPoint>{{4, 2}, {4, 1}, {3, 1}, {2, 1}, {1, 1}}));

  const Result<GridPath> stay = astar.find_path({2, 1}, {2, 1});
  EXPECT_EQ(stay->vertices, (std::vector<GridPoint>{{2, 1}}));
  EXPECT_EQ(stay->cost, 0);
}

TEST(GridAStar, LateralMovesLastDrivesFirst) {
  GridProblem p;
  p.grid = GridGraph(5, 3);
  p.dx_max = 4;
  GridAStarOptions options;
  options.lateral_moves = LateralMoves::kLast;
  GridAStar astar(p, options);
  const Result<GridPath> path = astar.find_path({0, 0}, {3, 2});
  ASSERT_TRUE(path.ok());
  EXPECT_EQ(path->vertices,
            (std::vector<GridPoint>{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2}}));
  EXPECT_EQ(path->cost, 2 * 4 + 3);
  const Result<GridPath> back = astar.find_path({4, 2}, {1, 1});
  EXPECT_EQ(back->vertices, (std::vector<GridPoint>{{4, 2}, {3, 2}, {2, 2}, {1, 2}, {1, 1}}));
}

TEST(GridAStar, RejectsPointsOutsideTheGrid) {
  GridProblem p;
  p.grid = GridGraph(3, 2);
  p.dx_max = 2;
  GridAStar astar(p);
  EXPECT_FALSE(astar.find_path({3, 0}, {0, 0}).ok());
  EXPECT_FALSE(astar.find_path({0, 0}, {0, -1}).ok());
  EXPECT_TRUE(astar.find_path({2, 1}, {0, 0}).ok());
}

}  // namespace
}  // namespace react::assignment
