// The transcription's Hessian of the Lagrangian (HessianOption::JacobianDifferences) against
// central differences of the NLP's own Lagrangian gradient, Ipopt's second-order derivative
// checker, and the no-allocation guarantee of its evaluation.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "colloco/collocation/transcription.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "support/alloc_counter.hpp"
#include "test_problems.hpp"

namespace colloco {
namespace {

std::vector<double> randomPoint(Transcription& nlp, unsigned seed, double spread) {
  std::vector<double> x(nlp.numVariables()), xl(x.size()), xu(x.size());
  std::vector<double> gl(nlp.numConstraints()), gu(gl.size());
  nlp.initialPoint(x.data());
  nlp.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-spread, spread);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i] + d(rng), xl[i], xu[i]);
  return x;
}

// sigma grad f + J' lambda
std::vector<double> lagrangianGradient(Transcription& nlp, const std::vector<double>& x,
                                       double sigma, const std::vector<double>& lambda) {
  const int n = nlp.numVariables(), nnz = nlp.jacobianNonZeros();
  std::vector<double> g(n), vals(nnz);
  std::vector<int> rows(nnz), cols(nnz);
  nlp.jacobianStructure(rows.data(), cols.data());
  nlp.gradient(x.data(), true, g.data());
  nlp.jacobianValues(x.data(), false, vals.data());
  for (int i = 0; i < n; ++i) g[i] *= sigma;
  for (int k = 0; k < nnz; ++k) g[cols[k]] += vals[k] * lambda[rows[k]];
  return g;
}

struct HessianError {
  double max = 0.0;  // max |H - H_ref| / (1 + |H_ref|), also over entries off the structure
  int row = -1, col = -1;
};

HessianError compareHessian(Transcription& nlp, const std::vector<double>& x, double sigma,
                            const std::vector<double>& lambda) {
  const int n = nlp.numVariables(), nh = nlp.hessianNonZeros();
  std::vector<int> rows(nh), cols(nh);
  std::vector<double> vals(nh);
  nlp.hessianStructure(rows.data(), cols.data());
  EXPECT_TRUE(nlp.hessianValues(x.data(), true, sigma, lambda.data(), true, vals.data()));
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < nh; ++k) {
    EXPECT_GE(rows[k], cols[k]);
    H(rows[k], cols[k]) += vals[k];
    if (rows[k] != cols[k]) H(cols[k], rows[k]) += vals[k];
  }
  HessianError e;
  std::vector<double> xp = x;
  for (int j = 0; j < n; ++j) {
    // central differences of the exact gradient: truncation ~1e-10, round-off ~1e-11
    const double step = 1e-5 * (1.0 + std::abs(x[j]));
    xp[j] = x[j] + step;
    const auto g1 = lagrangianGradient(nlp, xp, sigma, lambda);
    xp[j] = x[j] - step;
    const auto g2 = lagrangianGradient(nlp, xp, sigma, lambda);
    xp[j] = x[j];
    for (int i = 0; i < n; ++i) {
      const double ref = (g1[i] - g2[i]) / (2 * step);
      const double err = std::abs(H(i, j) - ref) / (1.0 + std::abs(ref));
      if (err > e.max) e = {err, i, j};
    }
  }
  return e;
}

// Forward node differences: error ~ sqrt(eps) |f'''| ~ 1e-7 relative; central ~ 1e-10. With the
// exact Hessian the dynamics' blocks are exact and the rest is differenced the same way.
void expectHessian(OptimalControlProblem& problem, CollocationScheme scheme, double spread,
                   HessianOption option = HessianOption::JacobianDifferences) {
  for (bool central : {false, true}) {
    Transcription nlp(problem, scheme, {}, option);
    nlp.setCentralHessianDifferences(central);
    ASSERT_TRUE(nlp.hasHessian());
    for (unsigned seed : {1u, 2u}) {
      const auto x = randomPoint(nlp, seed, spread);
      std::vector<double> lambda(nlp.numConstraints());
      std::mt19937 rng(seed + 10);
      std::uniform_real_distribution<double> d(-1.0, 1.0);
      for (auto& l : lambda) l = d(rng);
      const HessianError e = compareHessian(nlp, x, 0.7, lambda);
      EXPECT_LT(e.max, central ? 1e-6 : 2e-5)
          << (central ? "central: " : "forward: ") << nlp.variableName(e.row) << " / "
          << nlp.variableName(e.col);
    }
  }
}

