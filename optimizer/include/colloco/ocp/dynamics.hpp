#pragma once
// The ordinary differential equation of one phase,  xdot = f(t, x, u, p).

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace colloco {

using VecRef = Eigen::Ref<Eigen::VectorXd>;
using CVecRef = Eigen::Ref<const Eigen::VectorXd>;
using MatRef = Eigen::Ref<Eigen::MatrixXd>;

/// xdot = f(t, x, u, p) with its exact first derivatives.
///
/// t is the time since the start of the phase; x: dim nx(), u: dim nu(), p: dim np() (the
/// problem's parameters). Outputs are views into caller-preallocated storage of the stated size;
/// implementations must not allocate (keep any workspace, e.g. a dynamics Data, as members: the
/// methods are non-const for that reason). `eval` and `jacobian` may be called in any order.
class Dynamics {
 public:
  virtual ~Dynamics() = default;
  virtual int nx() const = 0;
  virtual int nu() const = 0;
  virtual int np() const { return 0; }

  /// xdot: dim nx.
  virtual void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                    VecRef xdot) = 0;
  /// xdot: dim nx (same value as eval); Jx = df/dx: nx x nx; Ju = df/du: nx x nu;
  /// Jp = df/dp: nx x np.
  virtual void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot,
                        MatRef Jx, MatRef Ju, MatRef Jp) = 0;

  /// Second derivatives, for the Hessian of the Lagrangian by differences of jacobian()
  /// (HessianOption::JacobianDifferences). With z = [x; u] (dim nx + nu) and a weight w (dim
  /// nx) the transcription needs H = Σ_k w_k ∂²f_k/∂z² (nx + nu square). It differences
  /// wᵀ·jacobian() along the coordinates of z listed here, which gives every entry in their rows
  /// and columns, and takes each entry between two coordinates not listed from
  /// addWeightedHessianRest(). Each listed coordinate costs one jacobian() call per collocation
  /// point: list fewer when f is linear in some coordinates or their block has a closed form.
  /// Default: all of z. Called once, when a transcription is set up.
  virtual std::vector<int> hessianDifferenceCoordinates() const {
    std::vector<int> all(nx() + nu());
    for (int i = 0; i < nx() + nu(); ++i) all[i] = i;
    return all;
  }
  /// Adds to H (nx + nu square) the entries H(a, b) = Σ_k w_k ∂²f_k/∂z_a∂z_b for which neither
  /// a nor b is listed by hessianDifferenceCoordinates(); leaves the other entries alone. w: dim
  /// nx; Jx (nx × nx), Ju (nx × nu): jacobian() at (t, x, u, p), which the caller has at hand.
  /// Default: adds nothing (those second derivatives vanish). Must not allocate.
  virtual void addWeightedHessianRest(double /*t*/, const CVecRef& /*x*/, const CVecRef& /*u*/,
                                      const CVecRef& /*p*/, const CVecRef& /*w*/,
                                      const Eigen::Ref<const Eigen::MatrixXd>& /*Jx*/,
                                      const Eigen::Ref<const Eigen::MatrixXd>& /*Ju*/,
                                      MatRef /*H*/) {}

  /// Whether weightedHessian() is implemented (HessianOption::Exact needs it).
  virtual bool hasWeightedHessian() const { return false; }
  /// H = Σ_k w_k ∂²f_k/∂z², z = [x; u], at (t, x, u, p): (nx + nu) square, symmetric, both
  /// triangles written. w: dim nx; Jx (nx × nx), Ju (nx × nu): jacobian() at the same point,
  /// which the caller has at hand. Exact second derivatives (not differences). Only called when
  /// hasWeightedHessian(); must not allocate.
  virtual void weightedHessian(double /*t*/, const CVecRef& /*x*/, const CVecRef& /*u*/,
                               const CVecRef& /*p*/, const CVecRef& /*w*/,
                               const Eigen::Ref<const Eigen::MatrixXd>& /*Jx*/,
                               const Eigen::Ref<const Eigen::MatrixXd>& /*Ju*/, MatRef H) {
    H.setZero();
  }

  /// Number of secondary outputs y(t, x, u, p) of the dynamics (e.g. a contact-eliminated
  /// dynamics' contact forces) whose weighted second derivatives weightedHessianWithOutputs()
  /// adds within the same evaluation; 0: none. Point constraints linear in them
  /// (PointConstraint::linearInOutputsOf) then share the dynamics' Hessian evaluation.
  virtual int hessianOutputs() const { return 0; }
  /// H = Σ_k w_k ∂²f_k/∂z² + Σ_i ν_i ∂²y_i/∂z², z = [x; u]: as weightedHessian() plus the
  /// outputs' second derivatives weighted by nu (dim hessianOutputs()). Only called when
  /// hessianOutputs() > 0 and hasWeightedHessian(); must not allocate.
  virtual void weightedHessianWithOutputs(double t, const CVecRef& x, const CVecRef& u,
                                          const CVecRef& p, const CVecRef& w, const CVecRef& /*nu*/,
                                          const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                                          const Eigen::Ref<const Eigen::MatrixXd>& Ju, MatRef H) {
    weightedHessian(t, x, u, p, w, Jx, Ju, H);
  }

  /// true if f depends on t explicitly; then timeDerivative must be overridden.
  virtual bool timeDependent() const { return false; }
  /// ft = df/dt: dim nx. Only called if timeDependent().
  virtual void timeDerivative(double /*t*/, const CVecRef& /*x*/, const CVecRef& /*u*/,
                              const CVecRef& /*p*/, VecRef ft) {
    ft.setZero();
  }
};

