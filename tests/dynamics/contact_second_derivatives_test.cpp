// Exact weighted second derivatives of the point-contact dynamics (contactDynamicsWeightedHessian,
// PointContactDynamics::weightedHessian) against central differences of the exact first
// derivatives (contactDynamicsDerivatives; PointContactDynamics::jacobian), on random trees, fixed
// and floating, with one to three point or rolling-sphere contacts, at random states.
//
// Reference: the fourth-order central difference (8 (g(x+h) − g(x−h)) − (g(x+2h) − g(x−2h))) / 12h
// of the exact weighted gradient g(z) = wᵀ ∂q̈/∂z + νᵀ ∂f/∂z (dim 3 nv). Its truncation error is
// h⁴/30 |g⁽⁵⁾| and its round-off about ε |g| / h. With h = 2.5e-5 the round-off is ~1e-11 |g|;
// the truncation depends on the higher derivatives of the constrained dynamics of these light
// random links, which are large where M or J M⁻¹ Jᵀ is nearly singular (Hessian entries up to
// 1e8 here). The comparison is relative to max(1, max |reference|), bound 1e-6, the bound of the
// unconstrained forward dynamics' Hessian in second_derivatives_test.cpp for the same reason; the
// worst case observed over these trees is 2.3e-9 (5e-9 for PointContactDynamics). A
// missing or wrong term (a cross product, a sign, a frame) is an error of order one in these
// units, and the negative tests show that changed weights, body masses or a rolling radius exceed
// the bound by orders of magnitude (relative errors 1e-2 to 5 observed, asserted > 1e-3).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "colloco/dynamics/contact_second_derivatives.hpp"
#include "colloco/ocp/contact_phase.hpp"
#include "support/alloc_counter.hpp"
#include "support/jacobian_check.hpp"
#include "support/mujoco_reference.hpp"
#include "support/random_tree.hpp"