// Ipopt's derivative checker (second order, includes the first-order check) at the starting
// point; returns its error count, or -1 if its summary is missing.
int ipoptSecondOrderErrors(SparseNlp& nlp) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string file = ::testing::TempDir() + "colloco_hessian_check_" +
                           std::to_string(getpid()) + "_" + info->name() + ".txt";
  SolverOptions opts;
  opts.set("hessian_approximation", "exact");
  opts.set("derivative_test", "second-order");
  opts.set("derivative_test_print_all", "no");
  opts.set("derivative_test_tol", 1e-4);  // Ipopt's default; its own differences are forward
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

scenario::BuiltProblem kickProblem(int grid) {
  const auto sc = scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/kick.yaml");
  return scenario::buildProblem(sc, grid);
}

TEST(Hessian, EveryTermHermiteSimpson) {
  auto p = test::everyTermProblem(6);
  expectHessian(p, CollocationScheme::HermiteSimpson, 0.3);
}
TEST(Hessian, EveryTermTrapezoidal) {
  auto p = test::everyTermProblem(6);
  expectHessian(p, CollocationScheme::Trapezoidal, 0.3);
}
TEST(Hessian, Brachistochrone) {
  auto p = test::brachistochrone(2.0, 1.0, 8);
  expectHessian(p, CollocationScheme::HermiteSimpson, 0.3);
}
TEST(Hessian, ExactEveryTermHermiteSimpson) {
  auto p = test::everyTermProblem(6);
  expectHessian(p, CollocationScheme::HermiteSimpson, 0.3, HessianOption::Exact);
}
TEST(Hessian, ExactEveryTermTrapezoidal) {
  auto p = test::everyTermProblem(6);
  expectHessian(p, CollocationScheme::Trapezoidal, 0.3, HessianOption::Exact);
}
TEST(Hessian, ExactBrachistochrone) {
  auto p = test::brachistochrone(2.0, 1.0, 8);
  expectHessian(p, CollocationScheme::HermiteSimpson, 0.3, HessianOption::Exact);
}

// The exact Hessian takes the dynamics' second derivatives as given: a wrong one (here the sign
// of the brachistochrone's curvature in u flipped) is caught by the comparison.
TEST(Hessian, ExactWithAWrongSecondDerivativeFails) {
  auto p = test::brachistochrone(2.0, 1.0, 8);
  auto& fd = static_cast<FunctionDynamics&>(*p.phases[0].dynamics);
  fd.setWeightedHessian(
      [](double, const CVecRef& x, const CVecRef& u, const CVecRef&, const CVecRef& w, MatRef H) {
        const double s = std::sin(u[0]), c = std::cos(u[0]);
        H.setZero();
        H(2, 3) = H(3, 2) = w[0] * c - w[1] * s;
        H(3, 3) = w[0] * x[2] * s + w[1] * x[2] * c + w[2] * 9.81 * c;
      });
  Transcription nlp(p, CollocationScheme::HermiteSimpson, {}, HessianOption::Exact);
  const auto x = randomPoint(nlp, 1, 0.3);
  std::vector<double> lambda(nlp.numConstraints(), 0.5);
  EXPECT_GT(compareHessian(nlp, x, 0.7, lambda).max, 1e-2);
}

// Dynamics without second derivatives cannot be transcribed with the exact Hessian.
TEST(Hessian, ExactNeedsTheDynamicsSecondDerivatives) {
  auto p = test::minimumTimeDoubleIntegrator(1.0, 1.0, 6);
  ASSERT_FALSE(p.phases[0].dynamics->hasWeightedHessian());
  try {
    Transcription nlp(p, CollocationScheme::HermiteSimpson, {}, HessianOption::Exact);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("second derivatives of the dynamics"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("phase 0"), std::string::npos) << e.what();
  }
}

// The exact Hessian solves the brachistochrone to the cycloid's descent time, as the other two.
TEST(Hessian, ExactSolvesTheBrachistochrone) {
  for (HessianOption h :
       {HessianOption::LimitedMemory, HessianOption::JacobianDifferences, HessianOption::Exact}) {
    auto p = test::brachistochrone(2.0, 1.0, 30);
    CollocationOptions o;
    o.hessian = h;
    o.solver.set("tol", 1e-9);
    const CollocationResult r = solveCollocation(p, o);
    ASSERT_TRUE(r.report.converged) << static_cast<int>(h);
    EXPECT_NEAR(r.trajectory.phases[0].duration(), test::cycloidTime(2.0, 1.0), 1e-5)
        << static_cast<int>(h);
  }
}

