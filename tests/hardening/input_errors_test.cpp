// Every `colloco` error on bad input names the offending file; the specific findings (duplicate
// keys, a directory as the scenario, --grid 0, an unavailable linear solver, a guess from
// another model, a non-finite result) each have their own case.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_command.hpp"
#include "support/scenario_copy.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;

const std::string kModels = COLLOCO_MODELS_DIR;
const std::string kSource = COLLOCO_SOURCE_DIR;

using test::readText;
using test::replaced;

// The Bryson-Denham scenario (a slider, solved in milliseconds) with absolute model paths.
std::string brysonDenham() {
  return replaced(readText(kSource + "/scenarios/examples/bryson_denham.yaml"),
                  "../../models/examples/slider.urdf", kModels + "/examples/slider.urdf");
}

test::CommandResult colloco(const std::string& args) {
  return test::runCommand(test::collocoBinary() + " " + args);
}

// One bad input: files to write into a fresh folder (name → text), the command (with @ for
// the folder), and the file the message must name (relative to the folder).
struct BadInput {
  std::string name;
  std::vector<std::pair<std::string, std::string>> files;
  std::string command;
  std::string offending;
  int exitCode = 2;
};

std::string slider() {
  return readText(kModels + "/examples/slider.urdf");
}

std::string withDir(std::string s, const std::string& dir) {
  for (size_t at; (at = s.find('@')) != std::string::npos;) s.replace(at, 1, dir);
  return s;
}