/// Dynamics from two callables (convenient for tests and small models). The callables must not
/// allocate if the no-allocation guarantee of the NLP is wanted.
class FunctionDynamics : public Dynamics {
 public:
  using EvalFn =
      std::function<void(double, const CVecRef&, const CVecRef&, const CVecRef&, VecRef)>;
  using JacobianFn = std::function<void(double, const CVecRef&, const CVecRef&, const CVecRef&,
                                        MatRef, MatRef, MatRef)>;
  using TimeFn =
      std::function<void(double, const CVecRef&, const CVecRef&, const CVecRef&, VecRef)>;
  /// hessian(t, x, u, p, w, H): H = Σ_k w_k ∂²f_k/∂[x; u]², (nx + nu) square.
  using HessianFn = std::function<void(double, const CVecRef&, const CVecRef&, const CVecRef&,
                                       const CVecRef&, MatRef)>;

  /// eval(t, x, u, p, xdot); jacobian(t, x, u, p, Jx, Ju, Jp); optional time(t, x, u, p, ft).
  FunctionDynamics(int nx, int nu, int np, EvalFn eval, JacobianFn jacobian, TimeFn time = {})
      : nx_(nx),
        nu_(nu),
        np_(np),
        eval_(std::move(eval)),
        jac_(std::move(jacobian)),
        time_(std::move(time)) {}

  int nx() const override { return nx_; }
  int nu() const override { return nu_; }
  int np() const override { return np_; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot) override {
    eval_(t, x, u, p, xdot);
  }
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot,
                MatRef Jx, MatRef Ju, MatRef Jp) override {
    eval_(t, x, u, p, xdot);
    jac_(t, x, u, p, Jx, Ju, Jp);
  }
  /// Gives the dynamics exact second derivatives (weightedHessian()).
  void setWeightedHessian(HessianFn hessian) { hessian_ = std::move(hessian); }
  bool hasWeightedHessian() const override { return static_cast<bool>(hessian_); }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& w, const Eigen::Ref<const Eigen::MatrixXd>&,
                       const Eigen::Ref<const Eigen::MatrixXd>&, MatRef H) override {
    if (hessian_)
      hessian_(t, x, u, p, w, H);
    else
      H.setZero();
  }
  bool timeDependent() const override { return static_cast<bool>(time_); }
  void timeDerivative(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                      VecRef ft) override {
    if (time_)
      time_(t, x, u, p, ft);
    else
      ft.setZero();
  }

 private:
  int nx_, nu_, np_;
  EvalFn eval_;
  JacobianFn jac_;
  TimeFn time_;
  HessianFn hessian_;
};

}  // namespace colloco
