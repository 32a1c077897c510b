#include "colloco/legged/trot_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/nlp/report_json.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace colloco::legged {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string resolve(const std::string& directory, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? p.string() : (fs::path(directory) / p).lexically_normal().string();
}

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

double positive(const YamlNode& parent, const std::string& key, double fallback) {
  const double v = parent.number(key, fallback);
  if (!(v > 0) || !std::isfinite(v)) parent.at(key).fail("expected a positive number");
  return v;
}

double nonNegative(const YamlNode& parent, const std::string& key, double fallback) {
  const double v = parent.number(key, fallback);
  if (!(v >= 0) || !std::isfinite(v)) parent.at(key).fail("expected a number >= 0");
  return v;
}

}  // namespace

bool isLeggedScenario(const std::string& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    return root.IsMap() && root["gait"].IsDefined();
  } catch (const std::exception&) {
    return false;
  }
}

LeggedScenario loadLeggedScenario(const std::string& path, int gridOverride) {
  const YamlNode root = YamlNode::load(path);
  root.expectKeys({"name", "description", "model", "gait", "constraints", "objective", "guess",
                   "solver", "replay", "validation", "render"});
  LeggedScenario sc;
  sc.file = path;
  sc.name = root.string("name", fs::path(path).stem().string());
  sc.description = root.string("description", "");
  const std::string dir = fs::path(path).parent_path().string();
  TrotOptions& o = sc.options;

  // model
  const YamlNode model = root.at("model");
  model.expectKeys({"urdf", "floating_base", "feet"});
  sc.urdf = resolve(dir, model.string("urdf"));
  if (!fs::is_regular_file(sc.urdf)) model.at("urdf").fail("no such file '" + sc.urdf + "'");
  o.urdf = sc.urdf;
  if (!model.boolean("floating_base", true))
    model.at("floating_base").fail("a legged gait needs a floating base (true)");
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
    o.footRadius = positive(feet, "radius", o.footRadius);
  }

  // gait
  const YamlNode gait = root.at("gait");
  gait.expectKeys({"type", "period", "speed", "phases", "mirror"});
  const std::string type = gait.string("type", "trot");
  if (type != "trot") gait.at("type").fail("unknown gait '" + type + "' (expected trot)");
  o.period = positive(gait, "period", o.period);
  o.speed = gait.number("speed", o.speed);
  if (!std::isfinite(o.speed)) gait.at("speed").fail("expected a number [m/s]");
  sc.phaseName = "trot_half";
  if (gait.has("phases")) {
    const std::vector<YamlNode> phases = gait.at("phases").elements();
    if (phases.size() != 1)
      gait.at("phases").fail(
          "a trot optimizes one half-cycle phase (the other half is its mirror); expected one "
          "phase");
    const YamlNode& ph = phases[0];
    ph.expectKeys({"name", "stance", "grid_points"});
    sc.phaseName = ph.string("name", sc.phaseName);
    o.gridPoints = ph.integer("grid_points", o.gridPoints);
    if (o.gridPoints < 3 || o.gridPoints > 1000) ph.at("grid_points").fail("expected 3..1000");
    if (ph.has("stance")) {
      std::vector<std::string> stance;
      for (const YamlNode& f : ph.at("stance").elements()) stance.push_back(legOfFoot(f));
      if (stance.size() != 2 || stance[0] == stance[1] || mirrorLeg(stance[0]) == stance[1] ||
          stance[0][0] == stance[1][0])
        ph.at("stance").fail("expected a diagonal pair of feet, e.g. [fl_foot, hr_foot]");
      o.stanceLegs = stance;
      o.swingLegs = {mirrorLeg(stance[0]), mirrorLeg(stance[1])};
    }
  }
  if (gridOverride > 0) o.gridPoints = std::max(3, gridOverride);
  if (gait.has("mirror")) {
    // the builder's mirror is the URDF's left/right reflection; the file states it for the
    // reader and is checked against it
    const YamlNode m = gait.at("mirror");
    m.expectKeys({"pairs", "flip"});
    if (m.has("pairs")) {
      std::set<std::set<std::string>> pairs;
      for (const YamlNode& p : m.at("pairs").elements()) {
        std::set<std::string> pair;
        for (const YamlNode& l : p.elements()) pair.insert(l.asString());
        pairs.insert(pair);
      }
      const std::set<std::set<std::string>> expected = {{"fl", "fr"}, {"hl", "hr"}};
      if (pairs != expected)
        m.at("pairs").fail("the trot builder mirrors left and right legs: [[fl, fr], [hl, hr]]");
    }
    if (m.has("flip")) {
      std::set<std::string> flip;
      for (const YamlNode& c : m.at("flip").elements()) flip.insert(c.asString());
      const std::set<std::string> expected = {"base_y", "base_yaw", "base_roll"};
      if (flip != expected)
        m.at("flip").fail("the left/right reflection flips exactly base_y, base_yaw, base_roll");
    }
  }

  // constraints
  if (root.has("constraints")) {
    const YamlNode c = root.at("constraints");
    c.expectKeys(
        {"friction", "min_normal_force", "clearance", "touchdown", "velocity_limit_scale"});
    o.friction = positive(c, "friction", o.friction);
    o.minNormalForce = nonNegative(c, "min_normal_force", o.minNormalForce);
    if (c.has("clearance")) {
      const YamlNode cl = c.at("clearance");
      cl.expectKeys({"height", "margin"});
      o.clearance = nonNegative(cl, "height", o.clearance);
      o.clearanceMargin = nonNegative(cl, "margin", o.clearanceMargin);
    }
    const std::string td = c.string("touchdown", "zero_velocity");
    if (td != "zero_velocity")
      c.at("touchdown").fail("unknown touchdown '" + td + "' (expected zero_velocity)");
    o.velocityLimitScale = positive(c, "velocity_limit_scale", o.velocityLimitScale);
  }
  if (root.has("objective")) {
    const YamlNode ob = root.at("objective");
    ob.expectKeys({"type", "weight"});
    const std::string t = ob.string("type", "effort");
    if (t != "effort") ob.at("type").fail("unknown objective '" + t + "' (expected effort)");
    o.effortWeight = positive(ob, "weight", o.effortWeight);
  }
  if (root.has("guess")) {
    const YamlNode g = root.at("guess");
    g.expectKeys({"type", "body_height"});
    const std::string t = g.string("type", "default");
    if (t != "default") g.at("type").fail("unknown guess '" + t + "' (expected default)");
    o.bodyHeight = positive(g, "body_height", o.bodyHeight);
  }
  if (root.has("solver")) {
    const YamlNode s = root.at("solver");
    s.expectKeys({"hessian", "ipopt", "verbose"});
    const std::string h = s.string("hessian", "limited_memory");
    if (h != "limited_memory")
      s.at("hessian").fail("the legged builders supply first derivatives only: limited_memory");
    sc.collocation.solver.verbose = s.boolean("verbose", false);
    if (s.has("ipopt")) {
      const YamlNode ip = s.at("ipopt");
      for (const auto& key : ip.keys()) {
        const YamlNode v = ip.at(key);
        const std::string error = setIpoptOptionFromText(sc.collocation.solver, key, v.asString());
        if (!error.empty()) v.fail(error);
      }
    }
  }

  // later stages; the replay's periodicity and foot radius follow from the gait by default
  // (edited in place: the file's nodes keep their line marks for the replay's messages)
  sc.replay = root.has("replay") ? root.at("replay").raw() : YAML::Node();
  if (sc.replay && !sc.replay.IsNull() && !sc.replay.IsMap())
    root.at("replay").fail("expected a map");
  if (!sc.replay || sc.replay.IsNull()) sc.replay = YAML::Node(YAML::NodeType::Map);
  if (!sc.replay["periodic"]) {
    YAML::Node periodic(YAML::NodeType::Map);
    periodic["period"] = o.period;
    periodic["shift"]["base_x"] = o.speed * o.period;
    sc.replay["periodic"] = periodic;
  }
  if (!sc.replay["foot_radius"]) sc.replay["foot_radius"] = o.footRadius;
  if (!sc.replay["feet"]) {
    YAML::Node feet(YAML::NodeType::Sequence);
    for (const auto& f : sc.feet) feet.push_back(f);
    sc.replay["feet"] = feet;
  }
  if (root.has("validation")) sc.validation = root.at("validation").raw();
  if (root.has("render")) sc.render = root.at("render").raw();
  return sc;
}

