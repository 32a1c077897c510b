// The generic contact components of colloco/ocp: point-contact and flat (6-D) contact dynamics
// and their constraints on the quadruped and humanoid URDF models — exact Jacobians against
// central differences, zero allocations per evaluation, the errors for unusable or singular
// contacts, and the name look-ups of colloco/model/names.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "colloco/dynamics/kinematics.hpp"
#include "colloco/model/model.hpp"
#include "colloco/model/names.hpp"
#include "colloco/ocp/contact_phase.hpp"
#include "colloco/ocp/flat_contact.hpp"
#include "support/alloc_counter.hpp"
#include "support/jacobian_check.hpp"
#include "support/random_state.hpp"

namespace colloco {
namespace {

std::string quadrupedUrdf() {
  return std::string(COLLOCO_MODELS_DIR) + "/quadruped/quadruped.urdf";
}
std::string humanoidUrdf() {
  return std::string(COLLOCO_MODELS_DIR) + "/humanoid/humanoid.urdf";
}

std::shared_ptr<const Model> loadModel(const std::string& urdf, bool floatingBase = true) {
  UrdfOptions uo;
  uo.floatingBase = floatingBase;
  return std::make_shared<const Model>(loadUrdf(urdf, uo));
}

using test::randomControls;
using test::randomState;

// Tolerance of the Jacobian checks: see support/jacobian_check.hpp (step 1e-6, relative error).
constexpr double kJacobianTolerance = 1e-5;

// ---------------------------------------------------------------------------------------------
TEST(ModelNames, LookUpsReturnIndicesAndNameTheFileAndTheElement) {
  const auto model = loadModel(quadrupedUrdf());
  EXPECT_EQ(requireJoint(*model, "base_z"), model->jointIndex("base_z"));
  EXPECT_EQ(requireFrame(*model, "hr_foot"), model->frameIndex("hr_foot"));
  const std::vector<int> feet = frameIndices(*model, {"hr_foot", "fl_foot"});
  ASSERT_EQ(feet.size(), 2u);
  EXPECT_EQ(feet[0], model->frameIndex("hr_foot"));
  EXPECT_EQ(feet[1], model->frameIndex("fl_foot"));
  try {
    requireJoint(*model, "no_such_joint");
    ADD_FAILURE() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), quadrupedUrdf() + ": no joint named 'no_such_joint'");
  }
  try {
    frameIndices(*model, {"fl_foot", "no_such_frame"});
    ADD_FAILURE() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), quadrupedUrdf() + ": no frame named 'no_such_frame'");
  }
  // the actuated joints in model order: every joint but the six floating-base coordinates
  const std::vector<int> actuated = actuatedJoints(*model);
  ASSERT_EQ(actuated.size(), 12u);
  for (int c = 0; c < 12; ++c) EXPECT_EQ(actuated[c], 6 + c);
}

// ---------------------------------------------------------------------------------------------
TEST(PointContactDynamics, JacobianMatchesCentralDifferences) {
  const auto model = loadModel(quadrupedUrdf());
  std::mt19937 rng(5);
  for (const std::vector<std::string>& stance :
       {std::vector<std::string>{"fl_foot", "hr_foot"}, std::vector<std::string>{}}) {
    PointContactDynamics dyn(model, frameIndices(*model, stance));
    EXPECT_EQ(dyn.nx(), 2 * model->nv);
    EXPECT_EQ(dyn.nu(), 12);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd x = randomState(*model, rng);
      const Eigen::VectorXd u = randomControls(dyn.nu(), rng);
      EXPECT_LT(test::dynamicsJacobianError(dyn, x, u), kJacobianTolerance)
          << stance.size() << " contacts, trial " << trial;
    }
  }
}

// Rolling spheres: the dynamics' Jacobian against central differences, with radii large enough
// that the rolling terms (r [e_z]× J_ω, the moment of the force at the bottom point) matter.
TEST(RollingContactDynamics, JacobianMatchesCentralDifferences) {
  const auto model = loadModel(quadrupedUrdf());
  std::mt19937 rng(11);
  for (const std::vector<double>& radii :
       {std::vector<double>{0.014, 0.014}, std::vector<double>{0.08, 0.0}}) {
    PointContactDynamics dyn(model, frameIndices(*model, {"fl_foot", "hr_foot"}), radii);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd x = randomState(*model, rng);
      const Eigen::VectorXd u = randomControls(dyn.nu(), rng);
      EXPECT_LT(test::dynamicsJacobianError(dyn, x, u), kJacobianTolerance)
          << "radii " << radii[0] << ", " << radii[1] << ", trial " << trial;
    }
  }
}

