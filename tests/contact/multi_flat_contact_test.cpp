// Several flat (6-D) contacts at once, e.g. both soles of the floating humanoid in a double
// support (12 rows on 18 dof): exact Jacobians of q̈ and of the stacked wrenches against central
// differences, both soles held, the wrench constraint of each contact, the one-frame case
// bit-identical to the one-frame algorithm, no allocation, and singular contact sets.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/model/model.hpp"
#include "colloco/model/names.hpp"
#include "colloco/ocp/contact_phase.hpp"
#include "colloco/ocp/flat_contact.hpp"
#include "support/alloc_counter.hpp"
#include "support/jacobian_check.hpp"
#include "support/random_state.hpp"

namespace colloco {
namespace {

std::shared_ptr<const Model> humanoid(bool floatingBase = true) {
  UrdfOptions uo;
  uo.floatingBase = floatingBase;
  return std::make_shared<const Model>(
      loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/humanoid/humanoid.urdf", uo));
}

using test::randomControls;
using test::randomState;

/// τ (dim nv) with the actuated entries u and zeros on the floating base.
VecX fullTorque(const Model& model, const Eigen::VectorXd& u) {
  VecX tau = VecX::Zero(model.nv);
  const std::vector<int> act = actuatedJoints(model);
  for (size_t c = 0; c < act.size(); ++c) tau[act[c]] = u[c];
  return tau;
}

// Tolerance of the Jacobian checks: see support/jacobian_check.hpp (step 1e-6, error relative to
// 1 + |numeric|; truncation ≈ 1e-12 and round-off ≈ 1e-10 for values of order 1–100).
constexpr double kJacobianTolerance = 1e-5;

/// Central differences (step 1e-6, error relative to 1 + |numeric|) of the stacked wrenches
/// sd.wrench (6k) with respect to q, v, τ (each nv) against dw_dq, dw_dv, dw_dtau (6k × nv) —
/// by default sd's own derivatives from flatContactDerivatives at (q, v, τ).
double wrenchJacobianError(const Model& model, FlatContactData& sd, const VecX& q, const VecX& v,
                           const VecX& tau, const MatX* dq = nullptr, const MatX* dv = nullptr,
                           const MatX* dtau = nullptr) {
  Data data(model);
  DerivativeData ddata(model);
  flatContactDerivatives(model, data, ddata, sd, q, v, tau);
  const MatX Dq = dq ? *dq : sd.dw_dq, Dv = dv ? *dv : sd.dw_dv, Dt = dtau ? *dtau : sd.dw_dtau;
  const int n = model.nv;
  const double h = 1e-6;
  double err = 0.0;
  for (int i = 0; i < 3 * n; ++i) {
    VecX y[2] = {VecX::Zero(3 * n), VecX::Zero(3 * n)};
    VecX w[2];
    for (int s = 0; s < 2; ++s) {
      y[s] << q, v, tau;
      y[s][i] += s == 0 ? h : -h;
      flatContactDynamics(model, data, sd, y[s].head(n), y[s].segment(n, n), y[s].tail(n));
      w[s] = sd.wrench;
    }
    const VecX num = (w[0] - w[1]) / (2 * h);
    const VecX ana = i < n       ? VecX(Dq.col(i))
                     : i < 2 * n ? VecX(Dv.col(i - n))
                                 : VecX(Dt.col(i - 2 * n));
    err = std::max(err, ((ana - num).array().abs() / (1.0 + num.array().abs())).maxCoeff());
  }
  return err;
}

// ---------------------------------------------------------------------------------------------
// Both soles held: 12 rows, J M⁻¹ Jᵀ positive definite, both spatial accelerations zero.
TEST(DoubleSupport, BothSolesAreHeld) {
  const auto model = humanoid();
  const int l = requireFrame(*model, "l_sole"), r = requireFrame(*model, "r_sole");
  std::mt19937 rng(21);
  Data data(*model);
  FlatContactData both(*model, std::vector<int>{l, r}), left(*model, l);
  EXPECT_EQ(both.k, 2);
  EXPECT_EQ(both.J.rows(), 12);
  EXPECT_EQ(both.wrench.size(), 12);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = randomState(*model, rng);
    const VecX tau = fullTorque(*model, randomControls(12, rng));
    const VecX q = x.head(model->nv), v = x.tail(model->nv);
    flatContactDynamics(*model, data, both, q, v, tau);
    const double minEig = Eigen::SelfAdjointEigenSolver<MatX>(both.A).eigenvalues().minCoeff();
    EXPECT_GT(minEig, 1e-6) << "trial " << trial;
    forwardKinematics(*model, data, q, v, both.qdd);
    EXPECT_LT(frameClassicalAcceleration(*model, data, l).norm(), 1e-9) << "trial " << trial;
    EXPECT_LT(frameClassicalAcceleration(*model, data, r).norm(), 1e-9) << "trial " << trial;
    // the single-support dynamics hold the left sole only (the check can fail)
    flatContactDynamics(*model, data, left, q, v, tau);
    forwardKinematics(*model, data, q, v, left.qdd);
    EXPECT_LT(frameClassicalAcceleration(*model, data, l).norm(), 1e-9);
    EXPECT_GT(frameClassicalAcceleration(*model, data, r).norm(), 1e-3);
  }
}

TEST(DoubleSupport, JacobiansMatchCentralDifferences) {
  const auto model = humanoid();
  const std::vector<int> soles = frameIndices(*model, {"l_sole", "r_sole"});
  std::mt19937 rng(23);
  FlatContactDynamics dyn(model, soles);
  FlatContactData sd(*model, soles);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = randomState(*model, rng);
    const Eigen::VectorXd u = randomControls(dyn.nu(), rng);
    EXPECT_LT(test::dynamicsJacobianError(dyn, x, u), kJacobianTolerance) << "trial " << trial;
    const VecX q = x.head(model->nv), v = x.tail(model->nv), tau = fullTorque(*model, u);
    EXPECT_LT(wrenchJacobianError(*model, sd, q, v, tau), kJacobianTolerance) << "trial " << trial;
  }
}

// The wrench check can fail: the two contacts' rows of ∂w/∂q exchanged are reported.
TEST(DoubleSupport, TheWrenchCheckReportsSwappedContacts) {
  const auto model = humanoid();
  FlatContactData sd(*model, frameIndices(*model, {"l_sole", "r_sole"}));
  std::mt19937 rng(29);
  const Eigen::VectorXd x = randomState(*model, rng);
  const VecX q = x.head(model->nv), v = x.tail(model->nv);
  const VecX tau = fullTorque(*model, randomControls(12, rng));
  Data data(*model);
  DerivativeData ddata(*model);
  flatContactDerivatives(*model, data, ddata, sd, q, v, tau);
  MatX swapped = sd.dw_dq;
  swapped.topRows(6) = sd.dw_dq.bottomRows(6);
  swapped.bottomRows(6) = sd.dw_dq.topRows(6);
  EXPECT_LT(wrenchJacobianError(*model, sd, q, v, tau), kJacobianTolerance);
  EXPECT_GT(wrenchJacobianError(*model, sd, q, v, tau, &swapped), 1e-2);
}

// The wrench constraint of each contact of a double support: exact Jacobians, the wrench of its
// own contact, no allocation.
TEST(DoubleSupport, WrenchConstraintPerContact) {
  const auto model = humanoid();
  const std::vector<int> soles = frameIndices(*model, {"l_sole", "r_sole"});
  std::mt19937 rng(31);
  FlatContactDynamics dyn(model, soles);
  FlatContactWrenchConstraint single(model, soles[1], FlatContactLimits{});
  for (int i = 0; i < 2; ++i) {
    FlatContactWrenchConstraint g(model, soles, i, FlatContactLimits{});
    EXPECT_EQ(g.size(), 11);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd x = randomState(*model, rng);
      const Eigen::VectorXd u = randomControls(12, rng);
      EXPECT_LT(test::constraintJacobianError(g, 0.0, x, u), kJacobianTolerance)
          << "contact " << i << " trial " << trial;
      Eigen::VectorXd p(0), gv(11), xdot(x.size());
      g.eval(0, x, u, p, gv);
      dyn.eval(0, x, u, p, xdot);
      EXPECT_LT((g.wrench() - dyn.wrench().segment<6>(6 * i)).norm(),
                1e-9 * (1 + g.wrench().norm()));
      if (i == 1) {  // the right sole's wrench depends on the left sole being held too
        Eigen::VectorXd gs(11);
        single.eval(0, x, u, p, gs);
        EXPECT_GT((single.wrench() - g.wrench()).norm(), 1e-3);
      }
    }
    Eigen::VectorXd x = randomState(*model, rng), u = randomControls(12, rng), p(0), gv(11);
    Eigen::MatrixXd Gx(11, x.size()), Gu(11, 12), Gp(11, 0);
    Eigen::VectorXd Gt(11);
    g.jacobian(0, x, u, p, Gx, Gu, Gp, Gt);
    test::AllocationGuard guard;
    for (int k = 0; k < 3; ++k) {
      g.eval(0, x, u, p, gv);
      g.jacobian(0, x, u, p, Gx, Gu, Gp, Gt);
    }
    EXPECT_EQ(guard.count(), 0u) << "contact " << i;
  }
  EXPECT_THROW(FlatContactWrenchConstraint(model, soles, 2, FlatContactLimits{}), ContactError);
  EXPECT_THROW(FlatContactWrenchConstraint(model, soles, -1, FlatContactLimits{}), ContactError);
}

