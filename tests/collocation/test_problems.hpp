#pragma once
// Small optimal control problems with known solutions, shared by the collocation tests.

#include <cmath>
#include <memory>

#include "colloco/ocp/problem.hpp"

namespace colloco::test {

/// xdot = [v, u]: position, velocity, acceleration control.
inline std::shared_ptr<Dynamics> doubleIntegrator() {
  return std::make_shared<FunctionDynamics>(
      2, 1, 0,
      [](double, const CVecRef& x, const CVecRef& u, const CVecRef&, VecRef xdot) {
        xdot[0] = x[1];
        xdot[1] = u[0];
      },
      [](double, const CVecRef&, const CVecRef&, const CVecRef&, MatRef Jx, MatRef Ju, MatRef) {
        Jx << 0, 1, 0, 0;
        Ju << 0, 1;
      });
}

/// Minimum time from rest at 0 to rest at d with |u| <= a:  t* = 2 sqrt(d / a).
inline OptimalControlProblem minimumTimeDoubleIntegrator(double d, double a, int grid) {
  Phase ph(doubleIntegrator(), "move");
  ph.stateNames = {"position", "velocity"};
  ph.controlNames = {"force"};
  ph.controlLower << -a;
  ph.controlUpper << a;
  ph.fixInitialState(Eigen::Vector2d(0, 0));
  ph.fixFinalState(Eigen::Vector2d(d, 0));
  ph.freeDuration(0.1, 10.0, 1.0);
  ph.gridPoints = grid;
  ph.guessFinal = Eigen::Vector2d(d, 0);
  ph.mayerCosts.push_back(std::make_shared<MinimumTimeCost>());
  OptimalControlProblem p;
  p.addPhase(ph);
  return p;
}

/// Bryson-Denham: x(0) = (0, 1), x(1) = (0, -1), position <= l, J = 1/2 int u^2.
/// J* = 4 / (9 l) for l <= 1/6.
inline OptimalControlProblem brysonDenham(double l, int grid) {
  Phase ph(doubleIntegrator(), "bryson_denham");
  ph.stateUpper[0] = l;
  ph.fixInitialState(Eigen::Vector2d(0, 1));
  ph.fixFinalState(Eigen::Vector2d(0, -1));
  ph.fixDuration(1.0);
  ph.gridPoints = grid;
  ph.guessInitial = Eigen::Vector2d(0, 1);
  ph.guessFinal = Eigen::Vector2d(0, -1);
  ph.lagrangeCosts.push_back(
      std::make_shared<ControlEffortCost>(Eigen::MatrixXd::Constant(1, 1, 0.5)));
  OptimalControlProblem p;
  p.addPhase(ph);
  return p;
}

/// LQ: double integrator, J = 1/2 int (x'x + u^2) dt + 1/2 x(T)' x(T), x(0) = x0, T fixed.
inline OptimalControlProblem linearQuadratic(const Eigen::Vector2d& x0, double T, int grid) {
  Phase ph(doubleIntegrator(), "lq");
  ph.fixInitialState(x0);
  ph.fixDuration(T);
  ph.gridPoints = grid;
  ph.guessInitial = x0;
  ph.lagrangeCosts.push_back(
      std::make_shared<ControlEffortCost>(Eigen::MatrixXd::Constant(1, 1, 0.5)));
  ph.lagrangeCosts.push_back(std::make_shared<StateTrackingCost>(
      StateTrackingCost::constant(0.5 * Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero())));
  ph.mayerCosts.push_back(
      std::make_shared<FinalStateCost>(0.5 * Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero()));
  OptimalControlProblem p;
  p.addPhase(ph);
  return p;
}

/// Brachistochrone: x = (horizontal, depth, speed), control theta from the vertical,
///   xdot = v sin(theta), ydot = v cos(theta), vdot = g cos(theta); from rest at the origin to
///   (xf, yf), minimum time.
inline OptimalControlProblem brachistochrone(double xf, double yf, int grid, double g = 9.81) {
  auto dyn = std::make_shared<FunctionDynamics>(
      3, 1, 0,
      [g](double, const CVecRef& x, const CVecRef& u, const CVecRef&, VecRef xdot) {
        xdot[0] = x[2] * std::sin(u[0]);
        xdot[1] = x[2] * std::cos(u[0]);
        xdot[2] = g * std::cos(u[0]);
      },
      [g](double, const CVecRef& x, const CVecRef& u, const CVecRef&, MatRef Jx, MatRef Ju,
          MatRef) {
        const double s = std::sin(u[0]), c = std::cos(u[0]);
        Jx.setZero();
        Jx(0, 2) = s;
        Jx(1, 2) = c;
        Ju << x[2] * c, -x[2] * s, -g * s;
      });
  dyn->setWeightedHessian(
      [g](double, const CVecRef& x, const CVecRef& u, const CVecRef&, const CVecRef& w, MatRef H) {
        // z = [x0, x1, x2, u]: f0 = x2 sin u, f1 = x2 cos u, f2 = g cos u
        const double s = std::sin(u[0]), c = std::cos(u[0]);
        H.setZero();
        H(2, 3) = H(3, 2) = w[0] * c - w[1] * s;
        H(3, 3) = -w[0] * x[2] * s - w[1] * x[2] * c - w[2] * g * c;
      });
  Phase ph(dyn, "slide");
  ph.controlLower << 0.0;
  ph.controlUpper << M_PI;
  ph.fixInitialState(Eigen::Vector3d(0, 0, 0));
  ph.fixFinalState(0, xf);
  ph.fixFinalState(1, yf);
  ph.freeDuration(0.01, 10.0, 1.0);
  ph.gridPoints = grid;
  ph.guessFinal = Eigen::Vector3d(xf, yf, std::sqrt(2 * g * yf));
  ph.guessControl << M_PI / 4;
  ph.mayerCosts.push_back(std::make_shared<MinimumTimeCost>());
  OptimalControlProblem p;
  p.addPhase(ph);
  return p;
}

/// Descent time along the cycloid through (0, 0) and (xf, yf), yf > 0 downwards.
inline double cycloidTime(double xf, double yf, double g = 9.81) {
  // solve (1 - cos phi) / (phi - sin phi) = yf / xf for phi in (0, 2 pi)
  double lo = 1e-6, hi = 2 * M_PI - 1e-9;
  const double ratio = yf / xf;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double r = (1 - std::cos(mid)) / (mid - std::sin(mid));
    (r > ratio ? lo : hi) = mid;
  }
  const double phi = 0.5 * (lo + hi), R = yf / (1 - std::cos(phi));
  return phi * std::sqrt(R / g);
}

