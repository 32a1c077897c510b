// The exact second derivatives of the contact phases' point constraints
// (PointConstraint::weightedHessian) and of the flight phases' joint-space dynamics
// (JointSpaceDynamics::weightedHessian) against central differences of their own analytic
// Jacobians, on random states of the quadruped (trot, a1_jump) and the humanoid (walk) with
// random multipliers; their symmetry; that evaluation does not allocate; and that the comparison
// fails for a wrong Hessian.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <set>
#include <string>

#include "colloco/dynamics/kinematic_second_derivatives.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/ocp/contact_phase.hpp"
#include "colloco/ocp/flat_contact.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/joint_space_dynamics.hpp"
#include "colloco/scenario/scenario.hpp"
#include "support/alloc_counter.hpp"

namespace colloco {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

scenario::BuiltProblem built(const std::string& name) {
  const auto sc =
      scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  return scenario::buildProblem(sc, 4);
}

struct Point {
  VectorXd x, u, p;
};

// A random state near the phase's guess: positions ± 0.3 rad (or m), velocities ± 1, torques ± 5.
Point randomPoint(const Phase& ph, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Point pt{ph.guessInitial, ph.guessControl, VectorXd::Zero(0)};
  const int nv = ph.nx() / 2;
  for (int i = 0; i < ph.nx(); ++i) pt.x[i] += (i < nv ? 0.3 : 1.0) * d(rng);
  for (int i = 0; i < ph.nu(); ++i) pt.u[i] += 5.0 * d(rng);
  return pt;
}

// Σ_r λ_r ∂²g_r/∂z² by central differences of the analytic Jacobian: H.col(c) =
// Central differences of a gradient g(x, u) (dim nx + nu): column c is
// (g(z + e_c) − g(z − e_c)) / 2e, step e = 1e-5 (1 + |z_c|). Truncation ~e² |g''| and round-off
// ~1e-16 |g| / e, both ~1e-10 relative to the entries' scale.
template <class Grad>
MatrixXd centralDifferences(const Point& pt, Grad&& grad) {
  const int nx = static_cast<int>(pt.x.size()), nu = static_cast<int>(pt.u.size());
  MatrixXd H(nx + nu, nx + nu);
  for (int k = 0; k < nx + nu; ++k) {
    VectorXd x = pt.x, u = pt.u;
    double& v = k < nx ? x[k] : u[k - nx];
    const double v0 = v, e = 1e-5 * (1.0 + std::abs(v0));
    v = v0 + e;
    const VectorXd g1 = grad(x, u);
    v = v0 - e;
    const VectorXd g0 = grad(x, u);
    H.col(k) = (g1 - g0) / (2 * e);
  }
  return H;
}

// The Hessian of λᵀg from differences of Gᵀλ (the constraint's jacobian()).
MatrixXd differencedHessian(PointConstraint& c, const Point& pt, const VectorXd& lambda) {
  const int nx = static_cast<int>(pt.x.size()), nu = static_cast<int>(pt.u.size());
  const int ng = c.size();
  MatrixXd Gx(ng, nx), Gu(ng, nu), Gp(ng, 0);
  VectorXd Gt(ng);
  return centralDifferences(pt, [&](const VectorXd& x, const VectorXd& u) {
    c.jacobian(0.0, x, u, pt.p, Gx, Gu, Gp, Gt);
    VectorXd g(nx + nu);
    g.head(nx) = Gx.transpose() * lambda;
    g.tail(nu) = Gu.transpose() * lambda;
    return g;
  });
}

// The Hessian of wᵀf from differences of fᵀw's gradient (the dynamics' jacobian()).
MatrixXd differencedDynamicsHessian(Dynamics& f, const Point& pt, const VectorXd& w) {
  const int nx = static_cast<int>(pt.x.size()), nu = static_cast<int>(pt.u.size());
  MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, 0);
  VectorXd xdot(nx);
  return centralDifferences(pt, [&](const VectorXd& x, const VectorXd& u) {
    f.jacobian(0.0, x, u, pt.p, xdot, Jx, Ju, Jp);
    VectorXd g(nx + nu);
    g.head(nx) = Jx.transpose() * w;
    g.tail(nu) = Ju.transpose() * w;
    return g;
  });
}

