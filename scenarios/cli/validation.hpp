// Judging a replay report against a scenario's thresholds: run::validateReplay
// (colloco/run/run.hpp), named in the CLI's namespace.
#pragma once

#include "colloco/run/run.hpp"

namespace colloco::cli {

using run::validateReplay;

}  // namespace colloco::cli