TEST(Hessian, KickTenGridPoints) {
  auto built = kickProblem(10);
  expectHessian(built.problem, CollocationScheme::HermiteSimpson, 0.05);
}

TEST(Hessian, ExactKickTenGridPoints) {
  auto built = kickProblem(10);
  expectHessian(built.problem, CollocationScheme::HermiteSimpson, 0.05, HessianOption::Exact);
}

// The trot (18-dof floating base, rolling point contacts, contact-force and clearance path
// constraints, mirror linkage) on 4 points per phase, with the point-contact dynamics' exact
// second derivatives.
TEST(Hessian, ExactTrotFourGridPoints) {
  const auto sc = scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/trot.yaml");
  auto built = scenario::buildProblem(sc, 4);
  for (const Phase& ph : built.problem.phases) ASSERT_TRUE(ph.dynamics->hasWeightedHessian());
  expectHessian(built.problem, CollocationScheme::HermiteSimpson, 0.01, HessianOption::Exact);
}

// The humanoid walk (floating base, flat soles: single and double support with the 6-D contact
// dynamics and the wrench constraints) on 4 points per phase, with the flat-contact dynamics' and
// the wrench constraints' exact second derivatives.
TEST(Hessian, ExactHumanoidWalkFourGridPoints) {
  const auto sc =
      scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/humanoid_walk.yaml");
  auto built = scenario::buildProblem(sc, 4);
  for (const Phase& ph : built.problem.phases) ASSERT_TRUE(ph.dynamics->hasWeightedHessian());
  expectHessian(built.problem, CollocationScheme::HermiteSimpson, 0.01, HessianOption::Exact);
}

// phi = w T² x0(T): a Mayer term curved in T and coupling T with the final state. `wrongHTT`
// makes its duration Hessian wrong (∂²phi/∂T² reported as 0), for the negative test.
class CurvedTimeCost : public MayerCost {
 public:
  CurvedTimeCost(double weight, bool wrongHTT) : w_(weight), wrong_(wrongHTT) {}
  double eval(double T, const CVecRef& xf, const CVecRef&) override { return w_ * T * T * xf[0]; }
  double gradient(double T, const CVecRef& xf, const CVecRef&, double& dT, VecRef dx,
                  VecRef dp) override {
    dT = 2 * w_ * T * xf[0];
    dx.setZero();
    dx[0] = w_ * T * T;
    dp.setZero();
    return w_ * T * T * xf[0];
  }
  bool hessian(double, const CVecRef&, const CVecRef&, MatRef Hxx) override {
    Hxx.setZero();
    return true;
  }
  bool hasDurationHessian() const override { return true; }
  void durationHessian(double T, const CVecRef& xf, const CVecRef&, double& HTT,
                       VecRef HTx) override {
    HTT = wrong_ ? 0.0 : 2 * w_ * xf[0];
    HTx.setZero();
    HTx[0] = 2 * w_ * T;
  }

 private:
  double w_;
  bool wrong_;
};