TEST(DoubleSupport, DynamicsDoNotAllocate) {
  const auto model = humanoid();
  FlatContactDynamics dyn(model, frameIndices(*model, {"l_sole", "r_sole"}));
  std::mt19937 rng(37);
  const Eigen::VectorXd x = randomState(*model, rng), u = randomControls(12, rng);
  const int nx = dyn.nx(), nu = dyn.nu();
  Eigen::VectorXd p(0), f(nx);
  Eigen::MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, 0);
  dyn.jacobian(0, x, u, p, f, Jx, Ju, Jp);
  test::AllocationGuard guard;
  for (int k = 0; k < 3; ++k) {
    dyn.eval(0, x, u, p, f);
    dyn.jacobian(0, x, u, p, f, Jx, Ju, Jp);
  }
  EXPECT_EQ(guard.count(), 0u);
}

// ---------------------------------------------------------------------------------------------
// The one-frame algorithm with fixed 6 × 6 sizes (the flat-contact dynamics before contact lists
// were supported), to show that one frame in the list gives the same bits.
struct OneFrameReference {
  OneFrameReference(const Model& model, int f) : frame(f), body(model.frames[f].body) {
    const int n = model.nv;
    J = MatX::Zero(6, n);
    MinvJt = MatX::Zero(n, 6);
    qdd = zero = VecX::Zero(n);
    dacc_dq = dacc_dv = frameDa = MatX::Zero(6, n);
    Y = MatX::Zero(n, 3 * n);
    coupling = MatX::Zero(6, 3 * n);
    fext.assign(model.nbodies, Vec6::Zero());
  }
  int frame, body;
  MatX J, MinvJt, dacc_dq, dacc_dv, frameDa, Y, coupling, dqdd_dq, dqdd_dv, dqdd_dtau, dw_dq, dw_dv,
      dw_dtau;
  Vec6 gamma, wrench;
  Mat6 A;
  Eigen::LLT<Mat6> llt;
  VecX qdd, zero;
  std::vector<Vec6> fext;

