#pragma once
// Constraints of an optimal control problem, independent of the transcription.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "colloco/ocp/dynamics.hpp"

namespace colloco {

/// A vector constraint at one time point,  lower <= g(t, x, u, p) <= upper,  g: dim size().
/// Used for path constraints (at every grid point of a phase), and for initial (t = 0) and
/// final (t = phase duration) boundary constraints. Equality: lower == upper.
class PointConstraint {
 public:
  virtual ~PointConstraint() = default;
  virtual int size() const = 0;
  /// g: dim size(). x: dim nx, u: dim nu, p: dim np of the phase it is attached to.
  virtual void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) = 0;
  /// Gx = dg/dx: size x nx; Gu = dg/du: size x nu; Gp = dg/dp: size x np;
  /// Gt = dg/dt: dim size (only used if timeDependent(), else leave it).
  virtual void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                        MatRef Gu, MatRef Gp, VecRef Gt) = 0;
  virtual bool timeDependent() const { return false; }
  virtual std::string name() const { return "constraint"; }
  /// The coordinates of z = [x; u] (dim nx + nu) along which the Hessian of Σ_r λ_r g_r is
  /// differenced (HessianOption::JacobianDifferences and Exact): the Hessian's entries between
  /// two coordinates not listed must vanish. Each listed coordinate costs one jacobian() call
  /// per node; list none for a constraint linear in z. Default: all of z.
  virtual std::vector<int> hessianDifferenceCoordinates(int nx, int nu) const {
    return coordinateRange(0, nx + nu);
  }
  /// Whether weightedHessian() is implemented; HessianOption::Exact then uses it instead of
  /// differences.
  virtual bool hasWeightedHessian() const { return false; }
  /// H = Σ_r λ_r ∂²g_r/∂z², z = [x; u], at (t, x, u, p): (nx + nu) square, symmetric, both
  /// triangles written. lambda: dim size(). Exact second derivatives (not differences). Only
  /// called when hasWeightedHessian(); must not allocate.
  virtual void weightedHessian(double /*t*/, const CVecRef& /*x*/, const CVecRef& /*u*/,
                               const CVecRef& /*p*/, const CVecRef& /*lambda*/, MatRef H) {
    H.setZero();
  }

  /// Whether g = C y(t, x, u, p) + g0 with y the secondary outputs of `dynamics`
  /// (Dynamics::hessianOutputs, e.g. its contact forces), C and g0 constant: HessianOption::Exact
  /// then adds Σ_r λ_r ∂²g_r/∂z² = Σ_i (Cᵀλ)_i ∂²y_i/∂z² to the dynamics' Hessian evaluation at
  /// the same point (Dynamics::weightedHessianWithOutputs) instead of calling weightedHessian().
  virtual bool linearInOutputsOf(const Dynamics& /*dynamics*/) const { return false; }
  /// nu += Cᵀ lambda (nu: dim of the dynamics' hessianOutputs(), lambda: dim size()). Only called
  /// when linearInOutputsOf() holds for the phase's dynamics.
  virtual void addOutputWeights(const CVecRef& /*lambda*/, VecRef /*nu*/) const {}

  Eigen::VectorXd lower, upper;  ///< dim size()

 protected:
  /// begin, begin + 1, ..., end − 1.
  static std::vector<int> coordinateRange(int begin, int end) {
    std::vector<int> r;
    for (int i = begin; i < end; ++i) r.push_back(i);
    return r;
  }
};

/// PointConstraint from callables; g(t,x,u,p,g) and jac(t,x,u,p,Gx,Gu,Gp,Gt).
class FunctionConstraint : public PointConstraint {
 public:
  using EvalFn =
      std::function<void(double, const CVecRef&, const CVecRef&, const CVecRef&, VecRef)>;
  using JacobianFn = std::function<void(double, const CVecRef&, const CVecRef&, const CVecRef&,
                                        MatRef, MatRef, MatRef, VecRef)>;
  FunctionConstraint(std::string name, Eigen::VectorXd lower, Eigen::VectorXd upper, EvalFn g,
                     JacobianFn jac, bool timeDependent = false)
      : name_(std::move(name)),
        eval_(std::move(g)),
        jac_(std::move(jac)),
        timeDependent_(timeDependent) {
    this->lower = std::move(lower);
    this->upper = std::move(upper);
  }
  int size() const override { return static_cast<int>(lower.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override {
    eval_(t, x, u, p, g);
  }
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override {
    jac_(t, x, u, p, Gx, Gu, Gp, Gt);
  }
  bool timeDependent() const override { return timeDependent_; }
  std::string name() const override { return name_; }

 private:
  std::string name_;
  EvalFn eval_;
  JacobianFn jac_;
  bool timeDependent_;
};

/// Linear constraint  lower <= A x + B u <= upper  at a point (A: size x nx, B: size x nu).
class LinearPointConstraint : public PointConstraint {
 public:
  LinearPointConstraint(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::VectorXd lower,
                        Eigen::VectorXd upper, std::string name = "linear")
      : A_(std::move(A)), B_(std::move(B)), name_(std::move(name)) {
    this->lower = std::move(lower);
    this->upper = std::move(upper);
  }
  int size() const override { return static_cast<int>(A_.rows()); }
  void eval(double, const CVecRef& x, const CVecRef& u, const CVecRef&, VecRef g) override {
    g.noalias() = A_ * x;
    if (B_.size() > 0) g.noalias() += B_ * u;
  }
  void jacobian(double, const CVecRef&, const CVecRef&, const CVecRef&, MatRef Gx, MatRef Gu,
                MatRef Gp, VecRef) override {
    Gx = A_;
    if (B_.size() > 0)
      Gu = B_;
    else
      Gu.setZero();
    Gp.setZero();
  }
  std::string name() const override { return name_; }
  std::vector<int> hessianDifferenceCoordinates(int, int) const override { return {}; }
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double, const CVecRef&, const CVecRef&, const CVecRef&, const CVecRef&,
                       MatRef H) override {
    H.setZero();
  }

 private:
  Eigen::MatrixXd A_, B_;
  std::string name_;
};

/// Linkage between the end of phase `from` and the start of phase `to`:
///
///   x_to(0)[target[r]] = sign[r] * x_from(T_from)[source[r]] + offset[r],   r = 0..rows-1.
///
/// Continuity between consecutive phases: from = k, to = k + 1, identity map, zero offset.
/// Periodicity of a gait: from = last phase, to = first phase, and a signed permutation
/// (left/right mirror) with offsets (e.g. the forward advance of the base per cycle).
struct PhaseLinkage {
  int from = 0;
  int to = 1;
  std::vector<int> target;     ///< state indices in phase `to`
  std::vector<int> source;     ///< state indices in phase `from`
  std::vector<double> sign;    ///< +1 or -1 (any factor is accepted)
  std::vector<double> offset;  ///< additive offsets
  std::string name = "linkage";

  /// x_to(0) = x_from(T) for all nx states.
  static PhaseLinkage continuity(int from, int to, int nx);
  /// x_to(0) = P x_from(T) + offset with P the signed permutation  (P x)[i] = sign[i] x[perm[i]].
  static PhaseLinkage periodic(int from, int to, std::vector<int> perm, std::vector<double> sign,
                               std::vector<double> offset);
  /// Keep only the rows whose target is in `states` (e.g. drop the forward base position).
  PhaseLinkage& only(const std::vector<int>& states);
  int size() const { return static_cast<int>(target.size()); }
};

}  // namespace colloco
