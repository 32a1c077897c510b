// `colloco run` end to end: the kick at a CI-sized grid, its outputs and its verdict, and bad
// input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;
const std::string kSource = COLLOCO_SOURCE_DIR;

test::CommandResult colloco(const std::string& args) {
  return test::runCommand(test::collocoBinary() + " " + args);
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::string fileText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// FNV-1a 64 of a file's bytes, as report.json's "outputs" records it
std::string fnv1a64(const fs::path& p) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : fileText(p)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// Every file report.json's "outputs" lists is in `dir` with the recorded size and hash.
void expectOutputsAsRecorded(const fs::path& dir, const nlohmann::json& report) {
  ASSERT_TRUE(report.contains("outputs") && report["outputs"].is_object());
  for (const auto& [file, rec] : report["outputs"].items()) {
    ASSERT_TRUE(fs::is_regular_file(dir / file)) << file;
    EXPECT_EQ(rec["bytes"].get<std::uintmax_t>(), fs::file_size(dir / file)) << file;
    EXPECT_EQ(rec["fnv1a64"].get<std::string>(), fnv1a64(dir / file)) << file;
  }
}

bool isRunId(const nlohmann::json& id) {
  if (!id.is_string()) return false;
  const std::string s = id.get<std::string>();
  return s.size() == 25 && s[8] == 'T' && s[15] == 'Z' && s[16] == '-';
}

TEST(RunCommand, KickEndToEnd) {
  const std::string out = test::makeTempDir("colloco-run-kick");
  const auto r = colloco("run " + kSource + "/scenarios/kick.yaml --grid 20 --out " + out);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* f :
       {"solution.json", "report.json", "model.xml", "timeseries.csv", "video.mp4", "filmstrip.png",
        "report.html", "figures/joints.png", "figures/fig10_kick_angles.png",
        "figures/fig11_excitation_calcium.svg", "figures/fig1_force_velocity.png"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
    EXPECT_GT(fs::file_size(fs::path(out) / f), 100u) << f;
  }
  const auto report = readJson(fs::path(out) / "report.json");
  EXPECT_TRUE(report["validation"]["passed"].get<bool>());
  EXPECT_GE(report["validation"]["checks"].size(), 3u);
  for (const auto& c : report["validation"]["checks"]) {
    EXPECT_TRUE(c.contains("name") && c.contains("value") && c.contains("limit") &&
                c.contains("passed"));
  }
  EXPECT_EQ(report["nlp"]["grid_points"], 20);
  EXPECT_EQ(report["solve"]["status"], "optimal");
  EXPECT_LE(report["replay"]["joint_rms_rad"].get<double>(), 0.01);
  // the ball rests where the shoe ends the swing; MuJoCo strikes it after the replay
  const auto& rep = report["replay"];
  EXPECT_TRUE(rep["ball_hit"].get<bool>());
  const double ball = rep["ball_speed_m_s"].get<double>();
  const double foot = rep["foot_speed_at_impact_m_s"].get<double>();
  EXPECT_GT(foot, 2.0) << "the shoe arrives fast";
  // momentum and restitution bound the launch speed by the shoe's (see Ball tests)
  EXPECT_GT(ball, 0.5 * foot);
  EXPECT_LT(ball, 2.0 * foot);
  EXPECT_NEAR(rep["ball_to_foot_speed_ratio"].get<double>(), ball / foot, 1e-9);
  const std::string xml = fileText(fs::path(out) / "model.xml");
  EXPECT_NE(xml.find("<freejoint name=\"ball\"/>"), std::string::npos);
  // the five muscles drawn as tendons along their paths
  size_t tendons = 0;
  for (size_t at = xml.find("<spatial "); at != std::string::npos;
       at = xml.find("<spatial ", at + 1))
    ++tendons;
  EXPECT_EQ(tendons, 5u);
  // the video's first frame shows the muscles at rest, in their blue (sky and floor are paler or
  // darker: a strongly saturated blue is a muscle)
  const std::string firstFrame = out + "/first_frame.png";
  ASSERT_EQ(test::runCommand("ffmpeg -v error -i " + out + "/video.mp4 -frames:v 1 " + firstFrame)
                .exitCode,
            0);
  const std::string rgb =
      test::runCommand("ffmpeg -v error -i " + firstFrame + " -f rawvideo -pix_fmt rgb24 -").out;
  int muscleBlue = 0;
  for (size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const int r = static_cast<unsigned char>(rgb[i]), g = static_cast<unsigned char>(rgb[i + 1]),
              b = static_cast<unsigned char>(rgb[i + 2]);
    muscleBlue += b - r > 110 && b - g > 90;
  }
  EXPECT_GT(muscleBlue, 200);
  fs::remove(firstFrame);
  // the follow-through of the strike is in the video, after the plan's frames
  const double planEnd = rep["plan_duration_s"].get<double>();
  EXPECT_GT(report["render"]["frames"].get<int>(), planEnd * 30 / 0.1 + 5);
  // the video: H.264 at the scenario's size, as many frames as the report says
  const auto probe = test::runCommand(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,nb_read_frames -of json " +
      out + "/video.mp4");
  ASSERT_EQ(probe.exitCode, 0) << probe.err;
  const auto stream = nlohmann::json::parse(probe.out)["streams"][0];
  EXPECT_EQ(stream["codec_name"], "h264");
  EXPECT_EQ(stream["width"], 640);
  EXPECT_EQ(stream["height"], 480);
  EXPECT_EQ(std::stoi(stream["nb_read_frames"].get<std::string>()),
            report["render"]["frames"].get<int>());
  // one run id on the outputs; report.json records each file this run wrote, with its hash
  EXPECT_TRUE(isRunId(report["run_id"])) << report["run_id"];
  const auto solution = readJson(fs::path(out) / "solution.json");
  EXPECT_TRUE(isRunId(solution["run_id"]));
  EXPECT_EQ(report["solution_run_id"], solution["run_id"]);
  for (const char* f : {"solution.json", "model.xml", "timeseries.csv", "video.mp4",
                        "filmstrip.png", "report.html", "figures/joints.png", "figures/joints.svg"})
    EXPECT_TRUE(report["outputs"].contains(f)) << f;
  expectOutputsAsRecorded(out, report);
  EXPECT_NE(fileText(fs::path(out) / "report.html").find(report["run_id"].get<std::string>()),
            std::string::npos);
  // the page: a row for every entry of "replay" (a check's, or the metric's own, or those of its
  // nested entries), and the 3D replay's data
  const std::string html = fileText(fs::path(out) / "report.html");
  for (const auto& [key, v] : report["replay"].items())
    EXPECT_TRUE(html.find("<tr id=\"check-" + key + "\"") != std::string::npos ||
                html.find("<tr id=\"metric-" + key + "\"") != std::string::npos ||
                html.find("<tr id=\"metric-" + key + ".") != std::string::npos)
        << key;
  EXPECT_NE(html.find("<script type=\"application/json\" id=\"viewer-data\">{\"geoms\":[{"),
            std::string::npos);
  // no temporary files left behind
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  // `colloco render` replays the saved solution again and rewrites the media, the same frames
  fs::remove(fs::path(out) / "video.mp4");
  fs::remove(fs::path(out) / "filmstrip.png");
  const auto again = colloco("render " + out + " --quiet");
  ASSERT_EQ(again.exitCode, 0) << again.err;
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "video.mp4"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "filmstrip.png"));
  const auto rerendered = readJson(fs::path(out) / "report.json");
  EXPECT_EQ(rerendered["render"]["frames"], report["render"]["frames"]);
  EXPECT_EQ(rerendered["replay"]["joint_rms_rad"], report["replay"]["joint_rms_rad"])
      << "the replay is deterministic";
  EXPECT_TRUE(isRunId(rerendered["run_id"]));
  EXPECT_NE(rerendered["run_id"], report["run_id"]) << "rendering again is another run";
  EXPECT_EQ(rerendered["solution_run_id"], solution["run_id"]) << "the same solution";
  expectOutputsAsRecorded(out, rerendered);
}

