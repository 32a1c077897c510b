#pragma once
// Mesh refinement: estimate the local error of a collocation solution per interval, bisect the
// intervals above a tolerance, re-solve warm-started, until the tolerance holds.

#include <vector>

#include "colloco/collocation/transcription.hpp"

namespace colloco {

/// Local error per interval, Betts-style: for interval [t_j, t_j+1] of each phase,
///
///   e_j = max_i  int_{t_j}^{t_j+1} | xdot~_i(t) - f_i(t, x~(t), u~(t), p) | dt / (1 + max|x_i|)
///
/// with x~ the cubic Hermite state and u~ the linear control of `trajectory`, integrated by
/// composite Simpson on `samples` (even, >= 2) sub-intervals. The residual is zero at the grid
/// points and (for Hermite-Simpson) the midpoint, so e_j measures the error between them.
/// Result: one vector of N_k - 1 errors per phase.
std::vector<std::vector<double>> intervalErrors(OptimalControlProblem& problem,
                                                const Trajectory& trajectory, int samples = 16);

struct MeshRefinementOptions {
  double tolerance = 1e-6;   ///< target for max_j e_j
  int maxRounds = 6;         ///< solves, including the first
  int maxGridPoints = 2000;  ///< per phase; refinement stops growing a phase beyond it
  int samples = 16;          ///< quadrature sub-intervals of the error estimate
  CollocationOptions collocation;
};

/// One round: the grid used, the solve, and the errors of its solution.
struct MeshRound {
  PhaseGrids grids;
  SolveReport report;
  std::vector<std::vector<double>> errors;  ///< per phase, per interval
  double maxError = 0.0;
  int intervalsRefined = 0;  ///< intervals bisected after this round
};

struct MeshRefinementResult {
  CollocationResult result;  ///< the last round's solution
  std::vector<MeshRound> rounds;
  bool toleranceMet = false;
};

/// Solves on options.collocation.grids (or uniform), then refines. Each re-solve starts from
/// the previous solution interpolated on the new grid. Stops when the tolerance holds, a solve
/// fails, or maxRounds is reached.
MeshRefinementResult solveWithMeshRefinement(OptimalControlProblem& problem,
                                             const MeshRefinementOptions& options = {},
                                             const Trajectory* guess = nullptr);

}  // namespace colloco
