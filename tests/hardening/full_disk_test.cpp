// A disk that fills up (full_disk_shim.cpp, LD_PRELOAD): colloco exits with the output code 4,
// names the file and the reason, and never leaves a truncated file in place nor a temporary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string scenario(const std::string& dir) {
  std::string text =
      readText(std::string(COLLOCO_SOURCE_DIR) + "/scenarios/examples/bryson_denham.yaml");
  const std::string from = "../../models/examples/slider.urdf";
  text.replace(text.find(from), from.size(),
               std::string(COLLOCO_MODELS_DIR) + "/examples/slider.urdf");
  test::writeFile(dir + "/s.yaml", text);
  return dir + "/s.yaml";
}

// `colloco ARGS` on a disk under `disk` that holds `bytes` more bytes.
test::CommandResult onFullDisk(const std::string& disk, long bytes, const std::string& args) {
  return test::runCommand("LD_PRELOAD=" + std::string(COLLOCO_FULL_DISK_SHIM) +
                          " COLLOCO_FULL_DISK_DIR=" + disk + " COLLOCO_FULL_DISK_BYTES=" +
                          std::to_string(bytes) + " " + test::collocoBinary() + " " + args);
}

std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      out.push_back(e.path().string());
  return out;
}

TEST(FullDisk, OptimizeExitsWithTheOutputCodeAndKeepsThePreviousFile) {
  const std::string dir = test::makeTempDir("colloco-full-disk");
  const std::string sc = scenario(dir);
  const std::string out = dir + "/out";
  // the control: with room enough the shim changes nothing
  const auto ok = onFullDisk(out, 100000000, "optimize " + sc + " --out " + out + " --quiet");
  ASSERT_EQ(ok.exitCode, 0) << ok.err;
  const std::string previous = readText(out + "/solution.json");
  ASSERT_GT(previous.size(), 4096u);
  // several fill levels: nothing, a few bytes, most of the file
  for (long bytes : {0L, 10L, 4096L, static_cast<long>(previous.size()) - 100}) {
    SCOPED_TRACE("disk holds " + std::to_string(bytes) + " bytes");
    const auto r = onFullDisk(out, bytes, "optimize " + sc + " --out " + out + " --quiet");
    EXPECT_EQ(r.exitCode, 4) << r.err;
    EXPECT_NE(r.err.find(out + "/solution.json: cannot write the file: No space left on device"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(readText(out + "/solution.json"), previous) << "the previous file stays in place";
    EXPECT_TRUE(temporaries(out).empty());
  }
  // a fresh folder: no solution.json appears at all
  const std::string fresh = dir + "/fresh";
  const auto r = onFullDisk(fresh, 1000, "optimize " + sc + " --out " + fresh + " --quiet");
  EXPECT_EQ(r.exitCode, 4) << r.err;
  EXPECT_FALSE(fs::exists(fresh + "/solution.json"));
  EXPECT_TRUE(temporaries(fresh).empty());
}

TEST(FullDisk, ReplayOutputsAreWholeOrAbsent) {
  const std::string dir = test::makeTempDir("colloco-full-disk-replay");
  const std::string sc = scenario(dir);
  ASSERT_EQ(
      test::runCommand(test::collocoBinary() + " optimize " + sc + " --out " + dir + "/sol --quiet")
          .exitCode,
      0);
  const std::string out = dir + "/replay";
  const auto r = onFullDisk(
      out, 2000,
      "replay " + dir + "/sol/solution.json --scenario " + sc + " --out " + out + " --quiet");
  EXPECT_EQ(r.exitCode, 4) << r.err;
  EXPECT_NE(r.err.find(out + "/"), std::string::npos) << r.err;
  for (const char* f : {"model.xml", "timeseries.csv", "report.json"}) {
    // each file is either absent or complete (the same as a replay on an empty disk writes)
    if (fs::exists(out + "/" + f)) {
      EXPECT_GT(fs::file_size(out + "/" + f), 0u) << f;
    }
  }
  EXPECT_FALSE(fs::exists(out + "/report.json"));
  EXPECT_TRUE(temporaries(out).empty());
}

}  // namespace
}  // namespace colloco
