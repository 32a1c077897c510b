// The parts of a scenario file that the stages after the solve read (replay, validation,
// render), whichever kind of scenario it is: a generic single-phase problem, a legged gait
// (top-level `gait:`, colloco::legged) or a humanoid walk (`gait: {type: walk}`,
// colloco::humanoid).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace colloco::cli {

struct RunScenario {
  enum class Kind { Generic, Legged, Humanoid } kind = Kind::Generic;
  std::string name, file, description;
  YAML::Node replay, validation, render;
};

/// Reads and checks the scenario file (InputFileError naming file, line and key on bad input),
/// including its `render` map.
RunScenario loadRunScenario(const std::string& path);

}  // namespace colloco::cli
