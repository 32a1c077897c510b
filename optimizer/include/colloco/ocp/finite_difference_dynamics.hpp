// A Dynamics whose Jacobian comes from finite differences of another Dynamics' eval — the named
// alternative to exact derivatives (the paper's Section IV-D compares the two).
#pragma once

#include <memory>

#include "colloco/ocp/dynamics.hpp"

namespace colloco {

class FiniteDifferenceDynamics : public Dynamics {
 public:
  /// `step`: relative forward-difference step, h_i = step · (1 + |z_i|); central = true uses
  /// central differences (twice the evaluations, error O(h²) instead of O(h)).
  FiniteDifferenceDynamics(std::shared_ptr<Dynamics> exact, double step = 1e-7,
                           bool central = false);

  int nx() const override { return inner_->nx(); }
  int nu() const override { return inner_->nu(); }
  int np() const override { return inner_->np(); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot) override;
  /// The Jacobian by perturbing each of x, u, p in turn: nx + nu + np (or twice that) evals.
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot,
                MatRef Jx, MatRef Ju, MatRef Jp) override;

 private:
  std::shared_ptr<Dynamics> inner_;
  double step_;
  bool central_;
  Eigen::VectorXd z_, fPlus_, fMinus_;  // workspace, [x; u; p]
};

}  // namespace colloco
