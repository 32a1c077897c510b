// `colloco run SCENARIO.yaml [--out DIR] [--grid N] [--no-render] [--no-robustness]
//  [--quiet | --verbose]`: optimize → save the solution → replay in MuJoCo → validate → the
// robustness sweep (when the scenario has a `robustness` map) → render → report.
//
// Outputs in DIR (default renders/<scenario name>), each written atomically: solution.json,
// model.xml, timeseries.csv, report.json, video.mp4, filmstrip.png, figures/*.png|svg and
// report.html. Exit codes: 0 validation passed, 1 validation failed, 2 bad input, 3 the solver
// did not converge (solution.json is still written, marked not converged).
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "colloco/mujoco/filmstrip.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/mujoco/video.hpp"
#include "colloco/report/figures.hpp"
#include "colloco/report/html.hpp"
#include "colloco/run/robustness.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "colloco/scenario/solution_paths.hpp"
#include "commands.hpp"
#include "robustness_cli.hpp"
#include "run_figures.hpp"
#include "run_page.hpp"
#include "run_scenario.hpp"
#include "validation.hpp"

namespace colloco::cli {

namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string scenario, out;
  int grid = 0;
  bool noRender = false, noRobustness = false, quiet = false, verbose = false;
};

/// One live line per stage on a terminal, plain log lines otherwise.
class Progress {
 public:
  Progress(bool quiet, bool verbose) : quiet_(quiet), verbose_(verbose), tty_(isatty(2) != 0) {}
  /// A transient status line (overwritten on a terminal; only with --verbose in logs).
  void update(const std::string& line) {
    if (quiet_) return;
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s", line.c_str());
      std::fflush(stderr);
      live_ = true;
    } else if (verbose_) {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
  }
  /// A stage result, kept in the output.
  void done(const std::string& line) {
    if (quiet_) return;
    if (tty_ && live_) std::fprintf(stderr, "\r\033[K");
    live_ = false;
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool quiet_, verbose_, tty_, live_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string fmt(const char* format, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), format, a);
  return buf;
}

using run::RenderSettings;
using run::renderSettings;

/// Writes `solution` — a solution document in its stored form, its paths relative to `outDir`
/// (scenario::relativeSolutionPaths) — to outDir/solution.json, then replays, validates, renders.
int replayValidateRender(const RunArgs& args, Progress& progress, const RunScenario& sc,
                         const fs::path& outDir, const nlohmann::json& solution,
                         const SolveReport& r);

/// A freshly made solution document (paths relative to the working directory) in the stored
/// form for outDir/solution.json.
nlohmann::json storedSolution(const nlohmann::json& solution, const fs::path& outDir) {
  return scenario::relativeSolutionPaths(solution, (outDir / "solution.json").string());
}

/// An Ipopt iteration as a live progress line.
std::function<bool(const IterationInfo&)> iterationLine(Progress& progress,
                                                        const std::string& name) {
  return [&progress, name](const IterationInfo& it) {
    progress.update(name + ": optimize iteration " + std::to_string(it.iteration) +
                    fmt("  objective %.6g", it.objective) +
                    fmt("  infeasibility %.2e", it.primalInfeasibility) +
                    fmt("  %.2f s", it.elapsedSeconds));
    return true;
  };
}

fs::path outputDir(const RunArgs& args, const RunScenario& sc) {
  const fs::path dir = args.out.empty() ? fs::path("renders") / sc.name : fs::path(args.out);
  createDirectories(dir.string());
  return dir;
}

int runScenario(const RunArgs& args) {
  Progress progress(args.quiet, args.verbose);
  const RunScenario sc = loadRunScenario(args.scenario);  // bad input fails before any output
  progress.update(sc.name + ": optimizing…");
  const scenario::Scenario scenarioFile = scenario::loadScenario(args.scenario);
  const scenario::ScenarioSolution sol =
      scenario::optimizeScenario(scenarioFile, args.grid, iterationLine(progress, sc.name));
  const fs::path dir = outputDir(args, sc);
  nlohmann::json solution = storedSolution(scenario::solutionJson(scenarioFile, sol), dir);
  solution["run_id"] = newRunId();
  return replayValidateRender(args, progress, sc, dir, solution, sol.result.report);
}

