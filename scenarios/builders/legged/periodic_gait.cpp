#include "colloco/legged/periodic_gait.hpp"

#include "colloco/legged/contact_phase.hpp"

namespace colloco::legged {

void reflectionJointMap(const Model& model,
                        const std::function<std::string(const std::string&)>& partner,
                        std::vector<int>& perm, std::vector<double>& sign) {
  perm.assign(model.nv, 0);
  sign.assign(model.nv, 1.0);
  for (int i = 0; i < model.nv; ++i) {
    const std::string& n = model.jointName[i];
    perm[i] = requireJoint(model, partner(n));
    // reflection y → −y: base_y and the rotations about z and x change sign; the legs' joint
    // axes are mirrored in the URDFs, so every leg angle maps with +1 onto its partner's
    if (n == "base_y" || n == "base_yaw" || n == "base_roll") sign[i] = -1.0;
  }
}

void setMirrorMaps(PeriodicGaitProblem& gait, const std::vector<int>& perm,
                   const std::vector<double>& sign) {
  const int nv = gait.model->nv;
  gait.mirrorPermutation.resize(2 * nv);
  gait.mirrorSign.resize(2 * nv);
  for (int i = 0; i < nv; ++i) {
    gait.mirrorPermutation[i] = perm[i];
    gait.mirrorPermutation[nv + i] = nv + perm[i];
    gait.mirrorSign[i] = gait.mirrorSign[nv + i] = sign[i];
  }
  const std::vector<int> actuated = actuatedJoints(*gait.model);
  gait.controlPermutation.clear();
  gait.controlSign.clear();
  for (size_t c = 0; c < actuated.size(); ++c) {
    const int partner = perm[actuated[c]];
    int pc = 0;
    while (actuated[pc] != partner) ++pc;
    gait.controlPermutation.push_back(pc);
    gait.controlSign.push_back(sign[actuated[c]]);
  }
}

Phase periodicGaitPhase(const Model& model, std::shared_ptr<Dynamics> dynamics,
                        const std::string& name, const std::vector<std::string>& contacts,
                        const GaitPhaseBounds& bounds, double duration, int gridPoints) {
  const int nv = model.nv;
  const std::vector<int> actuated = actuatedJoints(model);
  const int nu = static_cast<int>(actuated.size());
  Phase ph(std::move(dynamics), name);
  for (const auto& j : model.jointName) ph.stateNames.push_back(j);
  for (const auto& j : model.jointName) ph.stateNames.push_back(j + "_velocity");
  for (int i : actuated) ph.controlNames.push_back(model.jointName[i] + "_effort");
  ph.contacts = contacts;

  // limits from the URDF; the base is kept within a generous box
  for (int i = 0; i < nv; ++i) {
    if (!model.actuated[i]) continue;
    ph.stateLower[i] = model.lowerLimit[i];
    ph.stateUpper[i] = model.upperLimit[i];
    const double vmax = bounds.velocityLimitScale * model.velocityLimit[i];
    ph.stateLower[nv + i] = -vmax;
    ph.stateUpper[nv + i] = vmax;
  }
  const int bz = requireJoint(model, "base_z");
  ph.stateLower[bz] = bounds.baseHeightMin;
  ph.stateUpper[bz] = bounds.baseHeightMax;
  for (const char* r : {"base_yaw", "base_pitch", "base_roll"}) {
    const int i = requireJoint(model, r);
    ph.stateLower[i] = -0.5;
    ph.stateUpper[i] = 0.5;
  }
  for (int c = 0; c < nu; ++c) {
    ph.controlLower[c] = -model.effortLimit[actuated[c]];
    ph.controlUpper[c] = model.effortLimit[actuated[c]];
  }
  ph.fixDuration(duration);
  ph.fixInitialState(requireJoint(model, "base_x"), 0.0);
  ph.gridPoints = gridPoints;
  return ph;
}

void addMirroredPhase(PeriodicGaitProblem& gait, Phase phase, double advance) {
  gait.problem.addPhase(std::move(phase));
  std::vector<double> offset(2 * gait.model->nv, 0.0);
  offset[requireJoint(*gait.model, "base_x")] = -advance;
  PhaseLinkage link = PhaseLinkage::periodic(0, 0, gait.mirrorPermutation, gait.mirrorSign, offset);
  link.name = "mirror_periodicity";
  gait.problem.linkages.push_back(link);
}

void setGaitGuess(PeriodicGaitProblem& gait, Trajectory guess, double duration) {
  gait.guess = std::move(guess);
  Phase& p0 = gait.problem.phases[0];
  p0.guessInitial = gait.guess.phases[0].states.col(0);
  p0.guessFinal = gait.guess.phases[0].states.rightCols(1);
  p0.guessControl = gait.guess.phases[0].controls.col(0);
  p0.guessDuration = duration;
  gait.problem.validate();
}

TrajectoryPhase guessPhase(const PeriodicGaitProblem& gait, const std::string& name, int gridPoints,
                           const std::vector<std::string>& contacts) {
  const int nv = gait.model->nv;
  TrajectoryPhase ph;
  ph.name = name;
  ph.startTime = 0.0;
  ph.states.resize(2 * nv, gridPoints);
  ph.stateDerivatives.setZero(2 * nv, gridPoints);
  ph.controls.resize(static_cast<int>(actuatedJoints(*gait.model).size()), gridPoints);
  if (!gait.problem.phases.empty()) {
    ph.stateNames = gait.problem.phases[0].stateNames;
    ph.controlNames = gait.problem.phases[0].controlNames;
  }
  ph.contacts = contacts;
  return ph;
}

void sampleGuessStates(TrajectoryPhase& ph, const std::function<void(double, VecX&)>& configuration,
                       const VecX& seed, double duration, double dt, bool accelerations) {
  const int N = static_cast<int>(ph.states.cols()), nv = static_cast<int>(seed.size());
  VecX q = seed, qa = seed, qb = seed;
  for (int j = 0; j < N; ++j) {
    const double t = duration * j / (N - 1);
    ph.times.push_back(t);
    configuration(t, q);
    qa = q;
    qb = q;
    configuration(t + dt, qa);
    configuration(t - dt, qb);
    const VecX v = (qa - qb) / (2 * dt);
    ph.states.col(j) << q, v;
    ph.stateDerivatives.col(j).head(nv) = v;
    if (accelerations) ph.stateDerivatives.col(j).tail(nv) = (qa - 2 * q + qb) / (dt * dt);
  }
}

TrajectoryPhase mirroredPhase(const PeriodicGaitProblem& gait, const TrajectoryPhase& a,
                              double advance) {
  TrajectoryPhase b = a;
  const double T = a.duration();
  const int nx = a.nx(), nu = a.nu();
  const int bx = gait.model->jointIndex("base_x");
  b.startTime = a.startTime + T;
  for (auto& t : b.times) t += T;
  for (int j = 0; j < a.gridPoints(); ++j) {
    for (int i = 0; i < nx; ++i) {
      b.states(i, j) = gait.mirrorSign[i] * a.states(gait.mirrorPermutation[i], j);
      b.stateDerivatives(i, j) =
          gait.mirrorSign[i] * a.stateDerivatives(gait.mirrorPermutation[i], j);
    }
    b.states(bx, j) += advance;
    for (int c = 0; c < nu; ++c)
      b.controls(c, j) = gait.controlSign[c] * a.controls(gait.controlPermutation[c], j);
  }
  return b;
}

CollocationResult solvePeriodicGait(PeriodicGaitProblem& gait, const CollocationOptions& options) {
  CollocationOptions opt = options;
  auto setDefault = [&](const std::string& name, double value) {
    if (!opt.solver.numericOptions.count(name)) opt.solver.numericOptions[name] = value;
  };
  // tol 1e-4 (scaled KKT error) stops within 1 % of the objective of a 1e-6 solve in less than
  // half the iterations; constraints are still met to 1e-6 (absolute)
  setDefault("tol", 1e-4);
  setDefault("constr_viol_tol", 1e-6);
  if (!opt.solver.intOptions.count("max_iter")) opt.solver.intOptions["max_iter"] = 1000;
  if (!opt.solver.stringOptions.count("mu_strategy"))
    opt.solver.stringOptions["mu_strategy"] = "adaptive";
  return solveCollocation(gait.problem, opt, &gait.guess);
}

}  // namespace colloco::legged
