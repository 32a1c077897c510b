// The verdict can fail: plans replayed on a robot or a floor they were not made for, and a plan
// its drives cannot follow, fail validation, each on the check that measures the mismatch.
//   - the trot and the walk on their robot with every link mass and inertia ×1.5:
//     support_force_ratio (MuJoCo's floor carries 1.5× the weight the plan's forces carry);
//   - the trot and the walk on a floor with friction 0.2: friction_ratio (the plans assumed 0.3
//     and 0.5);
//   - the kick with muscles 20 % weaker: reserve_to_muscle_ratio;
//   - the walk with its torso's centre of mass 2 cm forward: cop_error_rms_m (a check the test
//     adds);
//   - the trot and the walk with their commands 30 ms late: the touchdown and lift-off timing;
//   - the Bryson-Denham example, whose planned force exceeds the slider's 1 N effort limit:
//     feedforward_beyond_drive_fraction (of the recommended checks; the file has none).
// Each mismatch is a copy of the shipped scenario with only its replay settings changed.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run_command.hpp"
#include "support/scenario_copy.hpp"
#include "support/urdf_edit.hpp"

namespace colloco {
namespace {

const std::string kSource = COLLOCO_SOURCE_DIR;

// The checks that failed in a replay's report.json.
std::vector<std::string> failedChecks(const std::string& report) {
  std::ifstream in(report);
  const nlohmann::json doc = nlohmann::json::parse(in);
  std::vector<std::string> out;
  for (const auto& c : doc.at("validation").at("checks"))
    if (!c.at("passed").get<bool>()) out.push_back(c.at("name").get<std::string>());
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

class Mismatch : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    dir_ = test::makeTempDir(std::string("mismatch_") + GetParam());
    scenario_ = kSource + "/scenarios/" + GetParam() + ".yaml";
    const auto r = test::runCommand(test::collocoBinary() + " optimize " + scenario_ +
                                    " --quiet --out " + dir_ + "/plan");
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  // Replays the plan with `variant` (a copy of the scenario) and returns the failed checks.
  std::vector<std::string> replay(const YAML::Node& variant, const std::string& name) {
    const std::string file = dir_ + "/" + name + ".yaml";
    test::writeYaml(file, variant);
    const auto r = test::runCommand(test::collocoBinary() + " replay " + dir_ +
                                    "/plan/solution.json --scenario " + file + " --quiet --out " +
                                    dir_ + "/" + name);
    EXPECT_EQ(r.exitCode, 1) << name << ": validation must fail\n" << r.err;
    return failedChecks(dir_ + "/" + name + "/report.json");
  }
  std::string dir_, scenario_;
};

TEST_P(Mismatch, NominalReplayPasses) {
  const auto r = test::runCommand(test::collocoBinary() + " replay " + dir_ +
                                  "/plan/solution.json --scenario " + scenario_ +
                                  " --quiet --out " + dir_ + "/nominal");
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST_P(Mismatch, HeavierRobotFails) {
  YAML::Node v = test::portableScenario(scenario_);
  const std::string heavy = dir_ + "/heavy.urdf";
  test::writeFile(
      heavy, test::withScaledMasses(test::readText(v["model"]["urdf"].as<std::string>()), 1.5));
  v["replay"]["model"] = heavy;
  const auto failed = replay(v, "heavy");
  EXPECT_TRUE(contains(failed, "support_force_ratio"));
}

TEST_P(Mismatch, SlipperyFloorFails) {
  YAML::Node v = test::portableScenario(scenario_);
  YAML::Node friction;
  friction.push_back(0.2);
  friction.push_back(0.005);
  friction.push_back(0.0001);
  v["replay"]["contact"]["friction"] = friction;
  const auto failed = replay(v, "slippery");
  EXPECT_TRUE(contains(failed, "friction_ratio"));
}

// References that reach the drives 30 ms late move every touchdown and lift-off: the timing
// checks pass the nominal replay (its events are within 10 ms of the plan's) and fail this one.
TEST_P(Mismatch, LateCommandsFailTheGaitTiming) {
  YAML::Node v = test::portableScenario(scenario_);
  for (const char* k : {"touchdown_timing_error_max_s", "liftoff_timing_error_max_s"})
    v["validation"][k]["max"] = 0.02;
  const std::string file = dir_ + "/timed.yaml";
  test::writeYaml(file, v);
  const auto nominal = test::runCommand(test::collocoBinary() + " replay " + dir_ +
                                        "/plan/solution.json --scenario " + file +
                                        " --quiet --out " + dir_ + "/timed");
  EXPECT_EQ(nominal.exitCode, 0) << nominal.err;
  v["replay"]["command_latency"] = 0.03;
  const auto failed = replay(v, "late");
  EXPECT_TRUE(contains(failed, "touchdown_timing_error_max_s"));
  EXPECT_TRUE(contains(failed, "liftoff_timing_error_max_s"));
}

INSTANTIATE_TEST_SUITE_P(Gaits, Mismatch, ::testing::Values("trot", "humanoid_walk"));

// The walk judged by its soles' CoP error (RMS at most 1 cm; the nominal replay's is about 4 mm)
// and replayed on its robot with the torso's centre of mass 2 cm forward: MuJoCo's soles carry
// the load further forward than the plan's, and only the CoP check sees it (the robot keeps
// walking, about 3 cm off).
TEST(MismatchCop, ShiftedTorsoMassFailsTheCop) {
  const std::string dir = test::makeTempDir("mismatch_cop");
  const std::string scenario = kSource + "/scenarios/humanoid_walk.yaml";
  const auto solved = test::runCommand(test::collocoBinary() + " optimize " + scenario +
                                       " --quiet --out " + dir + "/plan");
  ASSERT_EQ(solved.exitCode, 0) << solved.err;
  YAML::Node v = test::portableScenario(scenario);
  v["validation"]["cop_error_rms_m"]["max"] = 0.01;
  test::writeYaml(dir + "/cop.yaml", v);
  const auto nominal = test::runCommand(test::collocoBinary() + " replay " + dir +
                                        "/plan/solution.json --scenario " + dir +
                                        "/cop.yaml --quiet --out " + dir + "/nominal");
  EXPECT_EQ(nominal.exitCode, 0) << nominal.err;
  std::string urdf = test::readText(v["model"]["urdf"].as<std::string>());
  const std::string com = "<origin xyz=\"0 0 0.08\"/>";
  const size_t at = urdf.find(com, urdf.find("<link name=\"torso\">"));
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, com.size(), "<origin xyz=\"0.02 0 0.08\"/>");
  test::writeFile(dir + "/shifted.urdf", urdf);
  v["replay"]["model"] = dir + "/shifted.urdf";
  test::writeYaml(dir + "/shifted.yaml", v);
  const auto r = test::runCommand(test::collocoBinary() + " replay " + dir +
                                  "/plan/solution.json --scenario " + dir +
                                  "/shifted.yaml --quiet --out " + dir + "/shifted");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  const auto failed = failedChecks(dir + "/shifted/report.json");
  EXPECT_EQ(failed, std::vector<std::string>{"cop_error_rms_m"});
}

TEST(MismatchKick, WeakerMusclesFail) {
  const std::string dir = test::makeTempDir("mismatch_kick");
  const std::string scenario = kSource + "/scenarios/kick.yaml";
  ASSERT_EQ(test::runCommand(test::collocoBinary() + " optimize " + scenario + " --quiet --out " +
                             dir + "/plan")
                .exitCode,
            0);
  YAML::Node v = test::portableScenario(scenario);
  v["replay"]["muscle_strength"] = 0.8;
  test::writeYaml(dir + "/weak.yaml", v);
  const auto r = test::runCommand(test::collocoBinary() + " replay " + dir +
                                  "/plan/solution.json --scenario " + dir +
                                  "/weak.yaml --quiet --out " + dir + "/weak");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_TRUE(contains(failedChecks(dir + "/weak/report.json"), "reserve_to_muscle_ratio"));
}

TEST(MismatchDrives, BrysonDenhamSaturatesAndFails) {
  const std::string dir = test::makeTempDir("mismatch_bd");
  const auto r =
      test::runCommand(test::collocoBinary() + " run " + kSource +
                       "/scenarios/examples/bryson_denham.yaml --no-render --out " + dir);
  EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
  EXPECT_TRUE(contains(failedChecks(dir + "/report.json"), "feedforward_beyond_drive_fraction"));
}

}  // namespace
}  // namespace colloco
