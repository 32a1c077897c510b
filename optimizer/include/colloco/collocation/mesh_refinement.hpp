#pragma once
// Mesh refinement: estimate the local error of a collocation solution per interval, bisect the
// intervals above a tolerance, re-solve warm-started, until the tolerance holds. An interval is
// refined for any of three reasons: its dynamics residual between the collocation points
// (intervalErrors), a state or control bound or a path constraint violated between its nodes
// (intervalViolations), or a control that switches across it (a bang-bang arc's switch, which
// neither of the first two sees: the linear control between the two bounds satisfies both).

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

/// Bound and path-constraint violation per interval, between the nodes: for interval
/// [t_j, t_j+1] of each phase,
///
///   v_j = max over `samples` points t_j + h s / samples (s = 1 .. samples - 1) of
///         max_r excess_r / (1 + |bound_r|)
///
/// over the phase's state bounds, control bounds and the rows of every path constraint, with
/// excess_r how far the row lies outside [lower_r, upper_r] (0 inside), on the interpolant of
/// intervalErrors. Result: one vector of N_k - 1 violations per phase.
std::vector<std::vector<double>> intervalViolations(OptimalControlProblem& problem,
                                                    const Trajectory& trajectory, int samples = 10);

/// Intervals across which a control switches: for each bounded control i (finite range
/// R_i = upper_i − lower_i), interval j switches when |u_i(t_j+1) − u_i(t_j)| > fraction R_i.
/// Result: per phase, per interval, whether it switches.
std::vector<std::vector<bool>> switchingIntervals(const OptimalControlProblem& problem,
                                                  const Trajectory& trajectory, double fraction);

struct MeshRefinementOptions {
  double tolerance = 1e-6;   ///< target for max_j e_j and max_j v_j
  int maxRounds = 6;         ///< solves, including the first
  int maxGridPoints = 2000;  ///< per phase; refinement stops growing a phase beyond it
  int samples = 16;          ///< quadrature sub-intervals of the error estimate
  int checkSamples = 10;     ///< points per interval of intervalViolations (0: not checked)
  /// switchingIntervals' fraction (0: switches are not refined)
  double switchFraction = 0.25;
  /// a switching interval is refined while longer than this fraction of its phase's duration
  double minSwitchInterval = 1e-3;
  CollocationOptions collocation;
  /// Each re-solve starts its multipliers from the previous round's (solveCollocation's
  /// warmStart); false: only the trajectory is carried over.
  bool warmStartMultipliers = true;
};

/// One round: the grid used, the solve, and the errors of its solution.
struct MeshRound {
  PhaseGrids grids;
  SolveReport report;
  std::vector<std::vector<double>> errors;  ///< per phase, per interval (intervalErrors)
  double maxError = 0.0;
  double maxViolation = 0.0;   ///< max of intervalViolations
  int switchingIntervals = 0;  ///< switching intervals still longer than minSwitchInterval
  int intervalsRefined = 0;    ///< intervals bisected after this round
};

struct MeshRefinementResult {
  CollocationResult result;  ///< the last round's solution
  std::vector<MeshRound> rounds;
  bool toleranceMet = false;
};

/// Solves on options.collocation.grids (or uniform), then refines. Each re-solve starts from
/// the previous solution interpolated on the new grid, its multipliers too (warm start) unless
/// options.warmStartMultipliers is false. Stops when the residual and violation
/// tolerances hold and no switching interval is longer than minSwitchInterval (toleranceMet),
/// when a solve fails, when no interval may grow, or when maxRounds is reached.
MeshRefinementResult solveWithMeshRefinement(OptimalControlProblem& problem,
                                             const MeshRefinementOptions& options = {},
                                             const Trajectory* guess = nullptr);

}  // namespace colloco