// A rolling sphere's bottom point is at rest to second order (p̈ + r e_z × ω̇ = 0) while its
// centre accelerates; a held point's centre does not. Each model fails the other's condition.
TEST(RollingContactDynamics, BottomPointIsAtRestAndTheCentreMoves) {
  const auto model = loadModel(quadrupedUrdf());
  const int nv = model->nv;
  const std::vector<int> feet = frameIndices(*model, {"fl_foot", "hr_foot"});
  const double r = 0.05;
  PointContactDynamics rolling(model, feet, {r, r}), held(model, feet);
  std::mt19937 rng(3);
  const Eigen::VectorXd x = randomState(*model, rng);
  const Eigen::VectorXd u = randomControls(rolling.nu(), rng);
  Eigen::VectorXd p(0), xdRolling(2 * nv), xdHeld(2 * nv);
  rolling.eval(0, x, u, p, xdRolling);
  held.eval(0, x, u, p, xdHeld);
  Data data(*model);
  for (int f : feet) {
    forwardKinematics(*model, data, x.head(nv), x.tail(nv), xdRolling.tail(nv));
    const Vec6 a = frameClassicalAcceleration(*model, data, f);
    const Vec3 bottom = a.tail<3>() + r * Vec3::UnitZ().cross(a.head<3>());
    EXPECT_LT(bottom.norm(), 1e-9) << model->frames[f].name;
    EXPECT_GT(a.tail<3>().norm(), 1e-3) << model->frames[f].name << ": the centre is held";
    forwardKinematics(*model, data, x.head(nv), x.tail(nv), xdHeld.tail(nv));
    const Vec6 ah = frameClassicalAcceleration(*model, data, f);
    EXPECT_LT(ah.tail<3>().norm(), 1e-9);
    EXPECT_GT((ah.tail<3>() + r * Vec3::UnitZ().cross(ah.head<3>())).norm(), 1e-3);
  }
  EXPECT_THROW(PointContactDynamics(model, feet, {r}), ContactError);
  EXPECT_THROW(PointContactDynamics(model, feet, {r, -0.01}), ContactError);
}

// The flat contact holds the frame: its spatial acceleration is zero under q̈.
TEST(FlatContactDynamics, FrameAccelerationIsZero) {
  const auto model = loadModel(humanoidUrdf());
  std::mt19937 rng(11);
  const int sole = requireFrame(*model, "l_sole");
  Data data(*model);
  FlatContactData sd(*model, sole);
  const Eigen::VectorXd x = randomState(*model, rng);
  VecX tau = VecX::Zero(model->nv);
  for (int i = 6; i < model->nv; ++i) tau[i] = 0.3 * std::sin(i);
  flatContactDynamics(*model, data, sd, x.head(model->nv), x.tail(model->nv), tau);
  forwardKinematics(*model, data, x.head(model->nv), x.tail(model->nv), sd.qdd);
  EXPECT_LT(frameClassicalAcceleration(*model, data, sole).norm(), 1e-9);
  // the unconstrained accelerations do not hold it (the check can fail)
  Data free(*model);
  PointContactDynamics flight(model, {});
  Eigen::VectorXd u(12), p(0), xdot(2 * model->nv);
  for (int c = 0; c < 12; ++c) u[c] = tau[6 + c];
  flight.eval(0, x, u, p, xdot);
  forwardKinematics(*model, free, x.head(model->nv), x.tail(model->nv), xdot.tail(model->nv));
  EXPECT_GT(frameClassicalAcceleration(*model, free, sole).norm(), 1e-3);
}

