// scenarios/humanoid_walk.yaml through the CLI: `colloco run` solves it with colloco::humanoid,
// replays 6 cycles (12 steps) in MuJoCo with box soles and judges issue 9's thresholds, which
// live in the scenario's `validation` map; the test fails when the run fails or any of them is
// missed (and a stricter copy of the file makes the run itself fail). Also the YAML reader.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "colloco/humanoid/walk_scenario.hpp"
#include "colloco/legged/trot_scenario.hpp"
#include "support/gait_test_util.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;
const std::string kSource = COLLOCO_SOURCE_DIR;
const std::string kWalk = kSource + "/scenarios/humanoid_walk.yaml";

using test::readJson;
using test::readText;

/// The scenario file with the URDF path made absolute (for copies in a temporary folder).
std::string walkTextForCopy() {
  return test::scenarioTextForCopy(kWalk, "../models/humanoid/humanoid.urdf",
                                   kSource + "/models/humanoid/humanoid.urdf");
}

TEST(WalkScenario, IsRecognisedAsHumanoidAndNotAsTrot) {
  EXPECT_TRUE(humanoid::isHumanoidScenario(kWalk));
  EXPECT_FALSE(humanoid::isHumanoidScenario(kSource + "/scenarios/trot.yaml"));
  EXPECT_FALSE(humanoid::isHumanoidScenario(kSource + "/scenarios/kick.yaml"));
  EXPECT_FALSE(humanoid::isHumanoidScenario(kSource + "/scenarios/no_such_file.yaml"));
  // both use the top-level `gait` key: `colloco run` asks the humanoid reader first
  EXPECT_TRUE(legged::isLeggedScenario(kWalk));
}

TEST(WalkScenario, LoadsTheOptionsAndFillsReplayDefaults) {
  const humanoid::HumanoidScenario sc = humanoid::loadHumanoidScenario(kWalk);
  EXPECT_EQ(sc.name, "humanoid_walk");
  EXPECT_EQ(sc.phaseName, "step_left_stance");
  EXPECT_EQ(sc.soles, (std::vector<std::string>{"l_sole", "r_sole"}));
  const humanoid::WalkOptions& o = sc.options;
  EXPECT_EQ(o.stepTime, 0.4);
  EXPECT_EQ(o.speed, 0.125);
  EXPECT_EQ(o.gridPoints, 12);
  EXPECT_EQ(o.sole.length, 0.11);
  EXPECT_EQ(o.sole.width, 0.06);
  EXPECT_EQ(o.sole.copMargin, 0.005);
  EXPECT_EQ(o.sole.torsionalFriction, 0.01);
  EXPECT_EQ(o.clearance, 0.02);
  EXPECT_EQ(o.footSeparation, 0.07);
  EXPECT_EQ(o.velocityWeight, 1e-3);
  EXPECT_EQ(o.bodyHeight, 0.24);
  EXPECT_TRUE(fs::is_regular_file(o.urdf)) << o.urdf;
  EXPECT_EQ(sc.replay["periodic"]["period"].as<double>(), 0.8);
  EXPECT_EQ(sc.replay["foot_boxes"]["half_size"].size(), 3u);
  EXPECT_EQ(sc.replay["contact"]["noslip_iterations"].as<int>(), 10);
  EXPECT_TRUE(sc.validation.IsMap());
  EXPECT_EQ(humanoid::loadHumanoidScenario(kWalk, 8).options.gridPoints, 8);

  // defaults of the replay map from the gait when the file leaves them out
  const std::string dir = test::makeTempDir("colloco-walk-defaults");
  std::string text = walkTextForCopy();
  text.replace(text.find("  periodic:"), 0, "  # ");
  text.replace(text.find("  foot_boxes:"), 0, "  # ");
  const std::string file = dir + "/walk.yaml";
  test::writeFile(file, text);
  const humanoid::HumanoidScenario d = humanoid::loadHumanoidScenario(file);
  EXPECT_NEAR(d.replay["periodic"]["period"].as<double>(), 0.8, 1e-12);
  EXPECT_NEAR(d.replay["periodic"]["shift"]["base_x"].as<double>(), 0.1, 1e-12);
  EXPECT_NEAR(d.replay["foot_boxes"]["half_size"][0].as<double>(), 0.055, 1e-12);
  EXPECT_NEAR(d.replay["foot_boxes"]["half_size"][1].as<double>(), 0.03, 1e-12);
}

TEST(WalkScenario, BadFilesNameFileLineAndKey) {
  const std::string dir = test::makeTempDir("colloco-walk-bad");
  const std::string text = walkTextForCopy();
  const std::string bad = dir + "/bad.yaml";
  auto expectError = [&](const std::string& from, const std::string& to,
                         const std::string& keyInMessage) {
    std::string t = text;
    const size_t at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    test::writeFile(bad, t);
    try {
      humanoid::loadHumanoidScenario(bad);
      ADD_FAILURE() << "expected InputFileError for " << to;
    } catch (const InputFileError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(keyInMessage), std::string::npos) << e.what();
    }
  };
  expectError("  step_time: 0.4", "  step_tme: 0.4", "step_tme");
  expectError("stance: [l_sole]", "stance: [r_sole]", "gait.phases");
  expectError("transfer: instantaneous", "transfer: double_support", "gait.transfer");
  expectError("cop_margin: 0.005", "cop_margin: -1", "constraints.cop_margin");
  expectError("size: [0.11, 0.06]", "size: [0.11]", "model.soles.size");
  expectError("flip: [base_y, base_yaw, base_roll]", "flip: [base_y]", "gait.mirror.flip");
  // through the CLI: bad input is exit 2 with the key in the message
  std::string t = text;
  t.replace(t.find("grid_points: 12"), 15, "grid_points: two");
  test::writeFile(bad, t);
  const auto r = test::runCommand(test::collocoBinary() + " run " + bad + " --out " + dir +
                                  "/out --no-render --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("grid_points"), std::string::npos) << r.err;
}

