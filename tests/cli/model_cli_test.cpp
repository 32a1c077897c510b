// `colloco model` and `colloco dynamics` through the command line, good and bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

const std::string kLeg = std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf";
const std::string kBad = std::string(COLLOCO_TEST_DATA_DIR) + "/bad_urdf/";

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

test::CommandResult colloco(const std::string& args) {
  return test::runCommand(test::collocoBinary() + " " + args);
}

TEST(ModelCommand, SummarizesJointsMassAndFrames) {
  const auto r = colloco("model " + kLeg);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("dof 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total mass 14.9 kg"), std::string::npos) << r.out;
  EXPECT_LT(r.out.find(" hip "), r.out.find(" knee ")) << "joints in model order";
  EXPECT_NE(r.out.find("ankle"), std::string::npos) << "merged fixed link listed as a frame";
}

TEST(ModelCommand, JsonWithFloatingBase) {
  const auto r = colloco("model " + kLeg + " --floating-base --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dof"], 8);
  EXPECT_EQ(j["joints"][0]["name"], "base_x");
  EXPECT_EQ(j["joints"][5]["name"], "base_roll");
  EXPECT_EQ(j["joints"][6]["name"], "hip");
  EXPECT_FALSE(j["joints"][0]["actuated"].get<bool>());
  EXPECT_NEAR(j["total_mass"].get<double>(), 10.62 + 4.28 + 11.0, 1e-12);
}

