#pragma once
// A solver-independent sparse nonlinear program
//
//   min f(x)   subject to   x_l <= x <= x_u,   g_l <= g(x) <= g_u,
//
// with x in R^n and g in R^m. Jacobian entries are given as triplets whose structure is fixed
// once; only their values change between evaluations.

#include <string>

namespace colloco {

/// Interface an NLP solver back end (see ipopt_solver.hpp) consumes. All arrays are caller-owned
/// and have the documented lengths; implementations must not allocate inside the evaluation
/// functions (objective, gradient, constraints, jacobianValues, hessianValues).
///
/// `newX` is true when x differs from the x of the previous evaluation call, so implementations
/// may cache work shared between evaluations at the same point.
class SparseNlp {
 public:
  virtual ~SparseNlp() = default;

  /// n, the number of variables.
  virtual int numVariables() const = 0;
  /// m, the number of constraints.
  virtual int numConstraints() const = 0;
  /// Number of Jacobian triplets (structural non-zeros of dg/dx).
  virtual int jacobianNonZeros() const = 0;

  /// xl, xu: length n (+-1e20 or +-inf mean unbounded); gl, gu: length m.
  virtual void bounds(double* xl, double* xu, double* gl, double* gu) const = 0;
  /// x: length n, the starting point.
  virtual void initialPoint(double* x) const = 0;

  /// f(x). Returns false if f cannot be evaluated at x.
  virtual bool objective(const double* x, bool newX, double& f) = 0;
  /// grad: length n, df/dx.
  virtual bool gradient(const double* x, bool newX, double* grad) = 0;
  /// g: length m.
  virtual bool constraints(const double* x, bool newX, double* g) = 0;
  /// rows, cols: length jacobianNonZeros(), zero-based triplet indices.
  virtual void jacobianStructure(int* rows, int* cols) const = 0;
  /// values: length jacobianNonZeros(), in the order of jacobianStructure().
  virtual bool jacobianValues(const double* x, bool newX, double* values) = 0;

  /// A starting guess of the multipliers, for a warm start: zL, zU (length n) of the lower and
  /// upper variable bounds (>= 0; ignored where a bound is infinite) and lambda (length m) of
  /// the constraints, in the sign convention of the Lagrangian f + λᵀg. Returns false (and
  /// writes nothing) when there is none: the solver then starts its multipliers cold.
  virtual bool initialMultipliers(double* /*zL*/, double* /*zU*/, double* /*lambda*/) const {
    return false;
  }
  /// Whether initialMultipliers() has a guess.
  virtual bool hasInitialMultipliers() const { return false; }

  /// Whether the exact Hessian of the Lagrangian is available. If false, solvers use a
  /// quasi-Newton approximation.
  virtual bool hasHessian() const { return false; }
  /// Number of lower-triangle triplets of the Hessian of the Lagrangian.
  virtual int hessianNonZeros() const { return 0; }
  /// rows, cols: length hessianNonZeros(), lower triangle (row >= col).
  virtual void hessianStructure(int* /*rows*/, int* /*cols*/) const {}
  /// values of  objFactor * d2f/dx2 + sum_i lambda_i d2g_i/dx2;  lambda: length m.
  virtual bool hessianValues(const double* /*x*/, bool /*newX*/, double /*objFactor*/,
                             const double* /*lambda*/, bool /*newLambda*/, double* /*values*/) {
    return false;
  }

  /// Optional name of variable i, for diagnostics.
  virtual std::string variableName(int i) const { return "x[" + std::to_string(i) + "]"; }
  /// Optional name of constraint i, for diagnostics.
  virtual std::string constraintName(int i) const { return "g[" + std::to_string(i) + "]"; }
};

}  // namespace colloco
