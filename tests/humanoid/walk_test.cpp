// The humanoid walk: model, mirror map, exact Jacobians of the 6-D sole contact and of every
// constraint, the solved plan's constraints, and its replay in MuJoCo for ten and more steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>

#include "colloco/collocation/transcription.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/humanoid/sole_contact.hpp"
#include "colloco/humanoid/walk.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/mujoco/replay.hpp"
#include "support/gait_test_util.hpp"

namespace {

using namespace colloco;
using namespace colloco::humanoid;
using test::envOr;
using test::randomState;

std::string urdfPath() {
  return std::string(COLLOCO_MODELS_DIR) + "/humanoid/humanoid.urdf";
}

WalkOptions defaultOptions() {
  WalkOptions o;
  o.urdf = urdfPath();
  if (const char* n = std::getenv("COLLOCO_WALK_GRID")) o.gridPoints = std::atoi(n);
  return o;
}

struct Solved {
  WalkProblem walk;
  WalkSolution sol;
  double seconds = 0.0;
};

// The problem and its solution, computed once.
Solved& solved() {
  static Solved* s = [] {
    auto* out = new Solved{buildWalkProblem(defaultOptions()), {}, 0.0};
    CollocationOptions opt;
    opt.solver.verbose = std::getenv("COLLOCO_WALK_VERBOSE") != nullptr;
    // COLLOCO_WALK_CACHE=file: reuse a solved step (replay experiments)
    const char* cache = std::getenv("COLLOCO_WALK_CACHE");
    if (cache && std::ifstream(cache).good()) {
      out->sol.step = Trajectory::load(cache);
      out->sol.cycle = mirroredCycle(out->walk, out->sol.step);
      out->sol.report.converged = true;
      out->sol.report.status = "cached";
      return out;
    }
    const auto t0 = std::chrono::steady_clock::now();
    out->sol = solveWalk(out->walk, opt);
    out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (cache && out->sol.report.converged) out->sol.step.save(cache);
    test::printSolve("walk", out->sol.report, out->seconds);
    return out;
  }();
  return *s;
}

TEST(HumanoidModel, MassJointsAndSoles) {
  UrdfOptions uo;
  uo.floatingBase = true;
  const Model model = loadUrdf(urdfPath(), uo);
  EXPECT_EQ(model.nv, 18);
  EXPECT_NEAR(model.totalMass(), 3.147, 1e-9);
  test::expectTwelveActuatedJointsWithLimits(model);
  Data data(model);
  forwardKinematics(model, data, VecX::Zero(model.nv));
  for (const char* s : {"l_sole", "r_sole"}) {
    const int f = model.frameIndex(s);
    ASSERT_GE(f, 0) << s;
    // straight legs: sole 0.0285 + 0.11 + 0.11 + 0.0305 below the torso frame
    EXPECT_NEAR(framePlacement(model, data, f).p[2], -0.279, 1e-12);
  }
}

// Mirrored coordinates put the partner sole at the reflected pose, and mirrored state and
// torques give mirrored accelerations (left stance vs. right stance) and a mirrored wrench.
TEST(HumanoidModel, MirrorMapIsASymmetry) {
  const WalkProblem walk = buildWalkProblem(defaultOptions());
  const Model& model = *walk.model;
  const int nv = model.nv;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  Eigen::VectorXd x(2 * nv), xm(2 * nv);
  for (int i = 0; i < 2 * nv; ++i) x[i] = U(rng);
  for (int i = 0; i < 2 * nv; ++i) xm[i] = walk.mirrorSign[i] * x[walk.mirrorPermutation[i]];
  Data d1(model), d2(model);
  forwardKinematics(model, d1, x.head(nv));
  forwardKinematics(model, d2, xm.head(nv));
  const Eigen::Matrix3d S = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  for (const char* side : {"l", "r"}) {
    for (const std::string& corner : soleCorners(side)) {
      std::string partner = corner;
      partner[0] = partner[0] == 'l' ? 'r' : 'l';
      partner[partner.size() - 1] = partner.back() == 'l' ? 'r' : 'l';
      const Vec3 p = framePlacement(model, d1, model.frameIndex(corner)).p;
      const Vec3 pm = framePlacement(model, d2, model.frameIndex(partner)).p;
      EXPECT_LT((S * p - pm).norm(), 1e-12) << corner;
    }
  }
  SolePhaseDynamics a(walk.model, model.frameIndex("l_sole"));
  SolePhaseDynamics b(walk.model, model.frameIndex("r_sole"));
  const int nu = a.nu();
  Eigen::VectorXd u(nu), um(nu), p(0), fa(2 * nv), fb(2 * nv);
  for (int c = 0; c < nu; ++c) u[c] = U(rng);
  for (int c = 0; c < nu; ++c) um[c] = walk.controlSign[c] * u[walk.controlPermutation[c]];
  a.eval(0, x, u, p, fa);
  b.eval(0, xm, um, p, fb);
  for (int i = 0; i < 2 * nv; ++i)
    EXPECT_NEAR(fb[i], walk.mirrorSign[i] * fa[walk.mirrorPermutation[i]], 1e-8)
        << model.jointName[i % nv];
  // a force reflects as S f, a moment (axial vector) as −S n
  EXPECT_LT((S * a.wrench().tail<3>() - b.wrench().tail<3>()).norm(), 1e-8);
  EXPECT_LT((-S * a.wrench().head<3>() - b.wrench().head<3>()).norm(), 1e-8);
}

// The 6-D sole contact holds the sole: its spatial acceleration is zero under q̈.
TEST(SoleContact, SoleAccelerationIsZero) {
  const WalkProblem walk = buildWalkProblem(defaultOptions());
  const Model& model = *walk.model;
  std::mt19937 rng(11);
  const int sole = model.frameIndex("l_sole");
  Data data(model);
  SoleContactData sd(model, sole);
  const Eigen::VectorXd x = randomState(walk, rng, 2);
  VecX tau = VecX::Zero(model.nv);
  for (int i = 6; i < model.nv; ++i) tau[i] = 0.3 * std::sin(i);
  soleContactDynamics(model, data, sd, x.head(model.nv), x.tail(model.nv), tau);
  forwardKinematics(model, data, x.head(model.nv), x.tail(model.nv), sd.qdd);
  EXPECT_LT(frameClassicalAcceleration(model, data, sole).norm(), 1e-9);
}

TEST(WalkConstraints, DynamicsJacobianMatchesCentralDifferences) {
  const WalkProblem walk = buildWalkProblem(defaultOptions());
  std::mt19937 rng(5);
  SolePhaseDynamics dyn(walk.model, walk.model->frameIndex("l_sole"));
  test::expectDynamicsJacobianMatches(dyn, walk, rng);
}

TEST(WalkConstraints, JacobiansMatchCentralDifferences) {
  WalkProblem walk = buildWalkProblem(defaultOptions());
  std::mt19937 rng(7);
  test::expectConstraintJacobiansMatch(walk, rng);
}

TEST(WalkConstraints, NlpDerivativesMatchCentralDifferences) {
  WalkOptions o = defaultOptions();
  o.gridPoints = 4;
  WalkProblem walk = buildWalkProblem(o);
  test::expectNlpDerivativesMatch(walk);
}

TEST(WalkSolve, ConvergesFromTheDefaultGuess) {
  Solved& s = solved();
  EXPECT_TRUE(s.sol.report.converged) << s.sol.report.status;
}

// Every constraint at every grid point to Ipopt's tolerance (constr_viol_tol 1e-6), the mirror
// periodicity, and a report of the wrench, CoP and torques.
TEST(WalkSolve, PlanSatisfiesItsConstraints) {
  Solved& s = solved();
  ASSERT_TRUE(s.sol.report.converged);
  const double tol = 1e-6;
  Phase& ph = s.walk.problem.phases[0];
  const TrajectoryPhase& tp = s.sol.step.phases[0];
  // every constraint and bound, and the two steps end at their start + 2 L
  const double worst =
      test::expectPlanMeetsConstraints(s.walk, tp, s.sol.cycle, 2.0 * s.walk.stepLength, tol);
  Eigen::VectorXd p(0);
  auto wrench = std::dynamic_pointer_cast<SoleWrenchConstraint>(ph.pathConstraints[0]);
  ASSERT_TRUE(wrench);
  double fzMin = 1e9, fzMax = 0, copX = 0, copY = 0, peakTau = 0;
  for (int j = 0; j < tp.gridPoints(); ++j) {
    Eigen::VectorXd g(wrench->size());
    wrench->eval(0, tp.states.col(j), tp.controls.col(j), p, g);
    fzMin = std::min(fzMin, wrench->wrench()[5]);
    fzMax = std::max(fzMax, wrench->wrench()[5]);
    copX = std::max(copX, std::abs(wrench->centerOfPressure()[0]));
    copY = std::max(copY, std::abs(wrench->centerOfPressure()[1]));
    peakTau = std::max(peakTau, tp.controls.col(j).cwiseAbs().maxCoeff());
  }
  std::printf(
      "[walk] worst constraint violation %.2e; f_z in [%.2f, %.2f] N, max |CoP| x %.4f y %.4f m, "
      "peak |tau| %.3f N m\n",
      worst, fzMin, fzMax, copX, copY, peakTau);
}

// Ten and more steps in MuJoCo on the MJCF exported from the same model, box soles, PD +
// feedforward. Thresholds of issue 9.
TEST(WalkReplay, TenStepsInMujoco) {
  Solved& s = solved();
  ASSERT_TRUE(s.sol.report.converged);
  const Model& model = *s.walk.model;
  const double period = 2.0 * s.walk.options.stepTime;
  const std::vector<std::string> feet = {"l_sole", "r_sole"};

  mj::MjcfOptions mo;
  mo.timestep = envOr("COLLOCO_WALK_DT", 0.0005);
  mo.integrator = mj::Integrator::Euler;
  const double thick = 0.004;
  for (const auto& f : feet) {
    mj::ContactBox box;
    box.frame = f;
    box.halfSize = Vec3(0.5 * s.walk.options.sole.length, 0.5 * s.walk.options.sole.width, thick);
    box.placement.p = Vec3(0.0, 0.0, thick);  // bottom face on the sole plane
    mo.contactBoxes.push_back(box);
  }
  mo.friction = Vec3(1.0, 0.005, 0.0001);
  mo.solref = Eigen::Vector2d(envOr("COLLOCO_WALK_SOLREF", 0.005), 1.0);
  std::string xml = mj::exportMjcf(model, mo);
  const int noslip = static_cast<int>(envOr("COLLOCO_WALK_NOSLIP", 10));
  if (noslip > 0)
    xml = std::regex_replace(xml, std::regex("<option "),
                             "<option noslip_iterations=\"" + std::to_string(noslip) + "\" ");
  const mj::ModelPtr m = mj::loadXmlString(xml, "humanoid.xml");
  mj::Replayer replayer(model, m.get());

  const mj::Reference gait =
      test::periodicCycleReference(model, s.sol.cycle, period, 2.0 * s.walk.stepLength);

  // gains: kp 40–50, kd 0.06–0.08 N·m·s/rad all meet the targets (also at dt 0.25 and 1 ms);
  // kp ≤ 30 or kd ≥ 0.1 fall or chatter (kd/I·dt grows large at the light feet)
  mj::ReplayOptions ro;
  const double cycles = 6;  // 12 steps
  ro.duration = cycles * period;
  ro.controlRate = envOr("COLLOCO_WALK_RATE", 1000);
  ro.kpDefault = envOr("COLLOCO_WALK_KP", 45.0);
  ro.kdDefault = envOr("COLLOCO_WALK_KD", 0.08);
  ro.fallHeight = 0.15;
  ro.footGeoms = feet;
  ro.cyclePeriod = period;
  const double T = s.walk.options.stepTime;
  ro.plannedStance = [T](double t, int foot) {
    const int step = static_cast<int>(std::floor(t / T + 1e-9));
    return (step % 2 == 0) == (foot == 0);
  };
  const mj::ReplayResult r = replayer.run(gait, ro);
  const mj::ReplayMetrics& met = r.metrics;
  const double speedError = std::abs(met.forwardSpeedError) / std::abs(met.planForwardSpeed);
  std::printf(
      "[walk replay] cycles %.2f (%.1f steps), fell %d (at %.3f s), joint_rms_rad %.4f (max "
      "%.4f), forward speed plan %.4f sim %.4f (error %.1f %%), contact_agreement %.3f, base "
      "position rms %.4f m, orientation rms %.4f rad, feedback ratio %.2f, saturated %.3f, "
      "slip %.4f m\n",
      met.cycles, 2 * met.cycles, met.fell, met.fellAt, met.jointRms, met.jointMax,
      met.planForwardSpeed, met.simForwardSpeed, 100 * speedError, met.contactAgreement,
      met.basePositionRms, met.baseOrientationRms, met.feedbackRatio, met.saturatedFraction,
      met.footSlipMax);
  EXPECT_GE(met.cycles, 5.0);
  EXPECT_FALSE(met.fell);
  EXPECT_LE(met.jointRms, 0.05);
  EXPECT_LE(speedError, 0.10);
  EXPECT_GE(met.contactAgreement, 0.90);
  EXPECT_LE(met.baseOrientationRms, 0.05);
}

}  // namespace
