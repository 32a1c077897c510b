#include "colloco/scenario/builder.hpp"
#include "colloco/util/file_io.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "colloco/dynamics/kinematics.hpp"
#include "colloco/muscle/musculoskeletal_dynamics.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/nlp/report_json.hpp"
#include "colloco/ocp/contact_guess.hpp"
#include "colloco/ocp/contact_phase.hpp"
#include "colloco/ocp/flat_contact.hpp"
#include "colloco/scenario/joint_space_dynamics.hpp"
#include "colloco/scenario/plan_checks.hpp"

namespace colloco::scenario {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Midpoint of [lo, hi] where finite; else the finite end, else `fallback` clamped.
double inside(double lo, double hi, double fallback) {
  if (std::isfinite(lo) && std::isfinite(hi)) return 0.5 * (lo + hi);
  return std::min(std::max(fallback, lo), hi);
}

// A C¹ cubic (Catmull–Rom slopes) through the reference samples of the tracked joints, written
// into the state-sized vectors r and ṙ (untracked entries zero). Time is since the phase start.
struct ReferenceSpline {
  std::vector<double> time;                       // shifted to start at 0
  std::vector<int> state;                         // state index of each tracked joint
  std::vector<std::vector<double>> value, slope;  // per tracked joint, per sample

  void eval(double t, VecRef r, VecRef rdot) const {
    r.setZero();
    rdot.setZero();
    const int n = static_cast<int>(time.size());
    t = std::min(std::max(t, time.front()), time.back());
    int j = 0;
    while (j < n - 2 && t > time[j + 1]) ++j;
    const double h = time[j + 1] - time[j], s = (t - time[j]) / h;
    const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s,
                 h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
    const double d00 = (6 * s * s - 6 * s) / h, d10 = 3 * s * s - 4 * s + 1,
                 d01 = (-6 * s * s + 6 * s) / h, d11 = 3 * s * s - 2 * s;
    for (size_t k = 0; k < state.size(); ++k) {
      const auto& y = value[k];
      const auto& m = slope[k];
      r[state[k]] = h00 * y[j] + h10 * h * m[j] + h01 * y[j + 1] + h11 * h * m[j + 1];
      rdot[state[k]] = d00 * y[j] + d10 * m[j] + d01 * y[j + 1] + d11 * m[j + 1];
    }
  }
};

std::shared_ptr<ReferenceSpline> makeSpline(const Tracking& tr, const Model& model) {
  auto sp = std::make_shared<ReferenceSpline>();
  for (double t : tr.time) sp->time.push_back(t - tr.time.front());
  const int n = static_cast<int>(sp->time.size());
  for (const auto& [joint, y] : tr.positions) {
    sp->state.push_back(model.jointIndex(joint));
    std::vector<double> m(n);
    for (int i = 0; i < n; ++i) {
      const int a = std::max(i - 1, 0), b = std::min(i + 1, n - 1);
      m[i] = (y[b] - y[a]) / (sp->time[b] - sp->time[a]);
    }
    sp->value.push_back(y);
    sp->slope.push_back(m);
  }
  return sp;
}

void applyRanges(const std::map<std::string, Range>& ranges, const std::vector<std::string>& keys,
                 int offset, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  for (size_t i = 0; i < keys.size(); ++i) {
    const auto it = ranges.find(keys[i]);
    if (it == ranges.end()) continue;
    lo[offset + i] = it->second.min;
    hi[offset + i] = it->second.max;
  }
}

SolverOptions solverOptions(const Scenario& sc) {
  SolverOptions o;
  o.verbose = sc.solver.verbose;
  o.maxWallSeconds = sc.solver.maxWallTime;
  // defaults measured on the kick (see scenarios/builders/README.md): L-BFGS Hessian
  o.set("hessian_approximation", "limited-memory");
  if (sc.solver.hessian != "limited_memory") o.set("hessian_approximation", "exact");
  for (const auto& [name, value] : sc.solver.ipopt) {
    const std::string error = setIpoptOptionFromText(o, name, value);
    if (!error.empty()) throw InputFileError(sc.file + ": solver.ipopt." + name + ": " + error);
  }
  return o;
}

}  // namespace

namespace {

/// The phase whose end leads into phase k (k − 1, or for phase 0 the source of a linkage into
/// it, −1 if none) and whether that link mirrors the contacts.
std::pair<int, bool> predecessor(const Scenario& sc, int k) {
  if (k > 0) return {k - 1, false};
  for (const auto& l : sc.linkages)
    if (l.to == 0) return {l.from, l.type == LinkageSpec::Type::Mirror};
  return {-1, false};
}

std::vector<int> framesOf(const Model& model, const std::vector<std::string>& names) {
  std::vector<int> out;
  for (const auto& n : names) out.push_back(model.frameIndex(n));
  return out;
}

/// Per point contact of `names`: its sphere radius where the sphere rolls, else 0.
std::vector<double> rollingOf(const Scenario& sc, const std::vector<std::string>& names) {
  std::vector<double> out;
  for (const auto& n : names) {
    const ContactSpec* c = sc.contact(n);
    out.push_back(c && c->rolling ? c->radius : 0.0);
  }
  return out;
}

/// The corner frames of a flat contact, added to `model` once: "<frame>_corner_<k>", k = 0..3
/// at (±length/2, ±width/2, 0) in the contact frame.
std::vector<std::string> soleCorners(Model& model, const ContactSpec& c) {
  std::vector<std::string> names;
  const double hl = 0.5 * c.length, hw = 0.5 * c.width;
  const double xs[4] = {hl, hl, -hl, -hl}, ys[4] = {hw, -hw, hw, -hw};
  for (int k = 0; k < 4; ++k) {
    const std::string name = c.frame + "_corner_" + std::to_string(k);
    if (model.frameIndex(name) < 0) {
      SE3 placement;
      placement.p = Vec3(xs[k], ys[k], 0.0);
      model.addFrame(name, c.frame, placement);
    }
    names.push_back(name);
  }
  return names;
}

}  // namespace

