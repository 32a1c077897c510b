#include "colloco/nlp/report_json.hpp"

#include <cmath>

namespace colloco {

nlohmann::json finiteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

nlohmann::json nlpSizesJson(const NlpSizes& sizes) {
  return {{"variables", sizes.variables},
          {"equality_constraints", sizes.equalityConstraints},
          {"inequality_constraints", sizes.inequalityConstraints},
          {"jacobian_nonzeros", sizes.jacobianNonZeros},
          {"grid_points", sizes.gridPoints}};
}

nlohmann::json solveReportJson(const SolveReport& report) {
  nlohmann::json j = {{"status", report.status},
                      {"converged", report.converged},
                      {"iterations", report.iterations},
                      {"wall_s", report.wallSeconds},
                      {"cpu_s", report.cpuSeconds},
                      {"objective", finiteOrNull(report.objective)},
                      {"constraint_violation", finiteOrNull(report.constraintViolation)},
                      {"linear_solver", report.linearSolver}};
  if (!report.linearSolverNote.empty()) j["linear_solver_note"] = report.linearSolverNote;
  return j;
}

}  // namespace colloco