// A free-duration, time-invariant problem whose every term has exact second derivatives, so that
// HessianOption::Exact takes the duration column in closed form: a damped pendulum driven by u
// with a term curved in u (f1 = u − sin x0 − 0.2 x1 + 0.3 x1 u²), effort, a constant state
// regulation, minimum time, a final-state cost and CurvedTimeCost.
OptimalControlProblem freeTimePendulum(int grid, bool wrongMayer = false) {
  auto dyn = std::make_shared<FunctionDynamics>(
      2, 1, 0,
      [](double, const CVecRef& x, const CVecRef& u, const CVecRef&, VecRef xdot) {
        xdot[0] = x[1];
        xdot[1] = u[0] - std::sin(x[0]) - 0.2 * x[1] + 0.3 * x[1] * u[0] * u[0];
      },
      [](double, const CVecRef& x, const CVecRef& u, const CVecRef&, MatRef Jx, MatRef Ju, MatRef) {
        Jx << 0, 1, -std::cos(x[0]), -0.2 + 0.3 * u[0] * u[0];
        Ju << 0, 1 + 0.6 * x[1] * u[0];
      });
  dyn->setWeightedHessian(
      [](double, const CVecRef& x, const CVecRef& u, const CVecRef&, const CVecRef& w, MatRef H) {
        H.setZero();  // z = [x0, x1, u]
        H(0, 0) = w[1] * std::sin(x[0]);
        H(1, 2) = H(2, 1) = w[1] * 0.6 * u[0];
        H(2, 2) = w[1] * 0.6 * x[1];
      });
  Phase ph(dyn, "pendulum");
  ph.freeDuration(0.5, 5.0, 2.0);
  ph.gridPoints = grid;
  ph.fixInitialState(0, 0.1);
  ph.guessFinal = Eigen::Vector2d(1.0, 0.5);
  ph.guessControl << 0.2;
  ph.lagrangeCosts.push_back(
      std::make_shared<ControlEffortCost>(Eigen::MatrixXd::Constant(1, 1, 0.4)));
  ph.lagrangeCosts.push_back(std::make_shared<StateTrackingCost>(StateTrackingCost::constant(
      Eigen::Vector2d(1.0, 0.5).asDiagonal().toDenseMatrix(), Eigen::Vector2d(0.3, -0.2))));
  ph.mayerCosts.push_back(std::make_shared<MinimumTimeCost>(0.3));
  ph.mayerCosts.push_back(
      std::make_shared<FinalStateCost>(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1, 0)));
  ph.mayerCosts.push_back(std::make_shared<CurvedTimeCost>(0.7, wrongMayer));
  OptimalControlProblem p;
  p.addPhase(ph);
  return p;
}

// The duration column in closed form (trapezoid and Hermite-Simpson): with nothing differenced
// the exact Hessian matches central differences of the Lagrangian gradient to their own error
// (~1e-10; the bound of expectHessian is 1e-6).
TEST(Hessian, ExactDurationColumnHermiteSimpson) {
  auto p = freeTimePendulum(6);
  expectHessian(p, CollocationScheme::HermiteSimpson, 0.3, HessianOption::Exact);
}
TEST(Hessian, ExactDurationColumnTrapezoidal) {
  auto p = freeTimePendulum(6);
  expectHessian(p, CollocationScheme::Trapezoidal, 0.3, HessianOption::Exact);
}

// The closed form takes the Mayer terms' durationHessian as given: a wrong ∂²phi/∂T² is caught
// (it is the T–T entry alone, of size 2 w x0 ~ 1).
TEST(Hessian, ExactDurationColumnWithAWrongMayerHessianFails) {
  for (auto scheme : {CollocationScheme::HermiteSimpson, CollocationScheme::Trapezoidal}) {
    auto p = freeTimePendulum(6, true);
    Transcription nlp(p, scheme, {}, HessianOption::Exact);
    const auto x = randomPoint(nlp, 1, 0.3);
    std::vector<double> lambda(nlp.numConstraints(), 0.5);
    const HessianError e = compareHessian(nlp, x, 0.7, lambda);
    EXPECT_GT(e.max, 1e-2);
    EXPECT_EQ(e.row, nlp.reducedIndex(nlp.durationIndex(0)));
    EXPECT_EQ(e.col, nlp.reducedIndex(nlp.durationIndex(0)));
  }
}

// The time-optimal kick (free duration) on the trapezoid too.
TEST(Hessian, ExactKickTrapezoidal) {
  auto built = kickProblem(10);
  expectHessian(built.problem, CollocationScheme::Trapezoidal, 0.05, HessianOption::Exact);
}

// a1_jump: a stance phase (point contacts) and a flight phase (the joint-space dynamics' exact
// second derivatives), their contact, landing and clearance constraints.
TEST(Hessian, ExactJumpWithAFlightPhase) {
  const auto sc =
      scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/a1_jump.yaml");
  auto built = scenario::buildProblem(sc, 4);
  for (const Phase& ph : built.problem.phases) ASSERT_TRUE(ph.dynamics->hasWeightedHessian());
  expectHessian(built.problem, CollocationScheme::HermiteSimpson, 0.01, HessianOption::Exact);
}

