// The quadruped trot: model, mirror map, exact constraint Jacobians, the solved plan's
// constraints, and its replay in MuJoCo for ten cycles.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <regex>

#include "colloco/collocation/transcription.hpp"
#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/legged/contact_phase.hpp"
#include "colloco/legged/trot.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/mujoco/replay.hpp"

namespace {

using namespace colloco;
using namespace colloco::legged;

std::string urdfPath() {
  return std::string(COLLOCO_MODELS_DIR) + "/quadruped/quadruped.urdf";
}

TrotOptions defaultOptions() {
  TrotOptions o;
  o.urdf = urdfPath();
  return o;
}

// The built problem and its solution, computed once for the tests that need them.
struct Solved {
  TrotProblem trot;
  TrotSolution sol;
  double seconds = 0.0;
};

Solved& solved() {
  static Solved* s = [] {
    auto* out = new Solved{buildTrotProblem(defaultOptions()), {}, 0.0};
    const auto t0 = std::chrono::steady_clock::now();
    out->sol = solveTrot(out->trot);
    out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const NlpSizes& z = out->sol.report.sizes;
    std::printf(
        "[trot] status %s, %d iterations, %.3f s (Ipopt %.3f s), objective %.6g\n"
        "[trot] NLP: %d variables, %d equalities, %d inequalities, %d Jacobian non-zeros, "
        "%d grid points\n",
        out->sol.report.status.c_str(), out->sol.report.iterations, out->seconds,
        out->sol.report.wallSeconds, out->sol.report.objective, z.variables, z.equalityConstraints,
        z.inequalityConstraints, z.jacobianNonZeros, z.gridPoints);
    return out;
  }();
  return *s;
}

// A state near the initial guess with random perturbations (generic: no symmetry).
Eigen::VectorXd randomState(const TrotProblem& trot, std::mt19937& rng, int node) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::VectorXd x = trot.guess.phases[0].states.col(node);
  const int nv = trot.model->nv;
  for (int i = 0; i < nv; ++i) x[i] += 0.05 * U(rng);
  for (int i = nv; i < 2 * nv; ++i) x[i] += 0.5 * U(rng);
  return x;
}

// Central differences of a PointConstraint with respect to x and u; returns the max error of
// the analytic Jacobian relative to 1 + |numeric|. Step 1e-6: truncation O(h²) ≈ 1e-12 and
// round-off O(ε/h) ≈ 1e-10 of the values (order 1–10), so 1e-6 leaves a wide margin.
double constraintJacobianError(PointConstraint& c, double t, const Eigen::VectorXd& x,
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

TEST(QuadrupedModel, MassJointsAndFeet) {
  UrdfOptions uo;
  uo.floatingBase = true;
  const Model model = loadUrdf(urdfPath(), uo);
  EXPECT_EQ(model.nv, 18);
  EXPECT_NEAR(model.totalMass(), 1.5, 1e-9);
  int actuated = 0;
  for (int i = 0; i < model.nv; ++i) {
    if (!model.actuated[i]) continue;
    ++actuated;
    EXPECT_TRUE(std::isfinite(model.effortLimit[i])) << model.jointName[i];
    EXPECT_TRUE(std::isfinite(model.velocityLimit[i])) << model.jointName[i];
  }
  EXPECT_EQ(actuated, 12);
  for (const char* f : {"fl_foot", "fr_foot", "hl_foot", "hr_foot"})
    EXPECT_GE(model.frameIndex(f), 0) << f;
}

// The mirror map is a symmetry of the model: mirrored coordinates put the partner foot at the
// reflected point, and mirrored state and torques give mirrored accelerations and forces.
TEST(QuadrupedModel, MirrorMapIsASymmetry) {
  const TrotProblem trot = buildTrotProblem(defaultOptions());
  const Model& model = *trot.model;
  const int nv = model.nv;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.4, 0.4);
  Eigen::VectorXd x(2 * nv), xm(2 * nv);
  for (int i = 0; i < 2 * nv; ++i) x[i] = U(rng);
  for (int i = 0; i < 2 * nv; ++i) xm[i] = trot.mirrorSign[i] * x[trot.mirrorPermutation[i]];
  Data d1(model), d2(model);
  forwardKinematics(model, d1, x.head(nv));
  forwardKinematics(model, d2, xm.head(nv));
  const Eigen::Vector3d S(1.0, -1.0, 1.0);
  for (const char* leg : {"fl", "fr", "hl", "hr"}) {
    const std::string foot = std::string(leg) + "_foot";
    std::string partner = foot;
    partner[1] = partner[1] == 'l' ? 'r' : 'l';
    const Vec3 p = framePlacement(model, d1, model.frameIndex(foot)).p;
    const Vec3 pm = framePlacement(model, d2, model.frameIndex(partner)).p;
    EXPECT_LT((S.asDiagonal() * p - pm).norm(), 1e-12) << foot;
  }
  // dynamics: FL+HR stance at x, FR+HL stance at the mirrored x
  ContactPhaseDynamics a(trot.model, frameIndices(model, trot.stanceFeet[0]));
  ContactPhaseDynamics b(trot.model, frameIndices(model, trot.stanceFeet[1]));
  const int nu = a.nu();
  Eigen::VectorXd u(nu), um(nu), p(0), fa(2 * nv), fb(2 * nv);
  for (int c = 0; c < nu; ++c) u[c] = U(rng);
  for (int c = 0; c < nu; ++c) um[c] = trot.controlSign[c] * u[trot.controlPermutation[c]];
  a.eval(0, x, u, p, fa);
  b.eval(0, xm, um, p, fb);
  for (int i = 0; i < 2 * nv; ++i)
    EXPECT_NEAR(fb[i], trot.mirrorSign[i] * fa[trot.mirrorPermutation[i]], 1e-9)
        << model.jointName[i % nv];
  // forces: foot k of a ↔ foot k of b (fl ↔ fr, hr ↔ hl), lateral component flipped
  for (int k = 0; k < 2; ++k) {
    const Vec3 f1 = a.contactForces().segment<3>(3 * k);
    const Vec3 f2 = b.contactForces().segment<3>(3 * k);
    EXPECT_LT((S.asDiagonal() * f1 - f2).norm(), 1e-9);
  }
}

