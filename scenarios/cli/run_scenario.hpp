// The parts of a scenario file that the stages after the solve read (replay, validation,
// render): colloco/run/run.hpp, named in the CLI's namespace.
#pragma once

#include "colloco/run/run.hpp"

namespace colloco::cli {

using run::loadRunScenario;
using run::RunScenario;

}  // namespace colloco::cli
