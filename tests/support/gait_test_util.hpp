// Test helpers shared by the periodic gait suites (tests/legged: the quadruped trot,
// tests/humanoid: the humanoid walk): derivative checks by central differences, the check of a
// solved plan against its constraints, the replay reference of a solved cycle, and the reading of
// scenario files and run outputs. The helpers report with EXPECT_* (non-fatal), so a failed check
// fails the calling test.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/legged/periodic_gait.hpp"
#include "colloco/mujoco/replay.hpp"
#include "colloco/ocp/constraints.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco::test {

/// The number in the environment variable `name`, or `fallback` when it is not set.
inline double envOr(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : fallback;
}

/// The whole text of the file `p`.
inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The JSON document in the file `p`.
inline nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// The text of `scenarioFile` with its relative model path `relativeUrdf` replaced by the
/// absolute `absoluteUrdf` (for copies of the file in a temporary folder).
inline std::string scenarioTextForCopy(const std::string& scenarioFile,
                                       const std::string& relativeUrdf,
                                       const std::string& absoluteUrdf) {
  std::string text = readText(scenarioFile);
  const size_t at = text.find(relativeUrdf);
  if (at != std::string::npos) text.replace(at, relativeUrdf.size(), absoluteUrdf);
  return text;
}

/// Prints "[tag] status ..., iterations, seconds, objective" and the NLP sizes of a solve.
inline void printSolve(const char* tag, const SolveReport& report, double seconds) {
  const NlpSizes& z = report.sizes;
  std::printf(
      "[%s] status %s, %d iterations, %.3f s (Ipopt %.3f s), objective %.6g\n"
      "[%s] NLP: %d variables, %d equalities, %d inequalities, %d Jacobian non-zeros, "
      "%d grid points\n",
      tag, report.status.c_str(), report.iterations, seconds, report.wallSeconds, report.objective,
      tag, z.variables, z.equalityConstraints, z.inequalityConstraints, z.jacobianNonZeros,
      z.gridPoints);
}

/// A state near the guess at grid point `node` with random perturbations (generic: no
/// symmetry): ±0.05 on every coordinate q, ±0.5 on every rate v. Dim 2 nv.
inline Eigen::VectorXd randomState(const legged::PeriodicGaitProblem& gait, std::mt19937& rng,
                                   int node) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::VectorXd x = gait.guess.phases[0].states.col(node);
  const int nv = gait.model->nv;
  for (int i = 0; i < nv; ++i) x[i] += 0.05 * U(rng);
  for (int i = nv; i < 2 * nv; ++i) x[i] += 0.5 * U(rng);
  return x;
}

/// Central differences of a PointConstraint with respect to x and u (and t when it is
/// time-dependent); returns the max error of the analytic Jacobian relative to 1 + |numeric|.
/// Step 1e-6: truncation O(h²) ≈ 1e-12 and round-off O(ε/h) ≈ 1e-10 of values of order 1–100,
/// so a tolerance of 1e-5 leaves a wide margin.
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

/// The dynamics Jacobians [Jx Ju] of `dyn` at three perturbed guess states (grid points 0, 3, 6,
/// with the guess controls there) against central differences (step 1e-6, error relative to
/// 1 + |numeric|): expects an error below 1e-5 in each trial.
inline void expectDynamicsJacobianMatches(Dynamics& dyn, const legged::PeriodicGaitProblem& gait,
                                          std::mt19937& rng) {
  const int nx = dyn.nx(), nu = dyn.nu();
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = randomState(gait, rng, 3 * trial);
    const Eigen::VectorXd u = gait.guess.phases[0].controls.col(3 * trial);
    Eigen::VectorXd p(0), f(nx), fp(nx), fm(nx);
    Eigen::MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, 0);
    dyn.jacobian(0, x, u, p, f, Jx, Ju, Jp);
    const double h = 1e-6;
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
    EXPECT_LT(err, 1e-5) << "trial " << trial;
  }
}

/// Every path and initial constraint of the gait's phase at three perturbed guess states (grid
/// points 0, 4, 8, 10 ms after their times): expects constraintJacobianError() below 1e-5.
inline void expectConstraintJacobiansMatch(legged::PeriodicGaitProblem& gait, std::mt19937& rng) {
  Phase& ph = gait.problem.phases[0];
  std::vector<std::shared_ptr<PointConstraint>> all = ph.pathConstraints;
  all.insert(all.end(), ph.initialConstraints.begin(), ph.initialConstraints.end());
  for (auto& c : all) {
    for (int trial = 0; trial < 3; ++trial) {
      const int node = 4 * trial;
      const Eigen::VectorXd x = randomState(gait, rng, node);
      const Eigen::VectorXd u = gait.guess.phases[0].controls.col(node);
      const double t = gait.guess.phases[0].times[node] + 0.01;
      EXPECT_LT(constraintJacobianError(*c, t, x, u), 1e-5) << c->name() << " trial " << trial;
    }
  }
}

/// The whole NLP of the gait (defects, path and boundary constraints, mirror linkage, objective)
/// at its guess against central differences (step 1e-6): gradient and Jacobian errors below 1e-5.
inline void expectNlpDerivativesMatch(legged::PeriodicGaitProblem& gait) {
  Transcription nlp(gait.problem, CollocationScheme::HermiteSimpson);
  nlp.setGuess(gait.guess);
  std::vector<double> x(nlp.numVariables());
  nlp.initialPoint(x.data());
  const DerivativeCheck chk = checkDerivatives(nlp, x.data(), 1e-6);
  EXPECT_LT(chk.maxGradientError, 1e-5);
  EXPECT_LT(chk.maxJacobianError, 1e-5)
      << nlp.constraintName(chk.worstRow) << " / " << nlp.variableName(chk.worstCol);
}

