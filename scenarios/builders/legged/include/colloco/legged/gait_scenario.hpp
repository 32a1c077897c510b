// The scenario-file layer that the periodic gaits share (scenarios/trot.yaml through
// trot_scenario.hpp, scenarios/humanoid_walk.yaml through colloco::humanoid's walk_scenario.hpp):
// reading the keys every gait file has, with the same checks and messages, and writing the part
// of the solution document (the format of scenario::solutionJson) that does not depend on the
// robot. Each gait's reader keeps only its own keys (feet or soles, period or step time, its
// constraints) and its own "gait" block of the document.
//
// A gait file is read strictly (colloco::YamlNode: unknown keys, wrong types and bad values are
// InputFileError "FILE:LINE: key 'a.b': reason"). The shared keys:
//   name: <text>                       # default: the file's stem
//   description: "..."
//   model: {urdf: <path>, floating_base: true, <feet key>: ...}   # urdf relative to the file
//   gait:
//     speed: <m/s>                     # average forward speed, any finite number
//     phases:                          # the one optimized phase; the next is its mirror
//       - {name: <text>, stance: [...], grid_points: 3..1000}
//     mirror: {pairs: [...], flip: [base_y, base_yaw, base_roll]}   # checked against the builder
//   constraints: {friction: > 0, min_normal_force: >= 0, clearance: {height, margin: >= 0},
//                 touchdown: zero_velocity, velocity_limit_scale: > 0, ...}
//   objective: {type: effort, weight: > 0, ...}
//   guess: {type: default, body_height: > 0, ...}
//   solver: {hessian: limited_memory, ipopt: {name: value, ...}, verbose: false}
//   replay: {...}                      # mj::replaySetup's map; `periodic` and `feet` defaulted
//   validation: {...}
//   render: {...}
#pragma once

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <functional>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/model/model.hpp"
#include "colloco/trajectory/trajectory.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace colloco::legged {

/// True when `path` is a YAML map with a top-level `gait` key and, if `type` is not empty, a
/// `gait` map whose `type` is `type`. False for anything else, including unreadable files.
bool isGaitScenario(const std::string& path, const std::string& type = "");

/// What every parsed gait scenario holds besides its builder's options.
struct GaitScenario {
  std::string file, name, description;
  std::string urdf;                ///< resolved path (relative to the scenario's folder)
  std::string phaseName;           ///< name of the optimized phase
  CollocationOptions collocation;  ///< Ipopt options (the gait's solve adds its defaults)
  /// Sections owned by later stages (null node when absent); `replay` has its defaults filled.
  YAML::Node replay, validation, render;
};

/// parent[key] (or `fallback` when absent), which must be a finite number > 0.
double positiveNumber(const YamlNode& parent, const std::string& key, double fallback);
/// parent[key] (or `fallback` when absent), which must be a finite number >= 0.
double nonNegativeNumber(const YamlNode& parent, const std::string& key, double fallback);
/// The elements of the sequence `n` as a set of strings.
std::set<std::string> stringSet(const YamlNode& n);

/// Loads `path`, checks its top-level keys and reads name and description into sc (sc.file =
/// path). Returns the root map.
YamlNode openGaitScenario(const std::string& path, GaitScenario& sc);

/// Reads root.model (keys urdf, floating_base and `feetKey`): sc.urdf = the URDF path resolved
/// against the scenario's folder, which must be a file; floating_base must be true (else
/// `floatingBaseMessage`). Returns the model map for the gait's own key.
YamlNode readGaitModel(const YamlNode& root, GaitScenario& sc, const char* feetKey,
                       const std::string& floatingBaseMessage);

/// gait.speed (or `fallback`), any finite number [m/s].
double readGaitSpeed(const YamlNode& gait, double fallback);

/// Reads gait.phases, a list of exactly one phase (else `onePhaseMessage`) with keys name,
/// stance, grid_points: sc.phaseName (default `defaultName`), gridPoints in 3..1000, and passes
/// its stance list to `readStance` when present. gridOverride > 0 then replaces gridPoints
/// (at least 3).
void readGaitPhase(const YamlNode& gait, GaitScenario& sc, const std::string& defaultName,
                   const std::string& onePhaseMessage, int& gridPoints, int gridOverride,
                   const std::function<void(const YamlNode& stance)>& readStance);

