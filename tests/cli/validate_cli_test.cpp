// `colloco validate`: a report judged again against a scenario's thresholds.
#include <gtest/gtest.h>

#include "support/run_command.hpp"

namespace colloco {
namespace {

const std::string kKick = std::string(COLLOCO_SOURCE_DIR) + "/scenarios/kick.yaml";

test::CommandResult validate(const std::string& reportText) {
  const std::string dir = test::makeTempDir("colloco-validate");
  test::writeFile(dir + "/report.json", reportText);
  return test::runCommand(test::collocoBinary() + " validate " + dir + "/report.json --scenario " +
                          kKick);
}

TEST(ValidateCommand, PassFailAndBadInput) {
  const auto pass = validate(
      R"({"replay": {"joint_rms_rad": 0.005, "fell": false, "reserve_to_muscle_ratio": 0.01,
                     "feedforward_beyond_drive_fraction": 0, "ball_hit": true}})");
  EXPECT_EQ(pass.exitCode, 0) << pass.err << pass.out;
  EXPECT_NE(pass.out.find("validation passed"), std::string::npos);

  // the kick must reach its ball
  const auto missed = validate(
      R"({"replay": {"joint_rms_rad": 0.005, "fell": false, "reserve_to_muscle_ratio": 0.01,
                     "feedforward_beyond_drive_fraction": 0, "ball_hit": false}})");
  EXPECT_EQ(missed.exitCode, 1) << missed.out;
  EXPECT_NE(missed.out.find("FAIL  ball_hit"), std::string::npos) << missed.out;

  const auto fail = validate(
      R"({"replay": {"joint_rms_rad": 0.5, "fell": false, "reserve_to_muscle_ratio": 0.01}})");
  EXPECT_EQ(fail.exitCode, 1) << fail.err;
  EXPECT_NE(fail.out.find("FAIL  joint_rms_rad"), std::string::npos) << fail.out;

  const auto fell = validate(
      R"({"replay": {"joint_rms_rad": 0.005, "fell": true, "reserve_to_muscle_ratio": 0.01}})");
  EXPECT_EQ(fell.exitCode, 1);

  const auto missing = validate(R"({"replay": {"joint_rms_rad": 0.005}})");
  EXPECT_EQ(missing.exitCode, 1) << "a metric missing from the report fails its check";

  const auto malformed = validate(R"({"replay": )");
  EXPECT_EQ(malformed.exitCode, 2);
  EXPECT_NE(malformed.err.find("not valid JSON"), std::string::npos);
}

}  // namespace
}  // namespace colloco
