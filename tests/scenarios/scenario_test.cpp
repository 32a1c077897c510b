// The scenario layer in process: schema details, the torque-driven dynamics' exact Jacobian
// against central differences, and the problem the builder makes.
#include <gtest/gtest.h>

#include <cmath>

#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/joint_space_dynamics.hpp"
#include "colloco/scenario/scenario.hpp"

namespace colloco::scenario {
namespace {

const std::string kModels = COLLOCO_MODELS_DIR;

const char* kLegScenario = R"(
model: {urdf: kick_leg/leg.urdf}
phase:
  duration: {min: 0.1, max: 2.0, guess: 0.5}
  grid: {points: 7, scheme: trapezoidal, refinement: {tolerance: 1.0e-4, max_rounds: 2}}
  initial: {positions: {hip: 0.1, knee: 0.5}, velocities: 0.0}
  final: {positions: {hip: {min: 0.4, max: 0.6}}}
  bounds: {controls: {knee: {min: -50, max: 50}}}
objective: {time: 1.0, effort: 0.001}
solver: {ipopt: {max_iter: 100, tol: 1.0e-7, mu_strategy: adaptive}}
replay: {gains: {kp: 100}}
validation: {max_rms: 0.1}
render: {fps: 30}
)";

TEST(ScenarioSchema, ReadsEverySectionAndKeepsLaterStagesOpaque) {
  const Scenario sc = parseScenario(kLegScenario, "leg.yaml", kModels);
  EXPECT_EQ(sc.name, "leg");
  EXPECT_EQ(sc.model->nv, 2);
  ASSERT_EQ(sc.phases.size(), 1u);
  const ScenarioPhase& ph = sc.phases[0];
  EXPECT_EQ(ph.gridPoints, 7);
  EXPECT_EQ(ph.scheme, Scheme::Trapezoidal);
  EXPECT_TRUE(ph.refine);
  EXPECT_EQ(ph.refineMaxRounds, 2);
  EXPECT_DOUBLE_EQ(ph.initial.velocities.at("knee").min, 0.0);  // one value for every joint
  EXPECT_DOUBLE_EQ(ph.final.positions.at("hip").max, 0.6);
  EXPECT_DOUBLE_EQ(ph.objective.effort, 0.001);
  EXPECT_EQ(sc.solver.ipopt.at("max_iter"), "100");
  ASSERT_TRUE(sc.replay.IsMap());
  EXPECT_EQ(sc.replay["gains"]["kp"].as<int>(), 100);
  EXPECT_DOUBLE_EQ(sc.validation["max_rms"].as<double>(), 0.1);
  EXPECT_EQ(sc.render["fps"].as<int>(), 30);
}

TEST(ScenarioSchema, BuilderBoundsComeFromTheUrdfAndOverrides) {
  const Scenario sc = parseScenario(kLegScenario, "leg.yaml", kModels);
  const BuiltProblem b = buildProblem(sc, 9);
  const colloco::Phase& ph = b.problem.phases[0];
  EXPECT_EQ(ph.gridPoints, 9);
  EXPECT_EQ(ph.nx(), 4);
  EXPECT_EQ(ph.nu(), 2);
  EXPECT_DOUBLE_EQ(ph.stateLower[0], -0.6);  // hip limits of leg.urdf
  EXPECT_DOUBLE_EQ(ph.stateUpper[0], 2.1);
  EXPECT_DOUBLE_EQ(ph.stateUpper[3], 40.0);     // knee velocity limit
  EXPECT_DOUBLE_EQ(ph.controlUpper[0], 400.0);  // hip effort limit
  EXPECT_DOUBLE_EQ(ph.controlUpper[1], 50.0);   // knee override
  EXPECT_DOUBLE_EQ(ph.initialLower[0], 0.1);
  EXPECT_DOUBLE_EQ(ph.initialUpper[2], 0.0);
  EXPECT_DOUBLE_EQ(ph.finalLower[0], 0.4);
  EXPECT_TRUE(std::isinf(ph.finalLower[1]));
  EXPECT_DOUBLE_EQ(ph.durationLower, 0.1);
  EXPECT_EQ(ph.mayerCosts.size(), 1u);
  EXPECT_EQ(ph.lagrangeCosts.size(), 1u);
  EXPECT_EQ(b.collocation.scheme, CollocationScheme::Trapezoidal);
  EXPECT_EQ(b.collocation.solver.intOptions.at("max_iter"), 100);
  EXPECT_DOUBLE_EQ(b.collocation.solver.numericOptions.at("tol"), 1e-7);
  EXPECT_EQ(b.collocation.solver.stringOptions.at("mu_strategy"), "adaptive");
}

TEST(ScenarioSchema, ErrorsNameFileLineAndKey) {
  const auto message = [](const std::string& text) {
    try {
      parseScenario(text, "bad.yaml", kModels);
    } catch (const InputFileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string base = "model: {urdf: kick_leg/leg.urdf}\n";
  EXPECT_EQ(
      message(base + "phase: {duration: 1.0, grid: {points: 5}}\nobjective: effort\nextra: 1\n"),
      "bad.yaml:4: key 'extra': unknown key (expected one of: name, description, model, "
      "phase, phases, bounds, constraints, linkages, objective, tracking, solver, guess, "
      "replay, validation, render, robustness)");
  EXPECT_NE(message(base + "phase: {duration: 1.0, initial: {calcium: 0.1}}\nobjective: effort\n")
                .find("need a muscle model"),
            std::string::npos);
  EXPECT_NE(message(base + "phase: {duration: {min: 2, max: 1}}\nobjective: time\n")
                .find("bad.yaml:2: key 'phase.duration': infeasible bounds"),
            std::string::npos);
  const std::string phase = "phase: {duration: 1.0, grid: {points: 5}}\n";
  EXPECT_NE(message(base + phase + "objective: speed\n").find("unknown objective"),
            std::string::npos);
  EXPECT_NE(message(base + phase + "objective: effort\nsolver: {ipopt: {tol: x}}\n")
                .find("key 'solver.ipopt.tol': Ipopt option 'tol' expects a number"),
            std::string::npos);
  EXPECT_NE(message(base + "phases: [{name: a, duration: 1.0, grid: {points: 5}}, {name: a, "
                           "duration: 1.0, grid: {points: 5}}]\nobjective: effort\n")
                .find("phase name 'a' is used twice"),
            std::string::npos);
  EXPECT_NE(message(base + "phase: {duration: 1.0}\nobjective: effort\n")
                .find("bad.yaml:2: key 'phase': missing required key 'grid'"),
            std::string::npos);
}

// A multi-phase contact schedule: front pair, flight, hind pair, closed by a periodic linkage.
const char* kScheduleScenario = R"(
model:
  urdf: quadruped/quadruped.urdf
  floating_base: true
  contacts:
    fl_foot: {type: point, radius: 0.014}
    fr_foot: {type: point, radius: 0.014}
    hl_foot: {type: point, radius: 0.014}
    hr_foot: {type: point, radius: 0.014}
bounds: {positions: {base_z: {min: 0.02, max: 0.3}}}
constraints: {friction: 0.6, min_normal_force: 0.2}
phases:
  - name: front
    duration: 0.2
    grid: {points: 5}
    contacts: [fl_foot, fr_foot]
    initial: {positions: {base_x: 0.0}}
    bounds: {positions: {base_z: {max: 0.25}}}
  - name: flight
    duration: 0.1
    grid: {points: 4}
    constraints: {clearance: {height: 0.01, margin: 0.0}}
  - name: hind
    duration: 0.2
    grid: {points: 5}
    contacts: [hl_foot, hr_foot]
    constraints: {friction: 0.4}
linkages:
  - {type: periodic, from: hind, to: front, shift: {base_x: 0.05}}
objective: {effort: 1.0, velocity: 0.01}
guess: {base_height: 0.1}
)";

TEST(ScenarioSchema, AContactScheduleBuildsOnePhaseEachWithItsContactRows) {
  const Scenario sc = parseScenario(kScheduleScenario, "schedule.yaml", kModels);
  ASSERT_EQ(sc.phases.size(), 3u);
  EXPECT_EQ(sc.phases[1].contacts.size(), 0u);
  EXPECT_DOUBLE_EQ(*sc.phases[2].constraints.friction, 0.4);        // the phase's override
  EXPECT_DOUBLE_EQ(*sc.phases[2].constraints.minNormalForce, 0.2);  // the top level's
  // top-level bounds, overridden per phase entry by entry
  EXPECT_DOUBLE_EQ(sc.phases[0].bounds.positions.at("base_z").max, 0.25);
  EXPECT_DOUBLE_EQ(sc.phases[1].bounds.positions.at("base_z").max, 0.3);
  // replay defaults from the linkage and the contacts
  EXPECT_DOUBLE_EQ(sc.replay["periodic"]["period"].as<double>(), 0.5);
  EXPECT_DOUBLE_EQ(sc.replay["periodic"]["shift"]["base_x"].as<double>(), 0.05);
  EXPECT_DOUBLE_EQ(sc.replay["foot_radius"].as<double>(), 0.014);

  BuiltProblem b = buildProblem(sc);
  ASSERT_EQ(b.problem.phases.size(), 3u);
  // continuity front → flight → hind, then the periodic linkage hind → front with −shift
  ASSERT_EQ(b.problem.linkages.size(), 3u);
  const PhaseLinkage& periodic = b.problem.linkages[2];
  EXPECT_EQ(periodic.from, 2);
  EXPECT_EQ(periodic.to, 0);
  EXPECT_DOUBLE_EQ(periodic.offset[sc.model->jointIndex("base_x")], -0.05);
  const auto names = [](const std::vector<std::shared_ptr<PointConstraint>>& cs) {
    std::vector<std::string> out;
    for (const auto& c : cs) out.push_back(c->name());
    return out;
  };
  // front: forces; its feet land at its start (the hind phase before it had the hind feet)
  EXPECT_EQ(names(b.problem.phases[0].pathConstraints),
            (std::vector<std::string>{"contact_force"}));
  EXPECT_EQ(b.problem.phases[0].pathConstraints[0]->size(), 10);
  EXPECT_EQ(names(b.problem.phases[0].initialConstraints),
            (std::vector<std::string>{"frame_height", "frame_velocity"}));
  EXPECT_EQ(b.problem.phases[0].initialConstraints[1]->size(), 6);
  // flight: no forces, no landing, all four feet above the clearance profile
  EXPECT_EQ(names(b.problem.phases[1].pathConstraints), (std::vector<std::string>{"frame_height"}));
  EXPECT_EQ(b.problem.phases[1].pathConstraints[0]->size(), 4);
  EXPECT_TRUE(b.problem.phases[1].initialConstraints.empty());
  // hind: its feet land after the flight
  EXPECT_EQ(b.problem.phases[2].initialConstraints.size(), 2u);
  // the generated guess has the schedule: hind feet on the ground in the hind phase
  ASSERT_TRUE(b.guess.has_value());
  ASSERT_EQ(b.guess->phases.size(), 3u);
  EXPECT_EQ(b.guess->phases[2].contacts, (std::vector<std::string>{"hl_foot", "hr_foot"}));
  EXPECT_NEAR(b.guess->phases[0].states(sc.model->jointIndex("base_z"), 0), 0.1, 1e-12);
  // the last node sampled 0.1 ms inside the phase, at 0.1 m/s: 1e-5 m short of the cycle's end
  EXPECT_NEAR(b.guess->phases[2].states(sc.model->jointIndex("base_x"), 4), 0.05, 2e-5);
  // objective: effort and the velocity regularization
  EXPECT_EQ(b.problem.phases[0].lagrangeCosts.size(), 2u);
}

// The exact Jacobian of the torque-driven dynamics against central differences. Step 1e-6:
// truncation O(h^2) ~ 1e-12 times third derivatives of order 1e2, round-off eps/h ~ 1e-10
// times |f| ~ 1e2, so entries agree to ~1e-6 relative.
TEST(JointSpaceDynamics, JacobianMatchesCentralDifferences) {
  auto model = std::make_shared<const Model>(loadUrdf(kModels + "/kick_leg/leg.urdf"));
  JointSpaceDynamics f(model);
  ASSERT_EQ(f.nx(), 4);
  ASSERT_EQ(f.nu(), 2);
  Eigen::VectorXd x(4), u(2), p(0), xdot(4), xdotE(4), fp(4), fm(4);
  x << 0.3, 1.1, -2.0, 3.5;
  u << 20.0, -15.0;
  Eigen::MatrixXd Jx(4, 4), Ju(4, 2), Jp(4, 0);
  f.jacobian(0.0, x, u, p, xdot, Jx, Ju, Jp);
  f.eval(0.0, x, u, p, xdotE);
  EXPECT_LT((xdot - xdotE).norm(), 1e-12);
  const double h = 1e-6;
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    f.eval(0.0, xp, u, p, fp);
    f.eval(0.0, xm, u, p, fm);
    const Eigen::VectorXd num = (fp - fm) / (2 * h);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(Jx(i, k), num[i], 1e-6 * (1 + std::abs(num[i])));
  }
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd up = u, um = u;
    up[k] += h;
    um[k] -= h;
    f.eval(0.0, x, up, p, fp);
    f.eval(0.0, x, um, p, fm);
    const Eigen::VectorXd num = (fp - fm) / (2 * h);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(Ju(i, k), num[i], 1e-6 * (1 + std::abs(num[i])));
  }
}

TEST(JointSpaceDynamics, FloatingBaseIsNotActuated) {
  UrdfOptions opts;
  opts.floatingBase = true;
  auto model = std::make_shared<const Model>(loadUrdf(kModels + "/kick_leg/leg.urdf", opts));
  JointSpaceDynamics f(model);
  EXPECT_EQ(f.nx(), 16);
  EXPECT_EQ(f.nu(), 2);
  EXPECT_EQ(f.controlNames(), (std::vector<std::string>{"hip_effort", "knee_effort"}));
}

}  // namespace
}  // namespace colloco::scenario