// A problem using every term: time-dependent dynamics with a parameter, path / initial / final
// constraints (some time-dependent), tracking, effort, Mayer costs, free duration, a linkage.
inline OptimalControlProblem everyTermProblem(int grid) {
  auto dyn = std::make_shared<FunctionDynamics>(
      2, 1, 1,
      [](double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot) {
        xdot[0] = x[1];
        xdot[1] = p[0] * u[0] - std::sin(x[0]) + 0.3 * std::cos(t) * x[1];
      },
      [](double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Jx, MatRef Ju,
         MatRef Jp) {
        Jx << 0, 1, -std::cos(x[0]), 0.3 * std::cos(t);
        Ju << 0, p[0];
        Jp << 0, u[0];
      },
      [](double t, const CVecRef& x, const CVecRef&, const CVecRef&, VecRef ft) {
        ft << 0, -0.3 * std::sin(t) * x[1];
      });
  dyn->setWeightedHessian(
      [](double, const CVecRef& x, const CVecRef&, const CVecRef&, const CVecRef& w, MatRef H) {
        H.setZero();  // z = [x0, x1, u]: only −sin x0 in f1 is curved
        H(0, 0) = w[1] * std::sin(x[0]);
      });
  Phase ph(dyn, "every_term");
  ph.freeDuration(0.5, 5.0, 2.0);
  ph.gridPoints = grid;
  ph.fixInitialState(0, 0.1);
  ph.guessFinal = Eigen::Vector2d(1.0, 0.5);
  ph.guessControl << 0.2;
  ph.pathConstraints.push_back(std::make_shared<FunctionConstraint>(
      "x0^2 + u^2 - 0.1 t", Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, 4.0),
      [](double t, const CVecRef& x, const CVecRef& u, const CVecRef&, VecRef g) {
        g[0] = x[0] * x[0] + u[0] * u[0] - 0.1 * t;
      },
      [](double, const CVecRef& x, const CVecRef& u, const CVecRef&, MatRef Gx, MatRef Gu,
         MatRef Gp, VecRef Gt) {
        Gx << 2 * x[0], 0;
        Gu << 2 * u[0];
        Gp.setZero();
        Gt << -0.1;
      },
      true));
  ph.initialConstraints.push_back(std::make_shared<LinearPointConstraint>(
      Eigen::RowVector2d(1, 1), Eigen::MatrixXd::Zero(1, 1), Eigen::VectorXd::Constant(1, 0.2),
      Eigen::VectorXd::Constant(1, 0.2)));
  ph.finalConstraints.push_back(std::make_shared<FunctionConstraint>(
      "p x0 T", Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, 3.0),
      [](double t, const CVecRef& x, const CVecRef&, const CVecRef& p, VecRef g) {
        g[0] = p[0] * x[0] * t;
      },
      [](double t, const CVecRef& x, const CVecRef&, const CVecRef& p, MatRef Gx, MatRef Gu,
         MatRef Gp, VecRef Gt) {
        Gx << p[0] * t, 0;
        Gu.setZero();
        Gp << x[0] * t;
        Gt << p[0] * x[0];
      },
      true));
  ph.lagrangeCosts.push_back(std::make_shared<StateTrackingCost>(
      Eigen::Vector2d(1.0, 0.5).asDiagonal().toDenseMatrix(), [](double t, VecRef r, VecRef rdot) {
        r << std::sin(t), std::cos(t);
        rdot << std::cos(t), -std::sin(t);
      }));
  ph.lagrangeCosts.push_back(
      std::make_shared<ControlEffortCost>(Eigen::MatrixXd::Constant(1, 1, 0.1)));
  ph.lagrangeCosts.push_back(std::make_shared<FunctionLagrangeCost>(
      [](double t, const CVecRef& x, const CVecRef& u, const CVecRef& p) {
        return p[0] * x[0] * u[0] * t;
      },
      [](double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef Lx, VecRef Lu,
         VecRef Lp, double& Lt) {
        Lx << p[0] * u[0] * t, 0;
        Lu << p[0] * x[0] * t;
        Lp << x[0] * u[0] * t;
        Lt = p[0] * x[0] * u[0];
        return p[0] * x[0] * u[0] * t;
      }));
  ph.mayerCosts.push_back(std::make_shared<MinimumTimeCost>(0.3));
  ph.mayerCosts.push_back(
      std::make_shared<FinalStateCost>(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1, 0)));
  OptimalControlProblem p;
  p.addPhase(ph);
  p.setParameters(Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 2.0),
                  Eigen::VectorXd::Constant(1, 1.0));
  p.linkages.push_back(PhaseLinkage::periodic(0, 0, {1}, {-1.0}, {0.1}));
  p.linkages.back().target = {1};
  return p;
}

}  // namespace colloco::test
