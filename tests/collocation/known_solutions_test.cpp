// Collocation against optimal control problems with known optimal values.
#include <gtest/gtest.h>

#include "colloco/collocation/transcription.hpp"
#include "test_problems.hpp"

namespace colloco {
namespace {

TEST(KnownSolutions, MinimumTimeDoubleIntegrator) {
  // t* = 2 sqrt(d / a) = 2 s for d = 1, a = 1
  auto problem = test::minimumTimeDoubleIntegrator(1.0, 1.0, 41);
  auto result = solveCollocation(problem);
  ASSERT_EQ(result.report.status, "optimal");
  EXPECT_NEAR(result.trajectory.phases[0].duration(), 2.0, 2e-3);
  // bang-bang: full acceleration at the start, full braking at the end
  EXPECT_NEAR(result.trajectory.phases[0].controls(0, 0), 1.0, 1e-6);
  EXPECT_NEAR(result.trajectory.phases[0].controls(0, 40), -1.0, 1e-6);
}

TEST(KnownSolutions, MinimumTimeDoubleIntegratorOtherData) {
  // d = 2, a = 0.5: t* = 2 sqrt(4) = 4 s
  auto problem = test::minimumTimeDoubleIntegrator(2.0, 0.5, 41);
  auto result = solveCollocation(problem);
  ASSERT_EQ(result.report.status, "optimal");
  EXPECT_NEAR(result.trajectory.phases[0].duration(), 4.0, 4e-3);
}

TEST(KnownSolutions, BrysonDenham) {
  // J* = 4 / (9 l) = 4 for l = 1/9 (J = 1/2 int u^2)
  const double l = 1.0 / 9.0;
  auto problem = test::brysonDenham(l, 61);
  auto result = solveCollocation(problem);
  ASSERT_EQ(result.report.status, "optimal");
  EXPECT_NEAR(result.report.objective, 4.0 / (9 * l), 4.0 * 5e-3);
  // the state bound is active in the middle
  EXPECT_NEAR(result.trajectory.phases[0].states.row(0).maxCoeff(), l, 1e-8);
}

}  // namespace
}  // namespace colloco