std::vector<BadInput> table() {
  const std::string sc = brysonDenham();
  const std::string kick =
      replaced(replaced(readText(kSource + "/scenarios/kick.yaml"), "../models/kick_leg/leg.urdf",
                        kModels + "/kick_leg/leg.urdf"),
               "../models/kick_leg/muscles.yaml", "@/muscles.yaml");
  const std::string tracking =
      replaced(replaced(replaced(readText(kSource + "/scenarios/kick_tracking.yaml"),
                                 "../models/kick_leg/leg.urdf", kModels + "/kick_leg/leg.urdf"),
                        "../models/kick_leg/muscles.yaml", kModels + "/kick_leg/muscles.yaml"),
               "../models/kick_leg/reference_kick.csv", "@/reference.csv");
  const std::string muscles = readText(kModels + "/kick_leg/muscles.yaml");
  const std::string model = "model @/m.urdf";
  const std::string dyn = "dynamics --model " + kModels + "/kick_leg/leg.urdf --state @/s.json";
  const std::string opt = "optimize @/s.yaml --out @/out --quiet";
  return {
      {"UrdfBadMass",
       {{"m.urdf", replaced(slider(), "value=\"1.0\"", "value=\"1.5kg\"")}},
       model,
       "m.urdf"},
      {"UrdfInvalidUtf8",
       {{"m.urdf", replaced(slider(), "cart\"", "ca\xffrt\"")}},
       model,
       "m.urdf"},
      {"UrdfMalformedXml", {{"m.urdf", slider().substr(0, 300)}}, model, "m.urdf"},
      {"UrdfMissing", {}, model, "m.urdf"},
      {"UrdfIsADirectory", {{"m.urdf/x", ""}}, model, "m.urdf"},
      {"UrdfNotARobot", {{"m.urdf", "<html/>"}}, model, "m.urdf"},
      {"UrdfUnknownJointType",
       {{"m.urdf", replaced(slider(), "type=\"prismatic\"", "type=\"screw\"")}},
       model,
       "m.urdf"},
      {"UrdfMissingChild",
       {{"m.urdf", replaced(slider(), "<child link=\"cart\"/>", "")}},
       model,
       "m.urdf"},
      {"UrdfBinary",
       {{"m.urdf", std::string("\x7f"
                               "ELF\x02\x01\x01\0\0\0",
                               10)}},
       model,
       "m.urdf"},
      {"StateSyntax", {{"s.json", "{\"q\": {\"hip\": 1,}}"}}, dyn, "s.json"},
      {"StateOverflow", {{"s.json", "{\"q\": {\"hip\": 1e999}}"}}, dyn, "s.json"},
      {"StateInvalidUtf8", {{"s.json", "{\"q\": {\"h\xc3\x28ip\": 1}}"}}, dyn, "s.json"},
      {"StateUnknownJoint", {{"s.json", "{\"q\": {\"elbow\": 1}}"}}, dyn, "s.json"},
      {"StateNotAnObject", {{"s.json", "[1, 2]"}}, dyn, "s.json"},
      {"StateIsADirectory", {{"s.json/x", ""}}, dyn, "s.json"},
      {"StateNonFiniteResult", {{"s.json", "{\"v\": {\"hip\": 1e200}}"}}, dyn, "s.json", 3},
      {"ScenarioDuplicateKey", {{"s.yaml", sc + "phase: {duration: 2.0}\n"}}, opt, "s.yaml"},
      {"ScenarioInvalidUtf8",
       {{"s.yaml", replaced(sc, "name: bryson_denham", "name: b\xe2\x28")}},
       opt,
       "s.yaml"},
      {"ScenarioIsADirectory", {{"s.yaml/x", ""}}, opt, "s.yaml"},
      {"ScenarioMalformed", {{"s.yaml", sc + "phase: [\n"}}, opt, "s.yaml"},
      {"ScenarioBadConversion",
       {{"s.yaml", replaced(sc, "points: 61", "points: {a: 1}")}},
       opt,
       "s.yaml"},
      {"ScenarioMapAsKey", {{"s.yaml", sc + "? {a: 1}\n: 2\n"}}, opt, "s.yaml"},
      {"ScenarioDeepFlow",
       {{"s.yaml", sc + "x: " + std::string(100000, '[') + "\n"}},
       opt,
       "s.yaml"},
      {"ScenarioHugeNumber",
       {{"s.yaml", replaced(sc, "duration: 1.0", "duration: 1e999")}},
       opt,
       "s.yaml"},
      {"ScenarioLinearSolverMa57",
       {{"s.yaml", replaced(sc, "ipopt: {tol: 1.0e-9}", "ipopt: {linear_solver: ma57}")}},
       opt,
       "s.yaml"},
      {"ScenarioMissingUrdf",
       {{"s.yaml", replaced(sc, kModels + "/examples/slider.urdf", "@/none.urdf")}},
       opt,
       "s.yaml"},
      {"ScenariosUrdfBad",
       {{"m.urdf", replaced(slider(), "xyz=\"1 0 0\"", "xyz=\"%s%s%s%s\"")},
        {"s.yaml", replaced(sc, kModels + "/examples/slider.urdf", "@/m.urdf")}},
       opt,
       "m.urdf"},
      {"MuscleFileDuplicateKey",
       {{"muscles.yaml", muscles + "\n" + muscles.substr(muscles.find_first_not_of("# \n"))},
        {"s.yaml", kick}},
       opt,
       "muscles.yaml"},
      {"MuscleFileInvalidUtf8",
       {{"muscles.yaml", muscles + "\n# \xff\n"}, {"s.yaml", kick}},
       opt,
       "muscles.yaml"},
      {"ReferenceCsvNotANumber",
       {{"reference.csv", "time,hip,knee\n0,0,0\n0.1,abc,0\n"}, {"s.yaml", tracking}},
       opt,
       "reference.csv"},
      {"ReferenceCsvInfinite",
       {{"reference.csv", "time,hip,knee\n0,0,0\n0.1,inf,0\n"}, {"s.yaml", tracking}},
       opt,
       "reference.csv"},
      {"GuessMissing", {{"s.yaml", sc + "guess: {trajectory: @/none.json}\n"}}, opt, "s.yaml"},
      {"GuessNotJson",
       {{"g.json", "{"}, {"s.yaml", sc + "guess: {trajectory: @/g.json}\n"}},
       opt,
       "g.json"},
      {"SolutionNotJson",
       {{"solution.json", "{\"a\": "}},
       "replay @/solution.json --out @/o",
       "solution.json"},
      {"SolutionOverflow",
       {{"solution.json", "{\"a\": 1e999}"}},
       "replay @/solution.json --out @/o",
       "solution.json"},
      {"SolutionWrongShape",
       {{"solution.json", "{\"trajectory\": 3}"}},
       "replay @/solution.json --out @/o",
       "solution.json"},
      {"RenderNoSolution", {{"x", ""}}, "render @ --quiet", "solution.json"},
      {"BallUnknownStriker",
       {{"muscles.yaml", muscles}, {"s.yaml", replaced(kick, "striker: ankle", "striker: toe")}},
       "run @/s.yaml --grid 10 --no-render --out @/o --quiet",
       "s.yaml"},
      {"BallNegativeRadius",
       {{"muscles.yaml", muscles}, {"s.yaml", replaced(kick, "radius: 0.11", "radius: -0.11")}},
       "run @/s.yaml --grid 10 --no-render --out @/o --quiet",
       "s.yaml"},
      {"MusclePathUnknownFrame",
       {{"muscles.yaml", replaced(muscles, "frame: thigh", "frame: femur")}, {"s.yaml", kick}},
       opt,
       "muscles.yaml"},
      {"ReportNotJson",
       {{"report.json", "[1e999]"}, {"s.yaml", sc}},
       "validate @/report.json --scenario @/s.yaml",
       "report.json"},
  };
}