// max |H − R| / (1 + max |R|): the central differences' error (~1e-10 relative, see above) is a
// fraction of the largest entry, so entries are compared on that scale.
double relativeError(const MatrixXd& H, const MatrixXd& R) {
  return (H - R).cwiseAbs().maxCoeff() / (1.0 + R.cwiseAbs().maxCoeff());
}

// Measured worst: 3e-9 (the contact forces' Hessian, whose third derivatives are the largest),
// 1e-12 to 2e-11 for the kinematic constraints; the bound leaves a margin of 300.
constexpr double kTolerance = 1e-6;

VectorXd randomWeights(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  VectorXd w(n);
  for (int i = 0; i < n; ++i) w[i] = d(rng);
  return w;
}

// Every point constraint of the scenario's phases that has an exact Hessian (except linear ones,
// whose Hessian is zero by construction), on `trials` random states each; returns the names
// checked. With `wrong`, the Hessian compared is the one of other multipliers (the first row's
// flipped) and the check must fail.
std::set<std::string> checkConstraints(const std::string& scenarioName, int trials) {
  auto b = built(scenarioName);
  std::mt19937 rng(7);
  std::set<std::string> names;
  for (Phase& ph : b.problem.phases) {
    const int nz = ph.nx() + ph.nu();
    for (auto* list : {&ph.pathConstraints, &ph.initialConstraints, &ph.finalConstraints})
      for (auto& c : *list) {
        if (!c->hasWeightedHessian() || c->hessianDifferenceCoordinates(ph.nx(), ph.nu()).empty())
          continue;
        names.insert(c->name());
        for (int trial = 0; trial < trials; ++trial) {
          const Point pt = randomPoint(ph, rng);
          const VectorXd lambda = randomWeights(c->size(), rng);
          MatrixXd H = MatrixXd::Constant(nz, nz, 7.0);  // every entry must be written
          c->weightedHessian(0.0, pt.x, pt.u, pt.p, lambda, H);
          const MatrixXd R = differencedHessian(*c, pt, lambda);
          EXPECT_LT(relativeError(H, R), kTolerance)
              << scenarioName << " " << ph.name << " " << c->name() << " trial " << trial;
          EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(),
                    1e-12 * (1.0 + H.cwiseAbs().maxCoeff()))
              << c->name();
          // negative: the Hessian of other multipliers (row 0's sign flipped) is caught
          VectorXd other = lambda;
          other[0] = -other[0];
          MatrixXd Hw(nz, nz);
          c->weightedHessian(0.0, pt.x, pt.u, pt.p, other, Hw);
          EXPECT_GT(relativeError(Hw, R), 100 * kTolerance) << c->name() << " trial " << trial;
          // no allocation once set up
          test::AllocationGuard guard;
          c->weightedHessian(0.0, pt.x, pt.u, pt.p, lambda, H);
          EXPECT_EQ(guard.count(), 0u) << c->name();
        }
      }
  }
  return names;
}