BuiltProblem buildProblem(const Scenario& sc, int gridOverride) {
  BuiltProblem out;
  // contact scenarios add the sole corners of flat contacts as frames
  auto extended = std::make_shared<Model>(*sc.model);
  std::map<std::string, std::vector<std::string>> corners;
  for (const auto& c : sc.contacts)
    if (c.type == ContactSpec::Type::Flat) corners[c.frame] = soleCorners(*extended, c);
  const std::shared_ptr<const Model> modelPtr = extended;
  const Model& model = *modelPtr;
  const int nv = model.nv, nm = sc.nm();
  for (size_t k = 0; k < sc.phases.size(); ++k) {
    const ScenarioPhase& ps = sc.phases[k];
    std::shared_ptr<Dynamics> dyn;
    std::vector<std::string> controlKeys;  // control names as the scenario file writes them
    const auto fail = [&](const std::string& what) { throw InputFileError(ps.mark.message(what)); };
    std::vector<std::string> points, flats;
    for (const auto& c : ps.contacts)
      (sc.contact(c)->type == ContactSpec::Type::Flat ? flats : points).push_back(c);
    if (sc.muscleModel) {
      auto md = std::make_shared<MusculoskeletalDynamics>(sc.model, sc.muscleModel);
      out.stateNames = md->stateNames();
      out.controlNames = md->controlNames();
      for (const auto& m : sc.muscleModel->muscles) controlKeys.push_back(m.name);
      dyn = md;
    } else {
      auto jd = std::make_shared<JointSpaceDynamics>(modelPtr);
      out.stateNames = jd->stateNames();
      out.controlNames = jd->controlNames();
      for (int j : jd->actuatedJoints()) controlKeys.push_back(model.jointName[j]);
      dyn = jd;
      if (!flats.empty() && !points.empty())
        fail("phase '" + ps.name +
             "': flat and point contacts in one phase are not supported (use one kind)");
      try {
        if (!points.empty())
          dyn = std::make_shared<PointContactDynamics>(modelPtr, framesOf(model, points),
                                                       rollingOf(sc, points));
        else if (!flats.empty())
          dyn = std::make_shared<FlatContactDynamics>(modelPtr, framesOf(model, flats));
      } catch (const ModelError& e) {
        fail(std::string("phase '") + ps.name + "': " + e.what());
      }
    }
    out.dynamics.push_back(dyn);
    colloco::Phase phase(dyn, ps.name);
    phase.stateNames = out.stateNames;
    phase.controlNames = out.controlNames;
    phase.contacts = ps.contacts;
    phase.gridPoints = gridOverride > 0 ? gridOverride : ps.gridPoints;
    if (phase.gridPoints < 2) throw InputFileError("--grid: a grid needs at least 2 points");

    // path bounds: URDF limits, then the scenario's overrides
    for (int i = 0; i < nv; ++i) {
      phase.stateLower[i] = model.lowerLimit[i];
      phase.stateUpper[i] = model.upperLimit[i];
      phase.stateLower[nv + i] = -model.velocityLimit[i];
      phase.stateUpper[nv + i] = model.velocityLimit[i];
    }
    for (int m = 0; m < nm; ++m) {
      phase.stateLower[2 * nv + m] = 0.0;
      phase.stateUpper[2 * nv + m] = 1.0;
    }
    std::vector<std::string> muscleNames;
    for (int m = 0; m < nm; ++m) muscleNames.push_back(sc.muscleModel->muscles[m].name);
    applyRanges(ps.bounds.positions, model.jointName, 0, phase.stateLower, phase.stateUpper);
    applyRanges(ps.bounds.velocities, model.jointName, nv, phase.stateLower, phase.stateUpper);
    applyRanges(ps.bounds.calcium, muscleNames, 2 * nv, phase.stateLower, phase.stateUpper);
    for (int c = 0; c < phase.nu(); ++c) {
      if (sc.muscleModel) {
        phase.controlLower[c] = 0.0;
        phase.controlUpper[c] = 1.0;
      } else {
        const int j = model.jointIndex(controlKeys[c]);
        phase.controlLower[c] = -model.effortLimit[j];
        phase.controlUpper[c] = model.effortLimit[j];
      }
    }
    applyRanges(ps.controlBounds, controlKeys, 0, phase.controlLower, phase.controlUpper);
    // the drives' torque-speed lines (colloco/model/actuators.hpp): −τ_s <= τ + (τ_s/ω_0) v <= τ_s
    if (!sc.muscleModel) {
      std::vector<int> limited;
      for (int c = 0; c < phase.nu(); ++c) {
        const int j = model.jointIndex(controlKeys[c]);
        if (std::isfinite(model.stallTorque[j]) && std::isfinite(model.noLoadSpeed[j]))
          limited.push_back(c);
      }
      if (!limited.empty()) {
        const int rows = static_cast<int>(limited.size());
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, phase.nx());
        Eigen::MatrixXd B = Eigen::MatrixXd::Zero(rows, phase.nu());
        Eigen::VectorXd lo(rows), hi(rows);
        for (int r = 0; r < rows; ++r) {
          const int c = limited[r], j = model.jointIndex(controlKeys[c]);
          const double ts = model.stallTorque[j];
          B(r, c) = 1.0;
          A(r, nv + j) = ts / model.noLoadSpeed[j];
          lo[r] = -ts;
          hi[r] = ts;
        }
        phase.pathConstraints.push_back(std::make_shared<LinearPointConstraint>(
            std::move(A), std::move(B), std::move(lo), std::move(hi), "torque_speed"));
      }
    }

    // boundary conditions
    const auto boundary = [&](const StateRanges& s, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
      applyRanges(s.positions, model.jointName, 0, lo, hi);
      applyRanges(s.velocities, model.jointName, nv, lo, hi);
      applyRanges(s.calcium, muscleNames, 2 * nv, lo, hi);
    };
    boundary(ps.initial, phase.initialLower, phase.initialUpper);
    boundary(ps.final, phase.finalLower, phase.finalUpper);

    // duration
    if (ps.duration.fixed())
      phase.fixDuration(ps.duration.min);
    else
      phase.freeDuration(ps.duration.min, ps.duration.max, ps.durationGuess);

    // contacts: forces at every grid point, touchdown at the phase start, swing clearance
    const PhaseConstraints& cs = ps.constraints;
    if (!points.empty()) {
      if (!cs.friction)
        fail("phase '" + ps.name + "' has contacts: constraints.friction is needed");
      phase.pathConstraints.push_back(std::make_shared<PointContactForceConstraint>(
          modelPtr, framesOf(model, points), *cs.friction, cs.minNormalForce.value_or(0.0),
          rollingOf(sc, points)));
    }
    if (!flats.empty()) {
      if (!cs.friction || !cs.torsionalFriction)
        fail("phase '" + ps.name +
             "' has a flat contact: constraints.friction and constraints.torsional_friction are "
             "needed");
      // one wrench constraint per flat contact, each on the wrench of the phase's dynamics
      const std::vector<int> flatFrames = framesOf(model, flats);
      for (size_t i = 0; i < flats.size(); ++i) {
        const ContactSpec& f = *sc.contact(flats[i]);
        FlatContactLimits lim;
        lim.length = f.length;
        lim.width = f.width;
        lim.copMargin = cs.copMargin.value_or(0.0);
        lim.friction = *cs.friction;
        lim.torsionalFriction = *cs.torsionalFriction;
        lim.minNormalForce = cs.minNormalForce.value_or(0.0);
        if (!(2 * lim.copMargin < std::min(f.length, f.width)))
          fail("phase '" + ps.name + "': cop_margin leaves no room inside the sole '" + f.frame +
               "'");
        phase.pathConstraints.push_back(std::make_shared<FlatContactWrenchConstraint>(
            modelPtr, flatFrames, static_cast<int>(i), lim));
      }
    }
    // contacts that land at the start of this phase: on the ground and at rest
    const auto [prev, mirrored] = predecessor(sc, static_cast<int>(k));
    std::vector<std::string> landingPoints;
    for (const auto& c : ps.contacts) {
      bool wasActive = false;
      if (prev >= 0)
        for (const auto& pc : sc.phases[prev].contacts)
          if ((mirrored ? mirrorName(*sc.mirrorNaming, pc) : pc) == c) wasActive = true;
      if (wasActive) continue;
      const ContactSpec& spec = *sc.contact(c);
      const int frame = model.frameIndex(c);
      if (spec.type == ContactSpec::Type::Flat) {
        phase.initialConstraints.push_back(
            std::make_shared<FlatOnGroundConstraint>(modelPtr, frame));
        phase.initialConstraints.push_back(
            std::make_shared<FrameSpatialVelocityConstraint>(modelPtr, frame));
      } else {
        landingPoints.push_back(c);
      }
    }
    if (!landingPoints.empty()) {
      const double r = sc.contact(landingPoints[0])->radius;
      for (const auto& c : landingPoints)
        if (sc.contact(c)->radius != r)
          fail("phase '" + ps.name + "': point contacts landing together need one radius");
      auto onGround =
          std::make_shared<FrameHeightConstraint>(modelPtr, framesOf(model, landingPoints), r);
      onGround->upper = onGround->lower;
      phase.initialConstraints.push_back(onGround);
      phase.initialConstraints.push_back(std::make_shared<FrameVelocityConstraint>(
          modelPtr, framesOf(model, landingPoints), rollingOf(sc, landingPoints)));
    }
    if (cs.clearanceHeight) {
      if (!ps.duration.fixed())
        fail("phase '" + ps.name + "': a swing clearance needs a fixed phase duration");
      std::vector<std::string> swingPoints, swingCorners;
      for (const auto& c : sc.contacts) {
        if (std::find(ps.contacts.begin(), ps.contacts.end(), c.frame) != ps.contacts.end())
          continue;
        if (c.type == ContactSpec::Type::Flat) {
          const auto& cn = corners.at(c.frame);
          swingCorners.insert(swingCorners.end(), cn.begin(), cn.end());
        } else {
          swingPoints.push_back(c.frame);
        }
      }
      const double h = *cs.clearanceHeight, margin = cs.clearanceMargin.value_or(0.0);
      if (!swingPoints.empty()) {
        const double r = sc.contact(swingPoints[0])->radius;
        for (const auto& c : swingPoints)
          if (sc.contact(c)->radius != r)
            fail("phase '" + ps.name + "': swing point contacts need one radius");
        phase.pathConstraints.push_back(std::make_shared<FrameHeightConstraint>(
            modelPtr, framesOf(model, swingPoints), r, h, margin, ps.duration.min));
      }
      if (!swingCorners.empty())
        phase.pathConstraints.push_back(std::make_shared<FrameHeightConstraint>(
            modelPtr, framesOf(model, swingCorners), 0.0, h, margin, ps.duration.min));
    }
    if (cs.lateralSeparation)
      phase.pathConstraints.push_back(std::make_shared<LateralSeparationConstraint>(
          modelPtr, model.frameIndex(cs.separationFrames[0]),
          model.frameIndex(cs.separationFrames[1]), *cs.lateralSeparation));

    // guess: states linear between boundary values (or the middle of their bounds)
    for (int i = 0; i < phase.nx(); ++i) {
      const double lo0 = std::max(phase.initialLower[i], phase.stateLower[i]);
      const double hi0 = std::min(phase.initialUpper[i], phase.stateUpper[i]);
      phase.guessInitial[i] = inside(lo0, hi0, 0.0);
      const double lo1 = std::max(phase.finalLower[i], phase.stateLower[i]);
      const double hi1 = std::min(phase.finalUpper[i], phase.stateUpper[i]);
      const bool finalGiven =
          std::isfinite(phase.finalLower[i]) || std::isfinite(phase.finalUpper[i]);
      phase.guessFinal[i] = finalGiven ? inside(lo1, hi1, phase.guessInitial[i])
                                       : std::min(std::max(phase.guessInitial[i], lo1), hi1);
    }
    for (int c = 0; c < phase.nu(); ++c) {
      double g = inside(phase.controlLower[c], phase.controlUpper[c], 0.0);
      if (sc.muscleModel) g = 0.0;  // relaxed muscles unless the scenario says otherwise
      if (sc.guess.allControls) g = *sc.guess.allControls;
      const auto it = sc.guess.controls.find(controlKeys[c]);
      if (it != sc.guess.controls.end()) g = it->second;
      phase.guessControl[c] = std::min(std::max(g, phase.controlLower[c]), phase.controlUpper[c]);
    }

    // objective
    const Objective& ob = ps.objective;
    if (ob.time > 0) phase.mayerCosts.push_back(std::make_shared<MinimumTimeCost>(ob.time));
    double effort = ob.effort;
    if (ps.tracking && ob.tracking > 0) effort += ps.tracking->effortWeight;
    if (effort > 0)
      phase.lagrangeCosts.push_back(std::make_shared<ControlEffortCost>(
          effort * Eigen::MatrixXd::Identity(phase.nu(), phase.nu())));
    if (ob.velocity > 0) {
      Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(phase.nx(), phase.nx());
      Q.block(nv, nv, nv, nv).setIdentity();
      Q *= ob.velocity;
      phase.lagrangeCosts.push_back(std::make_shared<StateTrackingCost>(
          StateTrackingCost::constant(Q, Eigen::VectorXd::Zero(phase.nx()))));
    }
    if (ps.tracking && ob.tracking > 0) {
      const Tracking& tr = *ps.tracking;
      Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(phase.nx(), phase.nx());
      for (const auto& [joint, w] : tr.weights)
        Q(model.jointIndex(joint), model.jointIndex(joint)) = ob.tracking * tr.weight * w;
      const auto spline = makeSpline(tr, model);
      phase.lagrangeCosts.push_back(std::make_shared<StateTrackingCost>(
          Q, [spline](double t, VecRef r, VecRef rdot) { spline->eval(t, r, rdot); }));
      // start the states on the reference
      for (size_t k2 = 0; k2 < spline->state.size(); ++k2) {
        const int i = spline->state[k2];
        if (!std::isfinite(phase.initialLower[i]) && !std::isfinite(phase.initialUpper[i]))
          phase.guessInitial[i] = spline->value[k2].front();
        if (!std::isfinite(phase.finalLower[i]) && !std::isfinite(phase.finalUpper[i]))
          phase.guessFinal[i] = spline->value[k2].back();
      }
    }
    out.problem.addPhase(std::move(phase));
  }

  // linkages: continuity between consecutive phases, then the file's
  if (sc.phases.size() > 1) out.problem.linkConsecutivePhases();
  for (const auto& l : sc.linkages) {
    const int nx = out.problem.phases[l.from].nx();
    std::vector<int> perm(nx);
    std::vector<double> sign(nx, 1.0), offset(nx, 0.0);
    for (int i = 0; i < nx; ++i) perm[i] = i;
    if (l.type == LinkageSpec::Type::Mirror) {
      perm = sc.mirror->statePartner;
      sign = sc.mirror->stateSign;
    }
    for (int i = 0; i < nv; ++i) offset[i] = -l.shift[i];
    PhaseLinkage link = PhaseLinkage::periodic(l.from, l.to, perm, sign, offset);
    link.name = l.type == LinkageSpec::Type::Mirror ? "mirror_periodicity" : "periodicity";
    out.problem.linkages.push_back(link);
  }

  // a contact motion gets a guess from the model's geometry and the schedule
  if (!sc.contacts.empty() && model.floatingBase && sc.guess.trajectory.empty()) {
    ContactGuessOptions go;
    std::map<std::string, int> index;
    for (const auto& c : sc.contacts) {
      index[c.frame] = static_cast<int>(go.contacts.size());
      go.contacts.push_back({model.frameIndex(c.frame), c.type == ContactSpec::Type::Flat,
                             c.type == ContactSpec::Type::Flat ? 0.0 : c.radius});
    }
    const auto addPhase = [&](const ScenarioPhase& ps, const std::string& name, bool mirror,
                              int points) {
      GuessPhase g;
      g.name = name;
      g.duration = ps.durationGuess;
      g.gridPoints = points;
      for (const auto& c : ps.contacts)
        g.active.push_back(index.at(mirror ? mirrorName(*sc.mirrorNaming, c) : c));
      g.clearance = ps.constraints.clearanceHeight.value_or(0.0);
      go.schedule.push_back(g);
    };
    for (size_t k = 0; k < sc.phases.size(); ++k)
      addPhase(sc.phases[k], sc.phases[k].name, false, out.problem.phases[k].gridPoints);
    go.optimizedPhases = static_cast<int>(sc.phases.size());
    const int bx = model.jointIndex("base_x");
    for (const auto& l : sc.linkages) {
      if (l.to != 0) continue;
      go.periodic = true;
      go.cycleAdvance = l.shift[bx];
      if (l.type == LinkageSpec::Type::Mirror) {
        for (const auto& ps : sc.phases) addPhase(ps, ps.name + "_mirror", true, 2);
        go.cycleAdvance += sc.mirror->jointSign[bx] * l.shift[sc.mirror->jointPartner[bx]];
      }
    }
    const Phase& p0 = out.problem.phases[0];
    if (p0.initialLower[bx] == p0.initialUpper[bx]) go.baseX0 = p0.initialLower[bx];
    go.baseHeight = sc.contactGuess.baseHeight.value_or(-1.0);
    go.sway = sc.contactGuess.sway;
    go.seed = limitMidpointSeed(model);
    go.nominal = Eigen::VectorXd::Zero(model.nv);
    for (const auto& [joint, value] : sc.contactGuess.pose) {
      go.seed[model.jointIndex(joint)] = value;
      go.nominal[model.jointIndex(joint)] = value;
    }
    out.guess = contactMotionGuess(model, go);
    for (size_t k = 0; k < out.guess->phases.size(); ++k) {
      Phase& ph = out.problem.phases[k];
      auto& gp = out.guess->phases[k];
      gp.stateNames = ph.stateNames;
      gp.controlNames = ph.controlNames;
      ph.guessInitial = gp.states.col(0);
      ph.guessFinal = gp.states.rightCols(1);
      ph.guessControl = gp.controls.col(0);
    }
  }

  out.collocation.scheme = sc.phases.front().scheme == Scheme::Trapezoidal
                               ? CollocationScheme::Trapezoidal
                               : CollocationScheme::HermiteSimpson;
  out.collocation.solver = solverOptions(sc);
  if (sc.solver.hessian == "jacobian_differences")
    out.collocation.hessian = HessianOption::JacobianDifferences;
  if (sc.solver.hessian == "exact") {
    out.collocation.hessian = HessianOption::Exact;
    for (const Phase& ph : out.problem.phases)
      if (!ph.dynamics->hasWeightedHessian())
        throw InputFileError(sc.file +
                             ": solver.hessian: 'exact' needs second derivatives of the "
                             "dynamics, which phase '" +
                             ph.name +
                             "' does not have (they exist for muscle-driven models without "
                             "contacts, for phases with point or flat contacts and for flight "
                             "phases); use "
                             "jacobian_differences or limited_memory");
  }
  try {
    out.problem.validate();
  } catch (const std::invalid_argument& e) {
    throw InputFileError(sc.file + ": " + e.what());
  }
  return out;
}