class BadInputTable : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTable, MessageNamesTheOffendingFile) {
  const BadInput& c = GetParam();
  const std::string dir = test::makeTempDir("colloco-bad-" + c.name);
  for (const auto& [name, text] : c.files) {
    const fs::path p = fs::path(dir) / name;
    fs::create_directories(p.parent_path());
    test::writeFile(p.string(), withDir(text, dir));
  }
  const auto r = colloco(withDir(c.command, dir));
  EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
  const std::string path = dir + "/" + c.offending;
  EXPECT_NE(r.err.find(path), std::string::npos) << "expected " << path << " in: " << r.err;
  EXPECT_NE(r.err.find("colloco: error: "), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Hardening, BadInputTable, ::testing::ValuesIn(table()),
                         [](const auto& info) { return info.param.name; });

TEST(Findings, DuplicateKeyNamesBothLines) {
  const std::string dir = test::makeTempDir("colloco-dup");
  const std::string sc = brysonDenham();
  test::writeFile(dir + "/s.yaml", sc + "phase: {duration: 2.0}\n");
  const auto r = colloco("optimize " + dir + "/s.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("key 'phase' appears twice in the same map (first on line 6)"),
            std::string::npos)
      << r.err;
  // nested maps too
  test::writeFile(dir + "/n.yaml", replaced(sc, "duration: 1.0", "duration: 1.0\n  duration: 2.0"));
  const auto n = colloco("optimize " + dir + "/n.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(n.exitCode, 2);
  EXPECT_NE(n.err.find(dir + "/n.yaml:8: key 'duration' appears twice"), std::string::npos)
      << n.err;
  // the same key in two different maps is fine: the unchanged scenario solves
  test::writeFile(dir + "/ok.yaml", sc);
  EXPECT_EQ(colloco("optimize " + dir + "/ok.yaml --out " + dir + "/out --quiet").exitCode, 0);
}

TEST(Findings, DirectoryAsScenarioIsReportedAsADirectory) {
  const std::string dir = test::makeTempDir("colloco-dir");
  const auto r = colloco("optimize " + dir + " --out " + dir + "/out");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(dir + ": cannot read the scenario file: is a directory"), std::string::npos)
      << r.err;
}

TEST(Findings, GridZeroIsAnError) {
  const std::string dir = test::makeTempDir("colloco-grid");
  test::writeFile(dir + "/s.yaml", brysonDenham());
  for (const char* command : {"optimize", "run"}) {
    const auto r = colloco(std::string(command) + " " + dir + "/s.yaml --grid 0 --out " + dir +
                           "/out --no-render --quiet");
    EXPECT_EQ(r.exitCode, 2) << command;
    EXPECT_NE(r.err.find("--grid"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out/solution.json")) << command;
  }
  // --grid 2 is the smallest grid and is accepted
  const auto ok = colloco("optimize " + dir + "/s.yaml --grid 2 --out " + dir + "/out --quiet");
  EXPECT_NE(ok.exitCode, 2) << ok.err;
}

TEST(Findings, LinearSolverMa57ExitsTwoWithAClearMessage) {
  const std::string dir = test::makeTempDir("colloco-ma57");
  const std::string sc = brysonDenham();
  test::writeFile(dir + "/s.yaml",
                  replaced(sc, "ipopt: {tol: 1.0e-9}", "ipopt: {linear_solver: ma57}"));
  const auto r = colloco("optimize " + dir + "/s.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("linear solver 'ma57' is not available in this build"), std::string::npos)
      << r.err;
  // mumps is available
  test::writeFile(dir + "/m.yaml",
                  replaced(sc, "ipopt: {tol: 1.0e-9}", "ipopt: {linear_solver: mumps}"));
  EXPECT_EQ(colloco("optimize " + dir + "/m.yaml --out " + dir + "/out --quiet").exitCode, 0);
}

TEST(Findings, GuessFromAnotherModelIsRefusedByName) {
  const std::string dir = test::makeTempDir("colloco-guess");
  const std::string sc = brysonDenham();
  test::writeFile(dir + "/s.yaml", sc);
  ASSERT_EQ(colloco("optimize " + dir + "/s.yaml --out " + dir + "/a --quiet").exitCode, 0);
  // the same model under another joint name: same sizes, other names
  std::string other = replaced(slider(), "name=\"slide\"", "name=\"rail_slide\"");
  test::writeFile(dir + "/other.urdf", other);
  std::string osc = replaced(sc, kModels + "/examples/slider.urdf", dir + "/other.urdf");
  for (size_t at = osc.find("slide:"); at != std::string::npos; at = osc.find("slide:", at + 11))
    osc.replace(at, 6, "rail_slide:");
  test::writeFile(dir + "/o.yaml", osc);
  ASSERT_EQ(colloco("optimize " + dir + "/o.yaml --out " + dir + "/b --quiet").exitCode, 0);
  // b's solution as a guess for s.yaml: refused, naming the state
  test::writeFile(dir + "/g.yaml", sc + "guess: {trajectory: " + dir + "/b/solution.json}\n");
  const auto r = colloco("optimize " + dir + "/g.yaml --out " + dir + "/c --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/g.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(dir + "/b/solution.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has no state 'slide"), std::string::npos) << r.err;
  // its own solution is accepted as a guess
  test::writeFile(dir + "/h.yaml", sc + "guess: {trajectory: " + dir + "/a/solution.json}\n");
  const auto ok = colloco("optimize " + dir + "/h.yaml --out " + dir + "/d --quiet");
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
}

TEST(Findings, NonFiniteDynamicsIsNotSuccess) {
  const std::string dir = test::makeTempDir("colloco-nonfinite");
  const std::string urdf = kModels + "/kick_leg/leg.urdf";
  test::writeFile(dir + "/big.json", "{\"v\": {\"hip\": 1e200}}");
  const auto r = colloco("dynamics --model " + urdf + " --state " + dir + "/big.json");
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("is not finite") == std::string::npos ? r.err.find("nan")
                                                             : r.err.find("is not finite"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("joint '"), std::string::npos) << r.err;
  // a moderate velocity is fine
  test::writeFile(dir + "/ok.json", "{\"v\": {\"hip\": 10}}");
  EXPECT_EQ(colloco("dynamics --model " + urdf + " --state " + dir + "/ok.json").exitCode, 0);
}

TEST(Findings, WallClockLimitStopsTheSolve) {
  const std::string dir = test::makeTempDir("colloco-walltime");
  const std::string sc = brysonDenham();
  test::writeFile(dir + "/s.yaml", replaced(sc, "solver:\n", "solver:\n  max_wall_time: 1.0e-9\n"));
  const auto r = colloco("optimize " + dir + "/s.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(readText(dir + "/out/solution.json").find("\"max_wall_time\""), std::string::npos);
  test::writeFile(dir + "/bad.yaml", replaced(sc, "solver:\n", "solver:\n  max_wall_time: 0\n"));
  const auto bad = colloco("optimize " + dir + "/bad.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("key 'solver.max_wall_time'"), std::string::npos) << bad.err;
}

// solver.hessian: an unknown name, and 'exact' for dynamics without second derivatives (the
// flat-contact phases of the humanoid walk), exit 2 naming the file and the key, before anything
// is solved.
TEST(Findings, HessianNamesTheKeyAndWhatIsMissing) {
  const std::string dir = test::makeTempDir("colloco-hessian");
  const std::string sc = brysonDenham();
  const std::string walk =
      replaced(replaced(readText(kSource + "/scenarios/humanoid_walk.yaml"),
                        "../models/humanoid/humanoid.urdf", kModels + "/humanoid/humanoid.urdf"),
               "../models/humanoid/actuators.yaml", kModels + "/humanoid/actuators.yaml");
  test::writeFile(dir + "/exact.yaml", replaced(walk, "solver:\n", "solver:\n  hessian: exact\n"));
  // every dynamics a scenario builds has second derivatives: flat contacts (the walk's) and the
  // joint-space dynamics without contacts (a flight phase's)
  const auto exact = colloco("optimize " + dir + "/exact.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(exact.exitCode, 0) << exact.err;
  EXPECT_TRUE(fs::exists(dir + "/out/solution.json"));
  test::writeFile(dir + "/free.yaml", replaced(sc, "solver:\n", "solver:\n  hessian: exact\n"));
  const auto free = colloco("optimize " + dir + "/free.yaml --out " + dir + "/free --quiet");
  EXPECT_EQ(free.exitCode, 0) << free.err;
  test::writeFile(dir + "/newton.yaml", replaced(sc, "solver:\n", "solver:\n  hessian: newton\n"));
  const auto newton = colloco("optimize " + dir + "/newton.yaml --out " + dir + "/out --quiet");
  EXPECT_EQ(newton.exitCode, 2) << newton.err;
  EXPECT_NE(newton.err.find("unknown hessian 'newton'"), std::string::npos) << newton.err;
}

}  // namespace
}  // namespace colloco