namespace colloco {
namespace {

constexpr double kStep = 2.5e-5;
constexpr double kTolerance = 1e-6;
constexpr double kSymmetryTolerance = 1e-9;

MatX centralDifference(const std::function<VecX(const VecX&)>& g, const VecX& x) {
  return test::fourthOrderDifference(g, x, kStep);
}

struct ContactSetup {
  Model model;
  std::vector<int> frames;
  std::vector<double> radii;
};

// Tree `index`: floating base for odd indices, fixed for even ones; 1 + index % 3 contacts on
// leaves of different branches, every second one a rolling sphere of random radius. A set-up
// whose contact rows are dependent at q = 0 (J M⁻¹ Jᵀ singular) is drawn again.
ContactSetup contactSetup(std::mt19937& rng, int index) {
  for (;;) {
    test::RandomTreeOptions opt;
    opt.links = 8 + (index * 5) % 14;
    opt.fixedFraction = 0.0;
    ContactSetup s{loadUrdfString(test::randomTreeUrdf(rng, opt), {index % 2 == 1}), {}, {}};
    Model& model = s.model;
    const int want = 1 + index % 3;
    const int first = index % 2 == 1 ? 6 : 0;
    for (int i = model.nbodies - 1; i >= first && static_cast<int>(s.frames.size()) < want; --i) {
      if (!model.children[i].empty()) continue;
      bool independent = true;
      for (int c : s.frames) independent &= !model.isAncestor(i, model.frames[c].body);
      if (!independent) continue;
      const Vec3 offset = test::randomVector(rng, 3, -0.1, 0.1);
      s.frames.push_back(model.addFrame("contact" + std::to_string(i), model.bodyName[i],
                                        SE3(Mat3::Identity(), offset)));
      s.radii.push_back(s.frames.size() % 2 == 0 ? test::randomVector(rng, 1, 0.02, 0.1)[0] : 0.0);
    }
    if (static_cast<int>(s.frames.size()) < want) continue;
    Data data(model);
    ContactData cdata(model, s.frames, s.radii);
    const VecX zero = VecX::Zero(model.nv);
    try {
      contactDynamics(model, data, cdata, zero, zero, zero);
    } catch (const SingularContactError&) {
      continue;
    }
    // well-conditioned contact rows (so that random states nearby stay regular)
    const MatX A = cdata.J * cdata.MinvJt;
    const VecX eig = Eigen::SelfAdjointEigenSolver<MatX>(A).eigenvalues();
    if (eig.minCoeff() < 1e-3 * eig.maxCoeff()) continue;
    return s;
  }
}

// g(z) = wᵀ ∂q̈/∂z + νᵀ ∂f/∂z, dim 3 nv, from the exact first derivatives.
VecX weightedGradient(const Model& model, const ContactSetup& s, const VecX& z, const VecX& w,
                      const VecX& nu) {
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  ContactData cdata(model, s.frames, s.radii);
  ContactDerivativeData cd(model, cdata);
  contactDynamicsDerivatives(model, data, cdata, ddata, cd, z.head(n), z.segment(n, n), z.tail(n));
  VecX g(3 * n);
  g.head(n) = cd.dqdd_dq.transpose() * w + cd.df_dq.transpose() * nu;
  g.segment(n, n) = cd.dqdd_dv.transpose() * w + cd.df_dv.transpose() * nu;
  g.tail(n) = cd.dqdd_dtau.transpose() * w + cd.df_dtau.transpose() * nu;
  return g;
}

MatX exactHessian(const Model& model, const ContactSetup& s, const VecX& z, const VecX& w,
                  const VecX& nu) {
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  ContactData cdata(model, s.frames, s.radii);
  ContactDerivativeData cd(model, cdata);
  SecondDerivativeData d2(model);
  ContactSecondDerivativeData c2(model, cdata);
  MatX H(3 * n, 3 * n);
  contactDynamicsWeightedHessian(model, data, ddata, cdata, cd, d2, c2, z.head(n), z.segment(n, n),
                                 z.tail(n), w, nu, H);
  return H;
}

double asymmetry(const MatX& H) {
  return (H - H.transpose()).cwiseAbs().maxCoeff() / std::max(1.0, H.cwiseAbs().maxCoeff());
}

class ContactHessian : public ::testing::TestWithParam<int> {};

TEST_P(ContactHessian, MatchesCentralDifferencesOfTheExactJacobian) {
  std::mt19937 rng(700 + GetParam());
  const ContactSetup s = contactSetup(rng, GetParam());
  const Model& model = s.model;
  const int n = model.nv, m = 3 * static_cast<int>(s.frames.size());
  int checked = 0;
  for (int trial = 0; trial < 2; ++trial) {
    VecX z(3 * n);
    z << test::randomVector(rng, n, -0.5, 0.5), test::randomVector(rng, n, -1, 1),
        test::randomVector(rng, n, -2, 2);
    const VecX w = test::randomVector(rng, n, -1, 1);
    const VecX nu = test::randomVector(rng, m, -1, 1);
    MatX H;
    try {
      H = exactHessian(model, s, z, w, nu);
    } catch (const SingularContactError&) {
      continue;  // a random state where the contact rows happen to be dependent
    }
    const MatX ref =
        centralDifference([&](const VecX& y) { return weightedGradient(model, s, y, w, nu); }, z);
    ++checked;
    EXPECT_LT(test::relativeError(H, ref), kTolerance) << "trial " << trial << " nv " << n;
    EXPECT_LT(asymmetry(H), kSymmetryTolerance) << "trial " << trial;
    // the v–τ and τ–τ blocks vanish (q̈ and f are linear in τ)
    EXPECT_EQ(H.block(n, 2 * n, 2 * n, n).cwiseAbs().maxCoeff(), 0.0);
    // the force weights ν alone (the force constraint's use)
    const VecX zeroW = VecX::Zero(n);
    const MatX Hf = exactHessian(model, s, z, zeroW, nu);
    const MatX refF = centralDifference(
        [&](const VecX& y) { return weightedGradient(model, s, y, zeroW, nu); }, z);
    EXPECT_LT(test::relativeError(Hf, refF), kTolerance) << "trial " << trial;
    // negative: with changed weights (of q̈ and of the forces) or heavier bodies the check above
    // (error < kTolerance) fails, by at least a factor 100
    const VecX w2 = w + 0.5 * test::randomVector(rng, n, -1, 1);
    const VecX nu2 = nu + 0.5 * test::randomVector(rng, m, -1, 1);
    const double eW = test::relativeError(exactHessian(model, s, z, w2, nu2), ref);
    EXPECT_GT(eW, 100 * kTolerance);
    Model heavier = model;
    for (auto& inertia : heavier.inertia) inertia.mass *= 1.5;
    const double eM = test::relativeError(exactHessian(heavier, s, z, w, nu), ref);
    EXPECT_GT(eM, 100 * kTolerance);
  }
  EXPECT_GT(checked, 0);
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, ContactHessian, ::testing::Range(0, 12));

TEST(ContactHessianNegative, AChangedRollingRadiusFails) {
  std::mt19937 rng(81);
  ContactSetup s = contactSetup(rng, 5);  // floating, three contacts, the second one rolling
  ASSERT_GT(s.radii[1], 0.0);
  const int n = s.model.nv, m = 3 * static_cast<int>(s.frames.size());
  VecX z(3 * n);
  z << test::randomVector(rng, n, -0.5, 0.5), test::randomVector(rng, n, -1, 1),
      test::randomVector(rng, n, -2, 2);
  const VecX w = test::randomVector(rng, n, -1, 1), nu = test::randomVector(rng, m, -1, 1);
  const MatX ref =
      centralDifference([&](const VecX& y) { return weightedGradient(s.model, s, y, w, nu); }, z);
  EXPECT_LT(test::relativeError(exactHessian(s.model, s, z, w, nu), ref), kTolerance);
  s.radii[1] *= 1.5;
  EXPECT_GT(test::relativeError(exactHessian(s.model, s, z, w, nu), ref), 1e3 * kTolerance);
}

TEST(ContactHessianNegative, WrongDimensionsThrow) {
  std::mt19937 rng(82);
  const ContactSetup s = contactSetup(rng, 3);
  const Model& model = s.model;
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  ContactData cdata(model, s.frames, s.radii);
  ContactDerivativeData cd(model, cdata);
  SecondDerivativeData d2(model);
  ContactSecondDerivativeData c2(model, cdata);
  const VecX x = VecX::Zero(n), nuWrong = VecX::Zero(2);
  MatX H(3 * n, 3 * n);
  EXPECT_THROW(
      contactDynamicsWeightedHessian(model, data, ddata, cdata, cd, d2, c2, x, x, x, x, nuWrong, H),
      std::invalid_argument);
}

TEST(ContactHessianAllocation, DoesNotAllocate) {
  std::mt19937 rng(83);
  const ContactSetup s = contactSetup(rng, 5);
  const Model& model = s.model;
  const int n = model.nv, m = 3 * static_cast<int>(s.frames.size());
  Data data(model);
  DerivativeData ddata(model);
  ContactData cdata(model, s.frames, s.radii);
  ContactDerivativeData cd(model, cdata);
  SecondDerivativeData d2(model);
  ContactSecondDerivativeData c2(model, cdata);
  const VecX q = test::randomVector(rng, n, -0.5, 0.5), v = test::randomVector(rng, n, -1, 1);
  const VecX tau = test::randomVector(rng, n, -1, 1), w = test::randomVector(rng, n, -1, 1);
  const VecX nu = test::randomVector(rng, m, -1, 1);
  MatX H(3 * n, 3 * n);
  test::AllocationGuard guard;
  contactDynamicsWeightedHessian(model, data, ddata, cdata, cd, d2, c2, q, v, tau, w, nu, H);
  EXPECT_EQ(guard.count(), 0u);
}

// PointContactDynamics::weightedHessian against central differences of wᵀ [Jx Ju] over [x; u],
// with viscous damping and smoothed Coulomb friction on the actuated joints (the passive torques'
// chain rule and curvature).
class PointContactDynamicsHessian : public ::testing::TestWithParam<int> {};

TEST_P(PointContactDynamicsHessian, MatchesCentralDifferencesOfTheJacobian) {
  std::mt19937 rng(900 + GetParam());
  ContactSetup s = contactSetup(rng, GetParam());
  const bool friction = GetParam() % 2 == 0;
  for (int i = 0; i < s.model.nv; ++i) {
    if (!s.model.actuated[i] || !friction) continue;
    s.model.damping[i] = test::randomVector(rng, 1, 0.0, 0.5)[0];
    s.model.coulombFriction[i] = test::randomVector(rng, 1, 0.0, 0.3)[0];
  }
  s.model.frictionSmoothingSpeed = 0.5;  // a smooth tanh at the sampled rates
  auto model = std::make_shared<const Model>(s.model);
  PointContactDynamics dyn(model, s.frames, s.radii);
  ASSERT_TRUE(dyn.hasWeightedHessian());
  const int nx = dyn.nx(), nu = dyn.nu(), n = model->nv;
  VecX x(nx);
  x << test::randomVector(rng, n, -0.5, 0.5), test::randomVector(rng, n, -1, 1);
  const VecX u = test::randomVector(rng, nu, -2, 2);
  const VecX w = test::randomVector(rng, nx, -1, 1);
  const VecX p = VecX::Zero(0);
  const MatX ref = test::dynamicsHessianByDifferences(dyn, 0.0, x, u, p, w, kStep);
  MatX Jx(nx, nx), Ju(nx, nu), Jp(nx, 0);
  VecX xdot(nx);
  dyn.jacobian(0.0, x, u, p, xdot, Jx, Ju, Jp);
  MatX H(nx + nu, nx + nu);
  {
    test::AllocationGuard guard;
    dyn.weightedHessian(0.0, x, u, p, w, Jx, Ju, H);
    EXPECT_EQ(guard.count(), 0u);
  }
  EXPECT_LT(test::relativeError(H, ref), kTolerance);
  EXPECT_LT(asymmetry(H), kSymmetryTolerance);
  // negative: another weight
  VecX w2 = w;
  w2[nx - 1] += 1.0;
  MatX H2(nx + nu, nx + nu);
  dyn.weightedHessian(0.0, x, u, p, w2, Jx, Ju, H2);
  EXPECT_GT(test::relativeError(H2, ref), 1e3 * kTolerance);
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, PointContactDynamicsHessian, ::testing::Range(0, 6));

}  // namespace
}  // namespace colloco
