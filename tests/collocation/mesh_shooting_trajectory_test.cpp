// Mesh refinement, the direct-shooting baseline, and the trajectory type.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>

#include "colloco/collocation/mesh_refinement.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "colloco/shooting/direct_shooting.hpp"
#include "test_problems.hpp"

namespace colloco {
namespace {

TEST(MeshRefinement, ErrorEstimateIsZeroForAnExactlyRepresentedSolution) {
  // minimum effort rest to rest: u* is linear in t, x* cubic: Hermite-Simpson is exact
  auto p = test::brysonDenham(10.0, 6);  // bound inactive
  auto r = solveCollocation(p);
  ASSERT_TRUE(r.report.converged);
  const auto errors = intervalErrors(p, r.trajectory);
  ASSERT_EQ(errors[0].size(), 5u);
  for (double e : errors[0]) EXPECT_LT(e, 1e-10);
  EXPECT_NEAR(r.report.objective, 2.0, 1e-8);  // u* = -2 for all t, J = 1/2 * 4
}

TEST(MeshRefinement, BrachistochroneRefinesUntilTolerance) {
  // a nonlinear problem: the collocation residual between the collocation points is non-zero
  // (for the linear double integrator it vanishes identically, so the estimate sees nothing)
  auto p = test::brachistochrone(2.0, 1.0, 6);
  MeshRefinementOptions opts;
  opts.tolerance = 1e-7;
  opts.maxRounds = 8;
  auto out = solveWithMeshRefinement(p, opts);
  ASSERT_TRUE(out.toleranceMet);
  ASSERT_GE(out.rounds.size(), 2u);
  EXPECT_GT(out.rounds.front().maxError, opts.tolerance);
  EXPECT_LE(out.rounds.back().maxError, opts.tolerance);
  EXPECT_GT(out.rounds.front().intervalsRefined, 0);
  for (size_t k = 1; k < out.rounds.size(); ++k) {
    EXPECT_LT(out.rounds[k].maxError, out.rounds[k - 1].maxError);
    EXPECT_TRUE(out.rounds[k].report.converged);
    EXPECT_GT(out.rounds[k].grids[0].size(), out.rounds[k - 1].grids[0].size());
  }
  const double exact = test::cycloidTime(2.0, 1.0);
  EXPECT_NEAR(out.result.trajectory.phases[0].duration(), exact, 1e-6 * exact);
}

TEST(MeshRefinement, MinimumTimeSwitchIsRefined) {
  // bang-bang, t* = 2 s with the switch at 1 s. On 11 points the switch falls inside an interval,
  // across which the linear control runs from +1 to -1: the dynamics residual vanishes there
  // and no bound is violated, so only the switch criterion refines it.
  auto p = test::minimumTimeDoubleIntegrator(1.0, 1.0, 11);
  MeshRefinementOptions off;
  off.switchFraction = 0.0;
  off.maxRounds = 8;
  const auto plain = solveWithMeshRefinement(p, off);
  ASSERT_TRUE(plain.result.report.converged);
  ASSERT_EQ(plain.rounds.size(), 1u);
  EXPECT_EQ(plain.rounds[0].intervalsRefined, 0);
  const double plainError = plain.result.trajectory.phases[0].duration() - 2.0;
  EXPECT_GT(plainError, 5e-3);  // 0.67 % long

  auto q = test::minimumTimeDoubleIntegrator(1.0, 1.0, 11);
  MeshRefinementOptions on;
  on.maxRounds = 8;
  const auto refined = solveWithMeshRefinement(q, on);
  ASSERT_TRUE(refined.result.report.converged);
  EXPECT_GE(refined.rounds.size(), 2u);
  EXPECT_GT(refined.rounds[0].switchingIntervals, 0);
  EXPECT_GT(refined.rounds[0].intervalsRefined, 0);
  const TrajectoryPhase& ph = refined.result.trajectory.phases[0];
  const double error = ph.duration() - 2.0;
  std::printf("minimum time: %.7f s uniform 11 points, %.7f s after %zu rounds, %d points\n",
              2.0 + plainError, 2.0 + error, refined.rounds.size(), ph.gridPoints());
  EXPECT_LT(std::abs(error), plainError / 50.0);
  // a shortest interval of the final grid holds the switch, at half the duration (bisection
  // leaves two equal shortest intervals when the switch falls on the node between them)
  double shortest = ph.duration();
  for (int j = 0; j + 1 < ph.gridPoints(); ++j)
    shortest = std::min(shortest, ph.times[j + 1] - ph.times[j]);
  const double mid = ph.times.front() + 0.5 * ph.duration();
  bool held = false;
  for (int j = 0; j + 1 < ph.gridPoints(); ++j)
    held = held || (ph.times[j + 1] - ph.times[j] <= shortest * (1 + 1e-9) &&
                    ph.times[j] <= mid + 1e-9 && ph.times[j + 1] >= mid - 1e-9);
  EXPECT_TRUE(held) << "no shortest interval (" << shortest << " s) holds t = " << mid;
}

TEST(MeshRefinement, BoundViolatedBetweenNodesIsRefined) {
  // Bryson-Denham with x <= 1/9 active on an arc: at the nodes the bound holds, the cubic state
  // between them crosses it
  auto p = test::brysonDenham(1.0 / 9.0, 6);
  const auto coarse = solveCollocation(p);
  ASSERT_TRUE(coarse.report.converged);
  const auto v0 = intervalViolations(p, coarse.trajectory);
  double worst = 0.0;
  for (double v : v0[0]) worst = std::max(worst, v);
  EXPECT_GT(worst, 1e-4);
  // every interval's residual is below the tolerance: only the violations refine
  const auto residuals = intervalErrors(p, coarse.trajectory);
  for (double e : residuals[0]) EXPECT_LT(e, 1e-6);

  auto q = test::brysonDenham(1.0 / 9.0, 6);
  MeshRefinementOptions opts;
  opts.tolerance = 1e-4;
  opts.maxRounds = 10;
  const auto out = solveWithMeshRefinement(q, opts);
  ASSERT_TRUE(out.toleranceMet);
  EXPECT_GT(out.rounds.front().maxViolation, opts.tolerance);
  EXPECT_GT(out.rounds.front().intervalsRefined, 0);
  EXPECT_LE(out.rounds.back().maxViolation, opts.tolerance);
  std::printf("Bryson-Denham: violation %.2e on 6 points, %.2e on %zu after %zu rounds\n",
              out.rounds.front().maxViolation, out.rounds.back().maxViolation,
              out.rounds.back().grids[0].size(), out.rounds.size());
}

// Warm starts: a re-solve of a refined mesh starts its multipliers from the previous round's.
// On four problems (smooth, bang-bang, a state bound active on an arc, the muscle-driven kick)
// the warm rounds reach the same grids and optimum as cold ones in fewer iterations.
TEST(MeshRefinement, WarmStartedRoundsTakeFewerIterations) {
  struct Case {
    std::string name;
    std::function<OptimalControlProblem()> make;
    double tolerance;
    CollocationOptions collocation;
  };
  const auto kick =
      scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/kick.yaml");
  std::vector<std::shared_ptr<scenario::BuiltProblem>> kicks;  // keep the models alive
  const std::vector<Case> cases = {
      {"brachistochrone", [] { return test::brachistochrone(2.0, 1.0, 6); }, 1e-7, {}},
      {"minimum time", [] { return test::minimumTimeDoubleIntegrator(1.0, 1.0, 11); }, 1e-6, {}},
      {"Bryson-Denham", [] { return test::brysonDenham(1.0 / 9.0, 6); }, 1e-4, {}},
      {"kick",
       [&] {
         kicks.push_back(
             std::make_shared<scenario::BuiltProblem>(scenario::buildProblem(kick, 10)));
         return kicks.back()->problem;
       },
       1e-5, scenario::buildProblem(kick, 10).collocation},
  };
  for (const Case& c : cases) {
    int iterations[2] = {0, 0};
    double objective[2] = {0, 0};
    size_t points[2] = {0, 0};
    for (bool warm : {false, true}) {
      auto p = c.make();
      MeshRefinementOptions opts;
      opts.tolerance = c.tolerance;
      opts.maxRounds = c.name == "kick" ? 5 : 10;
      opts.collocation = c.collocation;
      opts.warmStartMultipliers = warm;
      const auto out = solveWithMeshRefinement(p, opts);
      ASSERT_TRUE(out.result.report.converged) << c.name;
      ASSERT_GE(out.rounds.size(), 2u) << c.name;
      for (size_t k = 1; k < out.rounds.size(); ++k) {
        iterations[warm] += out.rounds[k].report.iterations;
        EXPECT_EQ(out.rounds[k].report.warmStarted, warm) << c.name << " round " << k;
      }
      EXPECT_FALSE(out.rounds[0].report.warmStarted);
      objective[warm] = out.result.report.objective;
      points[warm] = out.result.trajectory.phases[0].gridPoints();
    }
    std::printf("%s: re-solves %d iterations cold, %d warm\n", c.name.c_str(), iterations[0],
                iterations[1]);
    EXPECT_LT(iterations[1], iterations[0]) << c.name;
    EXPECT_EQ(points[1], points[0]) << c.name;
    EXPECT_NEAR(objective[1], objective[0], 1e-6 * (1 + std::abs(objective[0]))) << c.name;
  }
}

// On the same grid the transfer is the identity, and a solved problem re-solved warm stops at
// once; multipliers of another problem's transcription are refused.
TEST(MeshRefinement, MultiplierGuessOnTheSameGridIsTheSolution) {
  auto p = test::brachistochrone(2.0, 1.0, 12);
  CollocationOptions o;
  const CollocationResult first = solveCollocation(p, o);
  ASSERT_TRUE(first.report.converged);
  Transcription again(p, o.scheme);
  ASSERT_TRUE(again.setMultiplierGuess(*first.transcription, first.report));
  ASSERT_TRUE(again.hasInitialMultipliers());
  const int n = again.numVariables(), m = again.numConstraints();
  std::vector<double> zl(n), zu(n), lambda(m);
  ASSERT_TRUE(again.initialMultipliers(zl.data(), zu.data(), lambda.data()));
  for (int i = 0; i < m; ++i) EXPECT_NEAR(lambda[i], first.report.multipliers[i], 1e-12) << i;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(zl[i], first.report.lowerBoundMultipliers[i], 1e-12) << i;
    EXPECT_NEAR(zu[i], first.report.upperBoundMultipliers[i], 1e-12) << i;
  }
  const CollocationResult warm = solveCollocation(p, o, &first.trajectory, &first);
  ASSERT_TRUE(warm.report.converged);
  EXPECT_TRUE(warm.report.warmStarted);
  EXPECT_LT(warm.report.iterations, first.report.iterations / 2) << first.report.iterations;
  // a report without multipliers sets nothing
  SolveReport empty;
  Transcription cold(p, o.scheme);
  EXPECT_FALSE(cold.setMultiplierGuess(*first.transcription, empty));
  EXPECT_FALSE(cold.hasInitialMultipliers());
  // another problem (other phases)
  auto other = test::everyTermProblem(6);
  auto twoPhases = other;
  twoPhases.addPhase(other.phases[0]);
  Transcription elsewhere(twoPhases, o.scheme);
  EXPECT_THROW(elsewhere.setMultiplierGuess(*first.transcription, first.report),
               std::invalid_argument);
}

TEST(Shooting, DoubleIntegratorMatchesCollocation) {
  // with controls linear on the same 11 points, states are cubic: Hermite-Simpson is exact,
  // so shooting and collocation solve the same finite problem and agree to solver accuracy
  auto pc = test::minimumTimeDoubleIntegrator(1.0, 1.0, 11);
  auto coll = solveCollocation(pc);
  ASSERT_TRUE(coll.report.converged);
  auto ps = test::minimumTimeDoubleIntegrator(1.0, 1.0, 11);
  ShootingOptions so;
  so.controlPoints = 11;
  auto shoot = solveDirectShooting(ps, so);
  ASSERT_TRUE(shoot.report.converged) << shoot.report.status;
  const double Tc = coll.trajectory.phases[0].duration();
  const double Ts = shoot.trajectory.phases[0].duration();
  EXPECT_NEAR(Ts, Tc, 1e-4);
  EXPECT_NEAR(Ts, 2.0, 0.05);  // piecewise-linear controls cannot switch instantly
  EXPECT_GT(shoot.integrations, shoot.report.iterations * 10);
  // final state reached
  EXPECT_NEAR(shoot.trajectory.phases[0].states(0, 10), 1.0, 1e-6);
  EXPECT_NEAR(shoot.trajectory.phases[0].states(1, 10), 0.0, 1e-6);
}

TEST(Shooting, Rk45IntegratesToTolerance) {
  Rk45Options o;
  o.relativeTolerance = o.absoluteTolerance = 1e-10;
  Rk45 rk(o);
  Eigen::VectorXd x(2);
  x << 1, 0;
  rk.integrate([](double, const Eigen::VectorXd& y, Eigen::VectorXd& yd) { yd << y[1], -y[0]; },
               0.0, 10.0, x);
  EXPECT_NEAR(x[0], std::cos(10.0), 1e-8);
  EXPECT_NEAR(x[1], -std::sin(10.0), 1e-8);
  EXPECT_GT(rk.stats().acceptedSteps, 10);
}

TrajectoryPhase cubicPhase() {
  // x(t) = t^3 - t, xdot = 3 t^2 - 1, u = 2 t on [0, 1, 2]
  TrajectoryPhase ph;
  ph.name = "test";
  ph.startTime = 0;
  ph.times = {0.0, 1.0, 2.0};
  ph.states.resize(1, 3);
  ph.stateDerivatives.resize(1, 3);
  ph.controls.resize(1, 3);
  for (int j = 0; j < 3; ++j) {
    const double t = j;
    ph.states(0, j) = t * t * t - t;
    ph.stateDerivatives(0, j) = 3 * t * t - 1;
    ph.controls(0, j) = 2 * t;
  }
  ph.stateNames = {"q"};
  ph.controlNames = {"tau"};
  ph.contacts = {"left_foot"};
  return ph;
}

TEST(TrajectoryType, HermiteInterpolationIsExactForCubics) {
  Trajectory t;
  t.phases.push_back(cubicPhase());
  for (double s : {0.0, 0.3, 0.99, 1.0, 1.7, 2.0}) {
    EXPECT_NEAR(t.state(s)[0], s * s * s - s, 1e-12) << s;
    EXPECT_NEAR(t.control(s)[0], 2 * s, 1e-12) << s;
    Eigen::VectorXd rate(1);
    t.phases[0].stateRate(s, rate);
    EXPECT_NEAR(rate[0], 3 * s * s - 1, 1e-12) << s;
  }
}

TEST(TrajectoryType, JsonRoundTripKeepsNamesTimesAndContacts) {
  auto p = test::minimumTimeDoubleIntegrator(1.0, 1.0, 9);
  auto r = solveCollocation(p);
  ASSERT_TRUE(r.report.converged);
  const std::string file = ::testing::TempDir() + "colloco_trajectory.json";
  r.trajectory.phases[0].contacts = {"foot"};
  r.trajectory.save(file);
  Trajectory back = Trajectory::load(file);
  std::remove(file.c_str());
  ASSERT_EQ(back.phases.size(), 1u);
  EXPECT_EQ(back.phases[0].stateNames, (std::vector<std::string>{"position", "velocity"}));
  EXPECT_EQ(back.phases[0].controlNames, std::vector<std::string>{"force"});
  EXPECT_EQ(back.phases[0].contacts, std::vector<std::string>{"foot"});
  EXPECT_TRUE(back.converged);
  EXPECT_EQ(back.status, "optimal");
  EXPECT_TRUE(back.phases[0].states.isApprox(r.trajectory.phases[0].states, 1e-15));
  EXPECT_NEAR(back.state(0.77)[0], r.trajectory.state(0.77)[0], 1e-14);
  EXPECT_NEAR(back.toJson()["phases"][0]["duration"].get<double>(),
              r.trajectory.phases[0].duration(), 1e-15);
}

TEST(TrajectoryType, LoadRejectsBadFilesWithClearErrors) {
  Trajectory t;
  t.phases.push_back(cubicPhase());
  auto expectError = [](const nlohmann::json& j, const std::string& needle) {
    try {
      Trajectory::fromJson(j);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto j = t.toJson();
  j["phases"][0]["states"][1][0] = nullptr;  // what NaN becomes in JSON
  expectError(j, "phases[0].states[1][0]");
  j = t.toJson();
  j["phases"][0]["controls"].erase(2);
  expectError(j, "3 grid points");
  j = t.toJson();
  j["phases"][0]["state_names"] = {"a", "b"};
  expectError(j, "state_names");
  j = t.toJson();
  j["phases"][0].erase("time");
  expectError(j, "time");
  j = t.toJson();
  j["phases"][0]["time"] = {0.0, 2.0, 1.0};
  expectError(j, "does not increase");
  // a NaN set in memory is rejected by validate
  t.phases[0].states(0, 1) = std::nan("");
  EXPECT_THROW(t.validate(), std::invalid_argument);
  // a missing file names the file
  try {
    Trajectory::load("/nonexistent/solution.json");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/solution.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace colloco
