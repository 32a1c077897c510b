// NLP sizes (the paper's counting convention) and the no-allocation guarantee of evaluations.
#include <gtest/gtest.h>

#include "colloco/collocation/transcription.hpp"
#include "support/alloc_counter.hpp"
#include "test_problems.hpp"

namespace colloco {
namespace {

// A kick-sized problem: 9 states, 5 controls, linear dynamics, free final time.
OptimalControlProblem kickSized(int grid) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(9, 9), B = Eigen::MatrixXd::Random(9, 5);
  auto dyn = std::make_shared<FunctionDynamics>(
      9, 5, 0,
      [A, B](double, const CVecRef& x, const CVecRef& u, const CVecRef&, VecRef xdot) {
        xdot.noalias() = A * x;
        xdot.noalias() += B * u;
      },
      [A, B](double, const CVecRef&, const CVecRef&, const CVecRef&, MatRef Jx, MatRef Ju, MatRef) {
        Jx = A;
        Ju = B;
      });
  Phase ph(dyn, "kick");
  ph.controlLower.setZero();
  ph.controlUpper.setOnes();
  ph.fixInitialState(Eigen::VectorXd::Zero(9));
  // 3 final conditions: hip angle, knee angle, knee velocity
  ph.fixFinalState(0, 1.0).fixFinalState(1, 0.2).fixFinalState(3, 0.0);
  ph.freeDuration(0.05, 1.0, 0.3);
  ph.gridPoints = grid;
  ph.mayerCosts.push_back(std::make_shared<MinimumTimeCost>());
  OptimalControlProblem p;
  p.addPhase(ph);
  return p;
}

TEST(Sizes, KickMatchesThePaper) {
  // the paper's Fig. 9: 10 grid points -> 129 variables, 81 equality constraints;
  // 60 -> 829 and 531. Variables 10 * (9 + 5) + 1 - 9 fixed initial - 3 fixed final.
  auto p10 = kickSized(10);
  Transcription t10(p10, CollocationScheme::HermiteSimpson);
  NlpSizes s10 = t10.sizes();
  EXPECT_EQ(s10.variables, 129);
  EXPECT_EQ(s10.equalityConstraints, 81);
  EXPECT_EQ(s10.inequalityConstraints, 0);
  EXPECT_EQ(s10.gridPoints, 10);
  // dense 9 x 29 defect blocks minus the columns of the 12 fixed states
  EXPECT_EQ(s10.jacobianNonZeros, 9 * 9 * 29 - 9 * 9 - 9 * 3);
  auto p60 = kickSized(60);
  Transcription t60(p60, CollocationScheme::HermiteSimpson);
  EXPECT_EQ(t60.sizes().variables, 829);
  EXPECT_EQ(t60.sizes().equalityConstraints, 531);
}

TEST(Sizes, FixedVariablesAreRemovedAndRestored) {
  auto p = kickSized(10);
  Transcription t(p, CollocationScheme::HermiteSimpson);
  EXPECT_EQ(t.reducedIndex(t.stateIndex(0, 0, 4)), -1);  // fixed initial state
  EXPECT_EQ(t.reducedIndex(t.stateIndex(0, 9, 0)), -1);  // fixed final hip angle
  EXPECT_GE(t.reducedIndex(t.stateIndex(0, 9, 2)), 0);   // free final hip velocity
  std::vector<double> x(t.numVariables(), 0.5);
  Trajectory traj = t.trajectory(x.data());
  EXPECT_DOUBLE_EQ(traj.phases[0].states(0, 9), 1.0);
  EXPECT_DOUBLE_EQ(traj.phases[0].states(1, 9), 0.2);
  EXPECT_DOUBLE_EQ(traj.phases[0].states(4, 0), 0.0);
  EXPECT_DOUBLE_EQ(traj.phases[0].states(2, 9), 0.5);
}

TEST(Sizes, InequalityRowsAreCounted) {
  auto p = test::everyTermProblem(5);
  Transcription t(p, CollocationScheme::HermiteSimpson);
  const NlpSizes s = t.sizes();
  // 4 intervals x 2 defects + 1 initial equality + 1 linkage; 5 path rows + 1 final row
  EXPECT_EQ(s.equalityConstraints, 4 * 2 + 1 + 1);
  EXPECT_EQ(s.inequalityConstraints, 5 + 1);
  EXPECT_EQ(s.variables, 5 * 3 + 1 + 1 - 1);
}

long allocationsDuringEvaluations(Transcription& nlp) {
  std::vector<double> x(nlp.numVariables()), grad(x.size()), g(nlp.numConstraints()),
      jac(nlp.jacobianNonZeros());
  nlp.initialPoint(x.data());
  double f = 0;
  test::AllocationGuard guard;
  for (int k = 0; k < 3; ++k) {
    x[0] += 0.01;
    nlp.objective(x.data(), true, f);
    nlp.gradient(x.data(), false, grad.data());
    nlp.constraints(x.data(), false, g.data());
    nlp.jacobianValues(x.data(), false, jac.data());
    x[1] += 0.01;
    nlp.jacobianValues(x.data(), true, jac.data());
    nlp.constraints(x.data(), false, g.data());
    nlp.gradient(x.data(), false, grad.data());
    nlp.objective(x.data(), false, f);
  }
  return static_cast<long>(guard.count());
}

TEST(Allocation, NlpEvaluationsDoNotAllocate) {
  for (auto scheme : {CollocationScheme::HermiteSimpson, CollocationScheme::Trapezoidal}) {
    auto kick = kickSized(10);
    Transcription t1(kick, scheme);
    EXPECT_EQ(allocationsDuringEvaluations(t1), 0);
    auto every = test::everyTermProblem(6);
    Transcription t2(every, scheme);
    EXPECT_EQ(allocationsDuringEvaluations(t2), 0);
  }
  // the counter works
  test::AllocationGuard guard;
  auto v = std::make_unique<std::vector<double>>(100);
  EXPECT_GT(guard.count(), 0u);
}

}  // namespace
}  // namespace colloco
