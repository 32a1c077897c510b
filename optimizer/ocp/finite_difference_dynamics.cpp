#include "colloco/ocp/finite_difference_dynamics.hpp"

#include <cmath>

namespace colloco {

FiniteDifferenceDynamics::FiniteDifferenceDynamics(std::shared_ptr<Dynamics> exact, double step,
                                                   bool central)
    : inner_(std::move(exact)), step_(step), central_(central) {
  const int n = inner_->nx() + inner_->nu() + inner_->np();
  z_.resize(n);
  fPlus_.resize(inner_->nx());
  fMinus_.resize(inner_->nx());
}

void FiniteDifferenceDynamics::eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                                    VecRef xdot) {
  inner_->eval(t, x, u, p, xdot);
}

void FiniteDifferenceDynamics::jacobian(double t, const CVecRef& x, const CVecRef& u,
                                        const CVecRef& p, VecRef xdot, MatRef Jx, MatRef Ju,
                                        MatRef Jp) {
  const int nx = inner_->nx(), nu = inner_->nu(), np = inner_->np();
  inner_->eval(t, x, u, p, xdot);
  z_ << x, u, p;
  for (int k = 0; k < nx + nu + np; ++k) {
    const double zk = z_[k];
    const double h = step_ * (1.0 + std::abs(zk));
    z_[k] = zk + h;
    inner_->eval(t, z_.head(nx), z_.segment(nx, nu), z_.tail(np), fPlus_);
    if (central_) {
      z_[k] = zk - h;
      inner_->eval(t, z_.head(nx), z_.segment(nx, nu), z_.tail(np), fMinus_);
      fPlus_ = (fPlus_ - fMinus_) / (2.0 * h);
    } else {
      fPlus_ = (fPlus_ - xdot) / h;
    }
    z_[k] = zk;
    if (k < nx) {
      Jx.col(k) = fPlus_;
    } else if (k < nx + nu) {
      Ju.col(k - nx) = fPlus_;
    } else {
      Jp.col(k - nx - nu) = fPlus_;
    }
  }
}

}  // namespace colloco
