#include "colloco/humanoid/walk_scenario.hpp"

#include <algorithm>
#include <cmath>

namespace colloco::humanoid {

using legged::nonNegativeNumber;
using legged::positiveNumber;

bool isHumanoidScenario(const std::string& path) {
  return legged::isGaitScenario(path, "walk");
}

HumanoidScenario loadHumanoidScenario(const std::string& path, int gridOverride) {
  HumanoidScenario sc;
  const YamlNode root = legged::openGaitScenario(path, sc);
  WalkOptions& o = sc.options;

  // model
  const YamlNode model =
      legged::readGaitModel(root, sc, "soles", "a walk needs a floating base (true)");
  o.urdf = sc.urdf;
  sc.soles = {"l_sole", "r_sole"};
  if (model.has("soles")) {
    const YamlNode soles = model.at("soles");
    soles.expectKeys({"frames", "size"});
    if (soles.has("frames")) {
      std::vector<std::string> frames;
      for (const YamlNode& f : soles.at("frames").elements()) frames.push_back(f.asString());
      if (frames != sc.soles)
        soles.at("frames").fail("the walk builder's soles are the URDF frames [l_sole, r_sole]");
    }
    if (soles.has("size")) {
      const std::vector<double> size = soles.at("size").asNumbers();
      if (size.size() != 2 || !(size[0] > 0) || !(size[1] > 0) || !std::isfinite(size[0] + size[1]))
        soles.at("size").fail("expected [length, width], two positive numbers [m]");
      o.sole.length = size[0];
      o.sole.width = size[1];
    }
  }

  // gait
  const YamlNode gait = root.at("gait");
  gait.expectKeys({"type", "step_time", "speed", "phases", "transfer", "mirror"});
  const std::string type = gait.string("type");
  if (type != "walk") gait.at("type").fail("unknown gait '" + type + "' (expected walk)");
  o.stepTime = positiveNumber(gait, "step_time", o.stepTime);
  o.speed = legged::readGaitSpeed(gait, o.speed);
  legged::readGaitPhase(
      gait, sc, "step_left_stance",
      "a walk optimizes one step (the next is its mirror); expected one phase", o.gridPoints,
      gridOverride, [](const YamlNode& node) {
        std::vector<std::string> stance;
        for (const YamlNode& f : node.elements()) stance.push_back(f.asString());
        if (stance != std::vector<std::string>{"l_sole"})
          node.fail(
              "the walk builder optimizes the left-stance step (the right one is its mirror): "
              "[l_sole]");
      });
  const std::string transfer = gait.string("transfer", "instantaneous");
  if (transfer != "instantaneous")
    gait.at("transfer").fail("unknown transfer '" + transfer + "' (expected instantaneous)");
  legged::checkGaitMirror(gait, {{"l", "r"}},
                          "the walk builder mirrors the l_ and r_ joints: [[l, r]]");

  // constraints
  if (root.has("constraints")) {
    const YamlNode c = root.at("constraints");
    c.expectKeys({"friction", "min_normal_force", "cop_margin", "torsional_friction", "clearance",
                  "foot_separation", "touchdown", "velocity_limit_scale"});
    o.sole.friction = positiveNumber(c, "friction", o.sole.friction);
    o.sole.minNormalForce = nonNegativeNumber(c, "min_normal_force", o.sole.minNormalForce);
    o.sole.copMargin = nonNegativeNumber(c, "cop_margin", o.sole.copMargin);
    if (2.0 * o.sole.copMargin >= std::min(o.sole.length, o.sole.width))
      c.at("cop_margin").fail("leaves no room for the centre of pressure on the sole");
    o.sole.torsionalFriction = nonNegativeNumber(c, "torsional_friction", o.sole.torsionalFriction);
    legged::readClearance(c, o.clearance, o.clearanceMargin);
    o.footSeparation = positiveNumber(c, "foot_separation", o.footSeparation);
    legged::checkTouchdown(c);
    o.velocityLimitScale = positiveNumber(c, "velocity_limit_scale", o.velocityLimitScale);
  }
  if (const auto ob = legged::readTypedSection(
          root, "objective", {"type", "weight", "velocity_regularization"}, "effort")) {
    o.effortWeight = positiveNumber(*ob, "weight", o.effortWeight);
    o.velocityWeight = nonNegativeNumber(*ob, "velocity_regularization", o.velocityWeight);
  }
  if (const auto g = legged::readTypedSection(
          root, "guess", {"type", "body_height", "foot_y", "sway"}, "default")) {
    o.bodyHeight = positiveNumber(*g, "body_height", o.bodyHeight);
    o.footY = positiveNumber(*g, "foot_y", o.footY);
    o.swayGuess = nonNegativeNumber(*g, "sway", o.swayGuess);
  }
  legged::readGaitSolver(root, sc,
                         "the walk builder supplies first derivatives only: limited_memory");

  // later stages; the replay's periodicity, feet and box soles follow from the gait and model by
  // default
  legged::readGaitStages(root, sc, 2.0 * o.stepTime, 2.0 * o.speed * o.stepTime, sc.soles);
  if (!sc.replay["foot_boxes"]) {
    const double halfThickness = 0.004;
    YAML::Node boxes(YAML::NodeType::Map);
    YAML::Node half(YAML::NodeType::Sequence);
    half.push_back(0.5 * o.sole.length);
    half.push_back(0.5 * o.sole.width);
    half.push_back(halfThickness);
    boxes["half_size"] = half;
    sc.replay["foot_boxes"] = boxes;
  }
  return sc;
}

HumanoidScenarioSolution optimizeHumanoidScenario(
    const std::string& path, int gridOverride, std::function<bool(const IterationInfo&)> progress) {
  return legged::optimizeGaitScenario<HumanoidScenario, WalkSolution>(
      path, gridOverride, std::move(progress), loadHumanoidScenario,
      [](const HumanoidScenario& sc) { return buildWalkProblem(sc.options); }, solveWalk,
      [](const HumanoidScenario& sc) { return sc.soles; },
      [](const HumanoidScenario& sc, const WalkProblem& walk, nlohmann::json& doc) {
        doc["model"]["sole_size"] = {sc.options.sole.length, sc.options.sole.width};
        doc["gait"] = {{"type", "walk"},
                       {"step_time_s", sc.options.stepTime},
                       {"period_s", 2.0 * sc.options.stepTime},
                       {"speed_mps", sc.options.speed},
                       {"step_length_m", walk.stepLength},
                       {"transfer", "instantaneous"},
                       {"optimized_phase", sc.phaseName},
                       {"mirror_permutation", walk.mirrorPermutation},
                       {"mirror_sign", walk.mirrorSign},
                       {"control_permutation", walk.controlPermutation},
                       {"control_sign", walk.controlSign}};
      });
}

}  // namespace colloco::humanoid
