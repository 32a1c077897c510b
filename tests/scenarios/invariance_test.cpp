// Nothing in the pipeline may depend on a robot's names or axis conventions: the shipped trot,
// solved on a generated copy of its URDF with every joint and link renamed (another maker's
// convention) and the right legs' abduction axes flipped (all along +x, limits negated so the
// robot is the same), must give the same optimum: the same objective, and joint trajectories
// equal up to the sign of the flipped joints. The copy's scenario names no mirror rule, so the
// rule is detected and every sign comes from the kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <unistd.h>

#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"

namespace colloco::scenario {
namespace {

namespace fs = std::filesystem;
const std::string kSource = COLLOCO_SOURCE_DIR;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// old → new names: leg prefixes and part names in the style of published quadruped URDFs
const std::vector<std::pair<std::string, std::string>> kLegs = {
    {"fl_", "FL_"}, {"fr_", "FR_"}, {"hl_", "RL_"}, {"hr_", "RR_"}};
const std::vector<std::pair<std::string, std::string>> kParts = {
    {"rotator", "hip_joint"}, {"elevator", "abad_joint"}, {"knee", "calf_joint"},
    {"shoulder", "hip"},      {"upper", "thigh"},         {"lower", "calf"}};

std::string renamed(std::string name) {
  for (const auto& [a, b] : kParts) name = replaceAll(name, a, b);
  for (const auto& [a, b] : kLegs)
    if (name.rfind(a, 0) == 0) name = b + name.substr(a.size());
  if (name == "body") name = "trunk";
  return name;
}

// The quadruped URDF with renamed links and joints and the right abduction axes along +x.
std::string variantUrdf() {
  std::string text = readText(kSource + "/models/quadruped/quadruped.urdf");
  // flip <axis xyz="-1 0 0"/> and the limits of fr_elevator and hr_elevator
  for (const std::string joint : {"fr_elevator", "hr_elevator"}) {
    const size_t at = text.find("<joint name=\"" + joint + "\"");
    const size_t end = text.find("</joint>", at);
    std::string block = text.substr(at, end - at);
    const std::string axis = "<axis xyz=\"-1 0 0\"/>";
    EXPECT_NE(block.find(axis), std::string::npos) << joint;
    block = replaceAll(block, axis, "<axis xyz=\"1 0 0\"/>");
    const std::regex limit("lower=\"([-0-9.]+)\" upper=\"([-0-9.]+)\"");
    std::smatch m;
    EXPECT_TRUE(std::regex_search(block, m, limit)) << joint;
    const double lo = std::stod(m[1]), hi = std::stod(m[2]);
    std::ostringstream flipped;
    flipped.precision(17);
    flipped << "lower=\"" << -hi << "\" upper=\"" << -lo << "\"";
    block = std::regex_replace(block, limit, flipped.str());
    text.replace(at, end - at, block);
  }
  // rename every name="..." and link="..." attribute
  const std::regex attr("(name|link)=\"([A-Za-z0-9_]+)\"");
  std::string out;
  auto begin = std::sregex_iterator(text.begin(), text.end(), attr);
  size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    out += text.substr(last, m.position(0) - last);
    out += m[1].str() + "=\"" + renamed(m[2]) + "\"";
    last = m.position(0) + m.length(0);
  }
  return out + text.substr(last);
}

TEST(Invariance, TrotIsTheSameOnARenamedRobotWithFlippedAbductionAxes) {
  const fs::path dir =
      fs::temp_directory_path() / ("colloco-invariance-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string urdf = (dir / "renamed.urdf").string();
  std::ofstream(urdf) << variantUrdf();

  std::string scenario = readText(kSource + "/scenarios/trot.yaml");
  scenario = replaceAll(scenario, "../models/quadruped/quadruped.urdf", urdf);
  scenario = replaceAll(scenario, "../models/quadruped/actuators.yaml",
                        kSource + "/models/quadruped/actuators.yaml");
  const std::string mirror = "  mirror: {pairs: [[fl, fr], [hl, hr]]}\n";
  ASSERT_NE(scenario.find(mirror), std::string::npos);
  scenario = replaceAll(scenario, mirror, "");  // the copy's rule is detected
  for (const auto& [a, b] : kLegs) scenario = replaceAll(scenario, a + "foot", b + "foot");
  const std::string file = (dir / "trot.yaml").string();
  std::ofstream(file) << scenario;

  Scenario original = loadScenario(kSource + "/scenarios/trot.yaml");
  Scenario variant = loadScenario(file);
  ASSERT_TRUE(variant.mirror.has_value());
  // the joints map one to one; the flipped abduction joints change sign
  std::map<std::string, double> sign;
  for (const auto& j : original.model->jointName)
    sign[j] = (j == "fr_elevator" || j == "hr_elevator") ? -1.0 : 1.0;
  for (const auto& j : original.model->jointName)
    ASSERT_GE(variant.model->jointIndex(renamed(j)), 0) << renamed(j);
  // the detected mirror has the same pairs, with the signs the flipped axes imply
  const MirrorMap& mo = *original.mirror;
  const MirrorMap& mv = *variant.mirror;
  for (int i = 0; i < original.model->nv; ++i) {
    const std::string& j = original.model->jointName[i];
    const int iv = variant.model->jointIndex(renamed(j));
    const std::string& partner = original.model->jointName[mo.jointPartner[i]];
    EXPECT_EQ(variant.model->jointName[mv.jointPartner[iv]], renamed(partner)) << j;
    EXPECT_EQ(mv.jointSign[iv], mo.jointSign[i] * sign[j] * sign[partner]) << j;
  }

  // "The same optimum" needs both solves converged tightly: at the file's loose tolerances the
  // stopping point depends on the path, and round-off (the flipped axes take other arithmetic
  // in the joint rotations) moves the path after a hundred L-BFGS steps. With the Hessian from
  // Jacobian differences both reach tol 1e-8 in well under a hundred iterations.
  for (Scenario* sc : {&original, &variant}) {
    sc->solver.hessian = "jacobian_differences";
    sc->solver.ipopt["tol"] = "1e-8";
    sc->solver.ipopt["constr_viol_tol"] = "1e-9";
  }
  const ScenarioSolution a = optimizeScenario(original);
  const ScenarioSolution b = optimizeScenario(variant);
  ASSERT_TRUE(a.result.report.converged);
  ASSERT_TRUE(b.result.report.converged);
  EXPECT_NEAR(b.result.report.objective, a.result.report.objective,
              1e-6 * std::abs(a.result.report.objective));
  const TrajectoryPhase& pa = a.result.trajectory.phases.at(0);
  const TrajectoryPhase& pb = b.result.trajectory.phases.at(0);
  ASSERT_EQ(pa.gridPoints(), pb.gridPoints());
  const int nv = original.model->nv;
  double worst = 0.0;
  for (int i = 0; i < nv; ++i) {
    const std::string& j = original.model->jointName[i];
    const int iv = variant.model->jointIndex(renamed(j));
    for (int k = 0; k < pa.gridPoints(); ++k) {
      worst = std::max(worst, std::abs(pb.states(iv, k) - sign[j] * pa.states(i, k)));
      worst = std::max(worst, std::abs(pb.states(nv + iv, k) - sign[j] * pa.states(nv + i, k)));
    }
  }
  EXPECT_LT(worst, 1e-5) << "largest joint difference up to the flipped signs";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace colloco::scenario
