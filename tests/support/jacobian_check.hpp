// Central-difference checks of the exact Jacobians of a Dynamics and of a PointConstraint (test
// helpers). Step 1e-6: truncation O(h²) ≈ 1e-12 and round-off O(ε/h) ≈ 1e-10 of values of order
// 1–100, so an error (relative to 1 + |numeric|) below 1e-5 leaves a wide margin for a correct
// Jacobian, while a wrong entry of order 1 gives an error of order 1.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "colloco/ocp/constraints.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco::test {

/// The Jacobian of f at x by the fourth-order central difference
///   f'(x) ≈ (8 (f(x + h) − f(x − h)) − (f(x + 2h) − f(x − 2h))) / 12h,
/// column by column (truncation O(h⁴ f⁽⁵⁾), round-off O(ε |f| / h)).
template <class F>
Eigen::MatrixXd fourthOrderDifference(F&& f, const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    auto at = [&](double t) {
      Eigen::VectorXd y = x;
      y[j] += t;
      return Eigen::VectorXd(f(y));
    };
    J.col(j) = (8.0 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12 * h);
  }
  return J;
}

/// The Hessian of wᵀ f(t, x, u, p) over z = [x; u] by fourthOrderDifference (step h) of its exact
/// gradient [Jxᵀ w; Juᵀ w] from dyn.jacobian(): (nx + nu) square. x: dim nx, u: dim nu, p: dim
/// np, w: dim nx.
inline Eigen::MatrixXd dynamicsHessianByDifferences(Dynamics& dyn, double t,
                                                    const Eigen::VectorXd& x,
                                                    const Eigen::VectorXd& u,
                                                    const Eigen::VectorXd& p,
                                                    const Eigen::VectorXd& w, double h) {
  const int nx = dyn.nx(), nu = dyn.nu();
  Eigen::MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, dyn.np());
  Eigen::VectorXd xdot(nx), z(nx + nu);
  z << x, u;
  return fourthOrderDifference(
      [&](const Eigen::VectorXd& y) {
        dyn.jacobian(t, y.head(nx), y.tail(nu), p, xdot, Jx, Ju, Jp);
        Eigen::VectorXd g(nx + nu);
        g.head(nx) = Jx.transpose() * w;
        g.tail(nu) = Ju.transpose() * w;
        return g;
      },
      z, h);
}

/// Central differences of a PointConstraint with respect to x and u (and t when it is
/// time-dependent); returns the max error of the analytic Jacobian relative to 1 + |numeric|.
/// x: dim nx, u: dim nu, no parameters.
inline double constraintJacobianError(PointConstraint& c, double t, const Eigen::VectorXd& x,
                                      const Eigen::VectorXd& u) {
  const int m = c.size(), nx = static_cast<int>(x.size()), nu = static_cast<int>(u.size());
  Eigen::MatrixXd Gx(m, nx), Gu(m, nu), Gp(m, 0);
  Eigen::VectorXd Gt(m), p(0), gp(m), gm(m);
  c.jacobian(t, x, u, p, Gx, Gu, Gp, Gt);
  const double h = 1e-6;
  double err = 0.0;
  for (int i = 0; i < nx + nu; ++i) {
    Eigen::VectorXd xp = x, xm = x, up = u, um = u;
    if (i < nx) {
      xp[i] += h, xm[i] -= h;
    } else {
      up[i - nx] += h, um[i - nx] -= h;
    }
    c.eval(t, xp, up, p, gp);
    c.eval(t, xm, um, p, gm);
    const Eigen::VectorXd num = (gp - gm) / (2 * h);
    const Eigen::VectorXd ana =
        i < nx ? Eigen::VectorXd(Gx.col(i)) : Eigen::VectorXd(Gu.col(i - nx));
    for (int r = 0; r < m; ++r)
      err = std::max(err, std::abs(ana[r] - num[r]) / (1.0 + std::abs(num[r])));
  }
  if (c.timeDependent()) {
    c.eval(t + h, x, u, p, gp);
    c.eval(t - h, x, u, p, gm);
    const Eigen::VectorXd num = (gp - gm) / (2 * h);
    for (int r = 0; r < m; ++r)
      err = std::max(err, std::abs(Gt[r] - num[r]) / (1.0 + std::abs(num[r])));
  }
  return err;
}

/// Central differences of the dynamics ẋ = f(0, x, u) with respect to x (dim nx) and u (dim nu),
/// no parameters, step h; returns the max error of the analytic [Jx Ju] relative to
/// 1 + |numeric|.
inline double dynamicsJacobianError(Dynamics& dyn, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& u, double h = 1e-6) {
  const int nx = dyn.nx(), nu = dyn.nu();
  Eigen::VectorXd p(0), f(nx), fp(nx), fm(nx);
  Eigen::MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, 0);
  dyn.jacobian(0, x, u, p, f, Jx, Ju, Jp);
  double err = 0;
  for (int i = 0; i < nx + nu; ++i) {
    Eigen::VectorXd xp = x, xm = x, up = u, um = u;
    if (i < nx)
      xp[i] += h, xm[i] -= h;
    else
      up[i - nx] += h, um[i - nx] -= h;
    dyn.eval(0, xp, up, p, fp);
    dyn.eval(0, xm, um, p, fm);
    const Eigen::VectorXd num = (fp - fm) / (2 * h);
    const Eigen::VectorXd ana =
        i < nx ? Eigen::VectorXd(Jx.col(i)) : Eigen::VectorXd(Ju.col(i - nx));
    err = std::max(err, ((ana - num).array().abs() / (1.0 + num.array().abs())).maxCoeff());
  }
  return err;
}

}  // namespace colloco::test
