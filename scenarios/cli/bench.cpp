// `colloco bench`: speed measured as ratios against references measured in the same run.
#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "bullet_dynamics.hpp"
#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/contact_second_derivatives.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/dynamics/second_derivatives.hpp"
#include "colloco/model/synthetic.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/ocp/finite_difference_dynamics.hpp"
#include "colloco/ocp/flat_contact.hpp"
#include "colloco/run/robustness.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "colloco/scenario/solution_paths.hpp"
#include "colloco/shooting/direct_shooting.hpp"
#include "commands.hpp"

#ifndef COLLOCO_BUILD_TYPE
#define COLLOCO_BUILD_TYPE "unknown"
#endif

namespace colloco::cli {

namespace {

/// Median over batches of the time per call, in microseconds.
double microsecondsPerCall(const std::function<void()>& fn) {
  using clock = std::chrono::steady_clock;
  for (int i = 0; i < 200; ++i) fn();  // warm-up
  // batch size so that a batch takes about 2 ms
  int batch = 1;
  for (;;) {
    const auto t0 = clock::now();
    for (int i = 0; i < batch; ++i) fn();
    const double dt = std::chrono::duration<double>(clock::now() - t0).count();
    if (dt > 2e-3 || batch > (1 << 24)) break;
    batch *= 2;
  }
  std::vector<double> samples;
  for (int b = 0; b < 41; ++b) {
    const auto t0 = clock::now();
    for (int i = 0; i < batch; ++i) fn();
    samples.push_back(std::chrono::duration<double, std::micro>(clock::now() - t0).count() / batch);
  }
  std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
  return samples[samples.size() / 2];
}

struct BenchModel {
  std::string name;
  std::string description;
  std::string urdf;
  bool floating;
};

nlohmann::json benchDynamics(const BenchModel& bm) {
  const Model model = loadUrdfString(bm.urdf, {bm.floating}, bm.name);
  Data data(model);
  DerivativeData ddata(model);
  std::mt19937 rng(1);
  const VecX q = randomVector(rng, model.nv, -1, 1);
  const VecX v = randomVector(rng, model.nv, -1, 1);
  const VecX tau = randomVector(rng, model.nv, -1, 1);
  nlohmann::json j;
  j["model"] = bm.name;
  j["description"] = bm.description;
  j["dof"] = model.nv;
  j["bodies"] = model.nbodies;
  const double abaUs = microsecondsPerCall([&] { aba(model, data, q, v, tau); });
  j["aba_us"] = abaUs;
  // Bullet's btInverseDynamics::MultiBodyTree on the same model, coordinate for coordinate
  // (bullet_dynamics.hpp): its inverse dynamics and mass matrix, each with its own kinematics,
  // timed right after colloco's RNEA and CRBA (this VM's speed drifts over seconds). The largest
  // relative difference from colloco's τ and M at this state is reported beside the times, so
  // that the times are those of the same quantities.
  bullet::BulletDynamics bt(model);
  bt.setState(q, v, tau);
  j["rnea_us"] = microsecondsPerCall([&] { rnea(model, data, q, v, tau); });
  const double btIdUs = microsecondsPerCall([&] { bt.inverseDynamics(); });
  j["crba_us"] = microsecondsPerCall([&] { crba(model, data, q); });
  const double btMassUs = microsecondsPerCall([&] { bt.massMatrix(); });
  j["bullet_inverse_dynamics_us"] = btIdUs;
  j["bullet_inverse_dynamics_over_rnea"] = btIdUs / j["rnea_us"].get<double>();
  j["bullet_mass_matrix_us"] = btMassUs;
  j["bullet_mass_matrix_over_crba"] = btMassUs / j["crba_us"].get<double>();
  const VecX tauColloco = rnea(model, data, q, v, tau);
  const MatX massColloco = crba(model, data, q);
  j["bullet_max_relative_difference"] =
      std::max((bt.tau() - tauColloco).cwiseAbs().maxCoeff() /
                   std::max(1.0, tauColloco.cwiseAbs().maxCoeff()),
               (bt.M() - massColloco).cwiseAbs().maxCoeff() /
                   std::max(1.0, massColloco.cwiseAbs().maxCoeff()));
  const double derivUs =
      microsecondsPerCall([&] { abaDerivatives(model, data, ddata, q, v, tau); });
  j["aba_derivatives_us"] = derivUs;
  j["aba_derivatives_over_aba"] = derivUs / abaUs;
  // the weighted forward-dynamics Hessian Σ w_k ∂²q̈_k/∂z² (second_derivatives.hpp), random w
  SecondDerivativeData d2data(model);
  MatX hessian(3 * model.nv, 3 * model.nv);
  std::mt19937 weightRng(2);
  const VecX weights = randomVector(weightRng, model.nv, -1, 1);
  const double secondUs = microsecondsPerCall([&] {
    forwardDynamicsWeightedHessian(model, data, ddata, d2data, q, v, tau, weights, hessian);
  });
  j["second_derivatives_us"] = secondUs;
  j["second_derivatives_over_aba"] = secondUs / abaUs;
  // floating models: the point-contact dynamics' weighted Hessian (contact_second_derivatives.hpp)
  // with a contact point on each of two leaves on different branches, as a ratio to one
  // contactDynamicsDerivatives call at the same state
  if (bm.floating) {
    Model contactModel = model;
    std::vector<int> frames;
    for (int i = contactModel.nbodies - 1; i >= 6 && frames.size() < 2; --i) {
      if (!contactModel.children[i].empty()) continue;
      bool independent = true;
      for (int c : frames) independent &= !contactModel.isAncestor(i, contactModel.frames[c].body);
      if (independent)
        frames.push_back(contactModel.addFrame("bench_contact" + std::to_string(i),
                                               contactModel.bodyName[i],
                                               SE3(Mat3::Identity(), Vec3(0.05, -0.02, -0.1))));
    }
    Data cdataData(contactModel);
    DerivativeData cdd(contactModel);
    ContactData cdata(contactModel, frames);
    ContactDerivativeData cddata(contactModel, cdata);
    SecondDerivativeData cd2(contactModel);
    ContactSecondDerivativeData c2(contactModel, cdata);
    MatX contactHessian(3 * model.nv, 3 * model.nv);
    const VecX forceWeights = randomVector(weightRng, 3 * static_cast<int>(frames.size()), -1, 1);
    const double contactUs = microsecondsPerCall([&] {
      contactDynamicsDerivatives(contactModel, cdataData, cdata, cdd, cddata, q, v, tau);
    });
    const double contactSecondUs = microsecondsPerCall([&] {
      contactDynamicsWeightedHessian(contactModel, cdataData, cdd, cdata, cddata, cd2, c2, q, v,
                                     tau, weights, forceWeights, contactHessian);
    });
    j["contact_points"] = frames.size();
    j["contact_derivatives_us"] = contactUs;
    j["contact_second_derivatives_us"] = contactSecondUs;
    j["contact_second_derivatives_over_derivatives"] = contactSecondUs / contactUs;
    // the first of these frames held flat (a 6-D contact, ocp/flat_contact.hpp; both would be
    // 12 rows, more than two three-joint legs of quadruped18 can move): the flat-contact
    // dynamics' weighted Hessian with weights on q̈ and on the wrench, as a ratio to one
    // flatContactDerivatives call at the same state
    FlatContactData sd(contactModel, frames.front());
    ContactSecondDerivativeData c2flat = flatContactSecondDerivativeData(contactModel, sd);
    const VecX wrenchWeights = randomVector(weightRng, 6 * sd.k, -1, 1);
    const double flatUs = microsecondsPerCall(
        [&] { flatContactDerivatives(contactModel, cdataData, cdd, sd, q, v, tau); });
    const double flatSecondUs = microsecondsPerCall([&] {
      flatContactWeightedHessian(contactModel, cdataData, cdd, sd, cd2, c2flat, q, v, tau, weights,
                                 wrenchWeights, contactHessian);
    });
    j["flat_contact_derivatives_us"] = flatUs;
    j["flat_contact_second_derivatives_us"] = flatSecondUs;
    j["flat_contact_second_derivatives_over_derivatives"] = flatSecondUs / flatUs;
  }

  // MuJoCo on the MJCF exported from the same model, contacts and constraints disabled
  mj::MjcfOptions options;
  options.floor = false;
  options.visualGeoms = false;
  auto m = mj::loadXmlString(mj::exportMjcf(model, options), bm.name + ".xml");
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT;
  auto d = mj::makeData(m.get());
  for (int i = 0; i < model.nv; ++i) {
    const int jnt = mj_name2id(m.get(), mjOBJ_JOINT, model.jointName[i].c_str());
    d->qpos[m->jnt_qposadr[jnt]] = q[i];
    d->qvel[m->jnt_dofadr[jnt]] = v[i];
    d->qfrc_applied[m->jnt_dofadr[jnt]] = tau[i];
  }
  const double mjUs = microsecondsPerCall([&] { mj_forward(m.get(), d.get()); });
  j["mujoco_forward_us"] = mjUs;
  j["mujoco_forward_over_aba"] = mjUs / abaUs;
  const int nx = 2 * m->nv + m->na;
  std::vector<mjtNum> A(static_cast<size_t>(nx) * nx), B(static_cast<size_t>(nx) * m->nu);
  const double fdUs = microsecondsPerCall(
      [&] { mjd_transitionFD(m.get(), d.get(), 1e-6, 0, A.data(), B.data(), nullptr, nullptr); });
  j["mujoco_transition_fd_us"] = fdUs;
  j["mujoco_transition_fd_over_aba_derivatives"] = fdUs / derivUs;
  // MuJoCo's mass matrix and inverse dynamics, each with the kinematics it needs, as colloco's
  // crba and rnea compute theirs: mj_kinematics, mj_comPos (and mj_comVel), then mj_crb and
  // mj_fullM (the dense matrix), resp. mj_rne with the accelerations
  std::vector<mjtNum> fullM(static_cast<size_t>(m->nv) * m->nv);
  const double mjCrbUs = microsecondsPerCall([&] {
    mj_kinematics(m.get(), d.get());
    mj_comPos(m.get(), d.get());
    mj_crb(m.get(), d.get());
    mj_fullM(m.get(), fullM.data(), d->qM);
  });
  j["mujoco_crb_us"] = mjCrbUs;
  j["mujoco_crb_over_crba"] = mjCrbUs / j["crba_us"].get<double>();
  // mj_crb and mj_fullM alone, the kinematics done beforehand (a lower bound for MuJoCo)
  const double mjCrbOnlyUs = microsecondsPerCall([&] {
    mj_crb(m.get(), d.get());
    mj_fullM(m.get(), fullM.data(), d->qM);
  });
  j["mujoco_crb_only_us"] = mjCrbOnlyUs;
  j["mujoco_crb_only_over_crba"] = mjCrbOnlyUs / j["crba_us"].get<double>();
  for (int i = 0; i < m->nv; ++i) d->qacc[i] = tau[static_cast<Eigen::Index>(i) % model.nv];
  std::vector<mjtNum> rne(static_cast<size_t>(m->nv));
  const double mjRneUs = microsecondsPerCall([&] {
    mj_kinematics(m.get(), d.get());
    mj_comPos(m.get(), d.get());
    mj_comVel(m.get(), d.get());
    mj_rne(m.get(), d.get(), 1, rne.data());
  });
  j["mujoco_rne_us"] = mjRneUs;
  j["mujoco_rne_over_rnea"] = mjRneUs / j["rnea_us"].get<double>();
  return j;
}

/// Best of `repeats` solves: the first pays one-off set-up (Ipopt's library, page faults).
template <class Solve>
auto bestOf(int repeats, Solve solve) {
  auto best = solve();
  for (int r = 1; r < repeats; ++r) {
    auto again = solve();
    if (again.report.wallSeconds < best.report.wallSeconds) best = std::move(again);
  }
  return best;
}

nlohmann::json solveJson(const SolveReport& r, double duration) {
  return {{"status", r.status},
          {"iterations", r.iterations},
          {"wall_s", r.wallSeconds},
          {"cpu_s", r.cpuSeconds},
          {"linear_solver", r.linearSolver},
          {"objective", r.objective},
          {"t_f", duration},
          {"variables", r.sizes.variables},
          {"equality_constraints", r.sizes.equalityConstraints},
          {"grid_points", r.sizes.gridPoints}};
}

double trajectoryDuration(const Trajectory& t) {
  return t.phases.empty() ? 0.0 : t.phases.back().endTime() - t.phases.front().startTime;
}

/// A reference measured in the same run as a solve: one call of the exact Jacobian of the first
/// phase's dynamics of a scenario, at the midpoint of its guess. This VM's speed drifts (the same
/// binary runs up to ~1.8x slower in some spells); timed before and after the solves, the
/// reference shows in which spell a run was, and a solve's wall time in reference calls compares
/// across runs.
class DynamicsReference {
 public:
  explicit DynamicsReference(const scenario::Scenario& sc)
      : built_(scenario::buildProblem(sc, 10)), dyn_(*built_.problem.phases.front().dynamics) {
    const Phase& ph = built_.problem.phases.front();
    const int nx = dyn_.nx(), nu = dyn_.nu();
    const bool guessed = ph.guessInitial.size() == nx && ph.guessFinal.size() == nx;
    x_ = guessed ? Eigen::VectorXd(0.5 * (ph.guessInitial + ph.guessFinal))
                 : Eigen::VectorXd::Zero(nx);
    u_ =
        ph.guessControl.size() == nu ? ph.guessControl : Eigen::VectorXd(Eigen::VectorXd::Zero(nu));
    p_ = built_.problem.parameterGuess;
    f_.resize(nx);
    Jx_.resize(nx, nx);
    Ju_.resize(nx, nu);
    Jp_.resize(nx, dyn_.np());
  }
  double microseconds() {
    return microsecondsPerCall([&] { dyn_.jacobian(0.0, x_, u_, p_, f_, Jx_, Ju_, Jp_); });
  }