TEST(ConstraintHessian, TrotPointContactConstraints) {
  const auto names = checkConstraints("trot", 3);
  for (const char* n : {"contact_force", "frame_height", "frame_velocity"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST(ConstraintHessian, HumanoidWalkFlatContactConstraints) {
  const auto names = checkConstraints("humanoid_walk", 3);
  for (const char* n :
       {"flat_on_ground", "frame_spatial_velocity", "lateral_separation", "frame_height"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST(ConstraintHessian, JumpStanceAndLanding) {
  const auto names = checkConstraints("a1_jump", 3);
  EXPECT_TRUE(names.count("contact_force"));
}

// The kinematic constraints on frames the scenarios do not combine that way: a rolling sphere
// on a humanoid's sole, several frames at once, every constraint on both models.
TEST(ConstraintHessian, KinematicConstraintsOnBothModels) {
  for (const std::string name : {"trot", "humanoid_walk"}) {
    auto b = built(name);
    const Phase& ph = b.problem.phases[0];
    const auto sc =
        scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    auto model = sc.model;
    std::vector<int> frames;
    for (const auto& c : sc.contacts) frames.push_back(model->frameIndex(c.frame));
    ASSERT_GE(frames.size(), 2u);
    std::vector<std::shared_ptr<PointConstraint>> cs = {
        std::make_shared<FrameHeightConstraint>(model, frames, 0.02),
        std::make_shared<FrameVelocityConstraint>(model, frames,
                                                  std::vector<double>(frames.size(), 0.03)),
        std::make_shared<FrameVelocityConstraint>(model, frames),
        std::make_shared<FlatOnGroundConstraint>(model, frames[0]),
        std::make_shared<FrameSpatialVelocityConstraint>(model, frames[1]),
        std::make_shared<LateralSeparationConstraint>(model, frames[0], frames[1], 0.1)};
    std::mt19937 rng(3);
    for (auto& c : cs) {
      ASSERT_TRUE(c->hasWeightedHessian()) << c->name();
      for (int trial = 0; trial < 3; ++trial) {
        const Point pt = randomPoint(ph, rng);
        const VectorXd lambda = randomWeights(c->size(), rng);
        const int nz = ph.nx() + ph.nu();
        MatrixXd H = MatrixXd::Constant(nz, nz, 7.0);
        c->weightedHessian(0.0, pt.x, pt.u, pt.p, lambda, H);
        const MatrixXd R = differencedHessian(*c, pt, lambda);
        EXPECT_LT(relativeError(H, R), kTolerance) << name << " " << c->name();
        EXPECT_GT(R.cwiseAbs().maxCoeff(), 1e-3) << c->name();  // a non-trivial Hessian
        // negative: without the q–v coupling (or, for poses, with the q–q block halved)
        MatrixXd Hw = H;
        const int nv = ph.nx() / 2;
        if (H.block(0, nv, nv, nv).cwiseAbs().maxCoeff() > 0) {
          Hw.block(0, nv, nv, nv).setZero();
          Hw.block(nv, 0, nv, nv).setZero();
        } else {
          Hw.topLeftCorner(nv, nv) *= 0.5;
        }
        EXPECT_GT(relativeError(Hw, R), 100 * kTolerance) << c->name();
      }
    }
  }
}

// The flight phase's dynamics (a1_jump: JointSpaceDynamics, with the A1's joint damping and
// friction if its URDF has them) against differences of their Jacobian.
TEST(ConstraintHessian, FlightDynamics) {
  auto b = built("a1_jump");
  int flights = 0;
  std::mt19937 rng(5);
  for (size_t k = 0; k < b.problem.phases.size(); ++k) {
    Phase& ph = b.problem.phases[k];
    auto* jd = dynamic_cast<scenario::JointSpaceDynamics*>(ph.dynamics.get());
    if (!jd) continue;
    ++flights;
    ASSERT_TRUE(jd->hasWeightedHessian());
    const int nx = ph.nx(), nu = ph.nu(), nz = nx + nu;
    for (int trial = 0; trial < 3; ++trial) {
      const Point pt = randomPoint(ph, rng);
      const VectorXd w = randomWeights(nx, rng);
      MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, 0), H = MatrixXd::Constant(nz, nz, 7.0);
      VectorXd xdot(nx);
      jd->jacobian(0.0, pt.x, pt.u, pt.p, xdot, Jx, Ju, Jp);
      jd->weightedHessian(0.0, pt.x, pt.u, pt.p, w, Jx, Ju, H);
      const MatrixXd R = differencedDynamicsHessian(*jd, pt, w);
      EXPECT_LT(relativeError(H, R), kTolerance) << "trial " << trial;
      EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + H.cwiseAbs().maxCoeff()));
      VectorXd other = w;
      other[nx / 2] = -other[nx / 2];
      MatrixXd Hw(nz, nz);
      jd->weightedHessian(0.0, pt.x, pt.u, pt.p, other, Jx, Ju, Hw);
      EXPECT_GT(relativeError(Hw, R), 100 * kTolerance);
      test::AllocationGuard guard;
      jd->weightedHessian(0.0, pt.x, pt.u, pt.p, w, Jx, Ju, H);
      EXPECT_EQ(guard.count(), 0u);
    }
  }
  EXPECT_GE(flights, 1);
}

// A joint with damping and Coulomb friction in flight: the passive torques' chain rule and
// curvature enter the Hessian.
TEST(ConstraintHessian, FlightDynamicsWithPassiveTorques) {
  const auto sc = scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/trot.yaml");
  auto model = std::make_shared<Model>(*sc.model);
  for (int i = 0; i < model->nv; ++i)
    if (model->actuated[i]) {
      model->damping[i] = 0.3;
      model->coulombFriction[i] = 0.5;
    }
  ASSERT_TRUE(model->hasPassiveTorques());
  scenario::JointSpaceDynamics jd(model);
  const int nv = model->nv, nx = 2 * nv, nu = jd.nu(), nz = nx + nu;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Point pt{VectorXd::Zero(nx), VectorXd::Zero(nu), VectorXd::Zero(0)};
  for (int i = 0; i < nx; ++i) pt.x[i] = (i < nv ? 0.3 : 0.02) * d(rng);  // v near v_s
  for (int i = 0; i < nu; ++i) pt.u[i] = 5.0 * d(rng);
  const VectorXd w = randomWeights(nx, rng);
  MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, 0), H(nz, nz);
  VectorXd xdot(nx);
  jd.jacobian(0.0, pt.x, pt.u, pt.p, xdot, Jx, Ju, Jp);
  jd.weightedHessian(0.0, pt.x, pt.u, pt.p, w, Jx, Ju, H);
  const MatrixXd R = differencedDynamicsHessian(jd, pt, w);
  EXPECT_LT(relativeError(H, R), kTolerance);
  // negative: without the v–v diagonal (the friction's curvature and the damping's coupling)
  MatrixXd Hw = H;
  Hw.block(nv, nv, nv, nv).diagonal().setZero();
  EXPECT_GT(relativeError(Hw, R), 100 * kTolerance);
}

// The contact-force constraint shares the dynamics' Hessian evaluation only with the dynamics
// of the same contacts: there its Hessian is the dynamics' secondary-output term with ν = Cᵀλ,
// H(w, ν) = H_dynamics(w) + H_constraint(λ).
TEST(ConstraintHessian, ContactForcesThroughTheDynamics) {
  auto b = built("trot");
  const auto sc = scenario::loadScenario(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/trot.yaml");
  std::mt19937 rng(13);
  int checked = 0;
  for (Phase& ph : b.problem.phases) {
    auto* pd = dynamic_cast<PointContactDynamics*>(ph.dynamics.get());
    ASSERT_NE(pd, nullptr);
    for (auto& c : ph.pathConstraints) {
      auto* fc = dynamic_cast<PointContactForceConstraint*>(c.get());
      if (!fc) continue;
      ++checked;
      ASSERT_TRUE(fc->linearInOutputsOf(*pd));
      // other contact sets, other rolling radii, other dynamics: not shared
      std::vector<int> frames = pd->contactFrames();
      std::vector<int> fewer(frames.begin(), frames.end() - 1);
      EXPECT_FALSE(fc->linearInOutputsOf(PointContactDynamics(sc.model, fewer)));
      EXPECT_FALSE(fc->linearInOutputsOf(
          PointContactDynamics(sc.model, frames, std::vector<double>(frames.size(), 0.5))));
      EXPECT_FALSE(fc->linearInOutputsOf(scenario::JointSpaceDynamics(sc.model)));
      const int nx = ph.nx(), nu = ph.nu(), nz = nx + nu;
      ASSERT_EQ(pd->hessianOutputs(), 3 * static_cast<int>(frames.size()));
      const Point pt = randomPoint(ph, rng);
      const VectorXd w = randomWeights(nx, rng), lambda = randomWeights(fc->size(), rng);
      VectorXd nuw = VectorXd::Zero(pd->hessianOutputs());
      fc->addOutputWeights(lambda, nuw);
      MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, 0), Hd(nz, nz), Hc(nz, nz), Hs(nz, nz);
      VectorXd xdot(nx);
      pd->jacobian(0.0, pt.x, pt.u, pt.p, xdot, Jx, Ju, Jp);
      pd->weightedHessian(0.0, pt.x, pt.u, pt.p, w, Jx, Ju, Hd);
      fc->weightedHessian(0.0, pt.x, pt.u, pt.p, lambda, Hc);
      pd->weightedHessianWithOutputs(0.0, pt.x, pt.u, pt.p, w, nuw, Jx, Ju, Hs);
      const MatrixXd sum = Hd + Hc;
      EXPECT_LT(relativeError(Hs, sum), 1e-12);
      EXPECT_GT(relativeError(Hd, sum), 100 * kTolerance);  // the forces' part matters
      test::AllocationGuard guard;
      pd->weightedHessianWithOutputs(0.0, pt.x, pt.u, pt.p, w, nuw, Jx, Ju, Hs);
      EXPECT_EQ(guard.count(), 0u);
    }
  }
  EXPECT_GE(checked, 2);
}

}  // namespace
}  // namespace colloco
