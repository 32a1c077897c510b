// `colloco optimize` through the command line: the example scenarios against their known optima,
// the kick's NLP sizes and convergence, tracking, solver failure and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;

const std::string kSource = COLLOCO_SOURCE_DIR;
const std::string kBad = std::string(COLLOCO_TEST_DATA_DIR) + "/scenarios/";

struct OptimizeRun {
  test::CommandResult command;
  std::string dir;
  nlohmann::json solution;  ///< null if no solution.json was written
};

OptimizeRun optimize(const std::string& scenario, const std::string& extra = "") {
  OptimizeRun run;
  run.dir = test::makeTempDir("colloco-optimize");
  run.command = test::runCommand(test::collocoBinary() + " optimize " + scenario + " --out " +
                                 run.dir + " --quiet " + extra);
  std::ifstream in(run.dir + "/solution.json");
  if (in) in >> run.solution;
  return run;
}

// Joint position `joint` over the grid of phase 0.
std::vector<double> jointSeries(const nlohmann::json& sol, int stateIndex) {
  std::vector<double> out;
  for (const auto& x : sol["trajectory"]["phases"][0]["states"])
    out.push_back(x[stateIndex].get<double>());
  return out;
}

TEST(OptimizeExamples, DoubleIntegratorMinimumTimeIsTwoSeconds) {
  const OptimizeRun r = optimize(kSource + "/scenarios/examples/double_integrator_min_time.yaml");
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  const auto& s = r.solution;
  EXPECT_EQ(s["solve"]["status"], "optimal");
  EXPECT_TRUE(s["solve"]["converged"].get<bool>());
  // bang-bang optimum t* = 2 sqrt(d / a) = 2 s; the grid represents the switch only to O(h)
  EXPECT_NEAR(s["phases"][0]["duration"].get<double>(), 2.0, 0.002);
  EXPECT_NEAR(s["solve"]["objective"].get<double>(), 2.0, 0.002);
  // the documented sections are there
  for (const char* key : {"variables", "equality_constraints", "inequality_constraints",
                          "jacobian_nonzeros", "grid_points"})
    EXPECT_TRUE(s["nlp"].contains(key)) << key;
  for (const char* key : {"status", "iterations", "wall_s", "objective", "constraint_violation"})
    EXPECT_TRUE(s["solve"].contains(key)) << key;
  EXPECT_EQ(s["model"]["joints"], nlohmann::json::array({"slide"}));
  EXPECT_EQ(s["model"]["name"], "slider");
  EXPECT_EQ(s["trajectory"]["phases"][0]["state_names"],
            nlohmann::json::array({"slide", "slide_velocity"}));
  // rest to rest, effort within the 1 N limit
  const auto q = jointSeries(s, 0);
  EXPECT_NEAR(q.front(), 0.0, 1e-9);
  EXPECT_NEAR(q.back(), 1.0, 1e-9);
  for (const auto& u : s["trajectory"]["phases"][0]["controls"])
    EXPECT_LE(std::abs(u[0].get<double>()), 1.0 + 1e-7);
  // no temporary file left behind by the atomic write
  int files = 0;
  for (const auto& e : fs::directory_iterator(r.dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(OptimizeExamples, BrysonDenhamEffortIsEight) {
  const OptimizeRun r = optimize(kSource + "/scenarios/examples/bryson_denham.yaml");
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  // J* = int u^2 dt = 4 / (9 l) = 8 for l = 1/9; stated tolerance 0.5 %
  EXPECT_NEAR(r.solution["solve"]["objective"].get<double>(), 8.0, 0.04);
  EXPECT_NEAR(r.solution["phases"][0]["duration"].get<double>(), 1.0, 1e-12);
  for (double q : jointSeries(r.solution, 0)) EXPECT_LE(q, 1.0 / 9.0 + 1e-7);
}

TEST(OptimizeExamples, GridOptionOverridesTheFile) {
  const OptimizeRun r =
      optimize(kSource + "/scenarios/examples/double_integrator_min_time.yaml", "--grid 11");
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  EXPECT_EQ(r.solution["nlp"]["grid_points"], 11);
  // 11 points x (2 states + 1 control) + T, minus 4 fixed boundary states
  EXPECT_EQ(r.solution["nlp"]["variables"], 11 * 3 + 1 - 4);
  EXPECT_EQ(r.solution["nlp"]["equality_constraints"], 10 * 2);
}

void expectKick(int grid, int variables, int equalities) {
  const OptimizeRun r =
      optimize(kSource + "/scenarios/kick.yaml", "--grid " + std::to_string(grid));
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  const auto& s = r.solution;
  EXPECT_EQ(s["solve"]["status"], "optimal");
  EXPECT_EQ(s["nlp"]["variables"], variables);
  EXPECT_EQ(s["nlp"]["equality_constraints"], equalities);
  EXPECT_EQ(s["nlp"]["grid_points"], grid);
  // a kick takes a tenth to a few tenths of a second (model-data.md: roughly 0.1-0.2 s measured)
  const double tf = s["phases"][0]["duration"].get<double>();
  EXPECT_GT(tf, 0.1);
  EXPECT_LT(tf, 0.3);
  // reaches the impact posture
  EXPECT_NEAR(jointSeries(s, 0).back(), 0.5, 1e-8);
  EXPECT_NEAR(jointSeries(s, 1).back(), 0.3, 1e-8);
  EXPECT_NEAR(jointSeries(s, 2).back(), 0.0, 1e-8);
  // 9 states, 5 excitations in [0, 1], calcium in [0, 1]
  const auto& ph = s["trajectory"]["phases"][0];
  EXPECT_EQ(ph["state_names"].size(), 9u);
  EXPECT_EQ(ph["control_names"].size(), 5u);
  for (const auto& u : ph["controls"])
    for (const auto& e : u) {
      EXPECT_GE(e.get<double>(), -1e-8);
      EXPECT_LE(e.get<double>(), 1.0 + 1e-8);
    }
  // muscle forces for the figures
  EXPECT_EQ(s["muscles"]["force"].size(), 5u);
  EXPECT_EQ(s["muscles"]["time"].size(), static_cast<size_t>(grid));
}

TEST(OptimizeKick, TenGridPointsHaveThePapersSizes) {
  expectKick(10, 129, 81);
}
TEST(OptimizeKick, SixtyGridPointsHaveThePapersSizes) {
  expectKick(60, 829, 531);
}

TEST(OptimizeKick, TrackingFollowsTheReference) {
  const OptimizeRun r = optimize(kSource + "/scenarios/kick_tracking.yaml");
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  ASSERT_TRUE(r.solution["solve"]["converged"].get<bool>());
  // the reference, linearly interpolated at the grid times
  std::ifstream in(kSource + "/models/kick_leg/reference_kick.csv");
  std::string line;
  std::vector<double> t, hip, knee;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    double a, b, c;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &a, &b, &c), 3);
    t.push_back(a);
    hip.push_back(b);
    knee.push_back(c);
  }
  const auto interp = [&](const std::vector<double>& y, double x) {
    size_t k = 0;
    while (k + 2 < t.size() && x > t[k + 1]) ++k;
    const double s = (x - t[k]) / (t[k + 1] - t[k]);
    return (1 - s) * y[k] + s * y[k + 1];
  };
  const auto& ph = r.solution["trajectory"]["phases"][0];
  double eh = 0, ek = 0;
  const int n = static_cast<int>(ph["time"].size());
  for (int j = 0; j < n; ++j) {
    const double tj = ph["time"][j].get<double>();
    eh += std::pow(ph["states"][j][0].get<double>() - interp(hip, tj), 2);
    ek += std::pow(ph["states"][j][1].get<double>() - interp(knee, tj), 2);
  }
  // stated: RMS deviation below 0.03 rad (1.7 deg) at the hip and 0.04 rad (2.3 deg) at the knee
  EXPECT_LT(std::sqrt(eh / n), 0.03);
  EXPECT_LT(std::sqrt(ek / n), 0.04);
}

