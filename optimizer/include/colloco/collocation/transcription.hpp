#pragma once
// Direct collocation of an OptimalControlProblem into a SparseNlp (DIRCOL's compressed form).
//
// Variables: per phase the grid values x_j (nx), u_j (nu), j = 0..N-1, and the duration T;
// then the problem's parameters p. Any variable whose bounds are equal is fixed and removed.
//
// Constraints, in this order per phase k (then the linkages):
//   defects (N-1) x nx, equality:
//     Hermite-Simpson  x_{j+1} - x_j - h/6 (f_j + 4 f_m + f_{j+1}) = 0,
//                      x_m = (x_j + x_{j+1})/2 + h/8 (f_j - f_{j+1}),  u_m = (u_j + u_{j+1})/2,
//                      t_m = t_j + h/2,  h = T (tau_{j+1} - tau_j)
//     trapezoidal      x_{j+1} - x_j - h/2 (f_j + f_{j+1}) = 0
//   path constraints at every grid point, initial constraints at j = 0, final at j = N-1;
//   linkages  x_to(0)[target] - sign x_from(T)[source] - offset = 0.
// Objective: Mayer terms plus Lagrange terms integrated by Simpson's rule with the same midpoint
// (Hermite-Simpson) or the trapezoidal rule.
//
// The constraint Jacobian is exact and assembled from dense per-interval blocks whose triplet
// structure is computed once at construction; evaluations do not allocate.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/nlp/sparse_nlp.hpp"
#include "colloco/ocp/problem.hpp"
#include "colloco/trajectory/trajectory.hpp"

namespace colloco {

enum class CollocationScheme { HermiteSimpson, Trapezoidal };

/// Hessian of the Lagrangian the transcription offers the solver.
///  - LimitedMemory: none; Ipopt's L-BFGS approximation.
///  - JacobianDifferences: second derivatives by differences of the exact first derivatives:
///    per node (grid points and Hermite-Simpson midpoints) the directional differences of
///    J(y)^T w for the node's accumulated multiplier w, combined by the exact chain rule of the
///    midpoint state; point constraints and Lagrange costs likewise (analytic where a cost
///    provides it); the columns of the duration T and of the parameters by differences of the
///    NLP's Lagrangian gradient. Not a true second-derivative Hessian (accuracy ~1e-7 forward,
///    ~1e-10 central, relative).
///  - Exact: as JacobianDifferences, but each node's Hessian of the dynamics is
///    Dynamics::weightedHessian(), the exact second derivatives (every phase's dynamics must
///    provide them: the constructor throws otherwise), and each point constraint's is
///    PointConstraint::weightedHessian() where it has one (or, for a constraint linear in the
///    dynamics' secondary outputs, PointConstraint::linearInOutputsOf, part of the dynamics'
///    evaluation at the same grid point: Dynamics::weightedHessianWithOutputs). The duration column
///    of a phase is exact too (from the Jacobians and node Hessians at hand: the defects and cost
///    terms are h times functions of the nodes and, for Hermite-Simpson, of the midpoint, whose
///    state depends on h) when the phase is time-invariant (dynamics, its constraints, Lagrange
///    costs LagrangeCost::timeInvariant()), its Mayer costs have durationHessian(), and no
///    parameter is free. Costs without an analytic Hessian, point constraints without
///    weightedHessian(), the other duration columns and the parameter columns are still differenced
///    as above.
enum class HessianOption { LimitedMemory, JacobianDifferences, Exact };

/// A normalised grid per phase: increasing, from 0 to 1, >= 2 points.
using PhaseGrids = std::vector<std::vector<double>>;

/// Uniform grids with phase.gridPoints points each.
PhaseGrids uniformGrids(const OptimalControlProblem& problem);

class Transcription : public SparseNlp {
 public:
  /// Keeps a reference to `problem` (must outlive this). grids: one per phase (empty: uniform).
  /// Throws std::invalid_argument if the problem or the grids are invalid, or if `hessian` is
  /// Exact and a phase's dynamics have no weightedHessian().
  Transcription(OptimalControlProblem& problem, CollocationScheme scheme, PhaseGrids grids = {},
                HessianOption hessian = HessianOption::LimitedMemory);
  ~Transcription() override;