TEST(ModelCommand, JsonReportsDampingAndFriction) {
  const std::string dir = test::makeTempDir("colloco-model-damping");
  std::string urdf = readText(kLeg);
  // <dynamics> on the first joint (hip) only
  urdf.insert(urdf.find("</joint>"), "<dynamics damping=\"1.5\" friction=\"0.25\"/>");
  test::writeFile(dir + "/leg.urdf", urdf);
  const auto r = colloco("model " + dir + "/leg.urdf --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["joints"][0]["name"], "hip");
  EXPECT_EQ(j["joints"][0]["damping"].get<double>(), 1.5);
  EXPECT_EQ(j["joints"][0]["friction"].get<double>(), 0.25);
  EXPECT_EQ(j["joints"][1]["damping"].get<double>(), 0.0);
  EXPECT_EQ(j["joints"][1]["friction"].get<double>(), 0.0);
  const auto text = colloco("model " + dir + "/leg.urdf");
  EXPECT_NE(text.out.find("damping 1.5  friction 0.25"), std::string::npos) << text.out;
}

TEST(ModelCommand, LockAndBalanceInertiaFlags) {
  auto r = colloco("model " + kLeg + " --lock knee=1.0 --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dof"], 1);
  EXPECT_EQ(j["joints"][0]["name"], "hip");
  EXPECT_EQ(j["locked_joints"]["knee"].get<double>(), 1.0);
  r = colloco("model " + kBad + "mimic_joint.urdf --lock j2=0.3 --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["dof"], 1);
  r = colloco("model " + kBad + "bad_inertia.urdf --balance-inertia --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["dof"], 1);
}

TEST(DynamicsCommand, MatchesLibrary) {
  const std::string dir = test::makeTempDir("colloco-dyn");
  test::writeFile(dir + "/state.json",
                  R"({"q": {"hip": 0.4, "knee": 1.1}, "v": {"hip": -2.0}, "tau": {"knee": 3.5}})");
  const auto r =
      colloco("dynamics --model " + kLeg + " --state " + dir + "/state.json --mass-matrix");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const Model model = loadUrdf(kLeg);
  Data data(model);
  VecX q(2), v(2), tau(2);
  q << 0.4, 1.1;
  v << -2.0, 0.0;
  tau << 0.0, 3.5;
  aba(model, data, q, v, tau);
  EXPECT_EQ(j["joints"], nlohmann::json({"hip", "knee"}));
  EXPECT_DOUBLE_EQ(j["qdd"]["hip"].get<double>(), data.qdd[0]);
  EXPECT_DOUBLE_EQ(j["qdd"]["knee"].get<double>(), data.qdd[1]);
  crba(model, data, q);
  EXPECT_DOUBLE_EQ(j["mass_matrix"][0][1].get<double>(), data.M(0, 1));
  nonLinearEffects(model, data, q, v);
  EXPECT_DOUBLE_EQ(j["bias"]["hip"].get<double>(), data.nle[0]);
}

struct BadCase {
  std::string name;
  std::string args;
  std::string expected;  // the message must name the problem
};

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ClearMessageAndExit2) {
  const auto& c = GetParam();
  const auto r = colloco(c.args);
  EXPECT_EQ(r.exitCode, 2) << r.err << r.out;
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << "stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << "no partial output on stdout: " << r.out;
}

std::string stateFile(const std::string& name, const std::string& text) {
  static const std::string dir = test::makeTempDir("colloco-bad");
  const std::string path = dir + "/" + name + ".json";
  test::writeFile(path, text);
  return path;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadInput,
    ::testing::Values(
        BadCase{"MissingFile", "model /nonexistent/robot.urdf",
                "/nonexistent/robot.urdf: cannot read the URDF: No such file or directory"},
        BadCase{"Malformed", "model " + kBad + "malformed.urdf",
                "malformed.urdf:3: not well-formed XML"},
        BadCase{"Planar", "model " + kBad + "planar_joint.urdf",
                "joint 'slider_plane': planar joints"},
        BadCase{"Floating", "model " + kBad + "floating_joint.urdf",
                "joint 'free_inside': floating joints inside the tree"},
        BadCase{"Mimic", "model " + kBad + "mimic_joint.urdf", "joint 'j2': mimic joints"},
        BadCase{"ClosedLoop", "model " + kBad + "closed_loop.urdf", "closed kinematic loops"},
        BadCase{"Massless", "model " + kBad + "massless_link.urdf",
                "joint 'shoulder': moves no mass (link 'arm'"},
        BadCase{"BadInertia", "model " + kBad + "bad_inertia.urdf", "link 'a' <inertial>"},
        BadCase{"BadInertiaNamesTheFlag", "model " + kBad + "bad_inertia.urdf",
                "--balance-inertia for colloco model"},
        BadCase{"MimicNamesTheLock", "model " + kBad + "mimic_joint.urdf", "--lock j2=VALUE"},
        BadCase{"LockUnknownJoint", "model " + kLeg + " --lock ankle=0.1",
                "no joint named 'ankle' (the URDF's movable joints: hip, knee)"},
        BadCase{"LockNotANumber", "model " + kLeg + " --lock knee=bent",
                "--lock knee=bent: expected NAME=VALUE"},
        BadCase{"LockNoValue", "model " + kLeg + " --lock knee",
                "--lock knee: expected NAME=VALUE"},
        BadCase{"LockOutsideLimits", "model " + kLeg + " --lock knee=3",
                "joint 'knee': locked position 3 is outside"},
        BadCase{"UnknownJoint",
                "dynamics --model " + kLeg + " --state " +
                    stateFile("unknown", R"({"q": {"ankle": 1}})"),
                "key \"q\": unknown joint \"ankle\""},
        BadCase{"WrongType",
                "dynamics --model " + kLeg + " --state " +
                    stateFile("type", R"({"v": {"hip": "fast"}})"),
                "key \"v\".\"hip\": expected a number"},
        BadCase{"UnknownKey",
                "dynamics --model " + kLeg + " --state " + stateFile("key", R"({"qd": {}})"),
                "unknown key \"qd\""},
        BadCase{"BadJson", "dynamics --model " + kLeg + " --state " + stateFile("json", "{\"q\": "),
                "not valid JSON"},
        BadCase{"MissingOption", "dynamics --model " + kLeg, "--state is required"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

}  // namespace
}  // namespace colloco