int replayValidateRender(const RunArgs& args, Progress& progress, const RunScenario& sc,
                         const fs::path& outDir, const nlohmann::json& solution,
                         const SolveReport& r) {
  const RenderSettings render = renderSettings(sc.render, sc.file);
  const fs::path solutionPath = outDir / "solution.json";
  // this command's id, on report.json, robustness.json and the page; solution.json keeps the id
  // of the run that solved it (`colloco render` writes it back unchanged)
  const std::string runId = newRunId();
  RunOutputs outputs(outDir.string());
  const std::string solutionText = scenario::jsonText(solution);
  writeFileAtomically(solutionPath.string(), solutionText);
  outputs.add("solution.json", solutionText);
  progress.done(sc.name + ": optimize " + r.status + " after " + std::to_string(r.iterations) +
                " iterations" + fmt(", %.3f s", r.wallSeconds) +
                fmt(", objective %.6g", r.objective) + "; NLP " +
                std::to_string(r.sizes.variables) + " variables, " +
                std::to_string(r.sizes.equalityConstraints) + " equalities");
  nlohmann::json report;
  report["run_id"] = runId;
  report["solution_run_id"] = solution.contains("run_id") ? solution["run_id"] : nlohmann::json();
  report["scenario"] = {{"name", sc.name}, {"file", sc.file}};
  report["nlp"] = solution["nlp"];
  report["solve"] = solution["solve"];
  if (!solution["solve"]["converged"].get<bool>()) {
    report["outputs"] = outputs.json();
    scenario::writeJsonAtomically(report, (outDir / "report.json").string());
    std::cerr << "colloco run: the solver did not converge (Ipopt status " << r.status
              << "); the last iterate is in " << solutionPath.string() << "\n";
    return kSolverFailure;
  }

  // 2. replay in MuJoCo, 3. validate
  progress.update(sc.name + ": replaying in MuJoCo…");
  run::ValidatedReplay validated = run::replayAndValidate(sc, solutionPath.string(), report);
  const mj::SolutionReplayInput& input = validated.input;
  mj::SolutionReplay& replay = validated.replay;
  const nlohmann::json& rep = replay.report["replay"];
  progress.done(sc.name + ": replay" + fmt(" joint RMS %.3g rad", rep.value("joint_rms_rad", NAN)) +
                fmt(", max %.3g rad", rep.value("joint_max_rad", NAN)) +
                (rep.value("fell", false) ? ", FELL" : ", did not fall"));
  const bool passed = validated.passed;
  if (replay.report["validation"].value("recommended", false))
    progress.done("  (no validation in the scenario: the recommended checks)");
  for (const auto& c : replay.report["validation"]["checks"]) {
    progress.done(std::string("  ") + (c["passed"].get<bool>() ? "pass  " : "FAIL  ") +
                  c["name"].get<std::string>() + " = " + c["value"].dump() + "  " +
                  c["limit"].dump());
  }
  outputs.add("model.xml", replay.mjcf);
  outputs.add("timeseries.csv", replay.timeseriesCsv);
  replay.report["outputs"] = outputs.json();
  mj::writeReplayOutputs(outDir.string(), replay);

  // the robustness sweep, when the scenario asks for one
  nlohmann::json robustness;
  bool robust = true;
  if (!args.noRobustness && sc.robustness && !sc.robustness.IsNull()) {
    const run::RobustnessSpec spec = run::robustnessSpec(sc.robustness, sc.file);
    run::SweepOptions so;
    so.progress = robustnessProgress(args.quiet, sc.name);
    const nlohmann::json partial = run::robustnessSweep(sc, solutionPath.string(), spec, so);
    robustness = finishRobustness(partial, outDir, spec.minPassRate, runId);
    outputs.addFile("robustness.json");
    for (const auto& f : robustness["figures"]) {
      const std::string png = f.get<std::string>();
      outputs.addFigure(png);
    }
    robust = robustness["passed"].get<bool>();
    progress.done(sc.name + ": " + robustnessLine(robustness) +
                  (robust ? "" : " — BELOW min_pass_rate"));
    replay.report["robustness"] = {{"file", "robustness.json"},
                                   {"samples", robustness["samples"]},
                                   {"pass_rate", robustness["pass_rate"]},
                                   {"wilson_95", robustness["wilson_95"]},
                                   {"min_pass_rate", robustness["min_pass_rate"]},
                                   {"passed", robust}};
    replay.report["outputs"] = outputs.json();
    scenario::writeJsonAtomically(replay.report, (outDir / "report.json").string());
  }

  // 4. render
  if (!args.noRender && render.enabled) {
    auto m = mj::loadXmlString(replay.mjcf, "model.xml");
    const auto frames = run::videoFrames(validated, render.fps / render.speed);
    mj::ReplayVideoOptions vo = run::videoOptions(render, !replay.result.metrics.feet.empty());
    vo.progress = [&](int done, int total) {
      progress.update(sc.name + ": rendering frame " + std::to_string(done) + " / " +
                      std::to_string(total));
    };
    const int n =
        mj::writeReplayVideo((outDir / "video.mp4").string(), *input.model, m.get(), frames, vo);
    mj::ReplayFilmstripOptions fo;
    fo.snapshots = render.snapshots;
    fo.times = run::phaseSnapshotTimes(
        validated.document.trajectory,
        rep.value("periodic", false) ? rep.value("period_s", 0.0) : 0.0, frames.back().t);
    fo.ghost = render.ghost;
    fo.render.camera = vo.render.camera;
    fo.render.contactForces = vo.render.contactForces;
    mj::writeReplayFilmstrip((outDir / "filmstrip.png").string(), *input.model, m.get(), frames,
                             fo);
    progress.update(sc.name + ": drawing figures…");
    const auto figures =
        writeRunFigures(outDir / "figures", runFigureData(input, replay, m.get(), sc.file));
    const report::ReportPage page =
        runReportPage({sc, r, runId, replay.report, passed, robustness, figures, "video.mp4",
                       "filmstrip.png", *input.model, m.get(), replay.result, &frames});
    report::writeReportHtml((outDir / "report.html").string(), page);
    replay.report["render"] = {{"video", "video.mp4"},    {"frames", n},
                               {"fps", render.fps},       {"width", render.width},
                               {"height", render.height}, {"filmstrip", "filmstrip.png"},
                               {"html", "report.html"},   {"figures", nlohmann::json::array()}};
    for (const auto& f : figures) replay.report["render"]["figures"].push_back(f.path);
    for (const char* f : {"video.mp4", "filmstrip.png", "report.html"}) outputs.addFile(f);
    for (const auto& f : figures) {
      outputs.addFigure(f.path);
    }
    replay.report["outputs"] = outputs.json();
    scenario::writeJsonAtomically(replay.report, (outDir / "report.json").string());
    progress.done(sc.name + ": rendered " + std::to_string(n) + " frames, filmstrip, " +
                  std::to_string(figures.size()) + " figures, report.html");
  }
  progress.done(sc.name + (passed ? ": validation passed" : ": VALIDATION FAILED") + " (" +
                outDir.string() + fmt(", %.1f s)", progress.elapsed()));
  return passed && robust ? kOk : kValidationFailed;
}

}  // namespace

