// Judging a replay report against a scenario's validation thresholds.
//
// The scenario's `validation` map names metrics of the report's "replay" object, each with a
// bound:
//   validation:
//     joint_rms_rad: {max: 0.01}        # value <= max
//     cycles: {min: 10}                 # value >= min
//     fell: {equals: false}             # value == the given boolean
//     forward_speed_error: {max_abs: 0.1}
// A metric that is missing or null in the report fails its check.
#pragma once

#include <nlohmann/json.hpp>

#include "colloco/util/yaml_reader.hpp"

namespace colloco::cli {

/// {"passed": bool, "checks": [{"name", "value", "limit", "passed"}...]}. Throws InputFileError
/// for a malformed validation map (unknown bound kind, wrong type) and for one that lists no
/// checks (a verdict with nothing checked would always pass).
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

}  // namespace colloco::cli
