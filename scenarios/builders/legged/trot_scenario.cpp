#include "colloco/legged/trot_scenario.hpp"

#include <set>

namespace colloco::legged {

namespace {

/// "fl_foot" → "fl"; fails unless the frame is one of the four "<leg>_foot".
std::string legOfFoot(const YamlNode& n) {
  const std::string f = n.asString();
  static const std::set<std::string> legs = {"fl", "fr", "hl", "hr"};
  if (f.size() != 7 || f.substr(2) != "_foot" || !legs.count(f.substr(0, 2)))
    n.fail("expected a foot frame fl_foot, fr_foot, hl_foot or hr_foot, got '" + f + "'");
  return f.substr(0, 2);
}

std::string mirrorLeg(const std::string& leg) {
  return std::string(1, leg[0]) + (leg[1] == 'l' ? "r" : "l");
}

}  // namespace

bool isLeggedScenario(const std::string& path) {
  return isGaitScenario(path);
}

LeggedScenario loadLeggedScenario(const std::string& path, int gridOverride) {
  LeggedScenario sc;
  const YamlNode root = openGaitScenario(path, sc);
  TrotOptions& o = sc.options;

  // model
  const YamlNode model =
      readGaitModel(root, sc, "feet", "a legged gait needs a floating base (true)");
  o.urdf = sc.urdf;
  sc.feet = {"fl_foot", "fr_foot", "hl_foot", "hr_foot"};
  if (model.has("feet")) {
    const YamlNode feet = model.at("feet");
    feet.expectKeys({"frames", "radius"});
    if (feet.has("frames")) {
      sc.feet.clear();
      std::set<std::string> legs;
      for (const YamlNode& f : feet.at("frames").elements()) {
        if (!legs.insert(legOfFoot(f)).second) f.fail("foot listed twice");
        sc.feet.push_back(f.asString());
      }
      if (legs.size() != 4) feet.at("frames").fail("expected the four feet of the quadruped");
    }
    o.footRadius = positiveNumber(feet, "radius", o.footRadius);
  }

  // gait
  const YamlNode gait = root.at("gait");
  gait.expectKeys({"type", "period", "speed", "phases", "mirror"});
  const std::string type = gait.string("type", "trot");
  if (type != "trot") gait.at("type").fail("unknown gait '" + type + "' (expected trot)");
  o.period = positiveNumber(gait, "period", o.period);
  o.speed = readGaitSpeed(gait, o.speed);
  readGaitPhase(gait, sc, "trot_half",
                "a trot optimizes one half-cycle phase (the other half is its mirror); expected "
                "one phase",
                o.gridPoints, gridOverride, [&](const YamlNode& node) {
                  std::vector<std::string> stance;
                  for (const YamlNode& f : node.elements()) stance.push_back(legOfFoot(f));
                  if (stance.size() != 2 || stance[0] == stance[1] ||
                      mirrorLeg(stance[0]) == stance[1] || stance[0][0] == stance[1][0])
                    node.fail("expected a diagonal pair of feet, e.g. [fl_foot, hr_foot]");
                  o.stanceLegs = stance;
                  o.swingLegs = {mirrorLeg(stance[0]), mirrorLeg(stance[1])};
                });
  checkGaitMirror(gait, {{"fl", "fr"}, {"hl", "hr"}},
                  "the trot builder mirrors left and right legs: [[fl, fr], [hl, hr]]");

  // constraints
  if (root.has("constraints")) {
    const YamlNode c = root.at("constraints");
    c.expectKeys(
        {"friction", "min_normal_force", "clearance", "touchdown", "velocity_limit_scale"});
    o.friction = positiveNumber(c, "friction", o.friction);
    o.minNormalForce = nonNegativeNumber(c, "min_normal_force", o.minNormalForce);
    readClearance(c, o.clearance, o.clearanceMargin);
    checkTouchdown(c);
    o.velocityLimitScale = positiveNumber(c, "velocity_limit_scale", o.velocityLimitScale);
  }
  if (const auto ob = readTypedSection(root, "objective", {"type", "weight"}, "effort"))
    o.effortWeight = positiveNumber(*ob, "weight", o.effortWeight);
  if (const auto g = readTypedSection(root, "guess", {"type", "body_height"}, "default"))
    o.bodyHeight = positiveNumber(*g, "body_height", o.bodyHeight);
  readGaitSolver(root, sc, "the legged builders supply first derivatives only: limited_memory");

  // later stages; the replay's periodicity, feet and foot radius follow from the gait by default
  readGaitStages(root, sc, o.period, o.speed * o.period, sc.feet);
  if (!sc.replay["foot_radius"]) sc.replay["foot_radius"] = o.footRadius;
  return sc;
}

LeggedScenarioSolution optimizeLeggedScenario(const std::string& path, int gridOverride,
                                              std::function<bool(const IterationInfo&)> progress) {
  return optimizeGaitScenario<LeggedScenario, TrotSolution>(
      path, gridOverride, std::move(progress), loadLeggedScenario,
      [](const LeggedScenario& sc) { return buildTrotProblem(sc.options); }, solveTrot,
      [](const LeggedScenario& sc) { return sc.feet; },
      [](const LeggedScenario& sc, const TrotProblem& trot, nlohmann::json& doc) {
        doc["model"]["foot_radius"] = sc.options.footRadius;
        doc["gait"] = {{"type", "trot"},
                       {"period_s", sc.options.period},
                       {"speed_mps", sc.options.speed},
                       {"stride_m", trot.strideLength},
                       {"optimized_phase", sc.phaseName},
                       {"mirror_permutation", trot.mirrorPermutation},
                       {"mirror_sign", trot.mirrorSign}};
      });
}

}  // namespace colloco::legged