Trajectory completeCycle(const Scenario& sc, const Trajectory& solved) {
  Trajectory out = solved;
  for (size_t k = 0; k < out.phases.size() && k < sc.phases.size(); ++k)
    out.phases[k].contacts = sc.phases[k].contacts;
  const LinkageSpec* mirror = nullptr;
  for (const auto& l : sc.linkages)
    if (l.type == LinkageSpec::Type::Mirror && l.to == 0) mirror = &l;
  if (!mirror || solved.phases.empty()) return out;
  const MirrorMap& m = *sc.mirror;
  const int nv = sc.model->nv;
  const double T = solved.endTime() - solved.startTime();
  for (size_t k = 0; k < solved.phases.size(); ++k) {
    const TrajectoryPhase& a = out.phases[k];
    TrajectoryPhase b = a;
    b.name = a.name + "_mirror";
    b.startTime = a.startTime + T;
    for (auto& t : b.times) t += T;
    for (int j = 0; j < a.gridPoints(); ++j) {
      for (int i = 0; i < a.nx(); ++i) {
        const int src = m.statePartner[i];
        const double shift = i < nv ? mirror->shift[src] : 0.0;
        b.states(i, j) = m.stateSign[i] * (a.states(src, j) + shift);
        b.stateDerivatives(i, j) = m.stateSign[i] * a.stateDerivatives(src, j);
      }
      for (int c = 0; c < a.nu(); ++c)
        b.controls(c, j) = m.controlSign[c] * a.controls(m.controlPartner[c], j);
    }
    b.contacts.clear();
    for (const auto& c : a.contacts) b.contacts.push_back(mirrorName(*sc.mirrorNaming, c));
    out.phases.push_back(b);
  }
  return out;
}

