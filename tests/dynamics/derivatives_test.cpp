// Analytic derivatives of RNEA, ABA, contact dynamics, frame kinematics and the centre of mass
// against central finite differences on random trees and states.
//
// Reference: the fourth-order central difference f'(x) ≈ (8 (f(x+h) − f(x−h)) − (f(x+2h) −
// f(x−2h))) / 12h, with truncation error h⁴/30 |f⁽⁵⁾| and round-off about ε |f| / h.
// Tolerance: max |analytic − reference| / max(1, max |reference|) < 1e-7. With h = 5e-5 and
// ε = 2.2e-16 both error terms are ~1e-11 for functions of order one. Forward dynamics of random
// light trees at |q|, |v| <= 2 is far from that: |q̈| and its higher derivatives reach 10³..10⁵
// times the first derivative, and the worst case observed is 1.4e-8 (ABA, a 10-link floating
// tree), where the error scales like h⁴ when h changes (2e-7 at h = 1e-4, 1.7e-5 at 3e-4), i.e.
// it is the reference's truncation, not the analytic derivative. Typical errors are 1e-11..1e-9.
// The plain central difference with h = 1e-6 is worse here (4e-7 in the same case). Any wrong
// term in an analytic derivative (a missing cross product, a wrong sign) shows as an error of
// order one.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "support/alloc_counter.hpp"
#include "support/jacobian_check.hpp"
#include "support/mujoco_reference.hpp"
#include "support/random_tree.hpp"