// With every term's second derivatives exact, HessianOption::Exact differences nothing: the
// values do not depend on the choice of forward or central differences (bit for bit), on the
// trot (point contacts), the humanoid walk (flat contacts), the jump (stance and flight), the
// kick (free duration) and the pendulum (free duration, costs). The everyTermProblem
// (time-dependent terms, a parameter) still has differenced entries, and its values do depend on
// it.
TEST(Hessian, ExactDifferencesNothing) {
  auto load = [](const std::string& name) {
    const auto sc =
        scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    return scenario::buildProblem(sc, 4);
  };
  auto trot = load("trot"), walk = load("humanoid_walk"), jump = load("a1_jump");
  auto kick = kickProblem(10);
  auto pendulum = freeTimePendulum(6);
  auto every = test::everyTermProblem(6);
  for (auto [prob, differenced] : {std::pair{&trot.problem, false}, std::pair{&walk.problem, false},
                                   std::pair{&jump.problem, false}, std::pair{&kick.problem, false},
                                   std::pair{&pendulum, false}, std::pair{&every, true}}) {
    Transcription nlp(*prob, CollocationScheme::HermiteSimpson, {}, HessianOption::Exact);
    const auto x = randomPoint(nlp, 3, 0.01);
    std::vector<double> lambda(nlp.numConstraints());
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    for (auto& l : lambda) l = d(rng);
    std::vector<double> forward(nlp.hessianNonZeros()), central(forward.size());
    nlp.setCentralHessianDifferences(false);
    ASSERT_TRUE(nlp.hessianValues(x.data(), true, 0.7, lambda.data(), true, forward.data()));
    nlp.setCentralHessianDifferences(true);
    ASSERT_TRUE(nlp.hessianValues(x.data(), true, 0.7, lambda.data(), true, central.data()));
    EXPECT_EQ(forward == central, !differenced) << prob->phases[0].name;
  }
}

TEST(Hessian, IpoptSecondOrderCheck) {
  auto every = test::everyTermProblem(6);
  Transcription t1(every, CollocationScheme::HermiteSimpson, {},
                   HessianOption::JacobianDifferences);
  EXPECT_EQ(ipoptSecondOrderErrors(t1), 0);
  auto brach = test::brachistochrone(2.0, 1.0, 8);
  Transcription t2(brach, CollocationScheme::HermiteSimpson, {},
                   HessianOption::JacobianDifferences);
  EXPECT_EQ(ipoptSecondOrderErrors(t2), 0);
  Transcription t2exact(brach, CollocationScheme::HermiteSimpson, {}, HessianOption::Exact);
  EXPECT_EQ(ipoptSecondOrderErrors(t2exact), 0);
  auto kick = kickProblem(10);
  Transcription t3(kick.problem, CollocationScheme::HermiteSimpson, {},
                   HessianOption::JacobianDifferences);
  EXPECT_EQ(ipoptSecondOrderErrors(t3), 0);
  Transcription t3exact(kick.problem, CollocationScheme::HermiteSimpson, {}, HessianOption::Exact);
  EXPECT_EQ(ipoptSecondOrderErrors(t3exact), 0);
}

TEST(Hessian, EvaluationDoesNotAllocate) {
  auto p = test::everyTermProblem(6);
  auto kick = kickProblem(10);
  auto pendulum = freeTimePendulum(6);
  const auto trotScenario =
      scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/trot.yaml");
  auto trot = scenario::buildProblem(trotScenario, 4);
  const auto jumpScenario =
      scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/a1_jump.yaml");
  auto jump = scenario::buildProblem(jumpScenario, 4);
  for (auto [prob, option] :
       {std::pair{&p, HessianOption::JacobianDifferences},
        std::pair{&kick.problem, HessianOption::JacobianDifferences},
        std::pair{&kick.problem, HessianOption::Exact}, std::pair{&pendulum, HessianOption::Exact},
        std::pair{&trot.problem, HessianOption::Exact},
        std::pair{&jump.problem, HessianOption::Exact}}) {
    Transcription nlp(*prob, CollocationScheme::HermiteSimpson, {}, option);
    std::vector<double> x(nlp.numVariables()), lambda(nlp.numConstraints(), 0.3),
        vals(nlp.hessianNonZeros());
    nlp.initialPoint(x.data());
    nlp.hessianValues(x.data(), true, 1.0, lambda.data(), true, vals.data());
    test::AllocationGuard guard;
    nlp.hessianValues(x.data(), true, 1.0, lambda.data(), true, vals.data());
    EXPECT_EQ(guard.count(), 0u);
  }
}

TEST(Hessian, LimitedMemoryOffersNone) {
  auto p = test::brachistochrone(2.0, 1.0, 8);
  Transcription nlp(p, CollocationScheme::HermiteSimpson);
  EXPECT_FALSE(nlp.hasHessian());
  EXPECT_EQ(nlp.hessianNonZeros(), 0);
}

}  // namespace
}  // namespace colloco