namespace {

// Reorders the rows of `guess` to the problem's state and control names, phase by phase; a
// guess from another model (a name missing) is refused, whatever its sizes. Returns the reason,
// or an empty string.
std::string matchGuessByName(const OptimalControlProblem& problem, Trajectory& guess) {
  const auto reorder = [](const std::vector<std::string>& want,
                          const std::vector<std::string>& have, const Eigen::MatrixXd& rows,
                          const std::string& what, const std::string& phase,
                          Eigen::MatrixXd& out) -> std::string {
    if (want.empty()) return "";
    if (rows.size() == 0) {
      out = rows;
      return "";
    }
    if (have.size() != static_cast<size_t>(rows.rows()))
      return "phase '" + phase + "' names no " + what + "s (a guess is matched by name)";
    out.resize(static_cast<Eigen::Index>(want.size()), rows.cols());
    for (size_t r = 0; r < want.size(); ++r) {
      const auto it = std::find(have.begin(), have.end(), want[r]);
      if (it == have.end())
        return "phase '" + phase + "' has no " + what + " '" + want[r] +
               "' (the guess is for another model or scenario)";
      out.row(static_cast<Eigen::Index>(r)) = rows.row(it - have.begin());
    }
    return "";
  };
  for (size_t k = 0; k < problem.phases.size() && k < guess.phases.size(); ++k) {
    const Phase& p = problem.phases[k];
    TrajectoryPhase& g = guess.phases[k];
    Eigen::MatrixXd x, xd, u;
    std::string why = reorder(p.stateNames, g.stateNames, g.states, "state", g.name, x);
    if (why.empty())
      why = reorder(p.stateNames, g.stateNames, g.stateDerivatives, "state", g.name, xd);
    if (why.empty())
      why = reorder(p.controlNames, g.controlNames, g.controls, "control", g.name, u);
    if (!why.empty()) return why;
    if (!p.stateNames.empty()) {
      g.states = x;
      g.stateDerivatives = xd;
      g.stateNames = p.stateNames;
    }
    if (!p.controlNames.empty()) {
      g.controls = u;
      g.controlNames = p.controlNames;
    }
  }
  return "";
}

}  // namespace