/// Checks gait.mirror against the builder's reflection: `pairs` must be `expectedPairs` as sets
/// (else `pairsMessage`), `flip` exactly base_y, base_yaw, base_roll.
void checkGaitMirror(const YamlNode& gait, const std::set<std::set<std::string>>& expectedPairs,
                     const std::string& pairsMessage);

/// Reads constraints.clearance {height, margin} (both >= 0 [m]) when present.
void readClearance(const YamlNode& constraints, double& height, double& margin);

/// Checks constraints.touchdown: zero_velocity, the only touchdown model.
void checkTouchdown(const YamlNode& constraints);

/// root[section] (e.g. objective, guess) when present, with allowed keys `keys` and its `type`
/// checked: `type` is the default and the only value (else "unknown <section> '<t>' (expected
/// <type>)"). Nothing when the file has no such section.
std::optional<YamlNode> readTypedSection(const YamlNode& root, const std::string& section,
                                         std::initializer_list<const char*> keys,
                                         const std::string& type);

/// Reads root.solver when present into sc.collocation.solver: hessian limited_memory (else
/// `hessianMessage`), verbose, and every ipopt option by name.
void readGaitSolver(const YamlNode& root, GaitScenario& sc, const std::string& hessianMessage);

/// Reads the later stages: sc.replay (a map, edited in place so that the file's nodes keep their
/// line marks) with `periodic` defaulted to {period: `period` [s], shift: {base_x: `shift` [m]}}
/// and `feet` to `feet`, sc.validation and sc.render.
void readGaitStages(const YamlNode& root, GaitScenario& sc, double period, double shift,
                    const std::vector<std::string>& feet);

/// The solution document of a solved gait without its "gait" block: "scenario", "model" (name,
/// urdf, floating_base, joints, `feet`), "nlp", "solve" (with total_wall_s), "phases" (the first
/// one optimized) and "trajectory" = `cycle`, whose phases are first named sc.phaseName and
/// sc.phaseName + "_mirror".
nlohmann::json gaitSolutionDocument(const GaitScenario& sc, const Model& model,
                                    const std::vector<std::string>& feet, Trajectory& cycle,
                                    const SolveReport& report, double totalWallSeconds);

/// The outcome of optimizing a gait scenario.
template <class Scenario, class Solution>
struct GaitScenarioSolution {
  Scenario scenario;
  Solution solution;              ///< has .cycle (the full cycle) and .report
  double totalWallSeconds = 0.0;  ///< building + solving
  /// The solution document, in the format of scenario::solutionJson: "scenario", "model",
  /// "nlp", "solve", "phases", "trajectory" (the full cycle: the optimized phase and its mirror,
  /// with the stance frames per phase), plus the gait's own "gait" block.
  nlohmann::json document;
};

/// Loads a gait scenario with load(path, gridOverride), builds its problem with
/// build(scenario) (a ModelError becomes InputFileError "FILE: model: ..."), solves it with
/// solve(problem, collocation options with `progress` as iteration callback), and writes the
/// document: gaitSolutionDocument() with the frames feet(scenario), then
/// describe(scenario, problem, document) for the gait's own parts.
template <class Scenario, class Solution, class Load, class Build, class Solve, class Feet,
          class Describe>
GaitScenarioSolution<Scenario, Solution> optimizeGaitScenario(
    const std::string& path, int gridOverride, std::function<bool(const IterationInfo&)> progress,
    Load load, Build build, Solve solve, Feet feet, Describe describe) {
  const auto start = std::chrono::steady_clock::now();
  GaitScenarioSolution<Scenario, Solution> out;
  out.scenario = load(path, gridOverride);
  const Scenario& sc = out.scenario;
  auto problem = [&] {
    try {
      return build(sc);
    } catch (const ModelError& e) {
      throw InputFileError(sc.file + ": model: " + e.what());
    }
  }();
  CollocationOptions opt = sc.collocation;
  opt.solver.iterationCallback = std::move(progress);
  out.solution = solve(problem, opt);
  out.totalWallSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.document = gaitSolutionDocument(sc, *problem.model, feet(sc), out.solution.cycle,
                                      out.solution.report, out.totalWallSeconds);
  describe(sc, problem, out.document);
  return out;
}

}  // namespace colloco::legged