 private:
  scenario::BuiltProblem built_;
  Dynamics& dyn_;
  Eigen::VectorXd x_, u_, p_, f_;
  Eigen::MatrixXd Jx_, Ju_, Jp_;
};

const char* hessianName(HessianOption h) {
  switch (h) {
    case HessianOption::LimitedMemory:
      return "limited_memory";
    case HessianOption::JacobianDifferences:
      return "jacobian_differences";
    case HessianOption::Exact:
      break;
  }
  return "exact";
}

nlohmann::json benchKick(const std::string& scenarioFile, int repeats, bool shooting,
                         bool finiteDifferences) {
  const scenario::Scenario sc = scenario::loadScenario(scenarioFile);
  nlohmann::json out;
  out["scenario"] = scenarioFile;
  // A reference measured in the same run, before and after the solves (see DynamicsReference)
  DynamicsReference reference(sc);
  const double referenceBefore = reference.microseconds();
  // collocation with exact derivatives at 10 and 60 grid points
  // the exact-derivative solves first, close to the first reference, then the (much longer)
  // finite-difference ones
  for (int grid : {10, 60}) {
    scenario::BuiltProblem built = scenario::buildProblem(sc, grid);
    const CollocationResult r =
        bestOf(repeats, [&] { return solveCollocation(built.problem, built.collocation); });
    out["collocation_" + std::to_string(grid)] =
        solveJson(r.report, trajectoryDuration(r.trajectory));
    out["collocation_" + std::to_string(grid)]["hessian"] = hessianName(built.collocation.hessian);
  }
  for (int grid : {10, 60}) {
    if (!finiteDifferences) break;
    // the same with finite-difference Jacobians of the dynamics (the paper's Section IV-D)
    scenario::BuiltProblem fd = scenario::buildProblem(sc, grid);
    for (auto& phase : fd.problem.phases) {
      phase.dynamics = std::make_shared<FiniteDifferenceDynamics>(phase.dynamics);
    }
    // differenced dynamics have no second derivatives: where the scenario asks for the exact
    // Hessian, these solves difference their (finite-difference) Jacobians instead
    if (fd.collocation.hessian == HessianOption::Exact)
      fd.collocation.hessian = HessianOption::JacobianDifferences;
    const CollocationResult rf =
        bestOf(repeats, [&] { return solveCollocation(fd.problem, fd.collocation); });
    out["collocation_" + std::to_string(grid) + "_finite_differences"] =
        solveJson(rf.report, trajectoryDuration(rf.trajectory));
    out["collocation_" + std::to_string(grid) + "_finite_differences"]["hessian"] =
        hessianName(fd.collocation.hessian);
  }
  if (finiteDifferences) {
    out["finite_differences_over_exact_10"] =
        out["collocation_10_finite_differences"]["wall_s"].get<double>() /
        out["collocation_10"]["wall_s"].get<double>();
    out["finite_differences_over_exact_60"] =
        out["collocation_60_finite_differences"]["wall_s"].get<double>() /
        out["collocation_60"]["wall_s"].get<double>();
  }
  out["paper_s"] = {{"collocation_10", 1.2}, {"collocation_60", 6.3}};
  auto addReference = [&] {
    const double after = reference.microseconds();
    out["reference"] = {{"what", "kick dynamics jacobian, microseconds per call"},
                        {"before_us", referenceBefore},
                        {"after_us", after}};
    const double unit = 1e-6 * 0.5 * (referenceBefore + after);
    for (const char* k : {"collocation_10", "collocation_60"})
      out[k]["wall_in_reference_calls"] = out[k]["wall_s"].get<double>() / unit;
  };
  if (!shooting) {
    addReference();
    return out;
  }
  // the direct-shooting baseline: 11 control grid points, RK45, forward differences
  scenario::BuiltProblem shoot = scenario::buildProblem(sc, 11);
  ShootingOptions so;
  so.controlPoints = 11;
  so.solver = shoot.collocation.solver;
  // forward differences over adaptive integrations are noisy at about sqrt(integration
  // tolerance / step); accept a point Ipopt cannot improve any more at 1e-5 (the t_f reported
  // shows how close it is to the collocation optimum)
  so.solver.set("tol", 1e-6);
  so.solver.set("acceptable_tol", 1e-5);
  so.solver.set("acceptable_iter", 5);
  so.solver.set("max_iter", 500);
  const ShootingResult sr = solveDirectShooting(shoot.problem, so);
  out["shooting_11"] = solveJson(sr.report, trajectoryDuration(sr.trajectory));
  out["shooting_11"]["integrations"] = sr.integrations;
  const double shootWall = sr.report.wallSeconds;
  out["shooting_over_collocation_10"] = shootWall / out["collocation_10"]["wall_s"].get<double>();
  out["shooting_over_collocation_60"] = shootWall / out["collocation_60"]["wall_s"].get<double>();
  addReference();
  return out;
}

// The gaits by collocation with each Hessian of the Lagrangian, in the same run: per scenario
// and Hessian the best of `repeats` solves, and the ratios of their wall times.
nlohmann::json benchGaits(const std::vector<std::string>& files,
                          const std::vector<std::string>& hessians, int repeats) {
  nlohmann::json out;
  out["scenarios"] = files;
  out["hessians"] = hessians;
  DynamicsReference reference(scenario::loadScenario(files.front()));
  const double referenceBefore = reference.microseconds();
  nlohmann::json gaits = nlohmann::json::object();
  for (const std::string& file : files) {
    scenario::Scenario sc = scenario::loadScenario(file);
    nlohmann::json g;
    g["file"] = file;
    for (const std::string& hessian : hessians) {
      sc.solver.hessian = hessian;
      scenario::BuiltProblem built = scenario::buildProblem(sc);
      // from the guess `colloco optimize` starts from
      const std::optional<Trajectory> guess = scenario::scenarioGuess(sc, built);
      const CollocationResult r = bestOf(repeats, [&] {
        return solveCollocation(built.problem, built.collocation, guess ? &*guess : nullptr);
      });
      g[hessian] = solveJson(r.report, trajectoryDuration(r.trajectory));
    }
    // wall time of each Hessian over that of each other one: "a_over_b" = wall(a) / wall(b)
    for (const std::string& a : hessians)
      for (const std::string& b : hessians)
        if (a != b)
          g[a + "_over_" + b] = g[a]["wall_s"].get<double>() / g[b]["wall_s"].get<double>();
    gaits[sc.name] = g;
  }
  const double after = reference.microseconds();
  out["reference"] = {
      {"what", "first phase dynamics jacobian of " + files.front() + ", microseconds per call"},
      {"before_us", referenceBefore},
      {"after_us", after}};
  const double unit = 1e-6 * 0.5 * (referenceBefore + after);
  for (auto& [name, g] : gaits.items())
    for (const std::string& h : hessians)
      g[h]["wall_in_reference_calls"] = g[h]["wall_s"].get<double>() / unit;
  out["gaits"] = gaits;
  return out;
}

// The factors of a robustness bench on a scenario without a `robustness` map: one of each kind
// of perturbation (plant, floor, controller, start, push), each of modest range.
constexpr const char* kBenchFactors = R"(
factors:
  mass: {uniform: [0.95, 1.05]}
  friction: {uniform: [0.7, 1.0]}
  latency: {uniform: [0, 0.001]}
  initial_angle: {uniform: [-0.005, 0.005]}
  push: {uniform: [0, 1]}
)";

/// A temporary folder, removed with everything in it when the object goes.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& prefix) {
    std::string templ = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (!mkdtemp(templ.data()))
      throw OutputError("cannot create a temporary folder " + templ + ": " + std::strerror(errno));
    path_ = templ;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Solves the scenario, then runs its robustness sweep (the scenario's map, or kBenchFactors)
/// without margins and the long-horizon replay, once on one thread and once on every core.
nlohmann::json benchRobustness(const std::string& scenarioFile, int samples) {
  using clock = std::chrono::steady_clock;
  const run::RunScenario sc = run::loadRunScenario(scenarioFile);  // bad input before the solve
  const bool ownMap = sc.robustness && !sc.robustness.IsNull();
  const run::RobustnessSpec spec =
      ownMap ? run::robustnessSpec(sc.robustness, sc.file)
             : run::robustnessSpec(YAML::Load(kBenchFactors), "colloco bench robustness factors");
  const scenario::Scenario file = scenario::loadScenario(scenarioFile);
  const scenario::ScenarioSolution sol = scenario::optimizeScenario(file);
  if (!sol.result.report.converged)
    throw NumericalError(scenarioFile + ": the solver did not converge (Ipopt status " +
                         sol.result.report.status + "); nothing to sweep");
  const TemporaryFolder dir("colloco-bench-robustness");
  const std::string solutionPath = (dir.path() / "solution.json").string();
  scenario::writeJsonAtomically(
      scenario::relativeSolutionPaths(scenario::solutionJson(file, sol), solutionPath),
      solutionPath);

  nlohmann::json out;
  out["scenario"] = scenarioFile;
  out["factors"] = ownMap ? "the scenario's robustness map" : "colloco bench robustness factors";
  out["samples"] = samples;
  out["solve_wall_s"] = sol.totalWallSeconds;
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  nlohmann::json results[2];
  for (int k = 0; k < 2; ++k) {
    run::SweepOptions opt;
    opt.samples = samples;
    opt.threads = k == 0 ? 1 : cores;
    opt.noMargins = true;
    opt.longHorizonCycles = 0;
    const auto t0 = clock::now();
    results[k] = run::robustnessSweep(sc, solutionPath, spec, opt);
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    out[k == 0 ? "threads_1" : "threads_all"] = {
        {"threads", opt.threads}, {"wall_s", wall}, {"samples_per_s", samples / wall}};
  }
  out["jobs"] = results[0]["sweep"]["jobs"];
  out["speedup"] =
      out["threads_1"]["wall_s"].get<double>() / out["threads_all"]["wall_s"].get<double>();
  // a sweep is a function of its seed alone: both runs give the same results
  out["results_identical"] = results[0] == results[1];
  out["pass_rate"] = run::summarizeRobustness(results[0])["pass_rate"];
  return out;
}

bool refuseDebug(int& exitCode) {
  const std::string buildType = COLLOCO_BUILD_TYPE;
  if (buildType == "Debug" || buildType.empty()) {
    std::cerr << "colloco bench: refusing to benchmark a "
              << (buildType.empty() ? "unset" : buildType)
              << " build; configure with -DCMAKE_BUILD_TYPE=Release\n";
    exitCode = kBadInput;
    return true;
  }
  return false;
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exitCode) {
  auto* bench = app.add_subcommand("bench", "benchmarks (Release builds only)");
  bench->require_subcommand(1);
  auto* dyn = bench->add_subcommand(
      "dynamics",
      "ABA, RNEA, CRBA against MuJoCo's forward pass, mass matrix and inverse dynamics, and "
      "Bullet's inverse dynamics and mass matrix");
  static bool asJson = false;
  dyn->add_flag("--json", asJson, "print JSON");
  dyn->callback([&exitCode] {
    if (refuseDebug(exitCode)) return;
    const std::string buildType = COLLOCO_BUILD_TYPE;
    std::mt19937 rng(2024);
    std::vector<BenchModel> models;
    models.push_back(
        {"chain12", "12-joint fixed-base revolute chain", randomChainUrdf(rng, 12), false});
    models.push_back(
        {"quadruped18", "18-dof floating quadruped-sized tree", quadrupedTreeUrdf(), true});
    RandomTreeOptions opt;
    opt.links = 30;
    opt.fixedFraction = 0.0;
    models.push_back({"random30", "30-body random tree (revolute and prismatic)",
                      randomTreeUrdf(rng, opt, "random30"), false});
    RandomTreeOptions floating = opt;
    floating.links = 32;
    models.push_back({"floating38", "38-dof floating random tree (32 bodies, humanoid-sized)",
                      randomTreeUrdf(rng, floating, "floating38"), true});
    nlohmann::json out;
    out["build_type"] = buildType;
    out["unit"] = "microseconds per call (median of 41 batches)";
    for (const auto& bm : models) out["models"].push_back(benchDynamics(bm));
    if (asJson) {
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << "build " << buildType << "\n";
      for (const auto& m : out["models"]) {
        std::cout << m["model"].get<std::string>() << " (" << m["dof"] << " dof): ABA "
                  << m["aba_us"] << " us, RNEA " << m["rnea_us"] << " us, CRBA " << m["crba_us"]
                  << " us, MuJoCo forward " << m["mujoco_forward_us"] << " us ("
                  << m["mujoco_forward_over_aba"] << "x ABA); derivatives "
                  << m["aba_derivatives_us"] << " us (" << m["aba_derivatives_over_aba"]
                  << "x ABA), MuJoCo mjd_transitionFD " << m["mujoco_transition_fd_us"]
                  << " us; MuJoCo CRB " << m["mujoco_crb_us"] << " us ("
                  << m["mujoco_crb_over_crba"] << "x CRBA; without its kinematics "
                  << m["mujoco_crb_only_us"] << " us, " << m["mujoco_crb_only_over_crba"]
                  << "x), MuJoCo RNE " << m["mujoco_rne_us"] << " us (" << m["mujoco_rne_over_rnea"]
                  << "x RNEA); Bullet inverse dynamics " << m["bullet_inverse_dynamics_us"]
                  << " us (" << m["bullet_inverse_dynamics_over_rnea"]
                  << "x RNEA), Bullet mass matrix " << m["bullet_mass_matrix_us"] << " us ("
                  << m["bullet_mass_matrix_over_crba"] << "x CRBA)\n";
        std::cout << "  weighted forward-dynamics Hessian " << m["second_derivatives_us"] << " us ("
                  << m["second_derivatives_over_aba"] << "x ABA)\n";
        if (m.contains("contact_second_derivatives_us"))
          std::cout << "  point-contact dynamics (" << m["contact_points"]
                    << " points): derivatives " << m["contact_derivatives_us"]
                    << " us, weighted Hessian " << m["contact_second_derivatives_us"] << " us ("
                    << m["contact_second_derivatives_over_derivatives"] << "x the derivatives)\n";
        if (m.contains("flat_contact_second_derivatives_us"))
          std::cout << "  flat-contact dynamics (the first of those frames held flat): derivatives "
                    << m["flat_contact_derivatives_us"] << " us, weighted Hessian "
                    << m["flat_contact_second_derivatives_us"] << " us ("
                    << m["flat_contact_second_derivatives_over_derivatives"]
                    << "x the derivatives)\n";
      }
    }
    exitCode = kOk;
  });

  auto* kick = bench->add_subcommand(
      "kick",
      "the kick by collocation (10, 60 grid points; exact and finite-difference "
      "derivatives) and by direct shooting (11 control points)");
  static std::string kickScenario = "scenarios/kick.yaml";
  static int repeats = 5;
  static bool kickJson = false;
  kick->add_option("--scenario", kickScenario, "the kick scenario file");
  kick->add_option("--repeats", repeats, "solves per collocation case; the fastest is reported")
      ->check(CLI::Range(1, 100));
  kick->add_flag("--json", kickJson, "print JSON");
  static bool noShooting = false;
  kick->add_flag("--no-shooting", noShooting, "skip the (slow) direct-shooting baseline");
  static bool noFiniteDifferences = false;
  kick->add_flag("--no-finite-differences", noFiniteDifferences,
                 "skip collocation with finite-difference Jacobians");
  kick->callback([&exitCode] {
    if (refuseDebug(exitCode)) return;
    nlohmann::json out = benchKick(kickScenario, repeats, !noShooting, !noFiniteDifferences);
    out["build_type"] = COLLOCO_BUILD_TYPE;
    if (kickJson) {
      std::cout << out.dump(2) << "\n";
    } else {
      for (const char* k : {"collocation_10", "collocation_60", "collocation_10_finite_differences",
                            "collocation_60_finite_differences", "shooting_11"}) {
        if (!out.contains(k)) continue;
        const auto& r = out[k];
        std::cout << k << ": " << r["status"].get<std::string>() << ", " << r["iterations"]
                  << " iterations, " << r["wall_s"].get<double>() * 1e3 << " ms, t_f " << r["t_f"]
                  << " s\n";
      }
      std::cout << "reference (kick dynamics jacobian): " << out["reference"]["before_us"]
                << " us before, " << out["reference"]["after_us"] << " us after\n";
      if (out.contains("shooting_11"))
        std::cout << "shooting / collocation(10) = " << out["shooting_over_collocation_10"]
                  << ", shooting / collocation(60) = " << out["shooting_over_collocation_60"]
                  << "\n";
    }
    exitCode = kOk;
  });

  auto* gaits = bench->add_subcommand(
      "gaits", "the shipped trot and walk by collocation with each Hessian, in the same run");
  static std::vector<std::string> gaitScenarios = {"scenarios/trot.yaml",
                                                   "scenarios/humanoid_walk.yaml"};
  static std::vector<std::string> gaitHessians = {"limited_memory", "jacobian_differences",
                                                  "exact"};
  static int gaitRepeats = 3;
  static bool gaitJson = false;
  gaits->add_option("--scenario", gaitScenarios, "gait scenario files (repeat the option)");
  gaits
      ->add_option("--hessian", gaitHessians,
                   "Hessians to compare (repeat the option): limited_memory, "
                   "jacobian_differences, exact")
      ->check(CLI::IsMember({"limited_memory", "jacobian_differences", "exact"}));
  gaits->add_option("--repeats", gaitRepeats, "solves per case; the fastest is reported")
      ->check(CLI::Range(1, 100));
  gaits->add_flag("--json", gaitJson, "print JSON");
  gaits->callback([&exitCode] {
    if (refuseDebug(exitCode)) return;
    nlohmann::json out = benchGaits(gaitScenarios, gaitHessians, gaitRepeats);
    out["build_type"] = COLLOCO_BUILD_TYPE;
    if (gaitJson) {
      std::cout << out.dump(2) << "\n";
    } else {
      for (const auto& [name, g] : out["gaits"].items()) {
        for (const std::string& h : gaitHessians) {
          const auto& r = g[h];
          std::cout << name << ", " << h << ": " << r["status"].get<std::string>() << ", "
                    << r["iterations"] << " iterations, " << r["wall_s"].get<double>() * 1e3
                    << " ms (" << r["wall_in_reference_calls"].get<double>()
                    << " reference calls)\n";
        }
      }
      std::cout << "reference (" << out["reference"]["what"].get<std::string>()
                << "): " << out["reference"]["before_us"] << " us before, "
                << out["reference"]["after_us"] << " us after\n";
    }
    exitCode = kOk;
  });

  auto* robust = bench->add_subcommand(
      "robustness",
      "a robustness sweep (no margins, no long horizon) on one thread and on every core");
  static std::string robustScenario = "scenarios/trot.yaml";
  static int robustSamples = 16;
  static bool robustJson = false;
  robust->add_option("--scenario", robustScenario,
                     "the scenario to solve and sweep (its robustness map, or built-in factors)");
  robust->add_option("--samples", robustSamples, "Monte-Carlo samples per sweep")
      ->check(CLI::Range(1, 100000));
  robust->add_flag("--json", robustJson, "print JSON");
  robust->callback([&exitCode] {
    if (refuseDebug(exitCode)) return;
    exitCode = withContext(robustScenario, [] {
      nlohmann::json out = benchRobustness(robustScenario, robustSamples);
      out["build_type"] = COLLOCO_BUILD_TYPE;
      if (robustJson) {
        std::cout << out.dump(2) << "\n";
      } else {
        std::cout << "build " << out["build_type"].get<std::string>() << ", "
                  << out["scenario"].get<std::string>() << ", " << robustSamples << " samples ("
                  << out["factors"].get<std::string>() << ")\n";
        for (const char* k : {"threads_1", "threads_all"}) {
          const auto& r = out[k];
          std::cout << r["threads"] << " thread" << (r["threads"] == 1 ? "" : "s") << ": "
                    << r["wall_s"].get<double>() << " s, " << r["samples_per_s"].get<double>()
                    << " samples/s\n";
        }
        std::cout << "speedup " << out["speedup"].get<double>() << ", results "
                  << (out["results_identical"].get<bool>() ? "identical" : "DIFFER") << "\n";
      }
      return kOk;
    });
  });
}

}  // namespace colloco::cli
