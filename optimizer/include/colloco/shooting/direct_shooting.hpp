#pragma once
// Direct single shooting over the same OptimalControlProblem (single phase): the baseline the
// paper's speed-up is measured against.
//
// Variables: controls u_j at M control grid points (piecewise linear in between), the duration
// T, the free components of x(0), the parameters p (fixed ones removed, as in collocation).
// States come from an adaptive RK45 integration (restarted at every control grid point), the
// Lagrange terms from an extra quadrature state. Constraints at the control grid points: finite
// state bounds, final-state bounds, path, initial and final constraints. Objective and
// constraint gradients by forward differences over re-integrations; Ipopt with a
// limited-memory Hessian.

#include <memory>

#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/nlp/sparse_nlp.hpp"
#include "colloco/ocp/problem.hpp"
#include "colloco/shooting/rk45.hpp"
#include "colloco/trajectory/trajectory.hpp"

namespace colloco {

struct ShootingOptions {
  int controlPoints = 11;        ///< M, uniform on [0, T]
  double differenceStep = 1e-6;  ///< forward-difference step, times (1 + |x_i|)
  Rk45Options integrator;
  SolverOptions solver;
};

class DirectShooting : public SparseNlp {
 public:
  /// problem must have one phase and no linkages (std::invalid_argument otherwise) and outlive
  /// this object.
  DirectShooting(OptimalControlProblem& problem, const ShootingOptions& options);
  ~DirectShooting() override;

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

  /// Trajectory of NLP point x: states at the control grid (from the integration), controls.
  Trajectory trajectory(const double* x);
  /// Number of full integrations over [0, T] so far.
  long integrations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ShootingResult {
  Trajectory trajectory;
  SolveReport report;
  long integrations = 0;
};

/// Solves `problem` by direct shooting with Ipopt (limited-memory Hessian).
ShootingResult solveDirectShooting(OptimalControlProblem& problem,
                                   const ShootingOptions& options = {});

}  // namespace colloco
