// Every shipped contact motion through the one scenario path: its problem's exact derivatives
// against central differences, the solved plan against its constraints and its cycle, and
// `colloco run` — started in a directory other than the checkout — replaying it in MuJoCo with
// every threshold of the file's `validation` met. A run with a threshold the replay cannot meet
// must fail.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "support/problem_checks.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;
const std::string kSource = COLLOCO_SOURCE_DIR;

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

struct Motion {
  const char* file;              ///< under scenarios/
  std::set<std::string> checks;  ///< the validation checks the file must carry
  /// the figures report.json lists, beside those of every replay, when the run also renders
  /// (empty: the run is not rendered, to keep the suite short)
  std::set<std::string> figures = {};
};

std::ostream& operator<<(std::ostream& os, const Motion& m) {
  return os << m.file;
}

class Gait : public ::testing::TestWithParam<Motion> {
 protected:
  std::string path() const { return kSource + "/scenarios/" + GetParam().file; }
};

TEST_P(Gait, DerivativesMatchCentralDifferences) {
  const scenario::Scenario sc = scenario::loadScenario(path());
  scenario::BuiltProblem b = scenario::buildProblem(sc);
  ASSERT_TRUE(b.guess.has_value()) << "a contact motion gets a generated guess";
  ASSERT_EQ(b.guess->phases.size(), b.problem.phases.size());
  std::mt19937 rng(7);
  test::expectDynamicsJacobiansMatch(b.problem, *b.guess, rng);
  test::expectConstraintJacobiansMatch(b.problem, *b.guess, rng);
  test::expectNlpDerivativesMatch(b.problem, *b.guess);
}

TEST_P(Gait, PlanMeetsItsConstraintsAndClosesItsCycle) {
  const scenario::Scenario sc = scenario::loadScenario(path());
  scenario::BuiltProblem b = scenario::buildProblem(sc);
  const scenario::ScenarioSolution sol = scenario::optimizeScenario(sc);
  ASSERT_TRUE(sol.result.report.converged) << sol.result.report.status;
  std::printf("[%s] %d iterations, %.3f s, objective %.6g\n", GetParam().file,
              sol.result.report.iterations, sol.result.report.wallSeconds,
              sol.result.report.objective);
  // constr_viol_tol of the files is at most 1e-5; bounds and constraints hold to that
  test::expectPlanMeetsConstraints(b.problem, sol.result.trajectory, 2e-5);
  // the cycle as replayed ends where it starts, advanced by the periodic shift
  const Trajectory cycle = scenario::completeCycle(sc, sol.result.trajectory);
  ASSERT_TRUE(sc.replay["periodic"].IsMap());
  const double period = sc.replay["periodic"]["period"].as<double>();
  EXPECT_NEAR(cycle.endTime() - cycle.startTime(), period, 1e-12);
  const Model& model = *sc.model;
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(2 * model.nv);
  for (const auto& kv : sc.replay["periodic"]["shift"])
    shift[model.jointIndex(kv.first.as<std::string>())] = kv.second.as<double>();
  const Eigen::VectorXd x0 = cycle.phases.front().states.col(0);
  const Eigen::VectorXd xT = cycle.phases.back().states.rightCols(1);
  for (int i = 0; i < 2 * model.nv; ++i)
    EXPECT_NEAR(xT[i], x0[i] + shift[i], 2e-5) << cycle.phases[0].stateNames[i];
  // every phase names its stance contacts, and the cycle uses every declared contact
  std::set<std::string> used;
  for (const auto& ph : cycle.phases) used.insert(ph.contacts.begin(), ph.contacts.end());
  EXPECT_EQ(used.size(), sc.contacts.size());
}

