#pragma once
// Cost terms of an optimal control problem. Each is one class that evaluates itself and its
// gradient; the transcription assembles them.

#include <Eigen/Core>
#include <functional>
#include <string>

#include "colloco/ocp/dynamics.hpp"

namespace colloco {

/// Mayer term of a phase,  phi(T, x(T), p),  T the phase duration, x(T): dim nx, p: dim np.
class MayerCost {
 public:
  virtual ~MayerCost() = default;
  virtual double eval(double T, const CVecRef& xf, const CVecRef& p) = 0;
  /// Returns phi; dT = dphi/dT, dx: dim nx, dp: dim np.
  virtual double gradient(double T, const CVecRef& xf, const CVecRef& p, double& dT, VecRef dx,
                          VecRef dp) = 0;
  /// Optional d2phi/dxf2 (nx x nx). Return false if not provided: the transcription then
  /// differences `gradient` where it needs second derivatives.
  virtual bool hessian(double /*T*/, const CVecRef& /*xf*/, const CVecRef& /*p*/, MatRef /*Hxx*/) {
    return false;
  }
  /// Whether durationHessian() is implemented: HessianOption::Exact then takes the duration's
  /// Hessian column of a free-duration phase from it instead of differences.
  virtual bool hasDurationHessian() const { return false; }
  /// HTT = ∂²phi/∂T², HTx = ∂²phi/∂T∂xf (dim nx). Only called when hasDurationHessian().
  virtual void durationHessian(double /*T*/, const CVecRef& /*xf*/, const CVecRef& /*p*/,
                               double& HTT, VecRef HTx) {
    HTT = 0.0;
    HTx.setZero();
  }
  virtual std::string name() const { return "mayer"; }
};

/// phi = weight * T. Added to every phase, it minimises the total time of the motion.
class MinimumTimeCost : public MayerCost {
 public:
  explicit MinimumTimeCost(double weight = 1.0) : weight_(weight) {}
  double eval(double T, const CVecRef&, const CVecRef&) override { return weight_ * T; }
  double gradient(double T, const CVecRef&, const CVecRef&, double& dT, VecRef dx,
                  VecRef dp) override {
    dT = weight_;
    dx.setZero();
    dp.setZero();
    return weight_ * T;
  }
  bool hessian(double, const CVecRef&, const CVecRef&, MatRef Hxx) override {
    Hxx.setZero();
    return true;
  }
  /// Linear in T: zero.
  bool hasDurationHessian() const override { return true; }
  std::string name() const override { return "minimum_time"; }

 private:
  double weight_;
};

/// phi = (x(T) - target)' Q (x(T) - target), Q: nx x nx symmetric.
class FinalStateCost : public MayerCost {
 public:
  FinalStateCost(Eigen::MatrixXd Q, Eigen::VectorXd target)
      : Q_(std::move(Q)), target_(std::move(target)), e_(target_.size()) {}
  double eval(double, const CVecRef& xf, const CVecRef&) override {
    e_ = xf - target_;
    return e_.dot(Q_ * e_);
  }
  double gradient(double, const CVecRef& xf, const CVecRef&, double& dT, VecRef dx,
                  VecRef dp) override {
    e_ = xf - target_;
    dT = 0.0;
    dx.noalias() = 2.0 * (Q_ * e_);
    dp.setZero();
    return e_.dot(dx) * 0.5;
  }
  bool hessian(double, const CVecRef&, const CVecRef&, MatRef Hxx) override {
    Hxx = Q_ + Q_.transpose();
    return true;
  }
  /// Independent of T: zero.
  bool hasDurationHessian() const override { return true; }
  std::string name() const override { return "final_state"; }

 private:
  Eigen::MatrixXd Q_;
  Eigen::VectorXd target_, e_;
};

/// Mayer term from callables: value(T, xf, p) and gradient(T, xf, p, dT, dx, dp) -> value.
class FunctionMayerCost : public MayerCost {
 public:
  using ValueFn = std::function<double(double, const CVecRef&, const CVecRef&)>;
  using GradientFn =
      std::function<double(double, const CVecRef&, const CVecRef&, double&, VecRef, VecRef)>;
  FunctionMayerCost(ValueFn value, GradientFn gradient)
      : value_(std::move(value)), gradient_(std::move(gradient)) {}
  double eval(double T, const CVecRef& xf, const CVecRef& p) override { return value_(T, xf, p); }
  double gradient(double T, const CVecRef& xf, const CVecRef& p, double& dT, VecRef dx,
                  VecRef dp) override {
    return gradient_(T, xf, p, dT, dx, dp);
  }

 private:
  ValueFn value_;
  GradientFn gradient_;
};

/// Lagrange term of a phase,  integral over [0, T] of L(t, x, u, p) dt,  t since phase start.
class LagrangeCost {
 public:
  virtual ~LagrangeCost() = default;
  virtual double eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p) = 0;
  /// Returns L; Lx: dim nx, Lu: dim nu, Lp: dim np, Lt = dL/dt.
  virtual double gradient(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef Lx,
                          VecRef Lu, VecRef Lp, double& Lt) = 0;
  /// Optional second derivatives with respect to [x; u] at fixed t and p: H, (nx+nu) square.
  /// Return false if not provided: the transcription then differences `gradient`.
  virtual bool hessian(double /*t*/, const CVecRef& /*x*/, const CVecRef& /*u*/,
                       const CVecRef& /*p*/, MatRef /*H*/) {
    return false;
  }
  /// True when L does not depend on t explicitly (Lt = 0 everywhere): HessianOption::Exact then
  /// derives the duration's Hessian column of a free-duration phase from the gradient instead of
  /// differences. Default false (t-dependence assumed).
  virtual bool timeInvariant() const { return false; }
  virtual std::string name() const { return "lagrange"; }
};