  /// JacobianDifferences only: central (2 evaluations per direction) instead of forward
  /// (1 per direction plus the base point) differences. Default forward.
  void setCentralHessianDifferences(bool central);

  // SparseNlp
  int numVariables() const override;
  int numConstraints() const override;
  int jacobianNonZeros() const override;
  void bounds(double* xl, double* xu, double* gl, double* gu) const override;
  void initialPoint(double* x) const override;
  bool objective(const double* x, bool newX, double& f) override;
  bool gradient(const double* x, bool newX, double* grad) override;
  bool constraints(const double* x, bool newX, double* g) override;
  void jacobianStructure(int* rows, int* cols) const override;
  bool jacobianValues(const double* x, bool newX, double* values) override;
  bool hasHessian() const override;
  int hessianNonZeros() const override;
  void hessianStructure(int* rows, int* cols) const override;
  bool hessianValues(const double* x, bool newX, double objFactor, const double* lambda,
                     bool newLambda, double* values) override;
  std::string variableName(int i) const override;
  std::string constraintName(int i) const override;

  /// Sets the starting point from the phase guesses of the problem (the default).
  void setGuessFromProblem();
  /// Sets the starting point by sampling `guess` at the grid times (phase by phase; phases
  /// beyond guess's count and mismatched dimensions fall back to the problem's guess).
  void setGuess(const Trajectory& guess);

  /// Starting multipliers for a warm start (solveWithIpopt then starts warm), from the solution
  /// `result` of `previous`, a transcription of the same problem on the same or other grids
  /// (mesh refinement, a re-solve after a change). The defect multipliers approximate the
  /// costates and are interpolated in normalised time between interval midpoints. Multipliers of
  /// path constraints and of the grid values' bounds scale with the grid spacing: their densities
  /// (multiplier over the node's weight, half its two intervals) are interpolated and multiplied
  /// by the new node's weight. Those of the initial, final and linkage constraints and of the
  /// durations' and parameters' bounds are copied. Returns false, setting nothing, if `result`
  /// has no multipliers (of previous's sizes). Throws std::invalid_argument if the phases or
  /// parameters differ.
  bool setMultiplierGuess(const Transcription& previous, const SolveReport& result);
  bool hasInitialMultipliers() const override;
  bool initialMultipliers(double* zL, double* zU, double* lambda) const override;

  /// The trajectory represented by NLP point x (dim numVariables()).
  Trajectory trajectory(const double* x);
  /// NLP sizes; gridPoints is the total over phases.
  NlpSizes sizes() const;
  const PhaseGrids& grids() const;
  CollocationScheme scheme() const;

  /// Full (with fixed variables) index of x_j[i] / u_j[i] / T of phase k / p[i]; tests.
  int stateIndex(int phase, int node, int i) const;
  int controlIndex(int phase, int node, int i) const;
  int durationIndex(int phase) const;
  /// Reduced NLP index of a full index, -1 if that variable is fixed.
  int reducedIndex(int fullIndex) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Options of solveCollocation.
struct CollocationOptions {
  CollocationScheme scheme = CollocationScheme::HermiteSimpson;
  PhaseGrids grids;  ///< empty: uniform with each phase's gridPoints
  /// JacobianDifferences and Exact make solveCollocation set Ipopt's hessian_approximation to
  /// exact.
  HessianOption hessian = HessianOption::LimitedMemory;
  bool centralHessianDifferences = false;  ///< see Transcription::setCentralHessianDifferences
  SolverOptions solver;
};

/// A solved (or not) collocation problem.
struct CollocationResult {
  Trajectory trajectory;  ///< last iterate; trajectory.converged mirrors report.converged
  SolveReport report;     ///< sizes include gridPoints
  /// The transcription that was solved (it refers to the problem), for a warm start of the next
  /// solve of the same problem.
  std::shared_ptr<const Transcription> transcription;
};

/// Transcribes and solves with Ipopt, starting from `guess` if given, else the problem's guess.
/// With `warmStart`, a converged earlier solve of the same problem (on any grids), the
/// multipliers start from its (Transcription::setMultiplierGuess) and Ipopt starts warm; pass
/// its trajectory as `guess` too.
CollocationResult solveCollocation(OptimalControlProblem& problem,
                                   const CollocationOptions& options = {},
                                   const Trajectory* guess = nullptr,
                                   const CollocationResult* warmStart = nullptr);

}  // namespace colloco
