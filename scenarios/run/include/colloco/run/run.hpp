// The stages of `colloco run` after the solve, as library functions: the scenario's replay,
// validation and render settings, the replay of a solution file in MuJoCo with those settings,
// and the validation of its report. The `colloco` CLI and the Python module both call these.
#pragma once

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <string>

#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/mujoco/video.hpp"
#include "colloco/scenario/scenario.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace colloco::run {

/// The parts of a scenario file that the stages after the solve read (replay, validation,
/// render, robustness).
struct RunScenario {
  std::string name, file, description;
  YAML::Node replay, validation, render, robustness;
};

/// Reads and checks the scenario file (InputFileError naming file, line and key on bad input),
/// including its `render` and `robustness` maps.
RunScenario loadRunScenario(const std::string& path);

/// The same parts of a scenario already loaded; checks its `render` and `robustness` maps
/// (InputFileError).
RunScenario runScenarioOf(const scenario::Scenario& scenario);

/// The scenario's `render` map (all keys optional).
struct RenderSettings {
  int width = 640, height = 480, fps = 30, snapshots = 6;
  bool ghost = true;
  bool contactForces = false, contactForcesGiven = false;  ///< default: on with contacts
  double distance = 0.0, azimuth = 90.0, elevation = -15.0;
  double speed = 1.0;  ///< playback speed: 0.1 shows a fast motion ten times slower
  bool enabled = true;
};

/// Reads a `render` map (null: defaults). InputFileError naming `file` and the key.
RenderSettings renderSettings(const YAML::Node& render, const std::string& file);

/// Video options (size, camera, fps, ghost) of `render`; `progress` is left unset. Contact-force
/// arrows are drawn when the scenario asks for them, and by default when `hasContacts`.
mj::ReplayVideoOptions videoOptions(const RenderSettings& render, bool hasContacts = false);

/// The filmstrip's snapshot times for a plan of several phases: t_0, the middle of each phase of
/// the first cycle (of length `period`; <= 0: the whole plan), and `end` (the last frame's time).
/// Empty for a plan of one phase (the filmstrip then spaces its snapshots evenly).
std::vector<double> phaseSnapshotTimes(const Trajectory& plan, double period, double end);

/// Judges a replay report against a scenario's thresholds. The scenario's `validation` map names
/// metrics of the report's "replay" object, each with a bound:
///   validation:
///     joint_rms_rad: {max: 0.01}        # value <= max
///     cycles: {min: 10}                 # value >= min
///     fell: {equals: false}             # value == the given boolean
///     forward_speed_error: {max_abs: 0.1}
/// A metric that is missing or null in the report fails its check.
/// Returns {"passed": bool, "checks": [{"name", "value", "limit", "passed"}...]}. Throws
/// InputFileError for a malformed validation map (unknown bound kind, wrong type) and for one
/// that lists no checks (a verdict with nothing checked would always pass).
nlohmann::json validateReplay(const nlohmann::json& replay, const YamlNode& validation);

/// The checks a scenario without a `validation` key gets, chosen from what the replay report
/// measures:
///   every replay: fell = false, joint_rms_rad <= 0.05, feedforward_beyond_drive_fraction = 0
///     (the plan's own torques are within what the simulated drives give; a plan at its bounds,
///     such as a minimum-time one, still saturates its feedback), feedback_ratio <= 1 (feedback
///     does not exceed the feedforward: the plan, not the controller, moves the robot);
///   floating base: base_orientation_rms_rad <= 0.05;
///   a periodic plan: cycles >= the cycles requested;
///   contacts: contact_agreement >= 0.9, support_force_ratio in [0.9, 1.1] (MuJoCo's floor
///     carries the weight the plan's contact forces carry: a robot heavier or lighter than the
///     plan's fails), friction_ratio >= 1 (the simulated floor's friction coefficient is at
///     least the one the plan's friction constraints assumed).
/// Muscle models add reserve_to_muscle_ratio <= 0.1.
YAML::Node recommendedValidation(const nlohmann::json& replay);

/// The scenario's validation map, or the recommended one when the scenario has none (`file` and
/// the key are used in messages).
nlohmann::json validateScenarioReplay(const nlohmann::json& replay, const YAML::Node& validation,
                                      const std::string& file);

/// A solution replayed in MuJoCo and judged.
struct ValidatedReplay {
  mj::SolutionDocument document;  ///< the solution file as read
  mj::SolutionReplayInput input;  ///< model, muscles, trajectory and the scenario's replay map
  /// replay.report holds the keys of `header`, then "scenario", "model", "replay" and
  /// "validation" (validateScenarioReplay: the recommended checks when the scenario has no
  /// validation map).
  mj::SolutionReplay replay;
  bool passed = true;
};

/// The frames of a replay's video: mj::replayFrames at `rate` frames per second of plan time,
/// each labelled with its plan phase ("phase: NAME"; a periodic replay's phase within its cycle)
/// above the stance feet, with the activations of the drawn muscles (those with a path), then
/// the follow-through of a struck ball (replay.ball) at the same rate. Throws
/// std::invalid_argument if rate <= 0 or the replay has no samples.
std::vector<mj::ReplayFrame> videoFrames(const ValidatedReplay& replay, double rate);

/// Reads the solution file `solutionPath` (as `colloco optimize` writes it), replays it in MuJoCo
/// with the scenario's `replay` settings, copies the keys of `header` into the report and
/// validates it against the scenario's `validation` map. Throws mj::SolutionError (a bad
/// solution) or InputFileError (a bad replay or validation map).
ValidatedReplay replayAndValidate(const RunScenario& scenario, const std::string& solutionPath,
                                  const nlohmann::json& header = nlohmann::json::object());

}  // namespace colloco::run