  void dynamics(const Model& model, Data& data, const VecX& q, const VecX& v, const VecX& tau) {
    crba(model, data, q);
    choleskyFactor(model, data);
    forwardKinematics(model, data, q, v, zero);
    nonLinearEffects(model, data, q, v);
    qdd = tau - data.nle;
    choleskySolve(model, data, qdd);
    frameJacobian(model, data, frame, J);
    gamma = frameClassicalAcceleration(model, data, frame);
    MinvJt = J.transpose();
    choleskySolveColumns(model, data, MinvJt);
    A.noalias() = J * MinvJt;
    llt.compute(A);
    wrench = -gamma;
    wrench.noalias() -= J * qdd;
    wrench = llt.solve(wrench);
    qdd.noalias() += MinvJt * wrench;
  }
  void derivatives(const Model& model, Data& data, DerivativeData& ddata, const VecX& q,
                   const VecX& v, const VecX& tau) {
    const int n = model.nv;
    dynamics(model, data, q, v, tau);
    const Vec3 n_w = wrench.head<3>(), f_w = wrench.tail<3>();
    for (auto& f : fext) f.setZero();
    fext[body] = pointForceOnBody(model, data, frame, f_w);
    fext[body].head<3>() += data.oMi[body].R.transpose() * n_w;
    rneaDerivatives(model, data, ddata, q, v, qdd, &fext);
    for (int j = body; j >= 0; j = model.parent[j]) {
      if (model.jointType[j] != JointType::Revolute) continue;
      const Vec3 wj = ddata.oS[j].head<3>();
      Vec6 dw;
      dw.head<3>() = wj.cross(n_w);
      dw.tail<3>() = wj.cross(f_w);
      for (int i = body; i >= 0; i = model.parent[i]) ddata.dtau_dq(i, j) += J.col(i).dot(dw);
    }
    frameAccelerationDerivatives(model, data, ddata, frame, dacc_dq, dacc_dv, frameDa);
    Y.leftCols(n) = -ddata.dtau_dq;
    Y.middleCols(n, n) = -ddata.dtau_dv;
    Y.rightCols(n).setIdentity();
    choleskySolveColumns(model, data, Y);
    coupling.leftCols(n) = -dacc_dq;
    coupling.middleCols(n, n) = -dacc_dv;
    coupling.rightCols(n).setZero();
    coupling.noalias() -= J * Y;
    llt.solveInPlace(coupling);
    dw_dq = coupling.leftCols(n);
    dw_dv = coupling.middleCols(n, n);
    dw_dtau = coupling.rightCols(n);
    dqdd_dq = Y.leftCols(n);
    dqdd_dq.noalias() += MinvJt * dw_dq;
    dqdd_dv = Y.middleCols(n, n);
    dqdd_dv.noalias() += MinvJt * dw_dv;
    dqdd_dtau = Y.rightCols(n);
    dqdd_dtau.noalias() += MinvJt * dw_dtau;
  }
};