/// L = u' W u, W: nu x nu symmetric (control effort).
class ControlEffortCost : public LagrangeCost {
 public:
  explicit ControlEffortCost(Eigen::MatrixXd W) : W_(std::move(W)), Wu_(W_.rows()) {}
  double eval(double, const CVecRef&, const CVecRef& u, const CVecRef&) override {
    Wu_.noalias() = W_ * u;
    return u.dot(Wu_);
  }
  double gradient(double, const CVecRef&, const CVecRef& u, const CVecRef&, VecRef Lx, VecRef Lu,
                  VecRef Lp, double& Lt) override {
    Wu_.noalias() = W_ * u;
    Lx.setZero();
    Lu = 2.0 * Wu_;
    Lp.setZero();
    Lt = 0.0;
    return u.dot(Wu_);
  }
  bool hessian(double, const CVecRef&, const CVecRef&, const CVecRef&, MatRef H) override {
    const int nu = static_cast<int>(W_.rows());
    H.setZero();
    H.bottomRightCorner(nu, nu) = W_ + W_.transpose();
    return true;
  }
  bool timeInvariant() const override { return true; }
  std::string name() const override { return "control_effort"; }

 private:
  Eigen::MatrixXd W_;
  Eigen::VectorXd Wu_;
};

/// L = (x - r(t))' Q (x - r(t)): tracking of a reference r(t) (dim nx), Q: nx x nx symmetric.
/// reference(t, r, rdot) fills r(t) and its time derivative (needed when T is free).
/// A constant reference (state regulation) is `StateTrackingCost::constant(Q, r)`, which is
/// time-invariant (timeInvariant()).
class StateTrackingCost : public LagrangeCost {
 public:
  using ReferenceFn = std::function<void(double, VecRef, VecRef)>;
  StateTrackingCost(Eigen::MatrixXd Q, ReferenceFn reference)
      : Q_(std::move(Q)),
        reference_(std::move(reference)),
        r_(Q_.rows()),
        rdot_(Q_.rows()),
        e_(Q_.rows()),
        Qe_(Q_.rows()) {}
  static StateTrackingCost constant(Eigen::MatrixXd Q, Eigen::VectorXd r) {
    StateTrackingCost c(std::move(Q), [r](double, VecRef out, VecRef outDot) {
      out = r;
      outDot.setZero();
    });
    c.constant_ = true;
    return c;
  }
  double eval(double t, const CVecRef& x, const CVecRef&, const CVecRef&) override {
    reference_(t, r_, rdot_);
    e_ = x - r_;
    Qe_.noalias() = Q_ * e_;
    return e_.dot(Qe_);
  }
  double gradient(double t, const CVecRef& x, const CVecRef&, const CVecRef&, VecRef Lx, VecRef Lu,
                  VecRef Lp, double& Lt) override {
    reference_(t, r_, rdot_);
    e_ = x - r_;
    Qe_.noalias() = Q_ * e_;
    Lx = 2.0 * Qe_;
    Lu.setZero();
    Lp.setZero();
    Lt = -2.0 * Qe_.dot(rdot_);
    return e_.dot(Qe_);
  }
  bool hessian(double, const CVecRef&, const CVecRef&, const CVecRef&, MatRef H) override {
    const int nx = static_cast<int>(Q_.rows());
    H.setZero();
    H.topLeftCorner(nx, nx) = Q_ + Q_.transpose();
    return true;
  }
  bool timeInvariant() const override { return constant_; }
  std::string name() const override { return "state_tracking"; }

 private:
  Eigen::MatrixXd Q_;
  ReferenceFn reference_;
  Eigen::VectorXd r_, rdot_, e_, Qe_;
  bool constant_ = false;  ///< made by constant(): r(t) does not change
};

/// Lagrange term from callables: value(t,x,u,p) and gradient(t,x,u,p,Lx,Lu,Lp,Lt) -> value.
class FunctionLagrangeCost : public LagrangeCost {
 public:
  using ValueFn = std::function<double(double, const CVecRef&, const CVecRef&, const CVecRef&)>;
  using GradientFn = std::function<double(double, const CVecRef&, const CVecRef&, const CVecRef&,
                                          VecRef, VecRef, VecRef, double&)>;
  FunctionLagrangeCost(ValueFn value, GradientFn gradient)
      : value_(std::move(value)), gradient_(std::move(gradient)) {}
  double eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p) override {
    return value_(t, x, u, p);
  }
  double gradient(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef Lx,
                  VecRef Lu, VecRef Lp, double& Lt) override {
    return gradient_(t, x, u, p, Lx, Lu, Lp, Lt);
  }

 private:
  ValueFn value_;
  GradientFn gradient_;
};

}  // namespace colloco
