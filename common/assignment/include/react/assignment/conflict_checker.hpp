#pragma once

#include <string>
#include <vector>

#include "react/assignment/grid_problem.hpp"

namespace react::assignment {

// The verdict of check_solution: empty `problems` means the solution is valid.
struct ConflictReport {
  std::vector<std::string> problems;  // one line per violated rule, naming robots and time
  int vertex_conflicts = 0;           // two robots on one vertex at one time step
  int swap_conflicts = 0;             // two robots exchanging vertices along one edge

  bool ok() const { return problems.empty(); }
};

// Checks any solution independently of the solver that produced it: one path per robot, all
// makespan + 1 long, starting at the robot and ending on its assigned target; the assignment is
// a permutation; each step stays or moves along one grid edge inside the grid; no two robots
// share a vertex at a time step; no two robots swap along an edge; the reported cost and column
// changes match the paths.
ConflictReport check_solution(const GridProblem& problem, const GridSolution& solution);

}  // namespace react::assignment
