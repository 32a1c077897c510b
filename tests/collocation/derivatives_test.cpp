// Exact NLP derivatives of the transcription against central differences, and Ipopt's own
// derivative checker, on every test problem and on a problem that uses every term.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "colloco/collocation/transcription.hpp"
#include "test_problems.hpp"

namespace colloco {
namespace {

// A point near the guess, away from any kink.
std::vector<double> randomPoint(Transcription& nlp, unsigned seed) {
  std::vector<double> x(nlp.numVariables()), xl(x.size()), xu(x.size());
  std::vector<double> gl(nlp.numConstraints()), gu(gl.size());
  nlp.initialPoint(x.data());
  nlp.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.3, 0.3);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i] + d(rng), xl[i], xu[i]);
  return x;
}

// Runs Ipopt's derivative checker (first order) at the initial point; returns the number of
// errors it reports, or -1 if its summary line is missing from the output file.
int ipoptDerivativeErrors(SparseNlp& nlp) {
  // one file per process and test: ctest runs the tests of this file in parallel processes
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string file = ::testing::TempDir() + "colloco_derivative_check_" +
                           std::to_string(getpid()) + "_" + info->name() + ".txt";
  SolverOptions opts;
  opts.set("derivative_test", "first-order");
  opts.set("derivative_test_print_all", "no");
  opts.set("derivative_test_tol", 1e-5);
  opts.set("output_file", file);
  opts.set("file_print_level", 5);
  opts.set("max_iter", 0);
  solveWithIpopt(nlp, opts);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::remove(file.c_str());
  const std::string s = text.str();
  if (s.find("No errors detected by derivative checker") != std::string::npos) return 0;
  std::smatch match;
  if (std::regex_search(s, match, std::regex("Derivative checker detected (\\d+) error")))
    return std::stoi(match[1]);
  return -1;
}

void expectExactDerivatives(OptimalControlProblem& problem, CollocationScheme scheme) {
  Transcription nlp(problem, scheme);
  for (unsigned seed : {1u, 2u}) {
    auto x = randomPoint(nlp, seed);
    // central differences: truncation O(h^2 f''') ~ 1e-12 and round-off eps/h ~ 1e-10,
    // relative to 1 + |value|
    const DerivativeCheck check = checkDerivatives(nlp, x.data(), 1e-6);
    EXPECT_LT(check.maxGradientError, 1e-6);
    EXPECT_LT(check.maxJacobianError, 1e-6)
        << nlp.constraintName(check.worstRow) << " / " << nlp.variableName(check.worstCol);
  }
  EXPECT_EQ(ipoptDerivativeErrors(nlp), 0);
}

TEST(Derivatives, EveryTermHermiteSimpson) {
  auto p = test::everyTermProblem(7);
  expectExactDerivatives(p, CollocationScheme::HermiteSimpson);
}
TEST(Derivatives, EveryTermTrapezoidal) {
  auto p = test::everyTermProblem(7);
  expectExactDerivatives(p, CollocationScheme::Trapezoidal);
}
TEST(Derivatives, MinimumTimeDoubleIntegrator) {
  auto p = test::minimumTimeDoubleIntegrator(1.0, 1.0, 8);
  expectExactDerivatives(p, CollocationScheme::HermiteSimpson);
}
TEST(Derivatives, BrysonDenham) {
  auto p = test::brysonDenham(1.0 / 9, 8);
  expectExactDerivatives(p, CollocationScheme::HermiteSimpson);
}
TEST(Derivatives, LinearQuadratic) {
  auto p = test::linearQuadratic(Eigen::Vector2d(1, 0), 2.0, 8);
  expectExactDerivatives(p, CollocationScheme::HermiteSimpson);
}
TEST(Derivatives, Brachistochrone) {
  auto p = test::brachistochrone(2.0, 1.0, 8);
  expectExactDerivatives(p, CollocationScheme::HermiteSimpson);
}

// The checker itself must be able to fail: a deliberately wrong Jacobian is caught.
// The transcription keeps its grid-node dynamics when only a time-invariant phase's duration
// changes (as in the Hessian's duration column). Its constraints and Jacobian after such a
// change must equal a fresh transcription's at that point exactly, for time-invariant dynamics
// (the cache is kept) and time-dependent ones (it is dropped), and again after the way back.
TEST(Derivatives, CachesFollowADurationOnlyChange) {
  auto brach = test::brachistochrone(2.0, 1.0, 9);
  auto every = test::everyTermProblem(6);
  for (auto* prob : {&brach, &every}) {
    for (auto scheme : {CollocationScheme::HermiteSimpson, CollocationScheme::Trapezoidal}) {
      Transcription warm(*prob, scheme);
      const int n = warm.numVariables(), m = warm.numConstraints();
      int duration = -1;
      for (int i = 0; i < n; ++i)
        if (warm.variableName(i) == "phase0.duration") duration = i;
      ASSERT_GE(duration, 0);
      const std::vector<double> x = randomPoint(warm, 11);
      std::vector<double> moved = x;
      moved[duration] *= 1.03;
      auto evaluate = [&](Transcription& t, const std::vector<double>& at) {
        std::vector<double> g(m), jac(t.jacobianNonZeros());
        EXPECT_TRUE(t.constraints(at.data(), true, g.data()));
        EXPECT_TRUE(t.jacobianValues(at.data(), false, jac.data()));
        g.insert(g.end(), jac.begin(), jac.end());
        return g;
      };
      const auto atX = evaluate(warm, x);
      const auto atMoved = evaluate(warm, moved);
      Transcription fresh(*prob, scheme);
      EXPECT_EQ(atMoved, evaluate(fresh, moved)) << warm.variableName(duration);
      EXPECT_EQ(atX, evaluate(warm, x));
      EXPECT_NE(atX, atMoved);  // the duration does enter
    }
  }
}

TEST(Derivatives, CheckerDetectsWrongJacobian) {
  auto p = test::minimumTimeDoubleIntegrator(1.0, 1.0, 6);
  p.phases[0].dynamics = std::make_shared<FunctionDynamics>(
      2, 1, 0,
      [](double, const CVecRef& x, const CVecRef& u, const CVecRef&, VecRef xdot) {
        xdot[0] = x[1];
        xdot[1] = u[0] * u[0];
      },
      [](double, const CVecRef&, const CVecRef&, const CVecRef&, MatRef Jx, MatRef Ju, MatRef) {
        Jx << 0, 1, 0, 0;
        Ju << 0, 1;  // wrong: should be 2 u
      });
  p.phases[0].guessControl << 0.7;
  Transcription nlp(p, CollocationScheme::HermiteSimpson);
  auto x = randomPoint(nlp, 3);
  EXPECT_GT(checkDerivatives(nlp, x.data()).maxJacobianError, 1e-2);
  EXPECT_GT(ipoptDerivativeErrors(nlp), 0);
}

}  // namespace
}  // namespace colloco