Trajectory parseGuess(const std::string& text, const Scenario& sc,
                      const OptimalControlProblem& problem) {
  const auto fail = [&](const std::string& why) {
    throw InputFileError(
        sc.guess.mark.message("cannot use guess trajectory '" + sc.guess.trajectory + "': " + why));
  };
  Trajectory guess;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    guess = Trajectory::fromJson(j.is_object() && j.contains("trajectory") ? j["trajectory"] : j);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  const std::string why = matchGuessByName(problem, guess);
  if (!why.empty()) fail(why);
  return guess;
}

std::optional<Trajectory> scenarioGuess(const Scenario& sc, const BuiltProblem& built) {
  if (!sc.guess.trajectory.empty()) {
    std::string text;
    const std::string error = readWholeFile(sc.guess.trajectory, text);
    if (!error.empty())
      throw InputFileError(sc.guess.mark.message("cannot use guess trajectory '" +
                                                 sc.guess.trajectory + "': " + error));
    return parseGuess(text, sc, built.problem);
  }
  return built.guess;
}

ScenarioSolution optimizeScenario(const Scenario& sc, int gridOverride,
                                  std::function<bool(const IterationInfo&)> progress) {
  const auto start = Clock::now();
  BuiltProblem built = buildProblem(sc, gridOverride);
  built.collocation.solver.iterationCallback = std::move(progress);
  const std::optional<Trajectory> guess = scenarioGuess(sc, built);
  ScenarioSolution sol;
  const ScenarioPhase& first = sc.phases.front();
  if (first.refine) {
    MeshRefinementOptions mo;
    mo.tolerance = first.refineTolerance;
    mo.maxRounds = first.refineMaxRounds;
    mo.switchFraction = first.refineSwitchFraction;
    mo.collocation = built.collocation;
    MeshRefinementResult r = solveWithMeshRefinement(built.problem, mo, guess ? &*guess : nullptr);
    sol.result = std::move(r.result);
    sol.refinementRounds = std::move(r.rounds);
  } else {
    sol.result = solveCollocation(built.problem, built.collocation, guess ? &*guess : nullptr);
  }
  sol.totalWallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  return sol;
}

