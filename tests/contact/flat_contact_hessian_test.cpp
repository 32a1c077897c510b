// Exact weighted second derivatives of the flat (6-D) contact dynamics (flatContactWeightedHessian,
// FlatContactDynamics::weightedHessian) and of the flat-contact wrench constraint
// (FlatContactWrenchConstraint::weightedHessian) against central differences of their exact first
// derivatives (flatContactDerivatives; the dynamics' and the constraint's jacobian()), on random
// floating trees with one or two flat frames (random placements) and on the humanoid (one sole,
// both soles), at random states.
//
// Reference: the fourth-order central difference (8 (g(x+h) − g(x−h)) − (g(x+2h) − g(x−2h))) / 12h
// of the exact weighted gradient g (for the dynamics g(z) = wᵀ ∂q̈/∂z + νᵀ ∂w/∂z, dim 3 nv; for
// the classes wᵀ [Jx Ju] resp. λᵀ [Gx Gu]). Its truncation error is h⁴/30 |g⁽⁵⁾| and its round-off
// about ε |g| / h: with h = 2.5e-5 the round-off is ~1e-11 |g|, and the truncation is large only
// where J M⁻¹ Jᵀ is nearly singular (the set-ups are drawn with a condition number below 1e3).
// The comparison is relative to max(1, max |reference|), bound 1e-6, the bound of the point-contact
// Hessian's test (contact_second_derivatives_test.cpp) for the same reasons; the worst case
// observed here is given at each check (at most 2e-9). A missing or wrong term (a cross product, a
// sign, an angular row, the turning of the constraint's moment axes) is an error of order one in
// these units; the negative tests show that changed weights or a perturbed entry exceed the bound
// by orders of magnitude.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/model/names.hpp"
#include "colloco/ocp/contact_phase.hpp"
#include "colloco/ocp/flat_contact.hpp"
#include "support/alloc_counter.hpp"
#include "support/jacobian_check.hpp"
#include "support/mujoco_reference.hpp"
#include "support/random_state.hpp"
#include "support/random_tree.hpp"

