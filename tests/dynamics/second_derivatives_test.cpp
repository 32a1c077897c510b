// Second derivatives of the dynamics (rneaWeightedHessian, forwardDynamicsWeightedHessian) against
// central differences of the analytic first derivatives (rneaDerivatives, abaDerivatives) on
// random trees, fixed and floating, 3 to 30 links, at random states.
//
// Reference: the fourth-order central difference g'(x) ≈ (8 (g(x+h) − g(x−h)) − (g(x+2h) −
// g(x−2h))) / 12h of the exact gradient g (λᵀ ∂τ/∂(q, v), λᵀ M, wᵀ ∂q̈/∂(q, v, τ)): truncation
// h⁴/30 |g⁽⁵⁾| and round-off about ε |g| / h. With h = 5e-5 and ε = 2.2e-16 both are ~1e-11 for
// functions of order one, so the analytic Hessians of inverse dynamics must agree to 1e-7 relative
// (max |difference| / max(1, max |reference|)), as the first derivatives do in
// derivatives_test.cpp. Forward dynamics of these light random links has much larger higher
// derivatives: Hessian entries reach 4e10 (tree 11, nearly singular M), and there the error at
// h = 5e-5 is 1.1e-6 and grows like h⁴ (1.8e-5 at h = 1e-4), i.e. it is the reference's
// truncation. Its reference uses h = 2.5e-5 (worst observed 1e-7, round-off ε/h ~1e-11 still far
// below) and the bound 1e-6. A wrong term (a missing cross product, a wrong sign) is an error of
// order one, and the negative tests show that a perturbation of a single entry or a changed body
// mass exceeds the bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <utility>

#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/second_derivatives.hpp"
#include "support/alloc_counter.hpp"
#include "support/jacobian_check.hpp"
#include "support/mujoco_reference.hpp"
#include "support/random_tree.hpp"
#include "support/urdf_parts.hpp"

