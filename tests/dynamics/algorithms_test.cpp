// ABA, RNEA, CRBA, kinematics and contact dynamics against closed forms and identities.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "support/alloc_counter.hpp"
#include "support/random_tree.hpp"

namespace colloco {
namespace {

// Two links hanging along −z from hinges about y: link k has mass m_k, centre of mass c_k below
// its joint, inertia I_k about y at the centre of mass; the knee is l1 below the hip.
constexpr double m1 = 2.0, m2 = 1.5, c1 = 0.3, c2 = 0.25, l1 = 0.6, I1 = 0.05, I2 = 0.03;

std::string doublePendulumUrdf() {
  auto link = [](const char* name, double m, double c, double I) {
    return std::string("<link name=\"") + name + "\"><inertial><origin xyz=\"0 0 " +
           std::to_string(-c) + "\"/><mass value=\"" + std::to_string(m) + "\"/><inertia ixx=\"" +
           std::to_string(I) + "\" iyy=\"" + std::to_string(I) +
           "\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>";
  };
  return "<robot name=\"dp\"><link name=\"base\"/>" + link("upper", m1, c1, I1) +
         link("lower", m2, c2, I2) +
         "<joint name=\"hip\" type=\"continuous\"><parent link=\"base\"/><child link=\"upper\"/>"
         "<axis xyz=\"0 1 0\"/></joint>"
         "<joint name=\"knee\" type=\"continuous\"><parent link=\"upper\"/><child link=\"lower\"/>"
         "<origin xyz=\"0 0 " +
         std::to_string(-l1) + "\"/><axis xyz=\"0 1 0\"/></joint></robot>";
}

TEST(ClosedForm, PendulumAcceleration) {
  const Model model = loadUrdfString(
      "<robot name=\"p\"><link name=\"base\"/><link name=\"bob\"><inertial><origin xyz=\"0 0 "
      "-0.5\"/><mass value=\"2\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" "
      "ixz=\"0\" iyz=\"0\"/></inertial></link><joint name=\"swing\" type=\"continuous\"><parent "
      "link=\"base\"/><child link=\"bob\"/><axis xyz=\"0 1 0\"/></joint></robot>");
  Data data(model);
  for (double q : {0.0, 0.3, -1.2, 2.5}) {
    VecX qv(1), v(1), tau(1);
    qv << q;
    v << 0.7;
    tau << 0.4;
    // θ about +y moves the bob towards +x: gravity torque is −m g l sin θ
    const double expected = (0.4 - 2.0 * 9.81 * 0.5 * std::sin(q)) / (0.01 + 2.0 * 0.25);
    EXPECT_NEAR(aba(model, data, qv, v, tau)[0], expected, 1e-12);
  }
}

TEST(ClosedForm, DoublePendulumMassMatrixAndBias) {
  const Model model = loadUrdfString(doublePendulumUrdf());
  Data data(model);
  ASSERT_EQ(model.nv, 2);
  const double g = 9.81;
  for (double q1 : {0.0, 0.4, -2.0}) {
    for (double q2 : {0.0, 1.1, -0.7}) {
      VecX q(2), v(2);
      q << q1, q2;
      v << 0.8, -1.3;
      crba(model, data, q);
      const double M11 =
          I1 + I2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * std::cos(q2));
      const double M12 = I2 + m2 * (c2 * c2 + l1 * c2 * std::cos(q2));
      const double M22 = I2 + m2 * c2 * c2;
      EXPECT_NEAR(data.M(0, 0), M11, 1e-12);
      EXPECT_NEAR(data.M(0, 1), M12, 1e-12);
      EXPECT_NEAR(data.M(1, 0), M12, 1e-12);
      EXPECT_NEAR(data.M(1, 1), M22, 1e-12);
      // Coriolis (h = m2 l1 c2 sin q2) and gravity terms of the planar double pendulum
      const double h = m2 * l1 * c2 * std::sin(q2);
      const double b1 = -h * (2 * v[0] * v[1] + v[1] * v[1]) +
                        g * ((m1 * c1 + m2 * l1) * std::sin(q1) + m2 * c2 * std::sin(q1 + q2));
      const double b2 = h * v[0] * v[0] + g * m2 * c2 * std::sin(q1 + q2);
      nonLinearEffects(model, data, q, v);
      EXPECT_NEAR(data.nle[0], b1, 1e-12);
      EXPECT_NEAR(data.nle[1], b2, 1e-12);
    }
  }
}

class RandomTrees : public ::testing::TestWithParam<int> {};

TEST_P(RandomTrees, Identities) {
  std::mt19937 rng(1000 + GetParam());
  test::RandomTreeOptions opt;
  opt.links = 5 + GetParam() % 26;
  const Model model = loadUrdfString(test::randomTreeUrdf(rng, opt), {GetParam() % 2 == 1});
  Data data(model);
  const int n = model.nv;
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = test::randomVector(rng, n, -2, 2);
    const VecX v = test::randomVector(rng, n, -2, 2);
    const VecX tau = test::randomVector(rng, n, -5, 5);
    const VecX qdd = aba(model, data, q, v, tau);
    // rnea(q, v, aba(q, v, τ)) = τ
    EXPECT_LT((rnea(model, data, q, v, qdd) - tau).norm(), 1e-9 * (1 + tau.norm()));
    // ABA equals CRBA + Cholesky solve, and the tree-sparse LᵀDL solve agrees with Eigen's LLT
    crba(model, data, q);
    const MatX M = data.M;
    EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
    Eigen::LLT<MatX> llt(M);
    ASSERT_EQ(llt.info(), Eigen::Success) << "M not positive definite";
    const VecX nle = nonLinearEffects(model, data, q, v);
    const VecX qddCrba = llt.solve(tau - nle);
    EXPECT_LT((qddCrba - qdd).norm(), 1e-8 * (1 + qdd.norm()));
    choleskyFactor(model, data);
    VecX x = tau - nle;
    choleskySolve(model, data, x);
    EXPECT_LT((x - qddCrba).norm(), 1e-8 * (1 + qdd.norm()));
    // the bias is rnea at zero acceleration
    EXPECT_LT((rnea(model, data, q, v, VecX::Zero(n)) - nle).norm(), 1e-12 * (1 + nle.norm()));
    // external forces: ABA and RNEA agree with the same fext
    std::vector<Vec6> fext(n);
    for (auto& f : fext) f = test::randomVector(rng, 6, -3, 3);
    const VecX qddExt = aba(model, data, q, v, tau, &fext);
    EXPECT_LT((rnea(model, data, q, v, qddExt, &fext) - tau).norm(), 1e-9 * (1 + tau.norm()));
  }
}