TEST(RunCommand, FailedValidationExits1) {
  const std::string dir = test::makeTempDir("colloco-run-strict");
  // the kick with an impossible threshold: the run completes and reports the failed check
  std::ifstream in(kSource + "/scenarios/kick.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string from = "joint_rms_rad: {max: 0.01}";
  const size_t at = yaml.find(from);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, from.size(), "joint_rms_rad: {max: 1.0e-9}");
  // paths in the scenario are relative to its folder
  const std::string scenario =
      kSource + "/scenarios/kick_strict_test_" + std::to_string(::getpid()) + ".yaml";
  test::writeFile(scenario, yaml);
  // a filmstrip an earlier run left in the folder
  test::writeFile(dir + "/filmstrip.png", "an earlier run's filmstrip");
  const auto r = colloco("run " + scenario + " --grid 12 --no-render --out " + dir);
  fs::remove(scenario);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  const auto report = readJson(fs::path(dir) / "report.json");
  EXPECT_FALSE(report["validation"]["passed"].get<bool>());
  EXPECT_FALSE(fs::exists(fs::path(dir) / "video.mp4")) << "--no-render";
  // the earlier run's file is recognisable: report.json does not list it as this run's
  EXPECT_TRUE(report["outputs"].contains("solution.json"));
  EXPECT_TRUE(report["outputs"].contains("timeseries.csv"));
  EXPECT_FALSE(report["outputs"].contains("filmstrip.png"));
  expectOutputsAsRecorded(dir, report);
}

struct BadRun {
  std::string name, scenario, expected;
};
class RunBadInput : public ::testing::TestWithParam<BadRun> {};

TEST_P(RunBadInput, Exit2WithMessageAndNoOutput) {
  const auto& c = GetParam();
  const std::string out = test::makeTempDir("colloco-run-bad") + "/out";
  const auto r = colloco("run " + c.scenario + " --out " + out);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "no output folder for bad input";
}

const std::string kBadDir = std::string(COLLOCO_TEST_DATA_DIR) + "/scenarios/";
INSTANTIATE_TEST_SUITE_P(
    Cli, RunBadInput,
    ::testing::Values(BadRun{"Malformed", kBadDir + "malformed.yaml", "malformed.yaml:"},
                      BadRun{"UnknownKey", kBadDir + "unknown_key.yaml", "unknown key"},
                      BadRun{"WrongType", kBadDir + "wrong_type.yaml", "wrong_type.yaml:"},
                      BadRun{"MissingModel", kBadDir + "missing_model.yaml", "missing_model.yaml"},
                      BadRun{"UnsupportedUrdf", kBadDir + "unsupported_urdf.yaml",
                             "joint 'slider_plane': planar joints are not supported"},
                      BadRun{"InfeasibleBounds", kBadDir + "infeasible_bounds.yaml",
                             "infeasible_bounds.yaml"},
                      BadRun{"MissingScenario", "/nonexistent/scenario.yaml",
                             "/nonexistent/scenario.yaml: cannot read the scenario file: No such "
                             "file or directory"}),
    [](const ::testing::TestParamInfo<BadRun>& info) { return info.param.name; });

}  // namespace
}  // namespace colloco
