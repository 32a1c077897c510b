// `colloco replay SOLUTION.json [--scenario SCENARIO.yaml] [--cycles K] [--open-loop] --out DIR`:
// replay a solution in MuJoCo under PD + feedforward (muscles in the loop for muscle models) and
// write DIR/model.xml, DIR/report.json and DIR/timeseries.csv atomically. With the scenario's
// `validation` map the report gets a "validation" verdict and a failed check exits 1.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/scenario/scenario.hpp"
#include "commands.hpp"
#include "validation.hpp"

namespace colloco::cli {

namespace {

struct ReplayArgs {
  std::string solution;
  std::string scenario;
  std::string out;
  int cycles = 0;
  bool openLoop = false;
  bool quiet = false;
};

std::string describe(const nlohmann::json& x) {
  if (x.is_null()) return "n/a";
  std::ostringstream o;
  if (x.is_number())
    o << std::setprecision(4) << x.get<double>();
  else
    o << x;
  return o.str();
}

int runReplay(const ReplayArgs& args) {
  if (args.cycles < 0) throw InputError("--cycles: must be >= 1");
  const mj::SolutionDocument sol = mj::loadSolutionFile(args.solution);

  // the scenario: given, or the one the solution names (if it still exists; loadSolutionFile
  // resolves it against the solution's folder)
  std::string scenarioFile = args.scenario;
  std::error_code ignored;
  if (scenarioFile.empty() && !sol.scenarioFile.empty() &&
      std::filesystem::is_regular_file(sol.scenarioFile, ignored))
    scenarioFile = sol.scenarioFile;
  mj::SolutionReplayInput input;
  YAML::Node validation;
  if (!scenarioFile.empty()) {
    const scenario::Scenario sc = scenario::loadScenario(scenarioFile);
    input.name = sc.name;
    input.model = sc.model;
    input.muscles = sc.muscleModel;
    input.trajectory = sol.trajectory;
    input.solutionJoints = sol.joints;
    input.replay = sc.replay;
    input.configFile = sc.file;
    input.actuators = sc.actuators;
    input.urdfOptions.floatingBase = sc.floatingBase;
    input.urdfOptions.lockedJoints = sc.lockedJoints;
    input.urdfOptions.balanceInertia = sc.balanceInertia;
    input.controlLimits = sol.controlLimits;
    input.planForces = sol.planForces;
    input.planCops = sol.planCops;
    input.planFriction = sol.planFriction;
    input.planChecks = sol.planChecks;
    validation = sc.validation;
    if (!sol.musclesFile.empty() && !sc.muscleModel)
      throw InputError(args.solution + ": the solution is muscle-driven, the scenario " + sc.file +
                       " is not");
  } else {
    input = mj::inputFromSolution(sol);
  }
  mj::SolutionReplayOptions opt;
  opt.cycles = args.cycles;
  opt.openLoop = args.openLoop;
  mj::SolutionReplay replay;
  try {
    replay = mj::replaySolution(input, opt);
  } catch (const mj::SolutionError& e) {
    throw InputError(args.solution + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    // the replay settings come from the scenario file (or the solution's defaults)
    throw InputError((input.configFile.empty() ? args.solution : input.configFile) + ": " +
                     e.what());
  }

  bool passed = true;
  if (!scenarioFile.empty()) {
    replay.report["validation"] =
        validateScenarioReplay(replay.report["replay"], validation, scenarioFile);
    passed = replay.report["validation"]["passed"].get<bool>();
  }
  const std::string outDir = args.out.empty() ? "renders/" + input.name : args.out;
  RunOutputs outputs(outDir);
  outputs.add("model.xml", replay.mjcf);
  outputs.add("timeseries.csv", replay.timeseriesCsv);
  replay.report["run_id"] = newRunId();
  replay.report["outputs"] = outputs.json();
  mj::writeReplayOutputs(outDir, replay);

  if (!args.quiet) {
    const nlohmann::json& r = replay.report["replay"];
    std::cout << input.name << ": replayed " << describe(r["duration_s"]) << " s in MuJoCo ("
              << r["mode"].get<std::string>() << (args.openLoop ? ", open loop" : "") << ")\n"
              << "  joint RMS " << describe(r["joint_rms_rad"]) << " rad, max "
              << describe(r["joint_max_rad"]) << " rad; feedback ratio "
              << describe(r["feedback_ratio"]) << "; fell "
              << (r["fell"].get<bool>() ? "yes" : "no") << "; cycles " << describe(r["cycles"])
              << "\n";
    if (r.contains("open_loop_joint_rms_rad"))
      std::cout << "  open loop: joint RMS " << describe(r["open_loop_joint_rms_rad"])
                << " rad, max " << describe(r["open_loop_joint_max_rad"]) << " rad\n";
    if (r.contains("muscles"))
      std::cout << "  muscle torque RMS " << describe(r["muscle_torque_rms_nm"])
                << " N·m, reserve torque RMS " << describe(r["reserve_torque_rms_nm"])
                << " N·m (ratio " << describe(r["reserve_to_muscle_ratio"]) << ")\n";
    if (!r["base_position_rms_m"].is_null())
      std::cout << "  base position RMS " << describe(r["base_position_rms_m"])
                << " m, orientation RMS " << describe(r["base_orientation_rms_rad"]) << " rad\n";
    if (!r["contact_agreement"].is_null())
      std::cout << "  contact agreement " << describe(r["contact_agreement"]) << ", foot slip max "
                << describe(r["foot_slip_max_m"]) << " m\n";
    if (replay.report.contains("validation")) {
      for (const auto& c : replay.report["validation"]["checks"])
        std::cout << "  " << (c["passed"].get<bool>() ? "pass" : "FAIL") << "  "
                  << c["name"].get<std::string>() << " = " << describe(c["value"]) << "  "
                  << c["limit"].dump() << "\n";
    }
    std::cout << "  wrote " << outDir << "/{report.json, timeseries.csv, model.xml}\n";
  }
  if (!passed) {
    std::cerr << "colloco replay: validation failed (see " << outDir << "/report.json)\n";
    return kValidationFailed;
  }
  return kOk;
}

}  // namespace

void addReplayCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ReplayArgs>();
  auto* sub = app.add_subcommand("replay", "replay a solution in MuJoCo");
  sub->add_option("solution", args->solution, "solution file (solution.json)")->required();
  sub->add_option("--scenario", args->scenario,
                  "scenario file (default: the one the solution names, if it exists)");
  sub->add_option("--cycles", args->cycles, "cycles of a periodic plan (overrides the scenario)");
  sub->add_flag("--open-loop", args->openLoop, "feedforward only, no feedback (a diagnostic)");
  sub->add_option("--out", args->out, "output directory (default renders/<scenario name>)");
  sub->add_flag("--quiet", args->quiet, "print nothing but errors");
  sub->callback([args, &exitCode] {
    const std::string context =
        args->solution + (args->scenario.empty() ? "" : " (scenario " + args->scenario + ")");
    exitCode = withContext(context, [&] { return runReplay(*args); });
  });
}

}  // namespace colloco::cli
