// `colloco optimize SCENARIO.yaml [--grid N] [--out DIR] [--quiet]`: build the scenario's optimal
// control problem, solve it, write DIR/solution.json atomically.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/solution_paths.hpp"
#include "commands.hpp"

namespace colloco::cli {

namespace {

struct OptimizeArgs {
  std::string scenario;
  std::string out;
  int grid = 0;
  int repeat = 1;
  bool quiet = false;
};

int runOptimize(const OptimizeArgs& args) {
  const scenario::Scenario sc = scenario::loadScenario(args.scenario);
  const std::string outDir = args.out.empty() ? "renders/" + sc.name : args.out;

  // progress: one live line on a terminal, nothing otherwise (the summary follows)
  const bool live = !args.quiet && isatty(STDERR_FILENO);
  std::function<bool(const IterationInfo&)> progress;
  if (live) {
    progress = [](const IterationInfo& it) {
      std::fprintf(stderr, "\r  iteration %4d  objective %-12.6g  infeasibility %-9.2e  %7.3f s",
                   it.iteration, it.objective, it.primalInfeasibility, it.elapsedSeconds);
      return true;
    };
  }
  scenario::ScenarioSolution sol = scenario::optimizeScenario(sc, args.grid, progress);
  if (live) std::fprintf(stderr, "\n");
  // timing runs: keep the fastest solve (the first one pays one-off library set-up costs)
  for (int k = 1; k < args.repeat; ++k) {
    scenario::ScenarioSolution again = scenario::optimizeScenario(sc, args.grid);
    if (!args.quiet)
      std::cout << "  repeat " << k << ": " << again.result.report.wallSeconds * 1e3 << " ms wall, "
                << again.result.report.cpuSeconds * 1e3 << " ms CPU\n";
    if (again.result.report.wallSeconds < sol.result.report.wallSeconds) sol = std::move(again);
  }

  const std::string path = (std::filesystem::path(outDir) / "solution.json").string();
  nlohmann::json solution = scenario::relativeSolutionPaths(scenario::solutionJson(sc, sol), path);
  solution["run_id"] = newRunId();
  scenario::writeJsonAtomically(solution, path);

  const SolveReport& r = sol.result.report;
  if (!args.quiet) {
    std::cout << sc.name << ": " << r.status << " after " << r.iterations << " iterations, "
              << std::setprecision(4) << r.wallSeconds * 1e3 << " ms (" << r.cpuSeconds * 1e3
              << " ms CPU); objective " << std::setprecision(8) << r.objective << "; duration "
              << sol.result.trajectory.endTime() - sol.result.trajectory.startTime() << " s\n"
              << "  NLP: " << r.sizes.variables << " variables, " << r.sizes.equalityConstraints
              << " equality and " << r.sizes.inequalityConstraints << " inequality constraints, "
              << r.sizes.jacobianNonZeros << " Jacobian non-zeros, " << r.sizes.gridPoints
              << " grid points\n"
              << "  wrote " << path << "\n";
  }
  if (!r.converged) {
    std::cerr << "colloco optimize: the solver did not converge (Ipopt status " << r.status
              << "); the last iterate is saved in " << path << ", marked not converged\n";
    return kSolverFailure;
  }
  return kOk;
}

}  // namespace

void addOptimizeCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<OptimizeArgs>();
  auto* sub = app.add_subcommand("optimize", "solve a scenario's optimal control problem");
  sub->add_option("scenario", args->scenario, "scenario file (YAML)")->required();
  sub->add_option("--grid", args->grid, "grid points of every phase (overrides the file)")
      ->check(CLI::Range(2, 100000));
  sub->add_option("--out", args->out, "output directory (default renders/<scenario name>)");
  sub->add_option("--repeat", args->repeat,
                  "solve K times and keep the fastest (timing; default 1)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--quiet", args->quiet, "print nothing but errors");
  sub->callback([args, &exitCode] {
    exitCode = withContext(args->scenario, [&] { return runOptimize(*args); });
  });
}

}  // namespace colloco::cli
