// LQ against Riccati, brachistochrone against the cycloid, convergence order, multi-phase
// linkage and periodicity, non-convergence reporting.
#include <gtest/gtest.h>

#include "colloco/collocation/transcription.hpp"
#include "test_problems.hpp"

namespace colloco {
namespace {

// J* = 1/2 x0' P(0) x0, with -Pdot = A'P + PA - P B B' P + I, P(T) = I (RK4, 20000 steps).
double riccatiCost(const Eigen::Vector2d& x0, double T) {
  Eigen::Matrix2d A;
  A << 0, 1, 0, 0;
  Eigen::Vector2d B(0, 1);
  auto rhs = [&](const Eigen::Matrix2d& P) -> Eigen::Matrix2d {
    return A.transpose() * P + P * A - P * B * B.transpose() * P + Eigen::Matrix2d::Identity();
  };
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
  const int steps = 20000;
  const double h = T / steps;  // backwards in time: dP/ds = rhs(P), s = T - t
  for (int i = 0; i < steps; ++i) {
    const Eigen::Matrix2d k1 = rhs(P), k2 = rhs(P + h / 2 * k1), k3 = rhs(P + h / 2 * k2),
                          k4 = rhs(P + h * k3);
    P += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return 0.5 * x0.dot(P * x0);
}

TEST(KnownSolutions, LinearQuadraticMatchesRiccati) {
  const Eigen::Vector2d x0(1, -0.5);
  const double exact = riccatiCost(x0, 2.0);
  auto problem = test::linearQuadratic(x0, 2.0, 21);
  auto result = solveCollocation(problem);
  ASSERT_EQ(result.report.status, "optimal");
  // 21 grid points, h = 0.1: the O(h^4) objective error is ~1e-7 relative
  EXPECT_NEAR(result.report.objective, exact, 1e-6 * exact);
}

TEST(KnownSolutions, Brachistochrone) {
  const double xf = 2.0, yf = 1.0;
  auto problem = test::brachistochrone(xf, yf, 31);
  auto result = solveCollocation(problem);
  ASSERT_EQ(result.report.status, "optimal");
  const double exact = test::cycloidTime(xf, yf);
  EXPECT_NEAR(result.trajectory.phases[0].duration(), exact, 1e-5 * exact);
}

// Pendulum from rest at 1 rad for 3 s, no freedom: the NLP is the implicit integrator.
double pendulumEndError(int intervals, CollocationScheme scheme) {
  auto dyn = std::make_shared<FunctionDynamics>(
      2, 0, 0,
      [](double, const CVecRef& x, const CVecRef&, const CVecRef&, VecRef xdot) {
        xdot << x[1], -std::sin(x[0]);
      },
      [](double, const CVecRef& x, const CVecRef&, const CVecRef&, MatRef Jx, MatRef, MatRef) {
        Jx << 0, 1, -std::cos(x[0]), 0;
      });
  Phase ph(dyn, "pendulum");
  ph.fixInitialState(Eigen::Vector2d(1, 0));
  ph.fixDuration(3.0);
  ph.gridPoints = intervals + 1;
  ph.guessInitial = ph.guessFinal = Eigen::Vector2d(1, 0);
  OptimalControlProblem p;
  p.addPhase(ph);
  CollocationOptions opts;
  opts.scheme = scheme;
  opts.solver.set("tol", 1e-12);
  auto result = solveCollocation(p, opts);
  EXPECT_TRUE(result.report.converged);
  // reference: RK4 with 30000 steps (error ~1e-15)
  Eigen::Vector2d x(1, 0);
  auto f = [](const Eigen::Vector2d& y) { return Eigen::Vector2d(y[1], -std::sin(y[0])); };
  const int steps = 30000;
  const double h = 3.0 / steps;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector2d k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2),
                          k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return (result.trajectory.phases[0].states.col(intervals) - x).norm();
}

TEST(Convergence, HermiteSimpsonErrorFallsAtLeast8xWhenGridIsHalved) {
  const double e10 = pendulumEndError(10, CollocationScheme::HermiteSimpson);
  const double e20 = pendulumEndError(20, CollocationScheme::HermiteSimpson);
  const double e40 = pendulumEndError(40, CollocationScheme::HermiteSimpson);
  // fourth order: ratios near 16
  EXPECT_GT(e10 / e20, 8.0) << e10 << " " << e20;
  EXPECT_GT(e20 / e40, 8.0) << e20 << " " << e40;
  // trapezoidal is second order: the ratio is near 4, so the test above can fail
  const double t10 = pendulumEndError(10, CollocationScheme::Trapezoidal);
  const double t20 = pendulumEndError(20, CollocationScheme::Trapezoidal);
  EXPECT_LT(t10 / t20, 5.0);
  EXPECT_GT(t10 / t20, 3.0);
}

TEST(Convergence, LinearQuadraticObjectiveErrorFalls) {
  const Eigen::Vector2d x0(1, -0.5);
  const double exact = riccatiCost(x0, 2.0);
  double previous = 0;
  for (int grid : {6, 11, 21}) {
    auto p = test::linearQuadratic(x0, 2.0, grid);
    CollocationOptions opts;
    opts.solver.set("tol", 1e-12);
    const double err = std::abs(solveCollocation(p, opts).report.objective - exact);
    if (previous > 0) {
      EXPECT_GT(previous / err, 8.0) << grid;
    }
    previous = err;
  }
}

// Two "legs", each a double integrator; two phases; continuity between them and a mirror
// periodicity that swaps the legs: x_0(0) = P x_1(T), P = swap(left, right).
TEST(MultiPhase, LinkageAndPeriodicityHoldInTheSolution) {
  auto dyn = std::make_shared<FunctionDynamics>(
      4, 2, 0,
      [](double, const CVecRef& x, const CVecRef& u, const CVecRef&, VecRef xdot) {
        xdot << x[2], x[3], u[0], u[1];
      },
      [](double, const CVecRef&, const CVecRef&, const CVecRef&, MatRef Jx, MatRef Ju, MatRef) {
        Jx.setZero();
        Jx(0, 2) = Jx(1, 3) = 1;
        Ju.setZero();
        Ju(2, 0) = Ju(3, 1) = 1;
      });
  OptimalControlProblem p;
  for (int k = 0; k < 2; ++k) {
    Phase ph(dyn, k == 0 ? "left_stance" : "right_stance");
    ph.stateNames = {"q_left", "q_right", "v_left", "v_right"};
    ph.contacts = {k == 0 ? "left_foot" : "right_foot"};
    ph.freeDuration(0.5, 2.0, 1.0);
    ph.gridPoints = 11;
    ph.lagrangeCosts.push_back(std::make_shared<ControlEffortCost>(Eigen::Matrix2d::Identity()));
    ph.mayerCosts.push_back(std::make_shared<MinimumTimeCost>(1.0));
    p.addPhase(ph);
  }
  p.phases[0].fixInitialState(0, 0.0).fixInitialState(1, 1.0);
  p.phases[0].finalLower[0] = 0.7;  // the left leg must swing forward in phase 0
  p.linkConsecutivePhases();
  p.linkages.push_back(PhaseLinkage::periodic(1, 0, {1, 0, 3, 2}, {1, 1, 1, 1}, {0, 0, 0, 0}));
  p.linkages.back().offset = {-0.0, 0.0, 0.0, 0.0};
  auto result = solveCollocation(p);
  ASSERT_TRUE(result.report.converged) << result.report.status;
  const auto& a = result.trajectory.phases[0];
  const auto& b = result.trajectory.phases[1];
  EXPECT_LT((b.states.col(0) - a.states.col(a.gridPoints() - 1)).norm(), 1e-8);
  const Eigen::Vector4d end = b.states.col(b.gridPoints() - 1);
  const Eigen::Vector4d mirrored(end[1], end[0], end[3], end[2]);
  EXPECT_LT((a.states.col(0) - mirrored).norm(), 1e-8);
  EXPECT_GE(a.states(0, a.gridPoints() - 1), 0.7 - 1e-8);
  // phase times chain
  EXPECT_NEAR(b.startTime, a.endTime(), 1e-12);
  EXPECT_EQ(b.contacts, std::vector<std::string>{"right_foot"});
  // the motion is not trivial: the legs do move
  EXPECT_GT((a.states.col(0) - a.states.col(a.gridPoints() - 1)).norm(), 0.1);
}

TEST(NonConvergence, MaxIterationsKeepsTheLastIterate) {
  auto problem = test::brachistochrone(2.0, 1.0, 21);
  CollocationOptions opts;
  opts.solver.set("max_iter", 2);
  auto result = solveCollocation(problem, opts);
  EXPECT_EQ(result.report.status, "max_iterations");
  EXPECT_FALSE(result.report.converged);
  EXPECT_FALSE(result.trajectory.converged);
  EXPECT_EQ(result.trajectory.status, "max_iterations");
  ASSERT_EQ(result.trajectory.phases.size(), 1u);
  EXPECT_EQ(result.trajectory.phases[0].gridPoints(), 21);
  EXPECT_EQ(result.report.x.size(), static_cast<size_t>(result.report.sizes.variables));
  EXPECT_GT(result.report.constraintViolation, 1e-6);
}

TEST(NonConvergence, InfeasibleProblemIsReported) {
  // rest to rest over 1 m in 1 s with |u| <= 0.1 needs 6.3 s: infeasible
  auto problem = test::minimumTimeDoubleIntegrator(1.0, 0.1, 11);
  problem.phases[0].fixDuration(1.0);
  auto result = solveCollocation(problem);
  EXPECT_FALSE(result.report.converged);
  EXPECT_EQ(result.report.status, "infeasible");
  EXPECT_FALSE(result.trajectory.phases.empty());
}

TEST(Solver, IterationCallbackSeesProgressAndCanStop) {
  auto problem = test::brachistochrone(2.0, 1.0, 21);
  CollocationOptions opts;
  int calls = 0;
  double lastElapsed = -1;
  opts.solver.iterationCallback = [&](const IterationInfo& info) {
    EXPECT_EQ(info.iteration, calls);
    EXPECT_GE(info.elapsedSeconds, lastElapsed);
    lastElapsed = info.elapsedSeconds;
    ++calls;
    return info.iteration < 3;
  };
  auto result = solveCollocation(problem, opts);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(result.report.status, "user_stop");
}

TEST(Solver, InvalidOptionIsReported) {
  auto problem = test::brachistochrone(2.0, 1.0, 11);
  CollocationOptions opts;
  opts.solver.set("no_such_option", 3);
  auto result = solveCollocation(problem, opts);
  EXPECT_EQ(result.report.status, "invalid_option");
  EXPECT_FALSE(result.report.converged);
}

}  // namespace
}  // namespace colloco