TEST(OptimizeFailure, NonConvergenceExitsThreeAndSavesTheLastIterate) {
  const OptimizeRun r = optimize(kBad + "max_iter.yaml");
  EXPECT_EQ(r.command.exitCode, 3) << r.command.err;
  EXPECT_NE(r.command.err.find("max_iterations"), std::string::npos) << r.command.err;
  ASSERT_FALSE(r.solution.is_null()) << "the last iterate is saved";
  EXPECT_FALSE(r.solution["solve"]["converged"].get<bool>());
  EXPECT_FALSE(r.solution["trajectory"]["converged"].get<bool>());
  EXPECT_EQ(r.solution["solve"]["status"], "max_iterations");
}

struct BadCase {
  const char* file;
  std::vector<const char*> mentions;  ///< substrings the message must contain
};

class OptimizeBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(OptimizeBadInput, ExitsTwoNamingTheProblemAndWritesNothing) {
  const BadCase& c = GetParam();
  const OptimizeRun r = optimize(kBad + c.file);
  EXPECT_EQ(r.command.exitCode, 2) << r.command.err;
  EXPECT_NE(r.command.err.find(c.file), std::string::npos) << "names the file: " << r.command.err;
  for (const char* m : c.mentions)
    EXPECT_NE(r.command.err.find(m), std::string::npos) << m << "\n" << r.command.err;
  EXPECT_TRUE(r.solution.is_null());
  EXPECT_TRUE(fs::is_empty(r.dir)) << "no partial output";
}

