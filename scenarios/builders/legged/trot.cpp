#include "colloco/legged/trot.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/legged/contact_phase.hpp"

namespace colloco::legged {

namespace {

const char* const kLegJoints[3] = {"rotator", "elevator", "knee"};

/// "fl" ↔ "fr", "hl" ↔ "hr" (the leg prefix of a joint or frame name); other names unchanged.
std::string mirrorName(const std::string& name) {
  if (name.size() < 2) return name;
  std::string out = name;
  if ((name[0] == 'f' || name[0] == 'h') && (name[1] == 'l' || name[1] == 'r') &&
      (name.size() == 2 || name[2] == '_'))
    out[1] = name[1] == 'l' ? 'r' : 'l';
  return out;
}

std::vector<std::string> feetOf(const std::vector<std::string>& legs) {
  std::vector<std::string> out;
  for (const auto& l : legs) out.push_back(l + "_foot");
  return out;
}

/// Per-leg inverse kinematics: moves the three joints of `leg` so that its foot reaches the world
/// point `target` (Gauss–Newton with a small damping, within the joint limits).
void legInverseKinematics(const Model& model, Data& data, const std::string& leg,
                          const Vec3& target, VecX& q) {
  const int foot = model.frameIndex(leg + "_foot");
  int joints[3];
  for (int k = 0; k < 3; ++k) joints[k] = requireJoint(model, leg + "_" + kLegJoints[k]);
  MatX Jp(3, model.nv);
  dampedLegInverseKinematics(
      model, joints,
      [&](const VecX& qk) -> Vec3 {
        forwardKinematics(model, data, qk);
        return target - framePlacement(model, data, foot).p;
      },
      [&]() -> const MatX& {
        framePointJacobian(model, data, foot, Jp);
        return Jp;
      },
      q);
}

}  // namespace

void jointMirrorMap(const Model& model, std::vector<int>& perm, std::vector<double>& sign) {
  reflectionJointMap(model, mirrorName, perm, sign);
}

TrotProblem buildTrotProblem(const TrotOptions& options) {
  TrotProblem trot;
  trot.options = options;
  UrdfOptions uo;
  uo.floatingBase = true;
  auto model = std::make_shared<Model>(loadUrdf(options.urdf, uo));
  for (const auto& leg : {"fl", "fr", "hl", "hr"}) {
    for (const char* j : kLegJoints) requireJoint(*model, std::string(leg) + "_" + j);
    if (model->frameIndex(std::string(leg) + "_foot") < 0)
      throw ModelError(options.urdf + ": no foot link '" + leg + "_foot'");
  }
  trot.model = model;
  const int nu = static_cast<int>(actuatedJoints(*model).size());
  const double half = 0.5 * options.period;
  trot.strideLength = options.speed * options.period;
  trot.stanceFeet = {feetOf(options.stanceLegs), feetOf(options.swingLegs)};
  trot.swingFeet = {feetOf(options.swingLegs), feetOf(options.stanceLegs)};

  std::vector<int> jperm;
  std::vector<double> jsign;
  jointMirrorMap(*model, jperm, jsign);
  setMirrorMaps(trot, jperm, jsign);

  const std::vector<int> stance = frameIndices(*model, trot.stanceFeet[0]);
  const std::vector<int> swing = frameIndices(*model, trot.swingFeet[0]);
  GaitPhaseBounds bounds;
  bounds.velocityLimitScale = options.velocityLimitScale;
  bounds.baseHeightMin = options.footRadius;
  bounds.baseHeightMax = 0.3;
  Phase ph = periodicGaitPhase(*model, std::make_shared<ContactPhaseDynamics>(model, stance),
                               "trot_half", trot.stanceFeet[0], bounds, half, options.gridPoints);

  // stance feet on the ground and at rest at the phase start
  auto onGround = std::make_shared<FootHeightConstraint>(model, stance, options.footRadius);
  onGround->upper = onGround->lower;
  ph.initialConstraints.push_back(onGround);
  ph.initialConstraints.push_back(std::make_shared<FootVelocityConstraint>(model, stance));
  // forces and swing clearance at every grid point
  ph.pathConstraints.push_back(std::make_shared<ContactForceConstraint>(
      model, stance, options.friction, options.minNormalForce));
  ph.pathConstraints.push_back(std::make_shared<FootHeightConstraint>(
      model, swing, options.footRadius, options.clearance, options.clearanceMargin, half));
  ph.lagrangeCosts.push_back(std::make_shared<ControlEffortCost>(
      options.effortWeight * Eigen::MatrixXd::Identity(nu, nu)));

  addMirroredPhase(trot, std::move(ph), 0.5 * trot.strideLength);
  setGaitGuess(trot, trotInitialGuess(trot), half);
  return trot;
}

Trajectory trotInitialGuess(const TrotProblem& trot) {
  const Model& model = *trot.model;
  const TrotOptions& o = trot.options;
  const int nv = model.nv, N = o.gridPoints;
  const double half = 0.5 * o.period, D = trot.strideLength;
  Data data(model);

  // nominal foot positions: straight legs at q = 0, base at the origin
  VecX q0 = VecX::Zero(nv);
  forwardKinematics(model, data, q0);
  std::vector<std::string> legs = o.stanceLegs;
  legs.insert(legs.end(), o.swingLegs.begin(), o.swingLegs.end());
  std::vector<Vec3> nominal;
  for (const auto& leg : legs)
    nominal.push_back(framePlacement(model, data, model.frameIndex(leg + "_foot")).p);

  // a crouched seed: front knees behind the hips, hind knees in front
  VecX seed = VecX::Zero(nv);
  for (const auto& leg : legs) {
    const bool front = leg[0] == 'f';
    seed[model.jointIndex(leg + "_rotator")] = front ? -0.7 : 0.7;
    seed[model.jointIndex(leg + "_knee")] = 1.4;
  }
  const int bx = model.jointIndex("base_x"), bz = model.jointIndex("base_z");
  auto configuration = [&](double t, VecX& q) {
    const double s = t / half;
    q[bx] = 0.5 * D * s;
    q[bz] = o.bodyHeight;
    for (size_t k = 0; k < legs.size(); ++k) {
      const bool inStance = k < o.stanceLegs.size();
      Vec3 target = nominal[k];
      target[2] = o.footRadius;
      if (inStance) {
        target[0] += 0.25 * D;
      } else {
        target[0] += -0.25 * D + D * 0.5 * (1.0 - std::cos(M_PI * s));
        target[2] += (o.clearance + 0.005) * std::sin(M_PI * s);
      }
      legInverseKinematics(model, data, legs[k], target, q);
    }
  };

  TrajectoryPhase ph = guessPhase(trot, "trot_half", N, trot.stanceFeet[0]);
  const std::vector<int> actuated = actuatedJoints(model);
  const int nu = static_cast<int>(actuated.size());
  const std::vector<int> stance = frameIndices(model, trot.stanceFeet[0]);
  const int k = static_cast<int>(stance.size());
  MatX Jc(3 * k, nv), Jp(3, nv);
  sampleGuessStates(ph, configuration, seed, half, 1e-6, false);
  for (int j = 0; j < N; ++j) {
    const VecX q = ph.states.col(j).head(nv);
    // quasi-static torques: base rows g_b = J_c,bᵀ f (least squares), then τ = g_a − J_c,aᵀ f
    const VecX g = gravityForces(model, data, q);
    forwardKinematics(model, data, q);
    for (int c = 0; c < k; ++c) {
      framePointJacobian(model, data, stance[c], Jp);
      Jc.middleRows(3 * c, 3) = Jp;
    }
    const MatX Jb = Jc.leftCols(6).transpose();  // 6 × 3k
    const MatX H = Jb.transpose() * Jb + 1e-6 * MatX::Identity(3 * k, 3 * k);
    const VecX f = H.ldlt().solve(Jb.transpose() * g.head(6));
    const VecX tau = g - Jc.transpose() * f;
    for (int c = 0; c < nu; ++c) ph.controls(c, j) = tau[actuated[c]];
  }
  Trajectory guess;
  guess.phases.push_back(ph);
  return guess;
}

Trajectory mirroredCycle(const TrotProblem& trot, const Trajectory& halfCycle) {
  Trajectory out = halfCycle;
  const TrajectoryPhase& a = halfCycle.phases.at(0);
  TrajectoryPhase b = mirroredPhase(trot, a, 0.5 * trot.strideLength);
  b.name = a.name + "_mirror";
  b.contacts.clear();
  for (const auto& c : a.contacts) b.contacts.push_back(mirrorName(c));
  out.phases.push_back(b);
  return out;
}

TrotSolution solveTrot(TrotProblem& trot, const CollocationOptions& options) {
  CollocationResult r = solvePeriodicGait(trot, options);
  TrotSolution sol;
  sol.report = r.report;
  sol.halfCycle = r.trajectory;
  if (!sol.halfCycle.phases.empty()) {
    sol.halfCycle.phases[0].contacts = trot.stanceFeet[0];
    sol.cycle = mirroredCycle(trot, sol.halfCycle);
  }
  return sol;
}

}  // namespace colloco::legged