namespace colloco {
namespace {

constexpr double kStep = 2.5e-5;
constexpr double kTolerance = 1e-6;
constexpr double kSymmetryTolerance = 1e-9;

MatX centralDifference(const std::function<VecX(const VecX&)>& g, const VecX& x) {
  return test::fourthOrderDifference(g, x, kStep);
}

double asymmetry(const MatX& H) {
  return (H - H.transpose()).cwiseAbs().maxCoeff() / std::max(1.0, H.cwiseAbs().maxCoeff());
}

struct FlatSetup {
  Model model;
  std::vector<int> frames;
};

// Random floating tree `index` with 1 + index % 2 flat frames, each on a leaf of its own branch
// at a random offset and orientation; drawn again unless J M⁻¹ Jᵀ (6k × 6k) at q = 0 has a
// condition number below 1e3.
FlatSetup randomFlatSetup(std::mt19937& rng, int index) {
  const int want = 1 + index % 2;
  for (int attempt = 0; attempt < 500; ++attempt) {
    test::RandomTreeOptions opt;
    opt.links = 10 + (index * 5) % 12;
    opt.fixedFraction = 0.0;
    FlatSetup s{loadUrdfString(test::randomTreeUrdf(rng, opt), {true}), {}};
    Model& model = s.model;
    for (int i = model.nbodies - 1; i >= 6 && static_cast<int>(s.frames.size()) < want; --i) {
      if (!model.children[i].empty()) continue;
      bool independent = true;
      for (int c : s.frames) independent &= !model.isAncestor(i, model.frames[c].body);
      if (!independent) continue;
      const Vec3 axis = test::randomVector(rng, 3, -1, 1).normalized();
      const double angle = test::randomVector(rng, 1, -M_PI, M_PI)[0];
      const Mat3 R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      s.frames.push_back(model.addFrame("flat" + std::to_string(i), model.bodyName[i],
                                        SE3(R, test::randomVector(rng, 3, -0.1, 0.1))));
    }
    if (static_cast<int>(s.frames.size()) < want) continue;
    Data data(model);
    FlatContactData sd(model, s.frames);
    const VecX zero = VecX::Zero(model.nv);
    try {
      flatContactDynamics(model, data, sd, zero, zero, zero);
    } catch (const SingularContactError&) {
      continue;
    }
    const VecX eig = Eigen::SelfAdjointEigenSolver<MatX>(sd.J * sd.MinvJt).eigenvalues();
    if (eig.minCoeff() < 1e-3 * eig.maxCoeff()) continue;
    return s;
  }
  ADD_FAILURE() << "no regular flat-contact set-up drawn for tree " << index;
  return {};
}

FlatSetup humanoidSetup(bool bothSoles) {
  UrdfOptions uo;
  uo.floatingBase = true;
  FlatSetup s{loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/humanoid/humanoid.urdf", uo), {}};
  s.frames = bothSoles ? frameIndices(s.model, {"l_sole", "r_sole"})
                       : std::vector<int>{requireFrame(s.model, "l_sole")};
  return s;
}

// g(z) = wᵀ ∂q̈/∂z + νᵀ ∂w/∂z, dim 3 nv, from the exact first derivatives.
VecX weightedGradient(const Model& model, const std::vector<int>& frames, const VecX& z,
                      const VecX& w, const VecX& nu) {
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  FlatContactData sd(model, frames);
  flatContactDerivatives(model, data, ddata, sd, z.head(n), z.segment(n, n), z.tail(n));
  VecX g(3 * n);
  g.head(n) = sd.dqdd_dq.transpose() * w + sd.dw_dq.transpose() * nu;
  g.segment(n, n) = sd.dqdd_dv.transpose() * w + sd.dw_dv.transpose() * nu;
  g.tail(n) = sd.dqdd_dtau.transpose() * w + sd.dw_dtau.transpose() * nu;
  return g;
}

MatX exactHessian(const Model& model, const std::vector<int>& frames, const VecX& z, const VecX& w,
                  const VecX& nu) {
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  FlatContactData sd(model, frames);
  SecondDerivativeData d2(model);
  ContactSecondDerivativeData c2 = flatContactSecondDerivativeData(model, sd);
  MatX H(3 * n, 3 * n);
  flatContactWeightedHessian(model, data, ddata, sd, d2, c2, z.head(n), z.segment(n, n), z.tail(n),
                             w, nu, H);
  return H;
}

VecX randomZ(std::mt19937& rng, int n) {
  VecX z(3 * n);
  z << test::randomVector(rng, n, -0.5, 0.5), test::randomVector(rng, n, -1, 1),
      test::randomVector(rng, n, -2, 2);
  return z;
}

// Worst relative error observed over these cases: 7e-10 (random trees), 6e-10 (humanoid).
void checkFlatHessian(const FlatSetup& s, std::mt19937& rng, const std::string& what) {
  const Model& model = s.model;
  const int n = model.nv, m = 6 * static_cast<int>(s.frames.size());
  int checked = 0;
  for (int trial = 0; trial < 2; ++trial) {
    const VecX z = randomZ(rng, n);
    const VecX w = test::randomVector(rng, n, -1, 1);
    const VecX nu = test::randomVector(rng, m, -1, 1);
    MatX H;
    try {
      H = exactHessian(model, s.frames, z, w, nu);
    } catch (const SingularContactError&) {
      continue;  // a random state where the contact rows happen to be dependent
    }
    const MatX ref = centralDifference(
        [&](const VecX& y) { return weightedGradient(model, s.frames, y, w, nu); }, z);
    ++checked;
    EXPECT_LT(test::relativeError(H, ref), kTolerance) << what << " trial " << trial;
    EXPECT_LT(asymmetry(H), kSymmetryTolerance) << what << " trial " << trial;
    // the v–τ and τ–τ blocks vanish (q̈ and the wrenches are linear in τ)
    EXPECT_EQ(H.block(n, 2 * n, 2 * n, n).cwiseAbs().maxCoeff(), 0.0);
    // the wrench weights alone (the wrench constraint's use)
    const VecX zeroW = VecX::Zero(n);
    const MatX refW = centralDifference(
        [&](const VecX& y) { return weightedGradient(model, s.frames, y, zeroW, nu); }, z);
    EXPECT_LT(test::relativeError(exactHessian(model, s.frames, z, zeroW, nu), refW), kTolerance)
        << what << " trial " << trial;
    // the angular weights alone: the terms that a point contact does not have
    VecX nuAngular = VecX::Zero(m);
    for (int c = 0; c < m / 6; ++c) nuAngular.segment<3>(6 * c) = nu.segment<3>(6 * c);
    const MatX refA = centralDifference(
        [&](const VecX& y) { return weightedGradient(model, s.frames, y, w, nuAngular); }, z);
    EXPECT_LT(test::relativeError(exactHessian(model, s.frames, z, w, nuAngular), refA), kTolerance)
        << what << " trial " << trial;
    // negative: changed weights fail the check by a factor 100, and one q–v entry off by 1e-5
    // (relative to the scale of the comparison) fails it too
    const VecX w2 = w + 0.5 * test::randomVector(rng, n, -1, 1);
    const VecX nu2 = nu + 0.5 * test::randomVector(rng, m, -1, 1);
    EXPECT_GT(test::relativeError(exactHessian(model, s.frames, z, w2, nu2), ref), 100 * kTolerance)
        << what;
    MatX perturbed = H;
    perturbed(0, n) += 1e-5 * std::max(1.0, ref.cwiseAbs().maxCoeff());
    EXPECT_GT(test::relativeError(perturbed, ref), 5 * kTolerance) << what;
  }
  EXPECT_GT(checked, 0) << what;
}

class FlatContactHessian : public ::testing::TestWithParam<int> {};

TEST_P(FlatContactHessian, MatchesCentralDifferencesOfTheExactJacobian) {
  std::mt19937 rng(1300 + GetParam());
  const FlatSetup s = randomFlatSetup(rng, GetParam());
  ASSERT_FALSE(s.frames.empty());
  checkFlatHessian(s, rng, "tree " + std::to_string(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, FlatContactHessian, ::testing::Range(0, 8));

TEST(FlatContactHessianHumanoid, OneSoleAndBothSoles) {
  std::mt19937 rng(1401);
  checkFlatHessian(humanoidSetup(false), rng, "left sole");
  checkFlatHessian(humanoidSetup(true), rng, "both soles");
}

TEST(FlatContactHessianNegative, WrongDimensionsThrow) {
  const FlatSetup s = humanoidSetup(true);
  const Model& model = s.model;
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  FlatContactData sd(model, s.frames);
  SecondDerivativeData d2(model);
  ContactSecondDerivativeData c2 = flatContactSecondDerivativeData(model, sd);
  const VecX x = VecX::Zero(n), nuWrong = VecX::Zero(6);
  MatX H(3 * n, 3 * n);
  EXPECT_THROW(flatContactWeightedHessian(model, data, ddata, sd, d2, c2, x, x, x, x, nuWrong, H),
               std::invalid_argument);
  // a workspace of another contact set
  FlatContactData left(model, s.frames[0]);
  const VecX nu6 = VecX::Zero(6);
  EXPECT_THROW(flatContactWeightedHessian(model, data, ddata, left, d2, c2, x, x, x, x, nu6, H),
               std::invalid_argument);
}

// The point-contact Hessian refuses a workspace made for other contact frames too.
TEST(ContactHessianWorkspace, OfAnotherPointContactSetThrows) {
  const FlatSetup s = humanoidSetup(true);
  const Model& model = s.model;
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  ContactData left(model, {s.frames[0]}), right(model, {s.frames[1]});
  ContactDerivativeData cd(model, left);
  SecondDerivativeData d2(model);
  ContactSecondDerivativeData c2Right(model, right), c2Left(model, left);
  const VecX x = VecX::Zero(n), nu = VecX::Zero(3);
  MatX H(3 * n, 3 * n);
  EXPECT_THROW(
      contactDynamicsWeightedHessian(model, data, ddata, left, cd, d2, c2Right, x, x, x, x, nu, H),
      std::invalid_argument);
  EXPECT_NO_THROW(
      contactDynamicsWeightedHessian(model, data, ddata, left, cd, d2, c2Left, x, x, x, x, nu, H));
}

TEST(FlatContactHessianAllocation, DoesNotAllocate) {
  const FlatSetup s = humanoidSetup(true);
  const Model& model = s.model;
  const int n = model.nv;
  std::mt19937 rng(1403);
  Data data(model);
  DerivativeData ddata(model);
  FlatContactData sd(model, s.frames);
  SecondDerivativeData d2(model);
  ContactSecondDerivativeData c2 = flatContactSecondDerivativeData(model, sd);
  const VecX z = randomZ(rng, n), w = test::randomVector(rng, n, -1, 1);
  const VecX nu = test::randomVector(rng, 12, -1, 1);
  MatX H(3 * n, 3 * n);
  test::AllocationGuard guard;
  flatContactWeightedHessian(model, data, ddata, sd, d2, c2, z.head(n), z.segment(n, n), z.tail(n),
                             w, nu, H);
  EXPECT_EQ(guard.count(), 0u);
}

// Damping and smoothed Coulomb friction on the actuated joints (the passive torques' chain rule
// and curvature).
void addJointFriction(Model& model, std::mt19937& rng) {
  for (int i = 0; i < model.nv; ++i) {
    if (!model.actuated[i]) continue;
    model.damping[i] = test::randomVector(rng, 1, 0.0, 0.5)[0];
    model.coulombFriction[i] = test::randomVector(rng, 1, 0.0, 0.3)[0];
  }
  model.frictionSmoothingSpeed = 0.5;  // a smooth tanh at the sampled rates
}

// FlatContactDynamics::weightedHessian against central differences of wᵀ [Jx Ju] over [x; u].
// Worst relative error observed: 2e-9.
void checkDynamicsHessian(FlatSetup s, std::mt19937& rng, const std::string& what) {
  addJointFriction(s.model, rng);
  auto model = std::make_shared<const Model>(s.model);
  FlatContactDynamics dyn(model, s.frames);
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
    EXPECT_EQ(guard.count(), 0u) << what;
  }
  EXPECT_LT(test::relativeError(H, ref), kTolerance) << what;
  EXPECT_LT(asymmetry(H), kSymmetryTolerance) << what;
  // negative: another weight
  VecX w2 = w;
  w2[nx - 1] += 1.0;
  MatX H2(nx + nu, nx + nu);
  dyn.weightedHessian(0.0, x, u, p, w2, Jx, Ju, H2);
  EXPECT_GT(test::relativeError(H2, ref), 1e3 * kTolerance) << what;
}

class FlatContactDynamicsHessian : public ::testing::TestWithParam<int> {};

TEST_P(FlatContactDynamicsHessian, MatchesCentralDifferencesOfTheJacobian) {
  std::mt19937 rng(1500 + GetParam());
  const FlatSetup s = randomFlatSetup(rng, GetParam());
  ASSERT_FALSE(s.frames.empty());
  checkDynamicsHessian(s, rng, "tree " + std::to_string(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, FlatContactDynamicsHessian, ::testing::Range(0, 4));

TEST(FlatContactDynamicsHessianHumanoid, OneSoleAndBothSoles) {
  std::mt19937 rng(1501);
  checkDynamicsHessian(humanoidSetup(false), rng, "left sole");
  checkDynamicsHessian(humanoidSetup(true), rng, "both soles");
}

// FlatContactWrenchConstraint::weightedHessian against central differences of λᵀ [Gx Gu] over
// [x; u], for each contact of the set. Worst relative error observed: 3e-10; other
// multipliers on the moment rows give 0.08 to 0.65.
void checkWrenchConstraintHessian(FlatSetup s, std::mt19937& rng, const std::string& what) {
  addJointFriction(s.model, rng);
  auto model = std::make_shared<const Model>(s.model);
  const int n = model->nv, nx = 2 * n;
  const int nu = static_cast<int>(actuatedJoints(*model).size());
  FlatContactLimits limits;
  limits.length = 0.2;
  limits.width = 0.1;
  limits.torsionalFriction = 0.03;
  for (int index = 0; index < static_cast<int>(s.frames.size()); ++index) {
    FlatContactWrenchConstraint g(model, s.frames, index, limits);
    ASSERT_TRUE(g.hasWeightedHessian());
    VecX x(nx);
    x << test::randomVector(rng, n, -0.5, 0.5), test::randomVector(rng, n, -1, 1);
    const VecX u = test::randomVector(rng, nu, -2, 2);
    const VecX lambda = test::randomVector(rng, g.size(), -1, 1);
    const VecX p = VecX::Zero(0);
    MatX Gx(g.size(), nx), Gu(g.size(), nu), Gp(g.size(), 0);
    VecX Gt(g.size());
    auto gradient = [&](const VecX& z) {
      g.jacobian(0.0, z.head(nx), z.tail(nu), p, Gx, Gu, Gp, Gt);
      VecX out(nx + nu);
      out.head(nx) = Gx.transpose() * lambda;
      out.tail(nu) = Gu.transpose() * lambda;
      return out;
    };
    VecX z(nx + nu);
    z << x, u;
    const MatX ref = centralDifference(gradient, z);
    MatX H(nx + nu, nx + nu);
    {
      test::AllocationGuard guard;
      g.weightedHessian(0.0, x, u, p, lambda, H);
      EXPECT_EQ(guard.count(), 0u) << what;
    }
    EXPECT_LT(test::relativeError(H, ref), kTolerance) << what << " contact " << index;
    EXPECT_LT(asymmetry(H), kSymmetryTolerance) << what << " contact " << index;
    // the u–u block vanishes (the wrench is linear in the torques)
    EXPECT_EQ(H.bottomRightCorner(nu, nu).cwiseAbs().maxCoeff(), 0.0);
    // negative: other multipliers on the moment rows (those whose axes turn with the frame)
    VecX lambda2 = lambda;
    lambda2.segment<4>(5) += VecX::Constant(4, 0.5);
    MatX H2(nx + nu, nx + nu);
    g.weightedHessian(0.0, x, u, p, lambda2, H2);
    EXPECT_GT(test::relativeError(H2, ref), 100 * kTolerance) << what << " contact " << index;
  }
}

class FlatContactWrenchHessian : public ::testing::TestWithParam<int> {};

TEST_P(FlatContactWrenchHessian, MatchesCentralDifferencesOfTheJacobian) {
  std::mt19937 rng(1600 + GetParam());
  const FlatSetup s = randomFlatSetup(rng, GetParam());
  ASSERT_FALSE(s.frames.empty());
  checkWrenchConstraintHessian(s, rng, "tree " + std::to_string(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, FlatContactWrenchHessian, ::testing::Range(0, 4));

TEST(FlatContactWrenchHessianHumanoid, OneSoleAndBothSoles) {
  std::mt19937 rng(1601);
  checkWrenchConstraintHessian(humanoidSetup(false), rng, "left sole");
  checkWrenchConstraintHessian(humanoidSetup(true), rng, "both soles");
}

}  // namespace
}  // namespace colloco
