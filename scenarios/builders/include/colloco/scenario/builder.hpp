// From a Scenario to an OptimalControlProblem, a solve, and the solution document.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "colloco/collocation/mesh_refinement.hpp"
#include "colloco/collocation/transcription.hpp"
#include "colloco/ocp/problem.hpp"
#include "colloco/scenario/scenario.hpp"

namespace colloco::scenario {

/// The problem built from a scenario, with the dynamics objects it refers to.
struct BuiltProblem {
  OptimalControlProblem problem;
  std::vector<std::shared_ptr<Dynamics>> dynamics;  ///< per phase
  std::vector<std::string> stateNames, controlNames;
  CollocationOptions collocation;  ///< scheme and solver options
  /// The guess of a contact motion (contactMotionGuess: from the geometry and the schedule),
  /// used unless the file gives guess.trajectory; empty otherwise.
  std::optional<Trajectory> guess;
};

/// Builds the problem of `scenario`: one OCP phase per file phase, continuity between
/// consecutive phases, the file's periodic and mirror linkages. gridOverride > 0 replaces every
/// phase's grid points. Path bounds default to the URDF limits (positions on q, velocities on v,
/// efforts on the torque controls); muscle models bound excitations and calcium to [0, 1]. A
/// phase with contacts gets their constrained dynamics (forces eliminated), force constraints,
/// landing conditions for contacts that touch down at its start, and swing clearance.
/// Throws InputFileError for inconsistencies only visible once the model is known.
BuiltProblem buildProblem(const Scenario& scenario, int gridOverride = 0);

/// The motion as replayed: the solved phases (with their contacts) and, when a mirror linkage
/// closes the cycle, their mirror images one cycle-half later (names "<phase>_mirror", contacts
/// mirrored, x_b(t) = P (x_a(t − T) + shift), u_b = P_u u_a).
Trajectory completeCycle(const Scenario& scenario, const Trajectory& solved);

/// The guess optimizeScenario starts from: the scenario's guess.trajectory file if it names one
/// (parseGuess), else built.guess (empty: the problem's own guess). Throws InputFileError as
/// parseGuess does, or when the file cannot be read.
std::optional<Trajectory> scenarioGuess(const Scenario& scenario, const BuiltProblem& built);

/// The scenario's guess.trajectory from its text (a solution document, or the "trajectory"
/// object of one), its rows matched to `problem`'s state and control names phase by phase.
/// Throws InputFileError naming the scenario's guess key and the guess file (a guess for another
/// model, a malformed file).
Trajectory parseGuess(const std::string& text, const Scenario& scenario,
                      const OptimalControlProblem& problem);

/// The outcome of optimizing a scenario.
struct ScenarioSolution {
  CollocationResult result;
  std::vector<MeshRound> refinementRounds;  ///< empty without mesh refinement
  double totalWallSeconds = 0.0;            ///< building + all solves
};

/// Builds and solves (with mesh refinement if the scenario asks for it). `progress`, if set,
/// receives each Ipopt iteration.
ScenarioSolution optimizeScenario(const Scenario& scenario, int gridOverride = 0,
                                  std::function<bool(const IterationInfo&)> progress = {});

/// The solution document: "scenario", "model", "nlp", "solve", "phases", "trajectory", and for
/// muscle models "muscles" (forces and joint torques at the grid points).
nlohmann::json solutionJson(const Scenario& scenario, const ScenarioSolution& solution);

/// The text writeJsonAtomically writes for `doc` (indented JSON, invalid UTF-8 replaced, a final
/// newline).
std::string jsonText(const nlohmann::json& doc);

/// Writes `doc` to DIR/solution.json atomically (temporary file in DIR, then rename).
/// Creates DIR if needed. Throws std::runtime_error if it cannot.
void writeJsonAtomically(const nlohmann::json& doc, const std::string& path);

}  // namespace colloco::scenario