TEST(FlatContactDynamics, JacobianMatchesCentralDifferences) {
  const auto model = loadModel(humanoidUrdf());
  std::mt19937 rng(5);
  FlatContactDynamics dyn(model, requireFrame(*model, "l_sole"));
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = randomState(*model, rng);
    const Eigen::VectorXd u = randomControls(dyn.nu(), rng);
    EXPECT_LT(test::dynamicsJacobianError(dyn, x, u), kJacobianTolerance) << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------------------------
/// Every contact constraint, with the settings of a gait (clearance profile, friction, patch).
struct Constraints {
  std::shared_ptr<const Model> model;
  std::vector<std::shared_ptr<PointConstraint>> all;
};

Constraints pointConstraints() {
  Constraints c{loadModel(quadrupedUrdf()), {}};
  const std::vector<int> stance = frameIndices(*c.model, {"fl_foot", "hr_foot"});
  const std::vector<int> swing = frameIndices(*c.model, {"fr_foot", "hl_foot"});
  c.all.push_back(std::make_shared<PointContactForceConstraint>(c.model, stance, 0.5, 0.5));
  c.all.push_back(std::make_shared<FrameHeightConstraint>(c.model, stance, 0.01));
  c.all.push_back(
      std::make_shared<FrameHeightConstraint>(c.model, swing, 0.01, 0.015, 0.001, 0.25));
  c.all.push_back(std::make_shared<FrameVelocityConstraint>(c.model, stance));
  // rolling spheres
  c.all.push_back(std::make_shared<PointContactForceConstraint>(c.model, stance, 0.5, 0.5,
                                                                std::vector<double>{0.05, 0.02}));
  c.all.push_back(
      std::make_shared<FrameVelocityConstraint>(c.model, stance, std::vector<double>{0.05, 0.02}));
  return c;
}

Constraints flatConstraints() {
  Constraints c{loadModel(humanoidUrdf()), {}};
  const int left = requireFrame(*c.model, "l_sole"), right = requireFrame(*c.model, "r_sole");
  c.all.push_back(
      std::make_shared<FlatContactWrenchConstraint>(c.model, left, FlatContactLimits{}));
  c.all.push_back(std::make_shared<FlatOnGroundConstraint>(c.model, left));
  c.all.push_back(std::make_shared<FrameSpatialVelocityConstraint>(c.model, left));
  c.all.push_back(std::make_shared<LateralSeparationConstraint>(c.model, left, right, 0.07));
  return c;
}

TEST(ContactConstraints, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(7);
  for (Constraints c : {pointConstraints(), flatConstraints()}) {
    const int nu = static_cast<int>(actuatedJoints(*c.model).size());
    for (auto& g : c.all) {
      for (int trial = 0; trial < 3; ++trial) {
        const Eigen::VectorXd x = randomState(*c.model, rng);
        const Eigen::VectorXd u = randomControls(nu, rng);
        const double t = 0.04 + 0.08 * trial;  // inside the clearance profile's 0.25 s
        EXPECT_LT(test::constraintJacobianError(*g, t, x, u), kJacobianTolerance)
            << g->name() << " trial " << trial;
      }
    }
  }
}

// The checks above can fail: a Jacobian with one wrong column is reported.
class WrongColumn : public PointConstraint {
 public:
  explicit WrongColumn(std::shared_ptr<PointConstraint> c) : c_(std::move(c)) {}
  int size() const override { return c_->size(); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override {
    c_->eval(t, x, u, p, g);
  }
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override {
    c_->jacobian(t, x, u, p, Gx, Gu, Gp, Gt);
    Gx.col(2) *= 1.1;  // ∂g/∂base_z off by 10 %
  }
  bool timeDependent() const override { return c_->timeDependent(); }

 private:
  std::shared_ptr<PointConstraint> c_;
};

TEST(ContactConstraints, TheJacobianCheckReportsAWrongColumn) {
  Constraints c = flatConstraints();
  std::mt19937 rng(7);
  const Eigen::VectorXd x = randomState(*c.model, rng);
  const Eigen::VectorXd u = randomControls(12, rng);
  WrongColumn height(c.all[1]);  // FlatOnGroundConstraint: row 0 is z_s, ∂z_s/∂base_z = 1
  EXPECT_LT(test::constraintJacobianError(*c.all[1], 0.0, x, u), kJacobianTolerance);
  EXPECT_GT(test::constraintJacobianError(height, 0.0, x, u), 1e-2);
}

// ---------------------------------------------------------------------------------------------
/// Heap allocations during three rounds of eval() and jacobian() of `dyn` at x, u.
long dynamicsAllocations(Dynamics& dyn, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const int nx = dyn.nx(), nu = dyn.nu();
  Eigen::VectorXd p(0), f(nx);
  Eigen::MatrixXd Jx(nx, nx), Ju(nx, nu), Jp(nx, 0);
  dyn.jacobian(0, x, u, p, f, Jx, Ju, Jp);  // warm-up outside the count
  test::AllocationGuard guard;
  for (int k = 0; k < 3; ++k) {
    dyn.eval(0, x, u, p, f);
    dyn.jacobian(0, x, u, p, f, Jx, Ju, Jp);
  }
  return static_cast<long>(guard.count());
}

/// Heap allocations during three rounds of eval() and jacobian() of `c` at t, x, u.
long constraintAllocations(PointConstraint& c, double t, const Eigen::VectorXd& x,
                           const Eigen::VectorXd& u) {
  const int m = c.size(), nx = static_cast<int>(x.size()), nu = static_cast<int>(u.size());
  Eigen::MatrixXd Gx(m, nx), Gu(m, nu), Gp(m, 0);
  Eigen::VectorXd Gt(m), p(0), g(m);
  c.jacobian(t, x, u, p, Gx, Gu, Gp, Gt);
  test::AllocationGuard guard;
  for (int k = 0; k < 3; ++k) {
    c.eval(t, x, u, p, g);
    c.jacobian(t, x, u, p, Gx, Gu, Gp, Gt);
  }
  return static_cast<long>(guard.count());
}

TEST(ContactComponents, EvaluationsDoNotAllocate) {
  std::mt19937 rng(13);
  {
    const auto model = loadModel(quadrupedUrdf());
    PointContactDynamics dyn(model, frameIndices(*model, {"fl_foot", "hr_foot"}));
    EXPECT_EQ(dynamicsAllocations(dyn, randomState(*model, rng), randomControls(12, rng)), 0);
  }
  {
    const auto model = loadModel(humanoidUrdf());
    FlatContactDynamics dyn(model, requireFrame(*model, "l_sole"));
    EXPECT_EQ(dynamicsAllocations(dyn, randomState(*model, rng), randomControls(12, rng)), 0);
  }
  for (Constraints c : {pointConstraints(), flatConstraints()})
    for (auto& g : c.all)
      EXPECT_EQ(constraintAllocations(*g, 0.1, randomState(*c.model, rng), randomControls(12, rng)),
                0)
          << g->name();
  // the counter works
  test::AllocationGuard guard;
  auto v = std::make_unique<std::vector<double>>(100);
  EXPECT_GT(guard.count(), 0u);
}

// ---------------------------------------------------------------------------------------------
// A flat contact needs a frame on a moving body; J M⁻¹ Jᵀ must be regular.
TEST(ContactErrors, UnusableFramesAreRejected) {
  const auto fixed = loadModel(humanoidUrdf(), false);
  const int torso = requireFrame(*fixed, "torso");  // the root link: on the world
  ASSERT_LT(fixed->frames[torso].body, 0);
  EXPECT_THROW(FlatContactData(*fixed, torso), ContactError);
  EXPECT_THROW(FlatContactData(*fixed, -1), ContactError);
  EXPECT_THROW(FlatContactData(*fixed, static_cast<int>(fixed->frames.size())), ContactError);
  EXPECT_THROW(FlatContactDynamics(fixed, torso), ContactError);
  EXPECT_THROW(FlatContactWrenchConstraint(fixed, torso, FlatContactLimits{}), ContactError);
  EXPECT_THROW(FlatOnGroundConstraint(fixed, torso), ContactError);
  EXPECT_THROW(FrameSpatialVelocityConstraint(fixed, torso), ContactError);
  const int sole = requireFrame(*fixed, "l_sole");
  EXPECT_THROW(LateralSeparationConstraint(fixed, sole, torso, 0.07), ContactError);
  EXPECT_NO_THROW(LateralSeparationConstraint(fixed, sole, requireFrame(*fixed, "r_sole"), 0.07));
  try {
    FlatContactData sd(*fixed, torso);
  } catch (const ContactError& e) {
    EXPECT_EQ(std::string(e.what()),
              "flat contact: frame " + std::to_string(torso) + " is not a frame on a moving body");
  }
}

// On the fixed-base humanoid, the frame of the first hip link turns only about the world z axis
// through its origin: its point and 6-D contact Jacobians have zero rows, J M⁻¹ Jᵀ is singular.
// The sole, six joints further down a bent leg, is a regular contact.
TEST(ContactErrors, SingularContactsThrow) {
  const auto fixed = loadModel(humanoidUrdf(), false);
  std::mt19937 rng(17);
  const Eigen::VectorXd x = randomState(*fixed, rng);
  const Eigen::VectorXd u = randomControls(fixed->nv, rng);
  Eigen::VectorXd p(0), xdot(2 * fixed->nv);
  const int hip = requireFrame(*fixed, "l_hip_yaw_link"), sole = requireFrame(*fixed, "l_sole");
  FlatContactDynamics singular(fixed, hip), regular(fixed, sole);
  EXPECT_THROW(singular.eval(0, x, u, p, xdot), ContactError);
  EXPECT_NO_THROW(regular.eval(0, x, u, p, xdot));
  PointContactDynamics singularPoint(fixed, {hip}), regularPoint(fixed, {sole});
  EXPECT_THROW(singularPoint.eval(0, x, u, p, xdot), ContactError);
  EXPECT_NO_THROW(regularPoint.eval(0, x, u, p, xdot));
  try {
    singularPoint.eval(0, x, u, p, xdot);
    ADD_FAILURE() << "no ContactError";
  } catch (const ContactError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("point contact: model " + fixed->name, 0), 0u) << what;
    EXPECT_NE(what.find("contact frame 'l_hip_yaw_link': J M⁻¹ Jᵀ is singular"), std::string::npos)
        << what;
    char q0[32];
    std::snprintf(q0, sizeof(q0), "%.6g", x[0]);
    EXPECT_NE(what.find("at q = {" + fixed->jointName[0] + ": " + q0), std::string::npos) << what;
  }
  PointContactForceConstraint forces(fixed, {hip}, 0.5, 0.5);
  Eigen::VectorXd g(forces.size());
  EXPECT_THROW(forces.eval(0, x, u, p, g), ContactError);
}

}  // namespace
}  // namespace colloco
