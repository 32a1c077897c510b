#pragma once
// The "nlp" and "solve" blocks every solution file carries (solution.json of colloco optimize).

#include <nlohmann/json.hpp>

#include "colloco/nlp/ipopt_solver.hpp"

namespace colloco {

/// x as a JSON number, or null when x is not finite.
nlohmann::json finiteOrNull(double x);

/// {"variables", "equality_constraints", "inequality_constraints", "jacobian_nonzeros",
///  "grid_points"} of `sizes`.
nlohmann::json nlpSizesJson(const NlpSizes& sizes);

/// {"status", "converged", "iterations", "wall_s", "cpu_s", "objective",
///  "constraint_violation", "linear_solver"} of `report`, plus "linear_solver_note" when the
/// default factorization was abandoned (see solveWithIpopt).
nlohmann::json solveReportJson(const SolveReport& report);

}  // namespace colloco