INSTANTIATE_TEST_SUITE_P(
    Files, OptimizeBadInput,
    ::testing::Values(
        BadCase{"unknown_key.yaml", {":5:", "phase.gird", "unknown key"}},
        BadCase{"wrong_type.yaml", {":5:", "phase.grid.points", "integer"}},
        BadCase{"unknown_joint.yaml", {":5:", "elbow", "unknown joint"}},
        BadCase{"infeasible_bounds.yaml",
                {":6:", "phase.final.positions.slide", "infeasible bounds"}},
        BadCase{"initial_outside_limits.yaml",
                {":5:", "phase.initial.positions.slide", "outside its limits"}},
        BadCase{"malformed.yaml", {"not valid YAML"}},
        BadCase{"missing_model.yaml", {"model.urdf", "no_such_robot.urdf"}},
        BadCase{"unknown_ipopt_option.yaml", {"solver.ipopt.tolerance", "unknown Ipopt option"}},
        BadCase{"fixed_duration_min_time.yaml", {"objective", "free duration"}},
        BadCase{"unknown_contact.yaml",
                {":15:", "phases[0].contacts[1]", "unknown contact 'hind_right_foot'"}},
        BadCase{"contact_not_in_model.yaml",
                {":7:", "model.contacts.fl_toe", "not a frame of the model"}},
        BadCase{"rolling_without_radius.yaml",
                {":6:", "model.contacts.fl_foot.rolling", "sphere radius > 0"}},
        BadCase{"mirror_partner_missing.yaml",
                {":14:", "linkages[0].type", "'hr_foot', which model.contacts"}},
        BadCase{"mirror_joint_missing.yaml",
                {":10:", "model.mirror", "no left/right mirror", "fl_"}},
        BadCase{"linkage_dimensions.yaml",
                {":15:", "linkages[0].shift", "has 3 values", "18 joint positions"}},
        BadCase{"phase_without_grid.yaml", {":13:", "phases[1]", "missing required key 'grid'"}}));

TEST(OptimizeBadInput, MissingScenarioFile) {
  const OptimizeRun r = optimize(kBad + "does_not_exist.yaml");
  EXPECT_EQ(r.command.exitCode, 2);
  EXPECT_NE(r.command.err.find("does_not_exist.yaml"), std::string::npos) << r.command.err;
  EXPECT_TRUE(fs::is_empty(r.dir));
}

}  // namespace
}  // namespace colloco