namespace colloco {
namespace {

constexpr double kStep = 5e-5;
constexpr double kTolerance = 1e-7;

/// Fourth-order central-difference Jacobian of f: R^n → R^m at x:
/// f'(x) by the fourth-order central difference with step kStep.
MatX centralDifference(const std::function<VecX(const VecX&)>& f, const VecX& x) {
  return test::fourthOrderDifference(f, x, kStep);
}

// Random tree number `index` (test::numberedRandomTree) with a frame off the origin of the last
// body, besides the links merged as frames.
Model randomModel(std::mt19937& rng, int index) {
  Model model = test::numberedRandomTree(rng, index);
  model.addFrame("tip", model.bodyName.back(), SE3(Mat3::Identity(), Vec3(0.1, -0.05, 0.2)));
  return model;
}

class Derivatives : public ::testing::TestWithParam<int> {};

TEST_P(Derivatives, RneaMatchesFiniteDifferences) {
  std::mt19937 rng(100 + GetParam());
  const Model model = randomModel(rng, GetParam());
  const int n = model.nv;
  Data data(model), fdData(model);
  DerivativeData ddata(model);
  for (int trial = 0; trial < 3; ++trial) {
    const VecX q = test::randomVector(rng, n, -2, 2);
    const VecX v = test::randomVector(rng, n, -2, 2);
    const VecX a = test::randomVector(rng, n, -2, 2);
    std::vector<Vec6> fext(n);
    for (auto& f : fext) f = test::randomVector(rng, 6, -2, 2);
    const std::vector<Vec6>* fe = trial == 0 ? nullptr : &fext;
    rneaDerivatives(model, data, ddata, q, v, a, fe);
    EXPECT_LT((data.tau - rnea(model, fdData, q, v, a, fe)).norm(), 1e-10 * (1 + data.tau.norm()));
    const MatX dq =
        centralDifference([&](const VecX& x) { return rnea(model, fdData, x, v, a, fe); }, q);
    const MatX dv =
        centralDifference([&](const VecX& x) { return rnea(model, fdData, q, x, a, fe); }, v);
    EXPECT_LT(test::relativeError(ddata.dtau_dq, dq), kTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(ddata.dtau_dv, dv), kTolerance) << "trial " << trial;
    crba(model, fdData, q);
    EXPECT_LT(test::relativeError(data.M, fdData.M), 1e-12);
  }
}

TEST_P(Derivatives, AbaMatchesFiniteDifferences) {
  std::mt19937 rng(200 + GetParam());
  const Model model = randomModel(rng, GetParam());
  const int n = model.nv;
  Data data(model), fdData(model);
  DerivativeData ddata(model);
  for (int trial = 0; trial < 3; ++trial) {
    const VecX q = test::randomVector(rng, n, -2, 2);
    const VecX v = test::randomVector(rng, n, -2, 2);
    const VecX tau = test::randomVector(rng, n, -5, 5);
    std::vector<Vec6> fext(n);
    for (auto& f : fext) f = test::randomVector(rng, 6, -2, 2);
    const std::vector<Vec6>* fe = trial == 0 ? nullptr : &fext;
    abaDerivatives(model, data, ddata, q, v, tau, fe);
    // q̈ through the LᵀDL factor of M, against ABA: two algorithms, equal to round-off times the
    // condition of M (up to 1e4 for these light random links)
    EXPECT_LT((data.qdd - aba(model, fdData, q, v, tau, fe)).norm(), 1e-10 * (1 + data.qdd.norm()));
    auto qdd = [&](const VecX& x, const VecX& y, const VecX& z) {
      return VecX(aba(model, fdData, x, y, z, fe));
    };
    const MatX dq = centralDifference([&](const VecX& x) { return qdd(x, v, tau); }, q);
    const MatX dv = centralDifference([&](const VecX& x) { return qdd(q, x, tau); }, v);
    const MatX dtau = centralDifference([&](const VecX& x) { return qdd(q, v, x); }, tau);
    EXPECT_LT(test::relativeError(ddata.dqdd_dq, dq), kTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(ddata.dqdd_dv, dv), kTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(ddata.dqdd_dtau, dtau), kTolerance) << "trial " << trial;
    // M⁻¹ is exact up to round-off: compare with the inverse of CRBA's M
    crba(model, fdData, q);
    const MatX Minv = fdData.M.inverse();
    EXPECT_LT(test::relativeError(ddata.dqdd_dtau, Minv), 1e-9);
  }
}

TEST_P(Derivatives, FrameKinematicsMatchFiniteDifferences) {
  std::mt19937 rng(300 + GetParam());
  const Model model = randomModel(rng, GetParam());
  const int n = model.nv;
  Data data(model), fdData(model);
  DerivativeData ddata(model);
  const VecX q = test::randomVector(rng, n, -2, 2);
  const VecX v = test::randomVector(rng, n, -2, 2);
  const VecX a = test::randomVector(rng, n, -2, 2);
  kinematicsDerivatives(model, data, ddata, q, v, a);
  MatX dvq(6, n), dvv(6, n), daq(6, n), dav(6, n), daa(6, n), J(6, n);
  for (int frame = 0; frame < static_cast<int>(model.frames.size()); ++frame) {
    frameVelocityDerivatives(model, data, ddata, frame, dvq, dvv);
    frameAccelerationDerivatives(model, data, ddata, frame, daq, dav, daa);
    auto vel = [&](const VecX& x, const VecX& y) {
      forwardKinematics(model, fdData, x, y);
      return VecX(frameVelocity(model, fdData, frame));
    };
    auto acc = [&](const VecX& x, const VecX& y, const VecX& z) {
      forwardKinematics(model, fdData, x, y, z);
      return VecX(frameClassicalAcceleration(model, fdData, frame));
    };
    EXPECT_LT(
        test::relativeError(dvq, centralDifference([&](const VecX& x) { return vel(x, v); }, q)),
        kTolerance)
        << model.frames[frame].name;
    EXPECT_LT(
        test::relativeError(daq, centralDifference([&](const VecX& x) { return acc(x, v, a); }, q)),
        kTolerance)
        << model.frames[frame].name;
    EXPECT_LT(
        test::relativeError(dav, centralDifference([&](const VecX& x) { return acc(q, x, a); }, v)),
        kTolerance)
        << model.frames[frame].name;
    // position: ∂p/∂q is the point Jacobian (linear rows of the frame Jacobian)
    auto position = [&](const VecX& x) {
      forwardKinematics(model, fdData, x);
      return VecX(framePlacement(model, fdData, frame).p);
    };
    const MatX dp = centralDifference(position, q);
    forwardKinematics(model, fdData, q);
    frameJacobian(model, fdData, frame, J);
    EXPECT_LT(test::relativeError(J.bottomRows(3), dp), kTolerance) << model.frames[frame].name;
    EXPECT_LT(test::relativeError(dvv, J), 1e-14);
    EXPECT_LT(test::relativeError(daa, J), 1e-14);
  }
  // centre-of-mass velocity ċ = Jcom(q) v
  MatX dcq(3, n), dcv(3, n), Jcom(3, n);
  centerOfMassVelocityDerivatives(model, data, ddata, dcq, dcv);
  auto comVelocity = [&](const VecX& x) {
    forwardKinematics(model, fdData, x);
    centerOfMassJacobian(model, fdData, Jcom);
    return VecX(Jcom * v);
  };
  EXPECT_LT(test::relativeError(dcq, centralDifference(comVelocity, q)), kTolerance);
  auto comPosition = [&](const VecX& x) {
    forwardKinematics(model, fdData, x);
    centerOfMass(model, fdData);
    return VecX(fdData.com);
  };
  const MatX dc = centralDifference(comPosition, q);
  forwardKinematics(model, fdData, q);
  centerOfMassJacobian(model, fdData, Jcom);
  EXPECT_LT(test::relativeError(dcv, Jcom), 1e-14);
  EXPECT_LT(test::relativeError(Jcom, dc), kTolerance);
}

// A floating tree with one contact on each of up to two leaves on different branches.
Model contactModel(std::mt19937& rng, int index, std::vector<int>& contacts) {
  test::RandomTreeOptions opt;
  opt.links = 8 + (index * 5) % 20;
  opt.fixedFraction = 0.0;
  Model model = loadUrdfString(test::randomTreeUrdf(rng, opt), {true});
  for (int i = model.nbodies - 1; i >= 6 && contacts.size() < 2; --i) {
    if (!model.children[i].empty()) continue;
    bool independent = true;
    for (int c : contacts) independent &= !model.isAncestor(i, model.frames[c].body);
    if (!independent) continue;
    contacts.push_back(model.addFrame("contact" + std::to_string(i), model.bodyName[i],
                                      SE3(Mat3::Identity(), Vec3(0.05, -0.02, -0.1))));
  }
  return model;
}

TEST_P(Derivatives, ContactDynamicsMatchesFiniteDifferences) {
  std::mt19937 rng(400 + GetParam());
  std::vector<int> contacts;
  const Model model = contactModel(rng, GetParam(), contacts);
  ASSERT_FALSE(contacts.empty());
  const int n = model.nv;
  const int m = 3 * static_cast<int>(contacts.size());
  Data data(model), fdData(model);
  ContactData cdata(model, contacts), fdContact(model, contacts);
  DerivativeData ddata(model);
  ContactDerivativeData cd(model, cdata);
  for (int trial = 0; trial < 3; ++trial) {
    const VecX q = test::randomVector(rng, n, -1, 1);
    const VecX v = test::randomVector(rng, n, -1, 1);
    const VecX tau = test::randomVector(rng, n, -3, 3);
    contactDynamicsDerivatives(model, data, cdata, ddata, cd, q, v, tau);
    // the stacked output [q̈; f] of contact dynamics
    auto solve = [&](const VecX& x, const VecX& y, const VecX& z) {
      contactDynamics(model, fdData, fdContact, x, y, z);
      VecX out(n + m);
      out << fdData.qdd, fdContact.force;
      return out;
    };
    const MatX dq = centralDifference([&](const VecX& x) { return solve(x, v, tau); }, q);
    const MatX dv = centralDifference([&](const VecX& x) { return solve(q, x, tau); }, v);
    const MatX dtau = centralDifference([&](const VecX& x) { return solve(q, v, x); }, tau);
    EXPECT_LT(test::relativeError(cd.dqdd_dq, dq.topRows(n)), kTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(cd.dqdd_dv, dv.topRows(n)), kTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(cd.dqdd_dtau, dtau.topRows(n)), kTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(cd.df_dq, dq.bottomRows(m)), kTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(cd.df_dv, dv.bottomRows(m)), kTolerance) << "trial " << trial;
    EXPECT_LT(test::relativeError(cd.df_dtau, dtau.bottomRows(m)), kTolerance) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, Derivatives, ::testing::Range(0, 12));

TEST(DerivativesAllocation, DerivativeCallsDoNotAllocate) {
  std::mt19937 rng(11);
  std::vector<int> contacts;
  const Model model = contactModel(rng, 3, contacts);
  const int n = model.nv;
  Data data(model);
  DerivativeData ddata(model);
  ContactData cdata(model, contacts);
  ContactDerivativeData cd(model, cdata);
  const VecX q = test::randomVector(rng, n, -1, 1);
  const VecX v = test::randomVector(rng, n, -1, 1);
  const VecX tau = test::randomVector(rng, n, -1, 1);
  std::vector<Vec6> fext(n, Vec6::Constant(0.1));
  MatX A(6, n), B(6, n), C(6, n), D(3, n), E(3, n);
  test::AllocationGuard guard;
  rneaDerivatives(model, data, ddata, q, v, tau);
  rneaDerivatives(model, data, ddata, q, v, tau, &fext);
  abaDerivatives(model, data, ddata, q, v, tau);
  abaDerivatives(model, data, ddata, q, v, tau, &fext);
  kinematicsDerivatives(model, data, ddata, q, v, tau);
  frameVelocityDerivatives(model, data, ddata, contacts[0], A, B);
  frameAccelerationDerivatives(model, data, ddata, contacts[0], A, B, C);
  centerOfMassVelocityDerivatives(model, data, ddata, D, E);
  contactDynamicsDerivatives(model, data, cdata, ddata, cd, q, v, tau);
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace colloco
