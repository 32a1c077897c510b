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

}  // namespace colloco::test
