#include "assignment_bench.hpp"

#include <lemon/list_graph.h>
#include <lemon/network_simplex.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "react/assignment/conflict_checker.hpp"
#include "react/assignment/hungarian_baseline.hpp"
#include "react/assignment/tcf_r2t.hpp"
#include "react/formation/interlaced.hpp"

namespace react::bench {
namespace {

using assignment::GridProblem;
using assignment::GridSolution;
using nlohmann::json;

struct Timing {
  double median = 0.0;
  double min = 0.0;
  double max = 0.0;
};

Timing summarize_ms(std::vector<double> samples) {
  std::sort(samples.begin(), samples.end());
  return {samples[samples.size() / 2], samples.front(), samples.back()};
}

json to_json(const Timing& t) { return {{"median", t.median}, {"min", t.min}, {"max", t.max}}; }

template <class F>
double time_ms(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// The Table I instance for n robots: the four-column interlaced structure as the robots'
// positions, the two-column one (ahead, past the narrowing) as the targets. The grid step is
// one interlaced row along x and one column along y, so every slot is its own cell.
Result<assignment::GridInstance> table_instance(int n) {
  formation::InterlacedOptions options;  // the default spacings; the grid is in their units
  const formation::InterlacedGenerator generator(options);
  const auto four = generator.layout(n, std::min(4, n));
  const auto two = generator.layout(n, std::min(2, n));
  if (!four.ok()) return Error{four.error().message};
  if (!two.ok()) return Error{two.error().message};
  std::vector<Eigen::Vector2d> robots;
  std::vector<Eigen::Vector2d> targets;
  for (const auto& slot : four->slots) robots.push_back(slot.offset);
  for (const auto& slot : two->slots) targets.push_back(slot.offset + Eigen::Vector2d(10.0, 0.0));
  assignment::GridOptions grid;
  grid.cell_x = options.longitudinal_spacing;
  grid.cell_y = options.lateral_spacing;
  return assignment::make_grid_problem(robots, targets, grid);
}

json points(const std::vector<assignment::GridPoint>& ps) {
  json out = json::array();
  for (const auto& p : ps) out.push_back({p.x, p.y});
  return out;
}

json solution_json(const GridSolution& s) {
  json paths = json::array();
  for (const auto& path : s.paths) paths.push_back(points(path));
  return {
      {"assignment", s.assignment}, {"paths", paths}, {"makespan", s.makespan}, {"cost", s.cost}};
}

json solution_summary(const GridProblem& problem, const GridSolution& s) {
  const assignment::ConflictReport report = assignment::check_solution(problem, s);
  return {{"makespan", s.makespan},
          {"cost", s.cost},
          {"column_changes", s.column_changes},
          {"conflicts", report.vertex_conflicts + report.swap_conflicts},
          {"valid", report.ok()}};
}

// LEMON's network simplex on the final network of TCF-R2T: the library alternative the issue
// allows, timed on the same network for the record.
double lemon_network_simplex_ms(const assignment::FlowNetwork& network, int source, int sink,
                                int amount, std::int64_t* cost) {
  lemon::ListDigraph graph;
  std::vector<lemon::ListDigraph::Node> nodes;
  for (int v = 0; v < network.node_count(); ++v) nodes.push_back(graph.addNode());
  lemon::ListDigraph::ArcMap<int> capacity(graph);
  lemon::ListDigraph::ArcMap<long long> arc_cost(graph);
  for (int tail = 0; tail < network.node_count(); ++tail) {
    for (int a = network.arcs_begin(tail); a < network.arcs_end(tail); ++a) {
      if (!network.is_forward(a)) continue;
      const auto arc = graph.addArc(nodes[static_cast<std::size_t>(tail)],
                                    nodes[static_cast<std::size_t>(network.head(a))]);
      capacity[arc] = network.capacity(a);
      arc_cost[arc] = network.cost(a);
    }
  }
  lemon::NetworkSimplex<lemon::ListDigraph, int, long long> simplex(graph);
  simplex.upperMap(capacity).costMap(arc_cost).stSupply(
      nodes[static_cast<std::size_t>(source)], nodes[static_cast<std::size_t>(sink)], amount);
  bool optimal = false;
  const double ms = time_ms([&] { optimal = simplex.run() == simplex.OPTIMAL; });
  *cost = optimal ? static_cast<std::int64_t>(simplex.totalCost()) : -1;
  return ms;
}

}  // namespace

int run_assignment_bench(const AssignmentBenchOptions& options, std::ostream& out) {
  json results = json::array();
  json dump = {{"instances", json::array()}};
  bool failed = false;
  for (int n : options.sizes) {
    const Result<assignment::GridInstance> instance = table_instance(n);
    if (!instance.ok()) {
      out << "n = " << n << ": cannot build the instance: " << instance.error().message << "\n";
      return 1;
    }
    const GridProblem& problem = instance->problem;

    // TCF-R2T as shipped (direct-arc expansion), and with the paper's edge gadget.
    assignment::TcfR2tOptions fast;
    fast.expansion = assignment::EdgeExpansion::kDirectArcs;
    assignment::TcfR2tOptions paper;
    paper.expansion = assignment::EdgeExpansion::kPaperGadget;
    assignment::TcfR2tSolver tcf(fast);
    assignment::TcfR2tSolver tcf_paper(paper);
    std::vector<double> tcf_ms;
    std::vector<double> tcf_paper_ms;
    std::vector<double> hungarian_ms;
    Result<assignment::TcfR2tResult> tcf_result = Error{"not run"};
    Result<assignment::TcfR2tResult> tcf_paper_result = Error{"not run"};
    Result<assignment::HungarianBaselineResult> baseline = Error{"not run"};
    // The baseline's A* paths drive forward first and change column at the target's x: on
    // this scenario the shape with which it finds conflict-free assignments soonest (with
    // column changes first it hits the cap from N = 30 on; both are reported).
    assignment::HungarianBaselineOptions baseline_options;
    baseline_options.max_assignments = options.hungarian_cap;
    baseline_options.lateral_moves = assignment::LateralMoves::kLast;
    assignment::HungarianBaselineOptions lateral_first = baseline_options;
    lateral_first.lateral_moves = assignment::LateralMoves::kFirst;
    std::vector<double> lateral_first_ms;
    Result<assignment::HungarianBaselineResult> baseline_first = Error{"not run"};
    for (int r = 0; r < options.repeat; ++r) {
      tcf_ms.push_back(time_ms([&] { tcf_result = tcf.solve(problem); }));
      tcf_paper_ms.push_back(time_ms([&] { tcf_paper_result = tcf_paper.solve(problem); }));
      hungarian_ms.push_back(time_ms(
          [&] { baseline = assignment::solve_hungarian_baseline(problem, baseline_options); }));
      lateral_first_ms.push_back(time_ms(
          [&] { baseline_first = assignment::solve_hungarian_baseline(problem, lateral_first); }));
    }
    if (!tcf_result.ok() || !tcf_paper_result.ok() || !baseline.ok() || !baseline_first.ok()) {
      out << "n = " << n << ": a solver failed: "
          << (!tcf_result.ok()         ? tcf_result.error().message
              : !tcf_paper_result.ok() ? tcf_paper_result.error().message
              : !baseline.ok()         ? baseline.error().message
                                       : baseline_first.error().message)
          << "\n";
      return 1;
    }

    // The min-cost flow alone on the final network: ours against LEMON's network simplex.
    assignment::TimeExpandedNetwork network;
    network.build(problem, tcf_result->solution.makespan, fast.expansion);
    assignment::MinCostFlow mcmf;
    std::vector<double> primal_dual_ms;
    std::vector<double> simplex_ms;
    std::int64_t simplex_cost = 0;
    for (int r = 0; r < options.repeat; ++r) {
      network.flow_network().clear_flow();
      primal_dual_ms.push_back(time_ms(
          [&] { mcmf.solve(network.flow_network(), network.source(), network.sink(), n); }));
      simplex_ms.push_back(lemon_network_simplex_ms(network.flow_network(), network.source(),
                                                    network.sink(), n, &simplex_cost));
    }

    json row = {{"n", n},
                {"grid", {{"width", problem.grid.width()}, {"height", problem.grid.height()}}},
                {"tcf_ms", to_json(summarize_ms(tcf_ms))},
                {"tcf_paper_gadget_ms", to_json(summarize_ms(tcf_paper_ms))},
                {"hungarian_ms", to_json(summarize_ms(hungarian_ms))},
                {"tcf", solution_summary(problem, tcf_result->solution)},
                {"tcf_paper_gadget", solution_summary(problem, tcf_paper_result->solution)},
                {"tcf_statistics",
                 {{"lower_bound", tcf_result->statistics.lower_bound},
                  {"horizons_tried", tcf_result->statistics.horizons_tried},
                  {"mcmf_phases", tcf_result->statistics.mcmf_phases},
                  {"network_nodes", tcf_result->statistics.network_nodes},
                  {"network_arcs", tcf_result->statistics.network_arcs}}},
                {"mcmf_comparison",
                 {{"primal_dual_ms", to_json(summarize_ms(primal_dual_ms))},
                  {"lemon_network_simplex_ms", to_json(summarize_ms(simplex_ms))},
                  {"costs_agree", simplex_cost == tcf_result->solution.cost}}}};
    json hungarian = {{"assignments_tried", baseline->assignments_tried},
                      {"cap_hit", baseline->cap_hit},
                      {"found", baseline->found}};
    if (baseline->found) hungarian.update(solution_summary(problem, baseline->solution));
    row["hungarian"] = hungarian;
    row["hungarian_lateral_first_ms"] = to_json(summarize_ms(lateral_first_ms));
    row["hungarian_lateral_first"] = {{"assignments_tried", baseline_first->assignments_tried},
                                      {"cap_hit", baseline_first->cap_hit},
                                      {"found", baseline_first->found}};
    failed = failed || !row["tcf"]["valid"].get<bool>() ||
             !row["tcf_paper_gadget"]["valid"].get<bool>() ||
             row["tcf"]["cost"] != row["tcf_paper_gadget"]["cost"] ||
             !row["mcmf_comparison"]["costs_agree"].get<bool>() ||
             (baseline->found && !row["hungarian"]["valid"].get<bool>());
    results.push_back(row);

    if (!options.dump_file.empty()) {
      dump["instances"].push_back(
          {{"n", n},
           {"grid", {{"width", problem.grid.width()}, {"height", problem.grid.height()}}},
           {"dx_max", problem.dx_max},
           {"robots", points(problem.robots)},
           {"targets", points(problem.targets)},
           {"tcf", solution_json(tcf_result->solution)},
           {"hungarian", baseline->found ? solution_json(baseline->solution) : json(nullptr)}});
    }
  }

  if (!options.dump_file.empty()) {
    std::ofstream file(options.dump_file);
    if (!file) {
      out << "cannot write " << options.dump_file << "\n";
      return 1;
    }
    file << dump.dump(1) << "\n";
  }

  if (options.json) {
    out << json{{"bench", "assignment"}, {"repeat", options.repeat}, {"results", results}}.dump(2)
        << "\n";
    return failed ? 1 : 0;
  }

  // The paper's Table I layout: sizes as columns.
  const auto cell = [](double v) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(v < 10 ? 3 : 1) << v;
    return s.str();
  };
  out << "Runtime of conflict-free assignment, median of " << options.repeat
      << " runs [ms] (interlaced 4 -> 2 columns)\n";
  out << std::left << std::setw(22) << "N";
  for (const json& row : results) out << std::right << std::setw(11) << row["n"].get<int>();
  out << "\n" << std::left << std::setw(22) << "Hungarian-based";
  for (const json& row : results) {
    const bool found = row["hungarian"]["found"].get<bool>();
    const std::string ms = cell(row["hungarian_ms"]["median"].get<double>());
    out << std::right << std::setw(11) << (found ? ms : ">" + ms);
  }
  out << "\n" << std::left << std::setw(22) << "TCF-R2T";
  for (const json& row : results) {
    out << std::right << std::setw(11) << cell(row["tcf_ms"]["median"].get<double>());
  }
  // Reduction of TCF-R2T's runtime against a baseline's; ">=" when the baseline stopped at the
  // cap without a conflict-free assignment, whose runtime then only bounds its own from below.
  const auto reduction_row = [&](const char* label, const char* key, const char* ms_key) {
    out << "\n" << std::left << std::setw(22) << label;
    for (const json& row : results) {
      const double h = row[ms_key]["median"].get<double>();
      const double t = row["tcf_ms"]["median"].get<double>();
      const bool found = row[key]["found"].get<bool>();
      out << std::right << std::setw(11) << ((found ? "" : ">=") + cell(100.0 * (h - t) / h));
    }
  };
  reduction_row("Reduction [%]", "hungarian", "hungarian_ms");
  out << "\n" << std::left << std::setw(22) << "Hungarian, lateral 1st";
  for (const json& row : results) {
    const bool found = row["hungarian_lateral_first"]["found"].get<bool>();
    const std::string ms = cell(row["hungarian_lateral_first_ms"]["median"].get<double>());
    out << std::right << std::setw(11) << (found ? ms : ">" + ms);
  }
  reduction_row("Reduction, lat. 1st [%]", "hungarian_lateral_first", "hungarian_lateral_first_ms");
  out << "\n" << std::left << std::setw(22) << "TCF-R2T (paper gadget)";
  for (const json& row : results) {
    out << std::right << std::setw(11) << cell(row["tcf_paper_gadget_ms"]["median"].get<double>());
  }
  out << "\n" << std::left << std::setw(22) << "MCMF ours / LEMON NS";
  for (const json& row : results) {
    const double ours = row["mcmf_comparison"]["primal_dual_ms"]["median"].get<double>();
    const double lemon = row["mcmf_comparison"]["lemon_network_simplex_ms"]["median"].get<double>();
    out << std::right << std::setw(11) << cell(ours / lemon);
  }
  out << "\n" << std::left << std::setw(22) << "TCF makespan / cost";
  for (const json& row : results) {
    out << std::right << std::setw(11)
        << (std::to_string(row["tcf"]["makespan"].get<int>()) + "/" +
            std::to_string(row["tcf"]["cost"].get<long>()));
  }
  out << "\n" << std::left << std::setw(22) << "Hungarian makespan/cost";
  for (const json& row : results) {
    const json& h = row["hungarian"];
    out << std::right << std::setw(11)
        << (h["found"].get<bool>() ? std::to_string(h["makespan"].get<int>()) + "/" +
                                         std::to_string(h["cost"].get<long>())
                                   : std::string("-"));
  }
  out << "\n";
  out << "Hungarian-based: A* paths that change column last; lateral 1st: plain A* tie-breaking\n"
         ">T: the baseline tried "
      << options.hungarian_cap
      << " assignments (--hungarian-cap) in T ms without finding a conflict-free one\n";
  if (failed) out << "a solution failed the conflict checker, or two solvers' costs disagree\n";
  return failed ? 1 : 0;
}

}  // namespace react::bench
