// A solved plan checked where the NLP does not look: between its grid points, and against its
// own dynamics integrated forward.
//
// Between nodes: on every interval of every optimized phase, `samplesPerInterval` points of the
// collocation interpolant (states: the cubic Hermite of TrajectoryPhase::state; controls: linear)
// are checked against the phase's state and control bounds and every path constraint (contact
// forces and friction, CoP, clearance, torque-speed lines, ...), with the constraints evaluated
// exactly as the transcription does at the nodes. A sample violates a bound or a row when it is
// outside by more than 1e-6 + 1e-3 |bound|.
//
// Re-integration: each optimized phase's dynamics integrated by RK45 (relative and absolute
// tolerance 1e-9) from the plan's x(0) under the interpolated controls, compared with the plan's
// positions at the same samples: the drift a simulator with the plan's own model would see.
#pragma once

#include <nlohmann/json.hpp>

#include "colloco/scenario/builder.hpp"

namespace colloco::scenario {

/// {"samples_per_interval", "state_bounds": {"violated_fraction", "max_excess", "worst"},
///  "control_bounds": {...}, "constraints": {name: {"violated_fraction", "max_excess"}},
///  "path_violated_fraction" (any path constraint row), "reintegration": {"position_drift_max",
///  "phases": [{"name", "position_drift_max", "ok"}]}} for the plan `solved` (the optimized
/// phases, in the order of built.problem.phases), whose states begin with `positions` positions
/// (the drift is the largest |q_integrated − q_plan| over them [rad or m]).
nlohmann::json planChecks(const BuiltProblem& built, const Trajectory& solved, int positions,
                          int samplesPerInterval = 10);

}  // namespace colloco::scenario