nlohmann::json solutionJson(const Scenario& sc, const ScenarioSolution& sol) {
  using nlohmann::json;
  const SolveReport& rep = sol.result.report;
  const Trajectory traj = completeCycle(sc, sol.result.trajectory);
  json doc;
  doc["scenario"] = {{"name", sc.name}, {"file", sc.file}, {"description", sc.description}};
  doc["model"] = {{"name", sc.model->name},
                  {"urdf", sc.urdf},
                  {"floating_base", sc.floatingBase},
                  {"joints", sc.model->jointName}};
  if (!sc.lockedJoints.empty()) doc["model"]["locked_joints"] = sc.lockedJoints;
  if (sc.balanceInertia) doc["model"]["balance_inertia"] = true;
  if (!sc.actuators.empty()) {
    json drives = json::object();
    for (const auto& [joint, values] : actuatorValues(sc.actuators)) {
      drives[joint] = values;
      drives[joint]["type"] = sc.actuators.at(joint).type;
    }
    doc["model"]["actuators"] = drives;
  }
  if (!sc.muscleModel) {
    // the plan's torque bounds per actuated joint, over all phases: the replay's ctrlrange
    json limits = json::object();
    for (int j = 0; j < sc.model->nv; ++j) {
      if (!sc.model->actuated[j]) continue;
      const double e = sc.model->effortLimit[j];
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (const ScenarioPhase& ps : sc.phases) {
        const auto it = ps.controlBounds.find(sc.model->jointName[j]);
        const bool own = it != ps.controlBounds.end();
        lo = std::min(lo, own ? it->second.min : -e);
        hi = std::max(hi, own ? it->second.max : e);
      }
      if (std::isfinite(lo) || std::isfinite(hi))
        limits[sc.model->jointName[j]] = {std::isfinite(lo) ? json(lo) : json(nullptr),
                                          std::isfinite(hi) ? json(hi) : json(nullptr)};
    }
    doc["model"]["control_limits"] = limits;
  }
  if (sc.muscleModel) {
    std::vector<std::string> names;
    for (const auto& m : sc.muscleModel->muscles) names.push_back(m.name);
    doc["model"]["muscles_file"] = sc.muscles;
    doc["model"]["muscles"] = names;
  }
  doc["nlp"] = nlpSizesJson(rep.sizes);
  doc["solve"] = solveReportJson(rep);
  doc["solve"]["total_wall_s"] = sol.totalWallSeconds;
  if (!sol.refinementRounds.empty()) {
    json rounds = json::array();
    for (const auto& r : sol.refinementRounds) {
      int points = 0;
      for (const auto& g : r.grids) points += static_cast<int>(g.size());
      rounds.push_back({{"grid_points", points},
                        {"status", r.report.status},
                        {"iterations", r.report.iterations},
                        {"wall_s", r.report.wallSeconds},
                        {"max_error", finiteOrNull(r.maxError)},
                        {"max_violation", finiteOrNull(r.maxViolation)},
                        {"switching_intervals", r.switchingIntervals},
                        {"intervals_refined", r.intervalsRefined}});
    }
    doc["solve"]["refinement"] = rounds;
  }
  doc["phases"] = json::array();
  for (size_t k = 0; k < traj.phases.size(); ++k) {
    const auto& ph = traj.phases[k];
    doc["phases"].push_back({{"name", ph.name},
                             {"start_time", ph.startTime},
                             {"duration", ph.duration()},
                             {"grid_points", ph.gridPoints()},
                             {"contacts", ph.contacts},
                             {"optimized", k < sc.phases.size()}});
  }
  doc["trajectory"] = traj.toJson();
  doc["plan_checks"] = planChecks(buildProblem(sc), sol.result.trajectory, sc.nv());

  // the plan's contact forces (world axes, on the robot) at every grid point of every phase,
  // from the phase's own constrained dynamics at the planned state and torques; flat contacts
  // also give the wrench's moment and the centre of pressure on the ground (z = 0)
  if (!sc.muscleModel) {
    json contactForces = json::array();
    for (const auto& ph : traj.phases) {
      json phaseForces = json::object();
      std::vector<std::string> points, flats;
      for (const auto& c : ph.contacts) {
        const ContactSpec* spec = sc.contact(c);
        (spec && spec->type == ContactSpec::Type::Flat ? flats : points).push_back(c);
      }
      std::shared_ptr<PointContactDynamics> pd;
      std::shared_ptr<FlatContactDynamics> fd;
      if (!points.empty() && flats.empty())
        pd = std::make_shared<PointContactDynamics>(sc.model, framesOf(*sc.model, points),
                                                    rollingOf(sc, points));
      else if (!flats.empty() && points.empty())
        fd = std::make_shared<FlatContactDynamics>(sc.model, framesOf(*sc.model, flats));
      std::vector<std::string> names = pd ? points : flats;
      std::vector<std::vector<std::array<double, 3>>> f(names.size()), cop(names.size());
      if (pd || fd) {
        Dynamics& dyn = pd ? static_cast<Dynamics&>(*pd) : static_cast<Dynamics&>(*fd);
        Eigen::VectorXd xdot(ph.nx()), x(ph.nx()), u(ph.nu()), p(0);
        Data data(*sc.model);
        for (int j = 0; j < ph.gridPoints(); ++j) {
          x = ph.states.col(j);
          u = ph.controls.col(j);
          dyn.eval(ph.times[j], x, u, p, xdot);
          for (size_t k = 0; k < names.size(); ++k) {
            const int kk = static_cast<int>(k);
            if (pd) {
              const auto fk = pd->contactForces().segment<3>(3 * kk);
              f[k].push_back({fk[0], fk[1], fk[2]});
            } else {
              const auto w = fd->wrench().segment<6>(6 * kk);  // [moment; force] at the frame
              f[k].push_back({w[3], w[4], w[5]});
              // the frame's origin r0 on the ground; CoP where the moment about it has no
              // horizontal part: c = r0 + (−n_y, n_x) / f_z
              forwardKinematics(*sc.model, data, x.head(sc.nv()));
              const Vec3 r0 = framePlacement(*sc.model, data, sc.model->frameIndex(names[k])).p;
              const double fz = w[5];
              if (fz > 1e-9)
                cop[k].push_back({r0.x() - w[1] / fz, r0.y() + w[0] / fz, 0.0});
              else
                cop[k].push_back({r0.x(), r0.y(), 0.0});
            }
          }
        }
      }
      for (size_t k = 0; k < names.size(); ++k) {
        phaseForces[names[k]] = {{"force", f[k]}};
        if (fd) phaseForces[names[k]]["cop"] = cop[k];
      }
      contactForces.push_back({{"name", ph.name}, {"times", ph.times}, {"contacts", phaseForces}});
    }
    doc["contact_forces"] = contactForces;
    // the largest friction coefficient any phase's constraints allow the plan: the floor it was
    // made for
    double mu = 0.0;
    for (const ScenarioPhase& ps : sc.phases)
      if (!ps.contacts.empty() && ps.constraints.friction)
        mu = std::max(mu, *ps.constraints.friction);
    if (mu > 0.0) doc["contact_model"] = {{"friction", mu}};
  }

  if (sc.muscleModel && !traj.phases.empty()) {
    const MuscleModel& mm = *sc.muscleModel;
    const int nv = sc.nv(), nm = sc.nm();
    MuscleData md(mm);
    json forces = json::object(), lengths = json::object(), active = json::object(),
         passive = json::object();
    std::vector<std::vector<double>> F(nm), L(nm), Ta(nv), Tp(nv);
    std::vector<double> times;
    for (const auto& ph : traj.phases) {
      for (int j = 0; j < ph.gridPoints(); ++j) {
        const Eigen::VectorXd x = ph.states.col(j);
        muscleTorques(mm, md, x.head(nv), x.segment(nv, nv), x.tail(nm), false);
        times.push_back(ph.times[j]);
        for (int m = 0; m < nm; ++m) {
          F[m].push_back(md.force[m]);
          L[m].push_back(md.length[m]);
        }
        for (int i = 0; i < nv; ++i) {
          Ta[i].push_back(md.activeTorque[i]);
          Tp[i].push_back(md.passiveTorque[i]);
        }
      }
    }
    for (int m = 0; m < nm; ++m) {
      forces[mm.muscles[m].name] = F[m];
      lengths[mm.muscles[m].name] = L[m];
    }
    for (int i = 0; i < nv; ++i) {
      active[sc.model->jointName[i]] = Ta[i];
      passive[sc.model->jointName[i]] = Tp[i];
    }
    doc["muscles"] = {{"time", times},
                      {"force", forces},
                      {"fibre_length", lengths},
                      {"active_torque", active},
                      {"passive_torque", passive}};
  }
  return doc;
}

std::string jsonText(const nlohmann::json& doc) {
  // invalid UTF-8 is refused by the readers; replacing it here keeps dump() from throwing
  return doc.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void writeJsonAtomically(const nlohmann::json& doc, const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create the directory: " + ec.message());
  writeFileAtomically(path, jsonText(doc));
}

}  // namespace colloco::scenario