namespace colloco {
namespace {

constexpr double kInverseStep = 5e-5;
constexpr double kForwardStep = 2.5e-5;
constexpr double kInverseTolerance = 1e-7;
constexpr double kForwardTolerance = 1e-6;
constexpr double kSymmetryTolerance = 1e-9;

/// Fourth-order central-difference Jacobian of g: R^n → R^m at x.
MatX centralDifference(const std::function<VecX(const VecX&)>& g, const VecX& x,
                       double h = kInverseStep) {
  return test::fourthOrderDifference(g, x, h);
}

Model randomModel(std::mt19937& rng, int index) {
  return test::numberedRandomTree(rng, index);
}

std::vector<Vec6> randomForces(std::mt19937& rng, int n) {
  std::vector<Vec6> fext(n);
  for (auto& f : fext) f = test::randomVector(rng, 6, -2, 2);
  return fext;
}

// The weighted gradient wᵀ [∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ] (dim 3 nv) from abaDerivatives.
VecX weightedForwardGradient(const Model& model, Data& data, DerivativeData& ddata, const VecX& q,
                             const VecX& v, const VecX& tau, const VecX& w,
                             const std::vector<Vec6>* fext) {
  const int n = model.nv;
  abaDerivatives(model, data, ddata, q, v, tau, fext);
  VecX g(3 * n);
  g.segment(0, n) = ddata.dqdd_dq.transpose() * w;
  g.segment(n, n) = ddata.dqdd_dv.transpose() * w;
  g.segment(2 * n, n) = ddata.dqdd_dtau.transpose() * w;
  return g;
}

MatX forwardReference(const Model& model, const VecX& q, const VecX& v, const VecX& tau,
                      const VecX& w, const std::vector<Vec6>* fext) {
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  VecX z(3 * n);
  z << q, v, tau;
  return centralDifference(
      [&](const VecX& x) {
        return weightedForwardGradient(model, data, ddata, x.segment(0, n), x.segment(n, n),
                                       x.segment(2 * n, n), w, fext);
      },
      z, kForwardStep);
}

double asymmetry(const MatX& H) {
  return (H - H.transpose()).cwiseAbs().maxCoeff() / std::max(1.0, H.cwiseAbs().maxCoeff());
}

class SecondDerivatives : public ::testing::TestWithParam<int> {};

TEST_P(SecondDerivatives, RneaHessianMatchesDifferencesOfFirstDerivatives) {
  std::mt19937 rng(500 + GetParam());
  const Model model = randomModel(rng, GetParam());
  const int n = model.nv;
  Data data(model), fdData(model);
  DerivativeData fd(model);
  SecondDerivativeData d2(model);
  for (int trial = 0; trial < 3; ++trial) {
    const VecX q = test::randomVector(rng, n, -2, 2);
    const VecX v = test::randomVector(rng, n, -2, 2);
    const VecX a = test::randomVector(rng, n, -2, 2);
    const VecX lambda = test::randomVector(rng, n, -1, 1);
    const std::vector<Vec6> fext = randomForces(rng, n);
    const std::vector<Vec6>* fe = trial == 0 ? nullptr : &fext;
    rneaWeightedHessian(model, data, d2, q, v, a, lambda, fe);
    // the gradient of the adjoint sweep equals the analytic first derivatives (exact both)
    rneaDerivatives(model, fdData, fd, q, v, a, fe);
    EXPECT_LT(test::relativeError(d2.phi_q, fd.dtau_dq.transpose() * lambda), 1e-11);
    EXPECT_LT(test::relativeError(d2.phi_v, fd.dtau_dv.transpose() * lambda), 1e-11);
    EXPECT_LT(test::relativeError(d2.phi_a, fdData.M * lambda), 1e-11);
    // the Hessian blocks against differences of the analytic gradients
    auto gq = [&](const VecX& x, const VecX& y, const VecX& z) {
      rneaDerivatives(model, fdData, fd, x, y, z, fe);
      return VecX(fd.dtau_dq.transpose() * lambda);
    };
    auto gv = [&](const VecX& x, const VecX& y) {
      rneaDerivatives(model, fdData, fd, x, y, a, fe);
      return VecX(fd.dtau_dv.transpose() * lambda);
    };
    auto ga = [&](const VecX& x) { return VecX(crba(model, fdData, x) * lambda); };
    const MatX gq_q = centralDifference([&](const VecX& x) { return gq(x, v, a); }, q);
    const MatX gq_v = centralDifference([&](const VecX& x) { return gq(q, x, a); }, v);
    const MatX gq_a = centralDifference([&](const VecX& x) { return gq(q, v, x); }, a);
    const MatX gv_q = centralDifference([&](const VecX& x) { return gv(x, v); }, q);
    const MatX gv_v = centralDifference([&](const VecX& x) { return gv(q, x); }, v);
    const MatX ga_q = centralDifference(ga, q);
    EXPECT_LT(test::relativeError(d2.phi_qq, gq_q), kInverseTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(d2.phi_qv, gq_v), kInverseTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(d2.phi_qv.transpose(), gv_q), kInverseTolerance)
        << "trial " << trial;
    EXPECT_LT(test::relativeError(d2.phi_vv, gv_v), kInverseTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(d2.phi_qa, gq_a), kInverseTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(d2.phi_qa.transpose(), ga_q), kInverseTolerance)
        << "trial " << trial;
    EXPECT_LT(asymmetry(d2.phi_qq), kSymmetryTolerance) << "trial " << trial;
    EXPECT_LT(asymmetry(d2.phi_vv), kSymmetryTolerance) << "trial " << trial;
  }
}

TEST_P(SecondDerivatives, ForwardDynamicsHessianMatchesDifferencesOfFirstDerivatives) {
  std::mt19937 rng(600 + GetParam());
  const Model model = randomModel(rng, GetParam());
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  SecondDerivativeData d2(model);
  MatX H(3 * n, 3 * n);
  for (int trial = 0; trial < 3; ++trial) {
    const VecX q = test::randomVector(rng, n, -2, 2);
    const VecX v = test::randomVector(rng, n, -2, 2);
    const VecX tau = test::randomVector(rng, n, -5, 5);
    const VecX w = test::randomVector(rng, n, -1, 1);
    const std::vector<Vec6> fext = randomForces(rng, n);
    const std::vector<Vec6>* fe = trial == 0 ? nullptr : &fext;
    forwardDynamicsWeightedHessian(model, data, ddata, d2, q, v, tau, w, H, fe);
    const MatX reference = forwardReference(model, q, v, tau, w, fe);
    EXPECT_LT(test::relativeError(H, reference), kForwardTolerance) << "trial " << trial;
    EXPECT_LT(asymmetry(H), kSymmetryTolerance) << "trial " << trial;
    // the v–τ and τ–τ blocks vanish: q̈ is affine in τ and ∂q̈/∂τ = M⁻¹(q) has no v
    EXPECT_EQ(H.bottomRightCorner(n, n).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(H.block(n, 2 * n, n, n).cwiseAbs().maxCoeff(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, SecondDerivatives, ::testing::Range(0, 12));

// The checks can fail: one perturbed entry, or a Hessian of a model with one body 5 % heavier,
// exceeds the bounds.
TEST(SecondDerivativesChecks, PerturbedEntryOrChangedModelFails) {
  std::mt19937 rng(77);
  const Model model = randomModel(rng, 5);  // floating
  const int n = model.nv;
  Model heavier = model;
  heavier.inertia[n - 1].mass *= 1.05;
  heavier.inertia[n - 1].inertiaCom *= 1.05;
  const VecX q = test::randomVector(rng, n, -2, 2);
  const VecX v = test::randomVector(rng, n, -2, 2);
  const VecX tau = test::randomVector(rng, n, -5, 5);
  const VecX w = test::randomVector(rng, n, -1, 1);
  const MatX reference = forwardReference(model, q, v, tau, w, nullptr);

  Data data(model);
  DerivativeData ddata(model);
  SecondDerivativeData d2(model);
  MatX H(3 * n, 3 * n);
  forwardDynamicsWeightedHessian(model, data, ddata, d2, q, v, tau, w, H);
  ASSERT_LT(test::relativeError(H, reference), kForwardTolerance);
  MatX perturbed = H;
  perturbed(1, n + 2) += 1e-4 * std::max(1.0, reference.cwiseAbs().maxCoeff());
  EXPECT_GT(test::relativeError(perturbed, reference), kForwardTolerance);
  perturbed = H;
  perturbed(n + 2, 1) += 1e-4 * std::max(1.0, H.cwiseAbs().maxCoeff());
  EXPECT_GT(asymmetry(perturbed), kSymmetryTolerance);

  Data hData(heavier);
  DerivativeData hd(heavier);
  SecondDerivativeData hd2(heavier);
  MatX Hh(3 * n, 3 * n);
  forwardDynamicsWeightedHessian(heavier, hData, hd, hd2, q, v, tau, w, Hh);
  EXPECT_GT(test::relativeError(Hh, reference), kForwardTolerance);

  // inverse dynamics: the heavier model's φ_qq against the original model's differences
  const VecX a = test::randomVector(rng, n, -2, 2);
  Data fdData(model);
  DerivativeData fd(model);
  const MatX gq_q = centralDifference(
      [&](const VecX& x) {
        rneaDerivatives(model, fdData, fd, x, v, a);
        return VecX(fd.dtau_dq.transpose() * w);
      },
      q);
  rneaWeightedHessian(model, data, d2, q, v, a, w);
  ASSERT_LT(test::relativeError(d2.phi_qq, gq_q), kInverseTolerance);
  rneaWeightedHessian(heavier, hData, hd2, q, v, a, w);
  EXPECT_GT(test::relativeError(hd2.phi_qq, gq_q), kInverseTolerance);
}

// Fixed base: a massless rail on a prismatic joint (along a rotated axis) carrying a revolute
// arm with a prismatic tip, so that the rail translates the whole model and the tip does not.
std::string railUrdf() {
  return "<robot name=\"rail\"><link name=\"base\"/><link name=\"rail\"/>" +
         test::massiveLink("arm", 0.8, "0.1 0 -0.2") +
         test::massiveLink("tip", 0.3, "0 0.05 -0.1") +
         test::urdfJoint("j_rail", "prismatic", "base", "rail", "0.1 -0.2 0.3", "0.3 -0.5 0.7",
                         "0.6 0 0.8") +
         test::urdfJoint("j_arm", "revolute", "rail", "arm", "0 0.1 0", "0.3 -0.5 0.7", "0 1 0") +
         test::urdfJoint("j_tip", "prismatic", "arm", "tip", "0 0 -0.4", "0.3 -0.5 0.7", "1 0 0") +
         "</robot>";
}

// The leading translations of the whole model (a floating base's x, y, z; a fixed base's rail)
// are set to exact zeros: the result equals the general computation (rootTranslations = 0) to
// round-off, and the differences of the first derivatives. The general path gives the same
// entries only to round-off, and a prismatic joint that moves part of the model (the rail's tip)
// has non-zero entries and is not counted.
TEST(SecondDerivativesChecks, WholeModelTranslationsAreZeroAsInTheGeneralComputation) {
  std::mt19937 rng(41);
  const Model floating = randomModel(rng, 5);
  const Model rail = loadUrdfString(railUrdf(), {false});
  ASSERT_EQ(rail.nv, 3);
  for (const Model* model : {&floating, &rail}) {
    const int n = model->nv;
    const int t = model == &rail ? 1 : 3;
    Data data(*model);
    DerivativeData ddata(*model);
    SecondDerivativeData d2(*model), general(*model);
    EXPECT_EQ(d2.rootTranslations, t);
    general.rootTranslations = 0;
    const VecX q = test::randomVector(rng, n, -2, 2);
    const VecX v = test::randomVector(rng, n, -2, 2);
    const VecX tau = test::randomVector(rng, n, -5, 5);
    const VecX w = test::randomVector(rng, n, -1, 1);
    const std::vector<Vec6> fext = randomForces(rng, model->nbodies);
    MatX H(3 * n, 3 * n), Hg(3 * n, 3 * n);
    forwardDynamicsWeightedHessian(*model, data, ddata, d2, q, v, tau, w, H, &fext);
    forwardDynamicsWeightedHessian(*model, data, ddata, general, q, v, tau, w, Hg, &fext);
    const double scale = std::max(1.0, Hg.cwiseAbs().maxCoeff());
    EXPECT_EQ(H.leftCols(t).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(H.topRows(t).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT(Hg.leftCols(t).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT(test::relativeError(H, Hg), 1e-12);
    EXPECT_LT(test::relativeError(H, forwardReference(*model, q, v, tau, w, &fext)),
              kForwardTolerance);
    // the inverse-dynamics blocks alone; the v–v block is computed as before
    rneaWeightedHessian(*model, data, d2, q, v, tau, w, &fext);
    rneaWeightedHessian(*model, data, general, q, v, tau, w, &fext);
    EXPECT_EQ(d2.phi_qq.leftCols(t).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(d2.phi_qq.topRows(t).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(d2.phi_qv.topRows(t).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(d2.phi_qa.topRows(t).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT(test::relativeError(d2.phi_qq, general.phi_qq), 1e-12);
    EXPECT_LT(test::relativeError(d2.phi_qv, general.phi_qv), 1e-12);
    EXPECT_LT(test::relativeError(d2.phi_qa, general.phi_qa), 1e-12);
    EXPECT_EQ(test::relativeError(d2.phi_vv, general.phi_vv), 0.0);
    if (model == &rail) {
      // the tip's q row and column are not zero: it moves the tip alone
      EXPECT_GT(H.col(2).head(n).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_GT(d2.phi_qa.row(2).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
  // a revolute root joint: nothing translates the whole model
  EXPECT_EQ(SecondDerivativeData(randomModel(rng, 2)).rootTranslations, 0);
}

double blocksError(const SecondDerivativeData& a, const SecondDerivativeData& b) {
  double e = 0.0;
  for (const auto& [x, y] : {std::pair{&a.phi_qq, &b.phi_qq},
                             {&a.phi_qv, &b.phi_qv},
                             {&a.phi_vv, &b.phi_vv},
                             {&a.phi_qa, &b.phi_qa}})
    e = std::max(e, test::relativeError(*x, *y));
  e = std::max(e, test::relativeError(a.phi_q, b.phi_q));
  e = std::max(e, test::relativeError(a.phi_v, b.phi_v));
  return std::max(e, test::relativeError(a.phi_a, b.phi_a));
}

// rneaWeightedHessian with the kinematics of rneaDerivatives at the same q and v (another a and
// other external forces) gives the blocks and gradient of the plain call to round-off, fixed and
// floating; with kinematics at another v it does not.
TEST(SecondDerivativesChecks, FirstDerivativeKinematicsGiveTheSameHessian) {
  std::mt19937 rng(19);
  for (int index : {0, 3, 5, 7}) {
    const Model model = randomModel(rng, index);
    const int n = model.nv;
    ASSERT_GE(n, 3) << "tree " << index;  // with one coordinate B_i multiplies only S × S = 0
    Data data(model);
    DerivativeData ddata(model);
    SecondDerivativeData plain(model), reused(model);
    const VecX q = test::randomVector(rng, n, -2, 2);
    const VecX v = test::randomVector(rng, n, -2, 2);
    const VecX a = test::randomVector(rng, n, -2, 2);
    const VecX lambda = test::randomVector(rng, n, -1, 1);
    const std::vector<Vec6> fext = randomForces(rng, model.nbodies);
    rneaWeightedHessian(model, data, plain, q, v, a, lambda, &fext);
    rneaDerivatives(model, data, ddata, q, v, test::randomVector(rng, n, -2, 2));
    rneaWeightedHessian(model, data, ddata, reused, q, v, a, lambda, &fext);
    EXPECT_LT(blocksError(reused, plain), 1e-12) << "tree " << index;
    rneaDerivatives(model, data, ddata, q, VecX(v + test::randomVector(rng, n, -1, 1)), a);
    rneaWeightedHessian(model, data, ddata, reused, q, v, a, lambda, &fext);
    EXPECT_GT(blocksError(reused, plain), 1e-6) << "tree " << index;
  }
}

TEST(SecondDerivativesChecks, WrongSizeIsRejected) {
  std::mt19937 rng(3);
  const Model model = randomModel(rng, 2);
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  SecondDerivativeData d2(model);
  MatX H(3 * n, 2 * n);
  const VecX x = VecX::Zero(n);
  EXPECT_THROW(forwardDynamicsWeightedHessian(model, data, ddata, d2, x, x, x, x, H),
               std::invalid_argument);
}

TEST(SecondDerivativesAllocation, CallsDoNotAllocate) {
  std::mt19937 rng(12);
  const Model model = randomModel(rng, 7);
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  SecondDerivativeData d2(model);
  MatX H(3 * n, 3 * n);
  const VecX q = test::randomVector(rng, n, -1, 1);
  const VecX v = test::randomVector(rng, n, -1, 1);
  const VecX tau = test::randomVector(rng, n, -1, 1);
  const VecX w = test::randomVector(rng, n, -1, 1);
  const std::vector<Vec6> fext = randomForces(rng, n);
  test::AllocationGuard guard;
  rneaWeightedHessian(model, data, d2, q, v, tau, w);
  rneaWeightedHessian(model, data, d2, q, v, tau, w, &fext);
  rneaDerivatives(model, data, ddata, q, v, tau);
  rneaWeightedHessian(model, data, ddata, d2, q, v, tau, w, &fext);
  forwardDynamicsWeightedHessian(model, data, ddata, d2, q, v, tau, w, H);
  forwardDynamicsWeightedHessian(model, data, ddata, d2, q, v, tau, w, H, &fext);
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace colloco