TEST_P(Gait, RunFromAnotherDirectoryPassesInMujoco) {
  const std::string cwd = test::makeTempDir("colloco-gait-cwd");
  const std::string out = test::makeTempDir("colloco-gait-out");
  // the nominal verdict; the scenario's robustness sweep is tested in tests/robustness
  const bool render = !GetParam().figures.empty();
  const auto r =
      test::runCommand("cd " + cwd + " && " + test::collocoBinary() + " run " + path() + " --out " +
                       out + (render ? "" : " --no-render") + " --no-robustness --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(fs::path(out) / "report.json")) << r.err;
  const auto report = readJson(fs::path(out) / "report.json");
  const auto& rep = report["replay"];
  std::printf("[%s run] %d iterations, %.3f s; replay: %s\n", GetParam().file,
              report["solve"]["iterations"].get<int>(), report["solve"]["wall_s"].get<double>(),
              rep.dump().substr(0, 600).c_str());
  EXPECT_TRUE(report["validation"]["passed"].get<bool>());
  std::set<std::string> checked;
  for (const auto& c : report["validation"]["checks"]) {
    checked.insert(c["name"].get<std::string>());
    EXPECT_TRUE(c["passed"].get<bool>()) << c.dump();
  }
  EXPECT_EQ(checked, GetParam().checks);
  EXPECT_FALSE(rep["fell"].get<bool>());
  // every planned touchdown and lift-off is found in MuJoCo, within a quarter of the cycle (the
  // shipped gaits' events are 3-31 ms from the plan's; an event matched to the wrong cycle would
  // be off by a whole cycle)
  EXPECT_GT(rep["gait_events_planned"].get<int>(), 0);
  EXPECT_EQ(rep["gait_events_missed"].get<int>(), 0);
  const double period = rep["period_s"].get<double>();
  for (const char* k : {"touchdown_timing_error_max_s", "liftoff_timing_error_max_s"}) {
    ASSERT_TRUE(rep[k].is_number()) << k;
    EXPECT_LT(rep[k].get<double>(), 0.25 * period) << k;
  }
  // the mean of the cycles' speed errors bounds the endpoint speed error from above (the cycles
  // cover the replay and plan the same travel each)
  EXPECT_GE(rep["forward_speed_error_cycle_mean_relative"].get<double>(),
            rep["forward_speed_error_relative"].get<double>() - 1e-12);
  EXPECT_EQ(rep["cycle_forward_speed_error_relative"].size(),
            static_cast<size_t>(rep["cycles"].get<double>()));
  EXPECT_TRUE(fs::is_empty(cwd)) << "nothing is written to the working directory";
  if (!render) return;
  // the figures that compare the plan with MuJoCo: listed in report.json, PNG and SVG written
  std::set<std::string> expected = {
      "joints",       "joint_velocities", "tracking_error", "torques", "ground_reaction_forces",
      "gait_diagram", "foot_heights",     "base_drift"};
  expected.insert(GetParam().figures.begin(), GetParam().figures.end());
  std::set<std::string> listed;
  for (const auto& f : report["render"]["figures"]) {
    const fs::path png = f.get<std::string>();
    listed.insert(png.stem().string());
    EXPECT_GT(fs::file_size(fs::path(out) / png), 1000u) << png;
    EXPECT_TRUE(report["outputs"].contains(png.string())) << png;
    fs::path svg = fs::path(out) / png;
    EXPECT_TRUE(fs::is_regular_file(svg.replace_extension(".svg"))) << svg;
  }
  for (const auto& name : expected) EXPECT_TRUE(listed.count(name)) << name;
  EXPECT_EQ(listed.count("cop"), GetParam().figures.count("cop")) << "CoP figures for soles only";
}

// Every contact motion checks its tracking, its base orientation, and the mismatches a plan for
// another robot or floor shows (support force, friction ratio, drive limits).
const std::set<std::string> kContactChecks = {"cycles",
                                              "fell",
                                              "joint_rms_rad",
                                              "forward_speed_error_relative",
                                              "contact_agreement",
                                              "base_orientation_rms_rad",
                                              "support_force_ratio",
                                              "friction_ratio",
                                              "feedforward_beyond_drive_fraction"};

std::set<std::string> withBaseHeight(std::set<std::string> checks) {
  checks.insert("base_height_rms_m");
  return checks;
}
const std::set<std::string> kQuadrupedChecks = withBaseHeight(kContactChecks);
// the trot and the walk also judge the speed cycle by cycle
std::set<std::string> withCycleSpeed(std::set<std::string> checks) {
  checks.insert("forward_speed_error_cycle_mean_relative");
  return checks;
}
const std::set<std::string> kTrotChecks = withCycleSpeed(kQuadrupedChecks);
const std::set<std::string> kWalkChecks = withCycleSpeed(kContactChecks);
const std::set<std::string> kA1Checks = withBaseHeight(kContactChecks);
const std::set<std::string> kBipedChecks = kContactChecks;

INSTANTIATE_TEST_SUITE_P(
    Shipped, Gait,
    ::testing::Values(Motion{"trot.yaml", kTrotChecks, {"controls"}},
                      Motion{"pace.yaml", kQuadrupedChecks}, Motion{"bound.yaml", kQuadrupedChecks},
                      Motion{"a1_trot.yaml", kA1Checks}, Motion{"a1_jump.yaml", kA1Checks},
                      Motion{"humanoid_walk.yaml", kWalkChecks, {"cop"}},
                      Motion{"humanoid_walk_double_support.yaml", kBipedChecks},
                      Motion{"biped_walk.yaml", kBipedChecks}),
    [](const ::testing::TestParamInfo<Motion>& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

// The validator can fail: the trot with a joint-tracking threshold no replay meets exits 1
// and names the failed check.
TEST(GaitVerdict, RunFailsWhenAThresholdIsMissed) {
  const std::string dir = test::makeTempDir("colloco-gait-strict");
  std::ifstream in(kSource + "/scenarios/trot.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string urdf = "../models/quadruped/quadruped.urdf";
  text.replace(text.find(urdf), urdf.size(), kSource + "/models/quadruped/quadruped.urdf");
  const std::string drives = "../models/quadruped/actuators.yaml";
  text.replace(text.find(drives), drives.size(), kSource + "/models/quadruped/actuators.yaml");
  const std::string from = "joint_rms_rad: {max: 0.05}";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "joint_rms_rad: {max: 0.00001}");
  const std::string file = dir + "/strict.yaml";
  test::writeFile(file, text);
  const auto r = test::runCommand(test::collocoBinary() + " run " + file + " --out " + dir +
                                  "/out --no-render --no-robustness");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("FAIL  joint_rms_rad"), std::string::npos) << r.err;
  const auto report = readJson(fs::path(dir) / "out" / "report.json");
  EXPECT_FALSE(report["validation"]["passed"].get<bool>());
}

}  // namespace
}  // namespace colloco
