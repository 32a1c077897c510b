#pragma once
// Solve a SparseNlp with Ipopt. This header does not include Ipopt; only optimizer/nlp/*.cpp do.

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "colloco/nlp/sparse_nlp.hpp"

namespace colloco {

/// One line of solver progress, passed to the iteration callback.
struct IterationInfo {
  int iteration = 0;
  double objective = 0.0;
  double primalInfeasibility = 0.0;  ///< Ipopt's inf_pr
  double dualInfeasibility = 0.0;    ///< Ipopt's inf_du
  double elapsedSeconds = 0.0;       ///< wall time since the solve started
};

/// Options passed through to Ipopt, plus the adapter's own.
struct SolverOptions {
  std::map<std::string, std::string> stringOptions;
  std::map<std::string, int> intOptions;
  std::map<std::string, double> numericOptions;
  /// false: Ipopt prints nothing (print_level 0, no banner) unless print_level is set explicitly.
  bool verbose = false;
  /// Called once per iteration; return false to stop the solve (status "user_stop").
  std::function<bool(const IterationInfo&)> iterationCallback;
  /// Wall-clock limit of the solve in seconds, checked after every iteration (also in Ipopt's
  /// restoration phase): past it the solve stops with status "max_wall_time". Ipopt 3.11 has
  /// only max_cpu_time, which a loaded machine or a blocked solver does not reach.
  double maxWallSeconds = std::numeric_limits<double>::infinity();

  void set(const std::string& name, const std::string& value) { stringOptions[name] = value; }
  void set(const std::string& name, const char* value) { stringOptions[name] = value; }
  void set(const std::string& name, int value) { intOptions[name] = value; }
  void set(const std::string& name, double value) { numericOptions[name] = value; }
};

/// NLP sizes as the paper reports them.
struct NlpSizes {
  int variables = 0;              ///< free variables (fixed ones are removed before the NLP)
  int equalityConstraints = 0;    ///< rows with g_l == g_u
  int inequalityConstraints = 0;  ///< the other rows
  int jacobianNonZeros = 0;
  int gridPoints = 0;  ///< total grid points over all phases (0 for a plain NLP)
};

/// Outcome of one solve.
struct SolveReport {
  /// "optimal", "acceptable", "infeasible", "max_iterations", "max_cpu_time", "max_wall_time",
  /// "user_stop",
  /// "search_direction_too_small", "diverging", "restoration_failed", "error_in_step",
  /// "not_enough_degrees_of_freedom", "invalid_problem", "invalid_option", "invalid_number",
  /// "feasible_point_found", "error".
  std::string status = "not_solved";
  bool converged = false;  ///< status is "optimal" or "acceptable"
  int ipoptReturnCode = 0;
  int iterations = 0;
  double objective = 0.0;
  double constraintViolation = 0.0;  ///< max over rows and bounds of the violation at x
  double wallSeconds = 0.0;
  double cpuSeconds = 0.0;  ///< CPU time of the calling thread (robust on a loaded machine)
  /// The KKT factorization: "colloco" (its sparse LDLᵀ, the default), "mumps", or the solver
  /// named by the linear_solver option. Times include a failed first attempt, if any.
  std::string linearSolver;
  std::string linearSolverNote;  ///< why the default was abandoned for MUMPS, else empty
  NlpSizes sizes;
  std::vector<double> x;            ///< last iterate (length n), also when not converged
  std::vector<double> multipliers;  ///< constraint multipliers (length m), if available
  /// Multipliers of the lower and upper variable bounds (length n, >= 0), if available.
  std::vector<double> lowerBoundMultipliers, upperBoundMultipliers;
  bool warmStarted = false;  ///< the solve started from nlp.initialMultipliers()
};

/// Solves `nlp` with Ipopt. Uses the exact Hessian if nlp.hasHessian() and the option
/// hessian_approximation is not set to "limited-memory"; otherwise limited-memory BFGS.
/// When nlp.hasInitialMultipliers() and the options do not set warm_start_init_point, the solve
/// is warm-started: Ipopt starts from nlp.initialPoint() and nlp.initialMultipliers() with
/// warm_start_init_point yes, the warm-start bound pushes and fractions at 1e-6 and mu_init 1e-6
/// (each unless set), so that the barrier does not push a near-optimal start back into the
/// interior. (Kick mesh refinement, re-solve iterations per round: about 20 at mu_init 1e-4, 12
/// at 1e-6, 30–39 cold.)
SolveReport solveWithIpopt(SparseNlp& nlp, const SolverOptions& options = {});

/// Process-wide allocator setting for programs that solve many small NLPs (glibc only; no-op
/// elsewhere): keeps freed memory in the heap instead of returning it to the system. MUMPS
/// allocates and frees its work arrays on every factorization; with glibc's defaults each cycle
/// maps, faults in and unmaps fresh pages (measured on the kick at 10 grid points: about a fifth
/// of the solve time). Call once, early, from main() or a benchmark; libraries do not call it.
void keepFreedMemoryForReuse();

/// Adds Ipopt option `name` given as text (e.g. read from an input file) to `options`, with the
/// type Ipopt registers for it (number, integer or string). Returns an empty string on success,
/// else why not (unknown option, value of the wrong type or out of range); options is then
/// unchanged.
std::string setIpoptOptionFromText(SolverOptions& options, const std::string& name,
                                   const std::string& value);

/// Counts the sizes of `nlp` (gridPoints left 0).
NlpSizes nlpSizes(const SparseNlp& nlp);

/// Result of a central-difference check of the gradient and the constraint Jacobian.
struct DerivativeCheck {
  double maxGradientError = 0.0;  ///< max |analytic - numeric| / (1 + |numeric|)
  double maxJacobianError = 0.0;  ///< same, over all Jacobian entries (also off the structure)
  int worstRow = -1, worstCol = -1;
};

/// Central differences of f and g at x (length n) with step h * (1 + |x_i|). Entries of the
/// numeric Jacobian outside the declared structure count as errors. Allocates; for tests.
DerivativeCheck checkDerivatives(SparseNlp& nlp, const double* x, double h = 1e-6);

}  // namespace colloco
