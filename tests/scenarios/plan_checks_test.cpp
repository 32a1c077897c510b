// The plan checked between its nodes and re-integrated (colloco/scenario/plan_checks.hpp), on the
// Bryson-Denham problem (a state bound x <= 1/9 that the optimum rides along): the solved plan
// passes, a plan whose interpolant leaves the bound between the nodes does not, and controls that
// do not produce the planned states show as drift.
#include "colloco/scenario/plan_checks.hpp"

#include <gtest/gtest.h>

#include "colloco/scenario/scenario.hpp"

namespace colloco {
namespace {

const std::string kScenario =
    std::string(COLLOCO_SOURCE_DIR) + "/scenarios/examples/bryson_denham.yaml";

struct Solved {
  scenario::Scenario sc;
  scenario::BuiltProblem built;
  Trajectory plan;
};

const Solved& solved() {
  static const Solved s = [] {
    Solved out{scenario::loadScenario(kScenario), {}, {}};
    out.built = scenario::buildProblem(out.sc);
    const scenario::ScenarioSolution sol = scenario::optimizeScenario(out.sc);
    EXPECT_TRUE(sol.result.report.converged);
    out.plan = sol.result.trajectory;
    return out;
  }();
  return s;
}

TEST(PlanChecks, SolvedPlanHoldsBetweenNodesAndReintegrates) {
  const Solved& s = solved();
  const nlohmann::json c = scenario::planChecks(s.built, s.plan, s.sc.nv());
  std::printf("%s\n", c.dump(1).c_str());
  EXPECT_EQ(c["samples_per_interval"], 10);
  // Hermite-Simpson's cubic stays within the bound's tolerance (1e-6 + 1e-3 |bound|)
  EXPECT_EQ(c["state_bounds"]["violated_fraction"].get<double>(), 0.0);
  EXPECT_LT(c["reintegration"]["position_drift_max"].get<double>(), 1e-4);
  EXPECT_TRUE(c["reintegration"]["phases"][0]["ok"].get<bool>());
}

TEST(PlanChecks, BulgeBetweenNodesIsFound) {
  const Solved& s = solved();
  Trajectory bulging = s.plan;
  TrajectoryPhase& ph = bulging.phases[0];
  // the node nearest the bound: a large slope there makes the cubic rise above it in between
  // while the node values stay where they were
  int j = 0;
  for (int k = 1; k + 1 < ph.gridPoints(); ++k)
    if (ph.states(0, k) > ph.states(0, j)) j = k;
  ph.stateDerivatives(0, j) += 2.0;
  const nlohmann::json c = scenario::planChecks(s.built, bulging, s.sc.nv());
  EXPECT_GT(c["state_bounds"]["violated_fraction"].get<double>(), 0.0);
  EXPECT_GT(c["state_bounds"]["max_excess"].get<double>(), 1e-3);
  EXPECT_EQ(c["state_bounds"]["worst"], "slide");
}

TEST(PlanChecks, ControlsThatDoNotFitTheStatesDrift) {
  const Solved& s = solved();
  const double nominal =
      scenario::planChecks(s.built, s.plan, s.sc.nv())["reintegration"]["position_drift_max"];
  Trajectory off = s.plan;
  off.phases[0].controls.array() += 0.5;  // 0.5 N more all along: 0.25 m over 1 s at 1 kg
  const double drift =
      scenario::planChecks(s.built, off, s.sc.nv())["reintegration"]["position_drift_max"];
  EXPECT_GT(drift, 0.1);
  EXPECT_GT(drift, 100 * nominal);
}

}  // namespace
}  // namespace colloco
