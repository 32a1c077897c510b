// Findings of the readers' fuzz targets and of their review (tests/fuzz), one case each: the
// input that went wrong and the error it gets now. Their inputs are also regression inputs of
// the fuzz targets (tests/fuzz/regressions/).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/run_command.hpp"
#include "support/scenario_copy.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;

const std::string kModels = COLLOCO_MODELS_DIR;
const std::string kSource = COLLOCO_SOURCE_DIR;

using test::readText;
using test::replaced;

test::CommandResult colloco(const std::string& args) {
  return test::runCommand(test::collocoBinary() + " " + args);
}

// kick_tracking.yaml with absolute model paths and the reference at `reference`.
std::string trackingScenario(const std::string& reference) {
  std::string s = readText(kSource + "/scenarios/kick_tracking.yaml");
  s = replaced(s, "../models/kick_leg/leg.urdf", kModels + "/kick_leg/leg.urdf");
  s = replaced(s, "../models/kick_leg/muscles.yaml", kModels + "/kick_leg/muscles.yaml");
  return replaced(s, "../models/kick_leg/reference_kick.csv", reference);
}

// The Bryson-Denham scenario solved into DIR/a (its solution names DIR/s.yaml).
std::string solvedBrysonDenham(const std::string& dir) {
  test::writeFile(dir + "/s.yaml",
                  replaced(readText(kSource + "/scenarios/examples/bryson_denham.yaml"),
                           "../../models/examples/slider.urdf", kModels + "/examples/slider.urdf"));
  const auto r = colloco("optimize " + dir + "/s.yaml --out " + dir + "/a --quiet");
  if (r.exitCode != 0) throw std::runtime_error("test set-up: the solve failed: " + r.err);
  return dir + "/a/solution.json";
}

TEST(ReaderFindings, ReferenceColumnTwiceIsNamed) {
  const std::string dir = test::makeTempDir("colloco-ref-twice");
  test::writeFile(dir + "/r.csv", "time,hip,hip\n0,0,0\n0.1,0.1,0.2\n");
  test::writeFile(dir + "/s.yaml", trackingScenario(dir + "/r.csv"));
  const auto r = colloco("optimize " + dir + "/s.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/r.csv:1: column 'hip' appears twice"), std::string::npos) << r.err;
}

TEST(ReaderFindings, ReferenceJsonWithoutPositionsIsAnError) {
  const std::string dir = test::makeTempDir("colloco-ref-json");
  test::writeFile(dir + "/r.json", "{\"time\": [0, 0.1], \"positions\": {}}");
  test::writeFile(dir + "/s.yaml", trackingScenario(dir + "/r.json"));
  const auto r = colloco("optimize " + dir + "/s.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/r.json:1: no joint positions"), std::string::npos) << r.err;
}

TEST(ReaderFindings, ReferenceNotUtf8NamesItsLine) {
  const std::string dir = test::makeTempDir("colloco-ref-utf8");
  test::writeFile(dir + "/r.csv", "time,hip\n0,0\n# \xff\n0.1,0.1\n");
  test::writeFile(dir + "/s.yaml", trackingScenario(dir + "/r.csv"));
  const auto r = colloco("optimize " + dir + "/s.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/r.csv:3: not valid UTF-8"), std::string::npos) << r.err;
}

TEST(ReaderFindings, ReferenceThatIsNoFileIsNamedByItsKey) {
  const std::string dir = test::makeTempDir("colloco-ref-dir");
  fs::create_directories(dir + "/r.csv");
  test::writeFile(dir + "/s.yaml", trackingScenario(dir + "/r.csv"));
  const auto r = colloco("optimize " + dir + "/s.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(
      r.err.find("key 'tracking.reference': tracking reference '" + dir + "/r.csv' not found"),
      std::string::npos)
      << r.err;
}

// "plan_checks" was read only after the whole replay, by a lookup that threw a bare JSON error.
TEST(ReaderFindings, MalformedPlanChecksAreRefusedBeforeTheReplay) {
  const std::string dir = test::makeTempDir("colloco-plan-checks");
  nlohmann::json doc = nlohmann::json::parse(readText(solvedBrysonDenham(dir)));
  doc["plan_checks"] = {{"state_bounds", {{"violated_fraction", "none"}}}};
  test::writeFile(dir + "/a/solution.json", doc.dump());
  const auto r = colloco("replay " + dir + "/a/solution.json --out " + dir + "/out --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/a/solution.json: plan_checks.state_bounds.violated_fraction: "
                             "expected a number or null"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out/report.json"));
}

// `colloco render` converted the solve report's counts with get<int>(): a float there was
// undefined behaviour (UBSan: float-cast-overflow), and the render went on.
TEST(ReaderFindings, SolveCountsMustBeIntegers) {
  const std::string dir = test::makeTempDir("colloco-counts");
  const std::string file = solvedBrysonDenham(dir);
  const nlohmann::json solved = nlohmann::json::parse(readText(file));
  for (const auto& [group, key, value] :
       {std::tuple<const char*, const char*, nlohmann::json>{"solve", "iterations", 1e300},
        {"nlp", "variables", 2.5},
        {"nlp", "grid_points", 4294967296LL}}) {
    nlohmann::json doc = solved;
    doc[group][key] = value;
    test::writeFile(file, doc.dump());
    const auto r = colloco("render " + dir + "/a --quiet");
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(file + ": " + group + "." + key + ": expected an integer"),
              std::string::npos)
        << r.err;
  }
}

// urdfdom links the links to each other with shared pointers before it looks for the root and
// leaked them (LeakSanitizer) when they formed a loop and it gave up; the check before urdfdom
// refuses every document whose joints do not make one tree.
TEST(ReaderFindings, UrdfThatIsNotATreeIsRefusedBeforeUrdfdom) {
  const std::string dir = test::makeTempDir("colloco-urdf-tree");
  const std::string links = "<link name=\"base\"/><link name=\"arm\"/><link name=\"tip\"/>";
  const auto joint = [](const char* name, const char* parent, const char* child) {
    return std::string("<joint name=\"") + name + "\" type=\"continuous\"><parent link=\"" +
           parent + "\"/><child link=\"" + child + "\"/></joint>";
  };
  for (const auto& [name, body, message] :
       {std::tuple<std::string, std::string, std::string>{
            "self", joint("a", "base", "arm") + joint("b", "arm", "arm"),
            ":1: joint 'b': parent and child are the same link 'arm'"},
        {"twice", joint("a", "base", "arm") + joint("b", "base", "tip") + joint("c", "arm", "tip"),
         ":1: link 'tip': child of joints 'b' and 'c': closed kinematic loops are not supported"},
        {"noroot", joint("a", "base", "arm") + joint("b", "arm", "tip") + joint("c", "tip", "base"),
         ":1: <robot>: no root link"},
        {"tworoots", joint("a", "base", "arm"),
         ":1: <robot>: links 'base' and 'tip' are both roots"},
        {"island",
         "<link name=\"x\"/>" + joint("a", "base", "arm") + joint("b", "tip", "x") +
             joint("c", "x", "tip"),
         ":1: link 'tip': not connected to the root link 'base'"}}) {
    const std::string file = dir + "/" + name + ".urdf";
    test::writeFile(file, "<robot name=\"r\">" + links + body + "</robot>\n");
    const auto r = colloco("model " + file);
    EXPECT_EQ(r.exitCode, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(file + message), std::string::npos) << name << ": " << r.err;
  }
}

}  // namespace
}  // namespace colloco
