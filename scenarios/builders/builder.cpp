#include "colloco/scenario/builder.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "colloco/muscle/musculoskeletal_dynamics.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/nlp/report_json.hpp"
#include "colloco/scenario/joint_space_dynamics.hpp"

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
  // defaults measured on the kick (see scenarios/builders/README.md): L-BFGS Hessian
  o.set("hessian_approximation", "limited-memory");
  if (sc.solver.hessian == "jacobian_differences") o.set("hessian_approximation", "exact");
  for (const auto& [name, value] : sc.solver.ipopt) {
    const std::string error = setIpoptOptionFromText(o, name, value);
    if (!error.empty()) throw InputFileError(sc.file + ": solver.ipopt." + name + ": " + error);
  }
  return o;
}

}  // namespace

BuiltProblem buildProblem(const Scenario& sc, int gridOverride) {
  BuiltProblem out;
  const Model& model = *sc.model;
  const int nv = model.nv, nm = sc.nm();
  for (const auto& ps : sc.phases) {
    std::shared_ptr<Dynamics> dyn;
    std::vector<std::string> controlKeys;  // control names as the scenario file writes them
    if (sc.muscleModel) {
      auto md = std::make_shared<MusculoskeletalDynamics>(sc.model, sc.muscleModel);
      out.stateNames = md->stateNames();
      out.controlNames = md->controlNames();
      for (const auto& m : sc.muscleModel->muscles) controlKeys.push_back(m.name);
      dyn = md;
    } else {
      auto jd = std::make_shared<JointSpaceDynamics>(sc.model);
      out.stateNames = jd->stateNames();
      out.controlNames = jd->controlNames();
      for (int j : jd->actuatedJoints()) controlKeys.push_back(model.jointName[j]);
      dyn = jd;
    }
    out.dynamics.push_back(dyn);
    colloco::Phase phase(dyn, ps.name);
    phase.stateNames = out.stateNames;
    phase.controlNames = out.controlNames;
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
        const int j = std::static_pointer_cast<JointSpaceDynamics>(dyn)->actuatedJoints()[c];
        phase.controlLower[c] = -model.effortLimit[j];
        phase.controlUpper[c] = model.effortLimit[j];
      }
    }
    applyRanges(ps.controlBounds, controlKeys, 0, phase.controlLower, phase.controlUpper);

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
    if (ps.tracking && ob.tracking > 0) {
      const Tracking& tr = *ps.tracking;
      Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(phase.nx(), phase.nx());
      for (const auto& [joint, w] : tr.weights)
        Q(model.jointIndex(joint), model.jointIndex(joint)) = ob.tracking * tr.weight * w;
      const auto spline = makeSpline(tr, model);
      phase.lagrangeCosts.push_back(std::make_shared<StateTrackingCost>(
          Q, [spline](double t, VecRef r, VecRef rdot) { spline->eval(t, r, rdot); }));
      // start the states on the reference
      for (size_t k = 0; k < spline->state.size(); ++k) {
        const int i = spline->state[k];
        if (!std::isfinite(phase.initialLower[i]) && !std::isfinite(phase.initialUpper[i]))
          phase.guessInitial[i] = spline->value[k].front();
        if (!std::isfinite(phase.finalLower[i]) && !std::isfinite(phase.finalUpper[i]))
          phase.guessFinal[i] = spline->value[k].back();
      }
    }
    out.problem.addPhase(std::move(phase));
  }
  out.collocation.scheme = sc.phases.front().scheme == Scheme::Trapezoidal
                               ? CollocationScheme::Trapezoidal
                               : CollocationScheme::HermiteSimpson;
  out.collocation.solver = solverOptions(sc);
  if (sc.solver.hessian == "jacobian_differences")
    out.collocation.hessian = HessianOption::JacobianDifferences;
  try {
    out.problem.validate();
  } catch (const std::invalid_argument& e) {
    throw InputFileError(sc.file + ": " + e.what());
  }
  return out;
}

ScenarioSolution optimizeScenario(const Scenario& sc, int gridOverride,
                                  std::function<bool(const IterationInfo&)> progress) {
  const auto start = Clock::now();
  BuiltProblem built = buildProblem(sc, gridOverride);
  built.collocation.solver.iterationCallback = std::move(progress);
  std::optional<Trajectory> guess;
  if (!sc.guess.trajectory.empty()) {
    try {
      nlohmann::json j;
      std::ifstream in(sc.guess.trajectory);
      in >> j;
      guess = Trajectory::fromJson(j.contains("trajectory") ? j["trajectory"] : j);
    } catch (const std::exception& e) {
      throw InputFileError(sc.guess.mark.message("cannot use guess trajectory '" +
                                                 sc.guess.trajectory + "': " + e.what()));
    }
  }
  ScenarioSolution sol;
  const ScenarioPhase& first = sc.phases.front();
  if (first.refine) {
    MeshRefinementOptions mo;
    mo.tolerance = first.refineTolerance;
    mo.maxRounds = first.refineMaxRounds;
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
  const Trajectory& traj = sol.result.trajectory;
  json doc;
  doc["scenario"] = {{"name", sc.name}, {"file", sc.file}, {"description", sc.description}};
  doc["model"] = {{"name", sc.model->name},
                  {"urdf", sc.urdf},
                  {"floating_base", sc.floatingBase},
                  {"joints", sc.model->jointName}};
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
                        {"intervals_refined", r.intervalsRefined}});
    }
    doc["solve"]["refinement"] = rounds;
  }
  doc["phases"] = json::array();
  for (const auto& ph : traj.phases)
    doc["phases"].push_back({{"name", ph.name},
                             {"start_time", ph.startTime},
                             {"duration", ph.duration()},
                             {"grid_points", ph.gridPoints()}});
  doc["trajectory"] = traj.toJson();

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

void writeJsonAtomically(const nlohmann::json& doc, const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir.string() + ": " + ec.message());
  std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file in " + dir.string());
  const std::string text = doc.dump(1) + "\n";
  bool ok = ::fchmod(fd, 0644) == 0;
  for (size_t done = 0; ok && done < text.size();) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    ok = w > 0;
    if (ok) done += static_cast<size_t>(w);
  }
  ok = ::fsync(fd) == 0 && ok;
  ok = ::close(fd) == 0 && ok;
  if (ok) ok = std::rename(tmpl.c_str(), path.c_str()) == 0;
  if (!ok) {
    std::remove(tmpl.c_str());
    throw std::runtime_error("cannot write " + path);
  }
}

}  // namespace colloco::scenario