/// Expects the solved phase `tp` of the gait's phase 0 to meet, within `tol`, every path
/// constraint at every grid point, every initial constraint at the first, and the state and
/// control bounds; and the full cycle `cycle` (two phases) to end at its start advanced by
/// `cycleAdvance` [m] on base_x. Returns the worst constraint violation.
inline double expectPlanMeetsConstraints(legged::PeriodicGaitProblem& gait,
                                         const TrajectoryPhase& tp, const Trajectory& cycle,
                                         double cycleAdvance, double tol) {
  Phase& ph = gait.problem.phases[0];
  Eigen::VectorXd p(0);
  double worst = 0.0;
  auto check = [&](PointConstraint& c, int j) {
    Eigen::VectorXd g(c.size());
    c.eval(tp.times[j] - tp.times[0], tp.states.col(j), tp.controls.col(j), p, g);
    for (int r = 0; r < c.size(); ++r) {
      const double v = std::max(c.lower[r] - g[r], g[r] - c.upper[r]);
      worst = std::max(worst, v);
      EXPECT_LE(v, tol) << c.name() << " row " << r << " node " << j;
    }
  };
  for (int j = 0; j < tp.gridPoints(); ++j)
    for (auto& c : ph.pathConstraints) check(*c, j);
  for (auto& c : ph.initialConstraints) check(*c, 0);
  for (int j = 0; j < tp.gridPoints(); ++j) {
    for (int i = 0; i < tp.nx(); ++i) {
      EXPECT_GE(tp.states(i, j), ph.stateLower[i] - tol) << ph.stateNames[i];
      EXPECT_LE(tp.states(i, j), ph.stateUpper[i] + tol) << ph.stateNames[i];
    }
    for (int c = 0; c < tp.nu(); ++c) {
      EXPECT_GE(tp.controls(c, j), ph.controlLower[c] - tol) << ph.controlNames[c];
      EXPECT_LE(tp.controls(c, j), ph.controlUpper[c] + tol) << ph.controlNames[c];
    }
  }
  // mirror periodicity and the forward advance: the full cycle ends at its start + advance
  const Eigen::VectorXd x0 = cycle.phases[0].states.col(0);
  const Eigen::VectorXd xT = cycle.phases[1].states.rightCols(1);
  const int bx = gait.model->jointIndex("base_x");
  for (int i = 0; i < tp.nx(); ++i) {
    const double shift = i == bx ? cycleAdvance : 0.0;
    EXPECT_NEAR(xT[i], x0[i] + shift, tol) << ph.stateNames[i];
  }
  return worst;
}

/// The replay reference of a solved cycle repeated with `period` [s], advancing `cycleAdvance`
/// [m] on base_x per period: q*, v* from the cycle's states (dim nv each), u_ff the cycle's
/// controls on the actuated joints (dim nv, zero elsewhere). Keeps references to model and cycle.
inline mj::Reference periodicCycleReference(const Model& model, const Trajectory& cycle,
                                            double period, double cycleAdvance) {
  const int nv = model.nv;
  std::vector<int> actuated;
  for (int i = 0; i < nv; ++i)
    if (model.actuated[i]) actuated.push_back(i);
  const mj::Reference oneCycle = [&cycle, nv, actuated](double t, VecX& q, VecX& v, VecX& uff) {
    const Eigen::VectorXd x = cycle.state(t);
    const Eigen::VectorXd u = cycle.control(t);
    q = x.head(nv);
    v = x.tail(nv);
    uff = VecX::Zero(nv);
    for (size_t c = 0; c < actuated.size(); ++c) uff[actuated[c]] = u[c];
  };
  VecX shift = VecX::Zero(nv);
  shift[model.jointIndex("base_x")] = cycleAdvance;
  return mj::periodicReference(oneCycle, 0.0, period, shift);
}

/// Expects a model with 12 actuated joints, each with finite effort and velocity limits.
inline void expectTwelveActuatedJointsWithLimits(const Model& model) {
  int actuated = 0;
  for (int i = 0; i < model.nv; ++i) {
    if (!model.actuated[i]) continue;
    ++actuated;
    EXPECT_TRUE(std::isfinite(model.effortLimit[i])) << model.jointName[i];
    EXPECT_TRUE(std::isfinite(model.velocityLimit[i])) << model.jointName[i];
  }
  EXPECT_EQ(actuated, 12);
}

/// Prints "[tag run] status after N iterations, times; NLP sizes" from a run's report.json.
inline void printRunSolve(const char* tag, const nlohmann::json& report) {
  std::printf(
      "[%s run] %s after %d iterations, %.3f s (CPU %.3f s); NLP %d variables, %d equalities, "
      "%d inequalities, %d Jacobian non-zeros\n",
      tag, report["solve"]["status"].get<std::string>().c_str(),
      report["solve"]["iterations"].get<int>(), report["solve"]["wall_s"].get<double>(),
      report["solve"]["cpu_s"].get<double>(), report["nlp"]["variables"].get<int>(),
      report["nlp"]["equality_constraints"].get<int>(),
      report["nlp"]["inequality_constraints"].get<int>(),
      report["nlp"]["jacobian_nonzeros"].get<int>());
}

/// Expects the validation of a run's report (report.json of `colloco run`, which must have a
/// "validation" entry) to have passed with every check passed. Returns the names of the checks.
inline std::set<std::string> expectValidationPassed(const nlohmann::json& report) {
  EXPECT_TRUE(report["validation"]["passed"].get<bool>());
  std::set<std::string> checked;
  for (const auto& c : report["validation"]["checks"]) {
    checked.insert(c["name"].get<std::string>());
    EXPECT_TRUE(c["passed"].get<bool>()) << c.dump();
  }
  return checked;
}

}  // namespace colloco::test