// Issue 9's acceptance through the CLI binary: exit 0, every threshold met, video and filmstrip.
TEST(WalkScenario, RunMeetsTheIssueThresholdsInMujoco) {
  const std::string out = test::makeTempDir("colloco-run-walk");
  const auto r =
      test::runCommand(test::collocoBinary() + " run " + kWalk + " --out " + out + " --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(fs::path(out) / "report.json")) << r.err;
  const auto report = readJson(fs::path(out) / "report.json");
  ASSERT_TRUE(report.contains("replay"));
  const auto& rep = report["replay"];
  test::printRunSolve("walk", report);
  std::printf(
      "[walk run] cycles %g (%g steps), fell %d, joint_rms_rad %.4f, forward speed error %.2f %%, "
      "contact_agreement %.3f, base_orientation_rms_rad %.4f\n",
      rep.value("cycles", -1.0), 2 * rep.value("cycles", -1.0), rep.value("fell", true),
      rep.value("joint_rms_rad", -1.0), 100 * rep.value("forward_speed_error_relative", -1.0),
      rep.value("contact_agreement", -1.0), rep.value("base_orientation_rms_rad", -1.0));
  EXPECT_TRUE(report["solve"]["converged"].get<bool>());
  // the verdict of the scenario's own thresholds, each of them present and passed
  ASSERT_TRUE(report.contains("validation"));
  const std::set<std::string> checked = test::expectValidationPassed(report);
  EXPECT_EQ(checked, (std::set<std::string>{"cycles", "fell", "joint_rms_rad",
                                            "forward_speed_error_relative", "contact_agreement",
                                            "base_orientation_rms_rad"}));
  // and the issue's numbers, independently of the file
  EXPECT_GE(2.0 * rep["cycles"].get<double>(), 10.0);
  EXPECT_FALSE(rep["fell"].get<bool>());
  EXPECT_LE(rep["joint_rms_rad"].get<double>(), 0.05);
  EXPECT_LE(rep["forward_speed_error_relative"].get<double>(), 0.10);
  EXPECT_GE(rep["contact_agreement"].get<double>(), 0.90);
  EXPECT_LE(rep["base_orientation_rms_rad"].get<double>(), 0.05);
  // the plan meets its constraints to the file's constr_viol_tol (1e-6)
  const auto sol = readJson(fs::path(out) / "solution.json");
  EXPECT_LE(sol["solve"]["constraint_violation"].get<double>(), 1e-6);
  // the generic solution document: two steps with their stance soles
  EXPECT_TRUE(sol["model"]["floating_base"].get<bool>());
  EXPECT_EQ(sol["model"]["joints"].size(), 18u);
  ASSERT_EQ(sol["trajectory"]["phases"].size(), 2u);
  EXPECT_EQ(sol["trajectory"]["phases"][0]["contacts"], (nlohmann::json{"l_sole"}));
  EXPECT_EQ(sol["trajectory"]["phases"][1]["contacts"], (nlohmann::json{"r_sole"}));
  // box soles, no spheres, and the no-slip pass in the exported model
  const std::string xml = readText(fs::path(out) / "model.xml");
  EXPECT_NE(xml.find("name=\"l_sole\" type=\"box\""), std::string::npos);
  EXPECT_NE(xml.find("name=\"r_sole\" type=\"box\""), std::string::npos);
  EXPECT_EQ(xml.find("type=\"sphere\" size=\"0.02\""), std::string::npos);
  EXPECT_NE(xml.find("noslip_iterations=\"10\""), std::string::npos);
  // the renders
  for (const char* f : {"video.mp4", "filmstrip.png"}) {
    const fs::path p = fs::path(out) / f;
    ASSERT_TRUE(fs::is_regular_file(p)) << f;
    EXPECT_GT(fs::file_size(p), 1000u) << f;
  }
  EXPECT_GT(report["render"]["frames"].get<int>(), 100);
}

// A threshold the replay misses makes `colloco run` fail (exit 1) and names the check.
TEST(WalkScenario, RunFailsWhenAThresholdIsMissed) {
  const std::string dir = test::makeTempDir("colloco-run-walk-strict");
  std::string text = walkTextForCopy();
  const std::string from = "joint_rms_rad: {max: 0.05}";
  text.replace(text.find(from), from.size(), "joint_rms_rad: {max: 0.0001}");
  const std::string file = dir + "/strict.yaml";
  test::writeFile(file, text);
  const auto r = test::runCommand(test::collocoBinary() + " run " + file + " --out " + dir +
                                  "/out --no-render");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("FAIL  joint_rms_rad"), std::string::npos) << r.err;
  const auto report = readJson(fs::path(dir) / "out" / "report.json");
  EXPECT_FALSE(report["validation"]["passed"].get<bool>());
}

}  // namespace
}  // namespace colloco
