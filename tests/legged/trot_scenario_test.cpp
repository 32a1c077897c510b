// scenarios/trot.yaml through the CLI: `colloco run` solves it with colloco::legged, replays
// 11 cycles in MuJoCo and judges issue 8's thresholds, which live in the scenario's `validation`
// map; the test fails when the run fails or any of them is missed. Also the legged YAML reader.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "colloco/legged/trot_scenario.hpp"
#include "support/gait_test_util.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;
const std::string kSource = COLLOCO_SOURCE_DIR;
const std::string kTrot = kSource + "/scenarios/trot.yaml";

using test::readJson;

TEST(TrotScenario, IsRecognisedAsLegged) {
  EXPECT_TRUE(legged::isLeggedScenario(kTrot));
  EXPECT_FALSE(legged::isLeggedScenario(kSource + "/scenarios/kick.yaml"));
  EXPECT_FALSE(legged::isLeggedScenario(kSource + "/scenarios/no_such_file.yaml"));
}

TEST(TrotScenario, LoadsTheOptionsAndFillsReplayDefaults) {
  const legged::LeggedScenario sc = legged::loadLeggedScenario(kTrot);
  EXPECT_EQ(sc.name, "trot");
  EXPECT_EQ(sc.options.period, 0.5);
  EXPECT_EQ(sc.options.speed, 0.1);
  EXPECT_EQ(sc.options.stanceLegs, (std::vector<std::string>{"fl", "hr"}));
  EXPECT_EQ(sc.options.swingLegs, (std::vector<std::string>{"fr", "hl"}));
  EXPECT_TRUE(sc.replay["periodic"].IsMap());
  EXPECT_EQ(sc.replay["contact"]["noslip_iterations"].as<int>(), 10);
  EXPECT_EQ(legged::loadLeggedScenario(kTrot, 8).options.gridPoints, 8);
  // the issue's thresholds are in the file
  std::set<std::string> keys;
  for (const auto& kv : sc.validation) keys.insert(kv.first.as<std::string>());
  EXPECT_EQ(keys, (std::set<std::string>{"cycles", "fell", "joint_rms_rad",
                                         "forward_speed_error_relative", "contact_agreement",
                                         "base_height_rms_m"}));
}

TEST(TrotScenario, BadKeysNameFileLineAndKey) {
  const std::string dir = test::makeTempDir("colloco-trot-yaml");
  // relative model path: the copy names the original's model
  const std::string text = test::scenarioTextForCopy(kTrot, "../models/quadruped/quadruped.urdf",
                                                     kSource + "/models/quadruped/quadruped.urdf");
  ASSERT_NE(text.find(kSource + "/models/quadruped/quadruped.urdf"), std::string::npos);
  const std::string bad = dir + "/bad.yaml";
  std::string t1 = text;
  t1.replace(t1.find("  speed: 0.1"), 12, "  sped: 0.1");
  test::writeFile(bad, t1);
  try {
    legged::loadLeggedScenario(bad);
    FAIL() << "expected InputFileError";
  } catch (const InputFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sped"), std::string::npos) << e.what();
  }
  std::string t2 = text;
  t2.replace(t2.find("stance: [fl_foot, hr_foot]"), 26, "stance: [fl_foot, fr_foot]");
  test::writeFile(bad, t2);
  EXPECT_THROW(legged::loadLeggedScenario(bad), InputFileError);
  const auto r = test::runCommand(test::collocoBinary() + " run " + bad + " --out " + dir +
                                  "/out --no-render --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("gait.phases"), std::string::npos) << r.err;
}

// Issue 8's acceptance through the CLI binary: exit 0 and every threshold met.
TEST(TrotScenario, RunMeetsTheIssueThresholdsInMujoco) {
  const std::string out = test::makeTempDir("colloco-run-trot");
  const auto r = test::runCommand(test::collocoBinary() + " run " + kTrot + " --out " + out +
                                  " --no-render --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(fs::path(out) / "report.json")) << r.err;
  const auto report = readJson(fs::path(out) / "report.json");
  ASSERT_TRUE(report.contains("replay"));
  const auto& rep = report["replay"];
  test::printRunSolve("trot", report);
  std::printf(
      "[trot run] cycles %g, fell %d, joint_rms_rad %.4f, forward speed error %.2f %%, "
      "contact_agreement %.3f, base_height_rms_m %.4f\n",
      rep.value("cycles", -1.0), rep.value("fell", true), rep.value("joint_rms_rad", -1.0),
      100 * rep.value("forward_speed_error_relative", -1.0), rep.value("contact_agreement", -1.0),
      rep.value("base_height_rms_m", -1.0));
  EXPECT_TRUE(report["solve"]["converged"].get<bool>());
  // the verdict of the scenario's own thresholds, each of them present and passed
  ASSERT_TRUE(report.contains("validation"));
  const std::set<std::string> checked = test::expectValidationPassed(report);
  EXPECT_EQ(checked.size(), 6u);
  // and the issue's numbers, independently of the file
  EXPECT_GE(rep["cycles"].get<double>(), 10.0);
  EXPECT_FALSE(rep["fell"].get<bool>());
  EXPECT_LE(rep["joint_rms_rad"].get<double>(), 0.05);
  EXPECT_LE(rep["forward_speed_error_relative"].get<double>(), 0.10);
  EXPECT_GE(rep["contact_agreement"].get<double>(), 0.90);
  EXPECT_LE(rep["base_height_rms_m"].get<double>(), 0.01);
  // the plan meets its constraints to the file's constr_viol_tol (1e-5, absolute)
  const auto sol = readJson(fs::path(out) / "solution.json");
  EXPECT_LE(sol["solve"]["constraint_violation"].get<double>(), 1e-5);
  // the solution document is the generic one: two phases with their stance feet
  EXPECT_TRUE(sol["model"]["floating_base"].get<bool>());
  EXPECT_EQ(sol["model"]["joints"].size(), 18u);
  ASSERT_EQ(sol["trajectory"]["phases"].size(), 2u);
  EXPECT_EQ(sol["trajectory"]["phases"][0]["contacts"], (nlohmann::json{"fl_foot", "hr_foot"}));
  EXPECT_EQ(sol["trajectory"]["phases"][1]["contacts"], (nlohmann::json{"fr_foot", "hl_foot"}));
  const std::string xml = test::readText(fs::path(out) / "model.xml");
  EXPECT_NE(xml.find("noslip_iterations=\"10\""), std::string::npos);
}

}  // namespace
}  // namespace colloco