LeggedScenarioSolution optimizeLeggedScenario(const std::string& path, int gridOverride,
                                              std::function<bool(const IterationInfo&)> progress) {
  const auto start = std::chrono::steady_clock::now();
  LeggedScenarioSolution out;
  out.scenario = loadLeggedScenario(path, gridOverride);
  const LeggedScenario& sc = out.scenario;
  TrotProblem trot = [&] {
    try {
      return buildTrotProblem(sc.options);
    } catch (const ModelError& e) {
      throw InputFileError(sc.file + ": model: " + e.what());
    }
  }();
  CollocationOptions opt = sc.collocation;
  opt.solver.iterationCallback = std::move(progress);
  out.solution = solveTrot(trot, opt);
  out.totalWallSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // the full cycle, phases named after the file's phase
  Trajectory& cycle = out.solution.cycle;
  if (!cycle.phases.empty()) {
    cycle.phases[0].name = sc.phaseName;
    if (cycle.phases.size() > 1) cycle.phases[1].name = sc.phaseName + "_mirror";
  }
  const SolveReport& rep = out.solution.report;
  const Model& model = *trot.model;
  json& doc = out.document;
  doc["scenario"] = {{"name", sc.name}, {"file", sc.file}, {"description", sc.description}};
  doc["model"] = {{"name", model.name},    {"urdf", sc.urdf},
                  {"floating_base", true}, {"joints", model.jointName},
                  {"feet", sc.feet},       {"foot_radius", sc.options.footRadius}};
  doc["nlp"] = nlpSizesJson(rep.sizes);
  doc["solve"] = solveReportJson(rep);
  doc["solve"]["total_wall_s"] = out.totalWallSeconds;
  doc["phases"] = json::array();
  for (const auto& ph : cycle.phases)
    doc["phases"].push_back({{"name", ph.name},
                             {"start_time", ph.startTime},
                             {"duration", ph.duration()},
                             {"grid_points", ph.gridPoints()},
                             {"contacts", ph.contacts},
                             {"optimized", &ph == &cycle.phases.front()}});
  doc["gait"] = {{"type", "trot"},
                 {"period_s", sc.options.period},
                 {"speed_mps", sc.options.speed},
                 {"stride_m", trot.strideLength},
                 {"optimized_phase", sc.phaseName},
                 {"mirror_permutation", trot.mirrorPermutation},
                 {"mirror_sign", trot.mirrorSign}};
  doc["trajectory"] = cycle.toJson();
  return out;
}

}  // namespace colloco::legged
