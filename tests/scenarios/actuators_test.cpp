// Joint drives (model.actuators): what they do to the model, the plan's torque-speed constraint,
// and the errors of bad drive files.
#include "colloco/model/actuators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "colloco/dynamics/crba.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;
const std::string kSource = COLLOCO_SOURCE_DIR;

TEST(Actuators, ApplyAddsArmaturePassiveTermsAndLimits) {
  Model model = loadUrdf(kSource + "/models/humanoid/humanoid.urdf", {true});
  const Model bare = model;
  Actuator a;
  a.type = "servo";
  a.gear = 200.0;
  a.rotorInertia = 1e-7;
  a.damping = 0.1;
  a.friction = 0.02;
  a.peakTorque = 2.0;
  a.stallTorque = 3.0;
  a.noLoadSpeed = 6.0;
  const int j = model.jointIndex(model.jointName[8]);
  ASSERT_TRUE(model.actuated[j]);
  applyActuators(model, {{model.jointName[j], a}});
  EXPECT_DOUBLE_EQ(model.armature[j], 1e-7 * 200.0 * 200.0);
  EXPECT_DOUBLE_EQ(model.damping[j], bare.damping[j] + 0.1);
  EXPECT_DOUBLE_EQ(model.coulombFriction[j], bare.coulombFriction[j] + 0.02);
  EXPECT_DOUBLE_EQ(model.effortLimit[j], std::min(bare.effortLimit[j], 2.0));
  for (int i = 0; i < model.nv; ++i) {
    if (i != j) {
      EXPECT_EQ(model.armature[i], 0.0) << model.jointName[i];
    }
  }
  // the armature is on M's diagonal and nowhere else
  Data d0(bare), d1(model);
  const VecX q = VecX::Zero(model.nv);
  MatX diff = crba(model, d1, q) - crba(bare, d0, q);
  EXPECT_NEAR(diff(j, j), model.armature[j], 1e-15);
  diff(j, j) = 0.0;
  EXPECT_EQ(diff.cwiseAbs().maxCoeff(), 0.0);
  // the torque interval at speed v: the torque-speed line within the peak torque
  double lo, hi;
  torqueSpeedBounds(model, j, 0.0, lo, hi);
  EXPECT_DOUBLE_EQ(lo, -model.effortLimit[j]);
  EXPECT_DOUBLE_EQ(hi, model.effortLimit[j]);
  torqueSpeedBounds(model, j, 4.0, lo, hi);  // 3 (1 − 4/6) = 1 when driving forward
  EXPECT_DOUBLE_EQ(hi, std::min(model.effortLimit[j], 1.0));
  EXPECT_DOUBLE_EQ(lo, -model.effortLimit[j]);
  torqueSpeedBounds(model, j, -6.0, lo, hi);  // at the no-load speed backwards: no backward torque
  EXPECT_NEAR(lo, 0.0, 1e-15);
  // an unknown joint is refused
  EXPECT_THROW(applyActuators(model, {{"no_such_joint", a}}), ModelError);
}

TEST(Actuators, ValuesRoundTripThroughJson) {
  Actuator a;
  a.type = "xm";
  a.gear = 353.5;
  a.rotorInertia = 9e-8;
  a.stallTorque = 4.1;
  a.noLoadSpeed = 4.82;
  const ActuatorMap in{{"knee", a}};
  const ActuatorMap out = actuatorsFromValues(actuatorValues(in), {{"knee", "xm"}});
  ASSERT_EQ(out.size(), 1u);
  const Actuator& b = out.at("knee");
  EXPECT_EQ(b.type, "xm");
  EXPECT_EQ(b.gear, a.gear);
  EXPECT_EQ(b.rotorInertia, a.rotorInertia);
  EXPECT_EQ(b.stallTorque, a.stallTorque);
  EXPECT_EQ(b.noLoadSpeed, a.noLoadSpeed);
  EXPECT_TRUE(std::isinf(b.peakTorque));
  EXPECT_THROW(actuatorsFromValues({{"knee", {{"gear", -1.0}}}}), std::invalid_argument);
  EXPECT_THROW(actuatorsFromValues({{"knee", {{"spin", 1.0}}}}), std::invalid_argument);
}

// The shipped walk's drives: loaded from the file next to the URDF, on the plan's model, a
// torque-speed path constraint in every phase, and the plan within it at every grid point.
TEST(Actuators, WalkPlanRespectsTheTorqueSpeedLine) {
  const scenario::Scenario sc = scenario::loadScenario(kSource + "/scenarios/humanoid_walk.yaml");
  ASSERT_FALSE(sc.actuators.empty());
  for (int i = 0; i < sc.model->nv; ++i) {
    if (!sc.model->actuated[i]) continue;
    EXPECT_GT(sc.model->armature[i], 0.01) << sc.model->jointName[i];
    EXPECT_TRUE(std::isfinite(sc.model->stallTorque[i])) << sc.model->jointName[i];
  }
  const scenario::BuiltProblem b = scenario::buildProblem(sc);
  for (const auto& ph : b.problem.phases) {
    int found = 0;
    for (const auto& c : ph.pathConstraints) found += c->name() == "torque_speed";
    EXPECT_EQ(found, 1);
  }
  const scenario::ScenarioSolution sol = scenario::optimizeScenario(sc);
  ASSERT_TRUE(sol.result.report.converged) << sol.result.report.status;
  const Model& m = *sc.model;
  double worst = 0.0;
  for (const auto& ph : sol.result.trajectory.phases) {
    for (int k = 0; k < ph.gridPoints(); ++k) {
      int c = 0;
      for (int i = 0; i < m.nv; ++i) {
        if (!m.actuated[i]) continue;
        const double tau = ph.controls(c++, k), v = ph.states(m.nv + i, k);
        const double use =
            std::abs(tau + m.stallTorque[i] / m.noLoadSpeed[i] * v) / m.stallTorque[i];
        worst = std::max(worst, use);
      }
    }
  }
  // Ipopt's constraint tolerance (1e-5 absolute on rows of order τ_s)
  EXPECT_LE(worst, 1.0 + 1e-4);
  std::printf("walk: largest use of the torque-speed line %.4f\n", worst);
}

struct BadDrive {
  const char* file;
  std::vector<const char*> mentions;
};

class ActuatorBadInput : public ::testing::TestWithParam<BadDrive> {};

TEST_P(ActuatorBadInput, ExitsTwoNamingFileAndKey) {
  const BadDrive& c = GetParam();
  const std::string dir = test::makeTempDir("bad_drive");
  const auto r = test::runCommand(test::collocoBinary() + " optimize " + COLLOCO_TEST_DATA_DIR +
                                  "/scenarios/" + c.file + " --quiet --out " + dir);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(c.file), std::string::npos) << r.err;
  for (const char* m : c.mentions)
    EXPECT_NE(r.err.find(m), std::string::npos) << m << "\n" << r.err;
  EXPECT_TRUE(fs::is_empty(dir));
}

INSTANTIATE_TEST_SUITE_P(
    Files, ActuatorBadInput,
    ::testing::Values(
        BadDrive{"actuator_unknown_joint.yaml",
                 {":6:", "model.actuators.joints.elbow", "no joint"}},
        BadDrive{"actuator_unknown_type.yaml",
                 {":6:", "model.actuators.joints.*", "unknown drive type 'servo2'"}},
        BadDrive{"actuator_bad_value.yaml", {":5:", "model.actuators.types.servo.gear", "> 0"}},
        BadDrive{"validation_empty.yaml", {":8:", "validation", "at least one check"}}));

}  // namespace
}  // namespace colloco
