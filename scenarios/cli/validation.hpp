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
/// for a malformed validation map (unknown bound kind, wrong type).
nlohmann::json validateReplay(const nlohmann::json& replay, const YamlNode& validation);

}  // namespace colloco::cli
