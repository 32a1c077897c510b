#include "colloco/humanoid/walk.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/legged/contact_phase.hpp"
#include "colloco/legged/periodic_gait.hpp"
#include "colloco/ocp/costs.hpp"

namespace colloco::humanoid {

using legged::requireFrame;
using legged::requireJoint;

namespace {

const char* const kLegJoints[6] = {"hip_yaw", "hip_roll",    "hip_pitch",
                                   "knee",    "ankle_pitch", "ankle_roll"};

/// "l_*" ↔ "r_*"; other names unchanged.
std::string mirrorName(const std::string& name) {
  if (name.size() >= 2 && name[1] == '_' && (name[0] == 'l' || name[0] == 'r')) {
    std::string out = name;
    out[0] = name[0] == 'l' ? 'r' : 'l';
    return out;
  }
  return name;
}

/// Orientation error e with R_target ≈ exp([e]×) R for small errors.
Vec3 rotationError(const Eigen::Matrix3d& R, const Eigen::Matrix3d& target) {
  Vec3 e = Vec3::Zero();
  for (int c = 0; c < 3; ++c) e += 0.5 * R.col(c).cross(target.col(c));
  return e;
}

/// 6-D inverse kinematics of one leg: moves its six joints so that its sole reaches the world
/// pose `target` (damped Gauss–Newton within the joint limits).
void legInverseKinematics(const Model& model, Data& data, const std::string& side,
                          const SE3& target, VecX& q) {
  const int sole = model.frameIndex(side + "_sole");
  int joints[6];
  for (int k = 0; k < 6; ++k) joints[k] = requireJoint(model, side + "_" + kLegJoints[k]);
  MatX J6(6, model.nv);
  legged::dampedLegInverseKinematics(
      model, joints,
      [&](const VecX& qk) -> Vec6 {
        forwardKinematics(model, data, qk);
        const SE3 s = framePlacement(model, data, sole);
        Vec6 e;
        e.head<3>() = rotationError(s.R, target.R);
        e.tail<3>() = target.p - s.p;
        return e;
      },
      [&]() -> const MatX& {
        frameJacobian(model, data, sole, J6);
        return J6;
      },
      q);
}

}  // namespace

std::vector<std::string> soleCorners(const std::string& side) {
  return {side + "_sole_fl", side + "_sole_fr", side + "_sole_hl", side + "_sole_hr"};
}

void humanoidMirrorMap(const Model& model, std::vector<int>& perm, std::vector<double>& sign) {
  // the URDF mirrors the yaw and roll axes of the right leg, so every leg angle maps with +1
  legged::reflectionJointMap(model, mirrorName, perm, sign);
}

WalkProblem buildWalkProblem(const WalkOptions& options) {
  WalkProblem walk;
  walk.options = options;
  UrdfOptions uo;
  uo.floatingBase = true;
  auto model = std::make_shared<Model>(loadUrdf(options.urdf, uo));
  for (const char* side : {"l", "r"}) {
    for (const char* j : kLegJoints) requireJoint(*model, std::string(side) + "_" + j);
    requireFrame(*model, std::string(side) + "_sole");
    // sole corners, in the sole frame (x forward, y left)
    const double hl = 0.5 * options.sole.length, hw = 0.5 * options.sole.width;
    const std::vector<std::string> names = soleCorners(side);
    const double xs[4] = {hl, hl, -hl, -hl}, ys[4] = {hw, -hw, hw, -hw};
    for (int k = 0; k < 4; ++k) {
      SE3 placement;
      placement.p = Vec3(xs[k], ys[k], 0.0);
      model->addFrame(names[k], std::string(side) + "_sole", placement);
    }
  }
  walk.model = model;
  const int nv = model->nv, nx = 2 * nv;
  const int nu = static_cast<int>(legged::actuatedJoints(*model).size());
  const double T = options.stepTime;
  walk.stepLength = options.speed * T;
  walk.stanceSole = {"l_sole", "r_sole"};
  walk.swingSole = {"r_sole", "l_sole"};

  std::vector<int> jperm;
  std::vector<double> jsign;
  humanoidMirrorMap(*model, jperm, jsign);
  legged::setMirrorMaps(walk, jperm, jsign);

  const int stance = requireFrame(*model, "l_sole"), swing = requireFrame(*model, "r_sole");
  legged::GaitPhaseBounds bounds;
  bounds.velocityLimitScale = options.velocityLimitScale;
  bounds.baseHeightMin = 0.10;
  bounds.baseHeightMax = 0.35;
  Phase ph =
      legged::periodicGaitPhase(*model, std::make_shared<SolePhaseDynamics>(model, stance),
                                "step_left_stance", {"l_sole"}, bounds, T, options.gridPoints);

  // stance sole flat on the ground and at rest at the phase start
  ph.initialConstraints.push_back(std::make_shared<SoleOnGroundConstraint>(model, stance));
  ph.initialConstraints.push_back(std::make_shared<SoleVelocityConstraint>(model, stance));
  // wrench, swing clearance, no foot collision at every grid point
  ph.pathConstraints.push_back(std::make_shared<SoleWrenchConstraint>(model, stance, options.sole));
  ph.pathConstraints.push_back(std::make_shared<legged::FootHeightConstraint>(
      model, legged::frameIndices(*model, soleCorners("r")), 0.0, options.clearance,
      options.clearanceMargin, T));
  ph.pathConstraints.push_back(
      std::make_shared<FootSeparationConstraint>(model, stance, swing, options.footSeparation));
  ph.lagrangeCosts.push_back(std::make_shared<ControlEffortCost>(
      options.effortWeight * Eigen::MatrixXd::Identity(nu, nu)));
  if (options.velocityWeight > 0) {
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(nx, nx);
    Q.bottomRightCorner(nv, nv).setIdentity();
    Q *= options.velocityWeight;
    ph.lagrangeCosts.push_back(std::make_shared<StateTrackingCost>(
        StateTrackingCost::constant(Q, Eigen::VectorXd::Zero(nx))));
  }

  legged::addMirroredPhase(walk, std::move(ph), walk.stepLength);
  legged::setGaitGuess(walk, walkInitialGuess(walk), T);
  return walk;
}

Trajectory walkInitialGuess(const WalkProblem& walk) {
  const Model& model = *walk.model;
  const WalkOptions& o = walk.options;
  const int nv = model.nv, N = o.gridPoints;
  const double T = o.stepTime, L = walk.stepLength;
  Data data(model);

  // a crouched seed: hip pitch a, knee 2a, ankle pitch a keeps the sole flat
  VecX seed = VecX::Zero(nv);
  for (const char* side : {"l", "r"}) {
    const std::string s = side;
    seed[model.jointIndex(s + "_hip_pitch")] = 0.4;
    seed[model.jointIndex(s + "_knee")] = 0.8;
    seed[model.jointIndex(s + "_ankle_pitch")] = 0.4;
  }
  const int bx = model.jointIndex("base_x"), by = model.jointIndex("base_y"),
            bz = model.jointIndex("base_z");
  auto configuration = [&](double t, VecX& q) {
    const double s = t / T;
    q[bx] = L * s;
    q[by] = o.swayGuess * std::sin(M_PI * s);
    q[bz] = o.bodyHeight;
    SE3 stance, swing;
    stance.p = Vec3(0.5 * L, o.footY, 0.0);
    swing.p = Vec3(-0.5 * L + 2.0 * L * 0.5 * (1.0 - std::cos(M_PI * s)), -o.footY,
                   (o.clearance + 0.005) * std::sin(M_PI * s));
    legInverseKinematics(model, data, "l", stance, q);
    legInverseKinematics(model, data, "r", swing, q);
  };

  TrajectoryPhase ph = legged::guessPhase(walk, "step_left_stance", N, {walk.stanceSole[0]});
  const std::vector<int> actuated = legged::actuatedJoints(model);
  const int nu = static_cast<int>(actuated.size());
  const int stance = model.frameIndex(walk.stanceSole[0]);
  MatX J6(6, nv);
  legged::sampleGuessStates(ph, configuration, seed, T, 1e-4, true);
  for (int j = 0; j < N; ++j) {
    const VecX q = ph.states.col(j).head(nv), v = ph.states.col(j).tail(nv),
               a = ph.stateDerivatives.col(j).tail(nv);
    // inverse dynamics; the stance wrench balances the base rows: τ_b = J_bᵀ w
    const VecX tauFull = rnea(model, data, q, v, a);
    forwardKinematics(model, data, q);
    frameJacobian(model, data, stance, J6);
    const Eigen::Matrix<double, 6, 6> Jb = J6.leftCols(6);
    const Vec6 w = Jb.transpose().fullPivLu().solve(tauFull.head(6));
    const VecX tau = tauFull - J6.transpose() * w;
    for (int c = 0; c < nu; ++c) {
      const int i = actuated[c];
      ph.controls(c, j) = std::min(std::max(tau[i], -model.effortLimit[i]), model.effortLimit[i]);
    }
  }
  Trajectory guess;
  guess.phases.push_back(ph);
  return guess;
}

Trajectory mirroredCycle(const WalkProblem& walk, const Trajectory& step) {
  Trajectory out = step;
  TrajectoryPhase b = legged::mirroredPhase(walk, step.phases.at(0), walk.stepLength);
  b.name = "step_right_stance";
  b.contacts = {walk.stanceSole[1]};
  out.phases.push_back(b);
  return out;
}

WalkSolution solveWalk(WalkProblem& walk, const CollocationOptions& options) {
  CollocationResult r = legged::solvePeriodicGait(walk, options);
  WalkSolution sol;
  sol.report = r.report;
  sol.step = r.trajectory;
  if (!sol.step.phases.empty()) {
    sol.step.phases[0].contacts = {walk.stanceSole[0]};
    sol.cycle = mirroredCycle(walk, sol.step);
  }
  return sol;
}

}  // namespace colloco::humanoid