SolveReport reportFromSolution(const nlohmann::json& solution, const std::string& file) {
  SolveReport r;
  // an integer field: a JSON integer that fits an int (converting a float or a larger number
  // would be undefined behaviour)
  const auto integer = [&](const nlohmann::json& group, const char* name, const char* key) {
    const nlohmann::json& x = group.at(key);
    const bool fits = x.is_number_unsigned() ? x.get<std::uint64_t>() <= INT_MAX
                      : x.is_number_integer()
                          ? x.get<std::int64_t>() >= INT_MIN && x.get<std::int64_t>() <= INT_MAX
                          : false;
    if (!fits)
      throw InputError(file + ": " + name + "." + key + ": expected an integer, got " + x.dump());
    return x.get<int>();
  };
  try {
    const auto& solve = solution.at("solve");
    const auto& nlp = solution.at("nlp");
    r.status = solve.at("status").get<std::string>();
    r.converged = solve.at("converged").get<bool>();
    r.iterations = integer(solve, "solve", "iterations");
    r.wallSeconds = solve.at("wall_s").get<double>();
    r.objective = solve.at("objective").get<double>();
    r.sizes.variables = integer(nlp, "nlp", "variables");
    r.sizes.equalityConstraints = integer(nlp, "nlp", "equality_constraints");
    r.sizes.inequalityConstraints = integer(nlp, "nlp", "inequality_constraints");
    r.sizes.gridPoints = integer(nlp, "nlp", "grid_points");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not a solution of colloco optimize or run: " + e.what());
  }
  return r;
}

