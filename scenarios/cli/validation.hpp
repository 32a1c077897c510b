// Judging a replay report against a scenario's thresholds (colloco/run/run.hpp), named in the
// CLI's namespace.
#pragma once

#include "colloco/run/run.hpp"

namespace colloco::cli {

using run::recommendedValidation;
using run::validateReplay;
using run::validateScenarioReplay;

}  // namespace colloco::cli