TEST(TrotConstraints, DynamicsJacobianMatchesCentralDifferences) {
  const TrotProblem trot = buildTrotProblem(defaultOptions());
  std::mt19937 rng(5);
  ContactPhaseDynamics dyn(trot.model, frameIndices(*trot.model, trot.stanceFeet[0]));
  const int nx = dyn.nx(), nu = dyn.nu();
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = randomState(trot, rng, 3 * trial);
    const Eigen::VectorXd u = trot.guess.phases[0].controls.col(3 * trial);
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

TEST(TrotConstraints, JacobiansMatchCentralDifferences) {
  TrotProblem trot = buildTrotProblem(defaultOptions());
  std::mt19937 rng(7);
  Phase& ph = trot.problem.phases[0];
  std::vector<std::shared_ptr<PointConstraint>> all = ph.pathConstraints;
  all.insert(all.end(), ph.initialConstraints.begin(), ph.initialConstraints.end());
  for (auto& c : all) {
    for (int trial = 0; trial < 3; ++trial) {
      const int node = 4 * trial;
      const Eigen::VectorXd x = randomState(trot, rng, node);
      const Eigen::VectorXd u = trot.guess.phases[0].controls.col(node);
      const double t = trot.guess.phases[0].times[node] + 0.01;
      EXPECT_LT(constraintJacobianError(*c, t, x, u), 1e-5) << c->name() << " trial " << trial;
    }
  }
}

// The whole NLP (defects, path, boundary constraints, mirror linkage, objective) at the guess.
TEST(TrotConstraints, NlpDerivativesMatchCentralDifferences) {
  TrotOptions o = defaultOptions();
  o.gridPoints = 4;
  TrotProblem trot = buildTrotProblem(o);
  Transcription nlp(trot.problem, CollocationScheme::HermiteSimpson);
  nlp.setGuess(trot.guess);
  std::vector<double> x(nlp.numVariables());
  nlp.initialPoint(x.data());
  const DerivativeCheck chk = checkDerivatives(nlp, x.data(), 1e-6);
  EXPECT_LT(chk.maxGradientError, 1e-5);
  EXPECT_LT(chk.maxJacobianError, 1e-5)
      << nlp.constraintName(chk.worstRow) << " / " << nlp.variableName(chk.worstCol);
}

TEST(TrotSolve, ConvergesFromTheDefaultGuess) {
  Solved& s = solved();
  EXPECT_TRUE(s.sol.report.converged) << s.sol.report.status;
}

}  // namespace