namespace {

struct RenderArgs {
  std::string dir, scenario;
  bool quiet = false, verbose = false;
};

int renderDir(const RenderArgs& args) {
  const fs::path dir(args.dir);
  const std::string solutionFile = (dir / "solution.json").string();
  // `solution` itself is written back unchanged
  const nlohmann::json solution = readJsonFile(solutionFile);
  const std::string scenarioFile =
      args.scenario.empty() ? scenarioOfSolution(solution, solutionFile) : args.scenario;
  const RunScenario sc = loadRunScenario(scenarioFile);
  const SolveReport r = reportFromSolution(solution, solutionFile);
  RunArgs run;
  run.scenario = scenarioFile;
  run.out = args.dir;
  run.quiet = args.quiet;
  run.verbose = args.verbose;
  run.noRobustness = true;  // rendering again does not repeat the sweep
  Progress progress(args.quiet, args.verbose);
  return replayValidateRender(run, progress, sc, dir, solution, r);
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<RenderArgs>();
  auto* sub = app.add_subcommand(
      "render", "replay DIR/solution.json again and write the video, filmstrip, figures, pages");
  sub->add_option("dir", args->dir, "output folder of colloco run or optimize")->required();
  sub->add_option("--scenario", args->scenario,
                  "scenario file (default: the one the solution names)");
  sub->add_flag("--quiet", args->quiet, "no progress output");
  sub->add_flag("--verbose", args->verbose, "progress lines also when not on a terminal");
  sub->callback([args, &exitCode] {
    exitCode = withContext(args->dir + "/solution.json", [&] { return renderDir(*args); });
  });
}

void addRunCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<RunArgs>();
  auto* sub = app.add_subcommand(
      "run", "optimize, replay in MuJoCo, validate, render and report a scenario");
  sub->add_option("scenario", args->scenario, "scenario file (YAML)")->required();
  sub->add_option("--out", args->out, "output directory (default renders/<scenario name>)");
  sub->add_option("--grid", args->grid, "grid points (overrides the scenario)")
      ->check(CLI::Range(2, 100000));
  sub->add_flag("--no-render", args->noRender, "skip the video, filmstrip, figures and page");
  sub->add_flag("--no-robustness", args->noRobustness, "skip the scenario's robustness sweep");
  sub->add_flag("--quiet", args->quiet, "no progress output");
  sub->add_flag("--verbose", args->verbose, "progress lines also when not on a terminal");
  sub->callback([args, &exitCode] {
    exitCode = withContext(args->scenario, [&] { return runScenario(*args); });
  });
}

}  // namespace colloco::cli
