// The walk's and the trot's plans replayed over the controller settings a user may choose: PD gains
// scaled ×0.5 to ×4 and control rates from 100 Hz to 1 kHz (the servo closes its loop at every
// MuJoCo step; the reference and feedforward update at the control rate). Every replay must meet
// every validation threshold of the scenario. The plan is solved once; each replay runs `colloco
// replay` on a copy of the scenario with only the replay settings changed.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "support/run_command.hpp"
#include "support/scenario_copy.hpp"

namespace colloco {
namespace {

class ServoSweep : public ::testing::TestWithParam<std::string> {};

TEST_P(ServoSweep, PassesOverGainsAndControlRates) {
  const std::string scenario = std::string(COLLOCO_SOURCE_DIR) + "/scenarios/" + GetParam();
  const std::string dir = test::makeTempDir("servo_sweep");
  const auto solved = test::runCommand(test::collocoBinary() + " optimize " + scenario +
                                       " --quiet --out " + dir + "/plan");
  ASSERT_EQ(solved.exitCode, 0) << solved.err;
  const YAML::Node base = test::portableScenario(scenario);
  ASSERT_TRUE(base["replay"]["gains"]["kp"]) << GetParam() << " gives kp and kd";
  const double kp = base["replay"]["gains"]["kp"].as<double>();
  const double kd = base["replay"]["gains"]["kd"].as<double>();
  int runs = 0;
  for (double scale : {0.5, 1.0, 2.0, 4.0}) {
    for (int rate : {100, 250, 500, 1000}) {
      YAML::Node variant = YAML::Clone(base);
      variant["replay"]["gains"]["kp"] = kp * scale;
      variant["replay"]["gains"]["kd"] = kd * scale;
      variant["replay"]["control_rate"] = rate;
      const std::string file =
          dir + "/x" + std::to_string(scale) + "_" + std::to_string(rate) + ".yaml";
      test::writeYaml(file, variant);
      const auto r =
          test::runCommand(test::collocoBinary() + " replay " + dir +
                           "/plan/solution.json --scenario " + file + " --out " + dir + "/replay");
      EXPECT_EQ(r.exitCode, 0) << GetParam() << ", gains x" << scale << ", " << rate << " Hz:\n"
                               << r.out << r.err;
      ++runs;
    }
  }
  EXPECT_EQ(runs, 16);
}

INSTANTIATE_TEST_SUITE_P(Gaits, ServoSweep, ::testing::Values("humanoid_walk.yaml", "trot.yaml"),
                         [](const auto& info) {
                           return info.param.substr(0, info.param.find('.'));
                         });

}  // namespace
}  // namespace colloco