TEST(FlatContactList, OneFrameIsBitIdenticalToTheOneFrameAlgorithm) {
  const auto model = humanoid();
  const int sole = requireFrame(*model, "l_sole");
  std::mt19937 rng(41);
  Data data(*model), refData(*model);
  DerivativeData ddata(*model), refDdata(*model);
  FlatContactData sd(*model, sole);
  OneFrameReference ref(*model, sole);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = randomState(*model, rng);
    const VecX q = x.head(model->nv), v = x.tail(model->nv);
    const VecX tau = fullTorque(*model, randomControls(12, rng));
    flatContactDerivatives(*model, data, ddata, sd, q, v, tau);
    ref.derivatives(*model, refData, refDdata, q, v, tau);
    EXPECT_TRUE(sd.qdd == ref.qdd) << "trial " << trial;
    EXPECT_TRUE(sd.wrench == VecX(ref.wrench)) << "trial " << trial;
    EXPECT_TRUE(sd.dqdd_dq == ref.dqdd_dq) << "trial " << trial;
    EXPECT_TRUE(sd.dqdd_dv == ref.dqdd_dv) << "trial " << trial;
    EXPECT_TRUE(sd.dqdd_dtau == ref.dqdd_dtau) << "trial " << trial;
    EXPECT_TRUE(sd.dw_dq == ref.dw_dq) << "trial " << trial;
    EXPECT_TRUE(sd.dw_dv == ref.dw_dv) << "trial " << trial;
    EXPECT_TRUE(sd.dw_dtau == ref.dw_dtau) << "trial " << trial;
    // the comparison sees a difference of one rounding step
    VecX nudged = sd.qdd;
    nudged[0] = std::nextafter(nudged[0], 1e300);
    EXPECT_FALSE(nudged == ref.qdd);
  }
}

// ---------------------------------------------------------------------------------------------
// A frame listed twice, or an empty list, cannot be a contact set.
TEST(FlatContactList, SingularOrEmptyContactSetsThrow) {
  const auto model = humanoid();
  const int l = requireFrame(*model, "l_sole"), r = requireFrame(*model, "r_sole");
  std::mt19937 rng(43);
  const Eigen::VectorXd x = randomState(*model, rng), u = randomControls(12, rng);
  Eigen::VectorXd p(0), xdot(x.size());
  FlatContactDynamics twice(model, std::vector<int>{l, l}), both(model, std::vector<int>{l, r});
  EXPECT_THROW(twice.eval(0, x, u, p, xdot), ContactError);
  EXPECT_NO_THROW(both.eval(0, x, u, p, xdot));
  FlatContactWrenchConstraint g(model, std::vector<int>{l, l}, 1, FlatContactLimits{});
  Eigen::VectorXd gv(11);
  EXPECT_THROW(g.eval(0, x, u, p, gv), ContactError);
  EXPECT_THROW(FlatContactData(*model, std::vector<int>{}), ContactError);
  EXPECT_THROW(FlatContactData(*model, std::vector<int>{l, -1}), ContactError);
  // the message names the model, the contact frames and the state
  try {
    twice.eval(0, x, u, p, xdot);
    ADD_FAILURE() << "no ContactError";
  } catch (const ContactError& e) {
    const std::string what = e.what();
    const std::string frame = "'" + model->frames[l].name + "'";
    EXPECT_EQ(what.rfind("flat contact: model " + model->name, 0), 0u) << what;
    EXPECT_NE(what.find("contact frames " + frame + ", " + frame + ": J M⁻¹ Jᵀ is singular"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("at q = {" + model->jointName[0] + ": "), std::string::npos) << what;
    EXPECT_NE(what.find(model->jointName[model->nv - 1] + ": "), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace colloco