TEST_P(RandomTrees, FrameKinematicsMatchFiniteDifferences) {
  std::mt19937 rng(2000 + GetParam());
  test::RandomTreeOptions opt;
  opt.links = 4 + GetParam() % 12;
  const Model model = loadUrdfString(test::randomTreeUrdf(rng, opt), {GetParam() % 2 == 0});
  Data data(model);
  const int n = model.nv;
  const VecX q = test::randomVector(rng, n, -1.5, 1.5);
  const VecX v = test::randomVector(rng, n, -1.5, 1.5);
  const VecX a = test::randomVector(rng, n, -1.5, 1.5);
  MatX J(6, n);
  // central differences along a path q(t) = q + t v + t²/2 a: error O(h²) ≈ 1e-8 for h = 1e-4
  const double h = 1e-4;
  for (int frame = 0; frame < static_cast<int>(model.frames.size()); ++frame) {
    auto position = [&](double t) {
      forwardKinematics(model, data, q + t * v + 0.5 * t * t * a);
      return Vec3(framePlacement(model, data, frame).p);
    };
    const Vec3 p0 = position(0), pp = position(h), pm = position(-h);
    const Vec3 velFd = (pp - pm) / (2 * h);
    const Vec3 accFd = (pp - 2 * p0 + pm) / (h * h);
    forwardKinematics(model, data, q, v, a);
    frameJacobian(model, data, frame, J);
    const Vec6 vel = frameVelocity(model, data, frame);
    const Vec6 acc = frameClassicalAcceleration(model, data, frame);
    EXPECT_LT((vel.tail<3>() - velFd).norm(), 1e-6);
    EXPECT_LT((acc.tail<3>() - accFd).norm(), 1e-4);  // second difference: error O(h²) + ε/h²
    EXPECT_LT((J * v - vel).norm(), 1e-12 * (1 + vel.norm()));
  }
  // centre of mass Jacobian
  MatX Jcom(3, n);
  forwardKinematics(model, data, q);
  centerOfMassJacobian(model, data, Jcom);
  auto com = [&](double t) {
    forwardKinematics(model, data, q + t * v);
    centerOfMass(model, data);
    return Vec3(data.com);
  };
  EXPECT_LT((Jcom * v - (com(h) - com(-h)) / (2 * h)).norm(), 1e-7);
}

TEST_P(RandomTrees, ContactDynamicsSatisfiesConstraints) {
  std::mt19937 rng(3000 + GetParam());
  test::RandomTreeOptions opt;
  opt.links = 8 + GetParam() % 20;
  opt.fixedFraction = 0.0;
  Model model = loadUrdfString(test::randomTreeUrdf(rng, opt), {true});
  // one contact on each of two leaves of different branches, when they exist
  std::vector<int> contacts;
  for (int i = model.nbodies - 1; i >= 6 && contacts.size() < 2; --i) {
    if (!model.children[i].empty()) continue;
    bool independent = true;
    for (int c : contacts) independent &= !model.isAncestor(i, model.frames[c].body);
    if (!independent) continue;
    contacts.push_back(model.addFrame("contact" + std::to_string(i), model.bodyName[i],
                                      SE3(Mat3::Identity(), Vec3(0.05, -0.02, -0.1))));
  }
  ASSERT_FALSE(contacts.empty());
  Data data(model);
  ContactData cdata(model, contacts);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = test::randomVector(rng, model.nv, -1, 1);
    const VecX v = test::randomVector(rng, model.nv, -1, 1);
    const VecX tau = test::randomVector(rng, model.nv, -3, 3);
    contactDynamics(model, data, cdata, q, v, tau);
    const VecX qdd = data.qdd;
    const VecX f = cdata.force;
    // contact points do not accelerate: J q̈ + J̇ v = 0
    forwardKinematics(model, data, q, v, qdd);
    for (size_t c = 0; c < contacts.size(); ++c) {
      EXPECT_LT(frameClassicalAcceleration(model, data, contacts[c]).tail<3>().norm(),
                1e-8 * (1 + qdd.norm()));
    }
    // equations of motion with the contact forces as external point forces
    std::vector<Vec6> fext(model.nv, Vec6::Zero());
    forwardKinematics(model, data, q);
    for (size_t c = 0; c < contacts.size(); ++c) {
      const int body = model.frames[contacts[c]].body;
      fext[body] += pointForceOnBody(model, data, contacts[c], f.segment<3>(3 * c));
    }
    EXPECT_LT((rnea(model, data, q, v, qdd, &fext) - tau).norm(), 1e-8 * (1 + f.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(Trees, RandomTrees, ::testing::Range(0, 20));

TEST(Allocation, AlgorithmsDoNotAllocate) {
  std::mt19937 rng(7);
  test::RandomTreeOptions opt;
  opt.links = 25;
  opt.fixedFraction = 0.0;
  Model model = loadUrdfString(test::randomTreeUrdf(rng, opt), {true});
  const int foot = model.addFrame("foot", model.bodyName.back(), SE3());
  Data data(model);
  ContactData cdata(model, {foot});
  const VecX q = test::randomVector(rng, model.nv, -1, 1);
  const VecX v = test::randomVector(rng, model.nv, -1, 1);
  const VecX tau = test::randomVector(rng, model.nv, -1, 1);
  std::vector<Vec6> fext(model.nv, Vec6::Constant(0.1));
  MatX J(6, model.nv), J3(3, model.nv);
  test::AllocationGuard guard;
  aba(model, data, q, v, tau);
  aba(model, data, q, v, tau, &fext);
  rnea(model, data, q, v, tau);
  rnea(model, data, q, v, tau, &fext);
  nonLinearEffects(model, data, q, v);
  crba(model, data, q);
  choleskyFactor(model, data);
  choleskySolve(model, data, data.tmp);
  forwardKinematics(model, data, q, v, tau);
  updateFramePlacements(model, data);
  frameJacobian(model, data, foot, J);
  framePointJacobian(model, data, foot, J3);
  centerOfMassJacobian(model, data, J3);
  contactDynamics(model, data, cdata, q, v, tau);
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace colloco
