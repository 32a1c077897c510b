#include "colloco/humanoid/walk_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/nlp/report_json.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace colloco::humanoid {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string resolve(const std::string& directory, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? p.string() : (fs::path(directory) / p).lexically_normal().string();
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

std::set<std::string> stringSet(const YamlNode& n) {
  std::set<std::string> out;
  for (const YamlNode& e : n.elements()) out.insert(e.asString());
  return out;
}

}  // namespace

bool isHumanoidScenario(const std::string& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap() || !root["gait"].IsMap()) return false;
    const YAML::Node type = root["gait"]["type"];
    return type.IsScalar() && type.as<std::string>() == "walk";
  } catch (const std::exception&) {
    return false;
  }
}

HumanoidScenario loadHumanoidScenario(const std::string& path, int gridOverride) {
  const YamlNode root = YamlNode::load(path);
  root.expectKeys({"name", "description", "model", "gait", "constraints", "objective", "guess",
                   "solver", "replay", "validation", "render"});
  HumanoidScenario sc;
  sc.file = path;
  sc.name = root.string("name", fs::path(path).stem().string());
  sc.description = root.string("description", "");
  const std::string dir = fs::path(path).parent_path().string();
  WalkOptions& o = sc.options;

  // model
  const YamlNode model = root.at("model");
  model.expectKeys({"urdf", "floating_base", "soles"});
  sc.urdf = resolve(dir, model.string("urdf"));
  if (!fs::is_regular_file(sc.urdf)) model.at("urdf").fail("no such file '" + sc.urdf + "'");
  o.urdf = sc.urdf;
  if (!model.boolean("floating_base", true))
    model.at("floating_base").fail("a walk needs a floating base (true)");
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
  o.stepTime = positive(gait, "step_time", o.stepTime);
  o.speed = gait.number("speed", o.speed);
  if (!std::isfinite(o.speed)) gait.at("speed").fail("expected a number [m/s]");
  sc.phaseName = "step_left_stance";
  if (gait.has("phases")) {
    const std::vector<YamlNode> phases = gait.at("phases").elements();
    if (phases.size() != 1)
      gait.at("phases").fail(
          "a walk optimizes one step (the next is its mirror); expected one phase");
    const YamlNode& ph = phases[0];
    ph.expectKeys({"name", "stance", "grid_points"});
    sc.phaseName = ph.string("name", sc.phaseName);
    o.gridPoints = ph.integer("grid_points", o.gridPoints);
    if (o.gridPoints < 3 || o.gridPoints > 1000) ph.at("grid_points").fail("expected 3..1000");
    if (ph.has("stance")) {
      std::vector<std::string> stance;
      for (const YamlNode& f : ph.at("stance").elements()) stance.push_back(f.asString());
      if (stance != std::vector<std::string>{"l_sole"})
        ph.at("stance").fail(
            "the walk builder optimizes the left-stance step (the right one is its mirror): "
            "[l_sole]");
    }
  }
  if (gridOverride > 0) o.gridPoints = std::max(3, gridOverride);
  const std::string transfer = gait.string("transfer", "instantaneous");
  if (transfer != "instantaneous")
    gait.at("transfer").fail("unknown transfer '" + transfer + "' (expected instantaneous)");
  if (gait.has("mirror")) {
    // the builder's mirror is the URDF's left/right reflection; the file states it for the
    // reader and is checked against it
    const YamlNode m = gait.at("mirror");
    m.expectKeys({"pairs", "flip"});
    if (m.has("pairs")) {
      std::set<std::set<std::string>> pairs;
      for (const YamlNode& p : m.at("pairs").elements()) pairs.insert(stringSet(p));
      if (pairs != std::set<std::set<std::string>>{{"l", "r"}})
        m.at("pairs").fail("the walk builder mirrors the l_ and r_ joints: [[l, r]]");
    }
    if (m.has("flip") &&
        stringSet(m.at("flip")) != std::set<std::string>{"base_y", "base_yaw", "base_roll"})
      m.at("flip").fail("the left/right reflection flips exactly base_y, base_yaw, base_roll");
  }

  // constraints
  if (root.has("constraints")) {
    const YamlNode c = root.at("constraints");
    c.expectKeys({"friction", "min_normal_force", "cop_margin", "torsional_friction", "clearance",
                  "foot_separation", "touchdown", "velocity_limit_scale"});
    o.sole.friction = positive(c, "friction", o.sole.friction);
    o.sole.minNormalForce = nonNegative(c, "min_normal_force", o.sole.minNormalForce);
    o.sole.copMargin = nonNegative(c, "cop_margin", o.sole.copMargin);
    if (2.0 * o.sole.copMargin >= std::min(o.sole.length, o.sole.width))
      c.at("cop_margin").fail("leaves no room for the centre of pressure on the sole");
    o.sole.torsionalFriction = nonNegative(c, "torsional_friction", o.sole.torsionalFriction);
    if (c.has("clearance")) {
      const YamlNode cl = c.at("clearance");
      cl.expectKeys({"height", "margin"});
      o.clearance = nonNegative(cl, "height", o.clearance);
      o.clearanceMargin = nonNegative(cl, "margin", o.clearanceMargin);
    }
    o.footSeparation = positive(c, "foot_separation", o.footSeparation);
    const std::string td = c.string("touchdown", "zero_velocity");
    if (td != "zero_velocity")
      c.at("touchdown").fail("unknown touchdown '" + td + "' (expected zero_velocity)");
    o.velocityLimitScale = positive(c, "velocity_limit_scale", o.velocityLimitScale);
  }
  if (root.has("objective")) {
    const YamlNode ob = root.at("objective");
    ob.expectKeys({"type", "weight", "velocity_regularization"});
    const std::string t = ob.string("type", "effort");
    if (t != "effort") ob.at("type").fail("unknown objective '" + t + "' (expected effort)");
    o.effortWeight = positive(ob, "weight", o.effortWeight);
    o.velocityWeight = nonNegative(ob, "velocity_regularization", o.velocityWeight);
  }
  if (root.has("guess")) {
    const YamlNode g = root.at("guess");
    g.expectKeys({"type", "body_height", "foot_y", "sway"});
    const std::string t = g.string("type", "default");
    if (t != "default") g.at("type").fail("unknown guess '" + t + "' (expected default)");
    o.bodyHeight = positive(g, "body_height", o.bodyHeight);
    o.footY = positive(g, "foot_y", o.footY);
    o.swayGuess = nonNegative(g, "sway", o.swayGuess);
  }
  if (root.has("solver")) {
    const YamlNode s = root.at("solver");
    s.expectKeys({"hessian", "ipopt", "verbose"});
    const std::string h = s.string("hessian", "limited_memory");
    if (h != "limited_memory")
      s.at("hessian").fail("the walk builder supplies first derivatives only: limited_memory");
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

  // later stages; the replay's periodicity, feet and box soles follow from the gait and model by
  // default (edited in place: the file's nodes keep their line marks for the replay's messages)
  sc.replay = root.has("replay") ? root.at("replay").raw() : YAML::Node();
  if (sc.replay && !sc.replay.IsNull() && !sc.replay.IsMap())
    root.at("replay").fail("expected a map");
  if (!sc.replay || sc.replay.IsNull()) sc.replay = YAML::Node(YAML::NodeType::Map);
  if (!sc.replay["periodic"]) {
    YAML::Node periodic(YAML::NodeType::Map);
    periodic["period"] = 2.0 * o.stepTime;
    periodic["shift"]["base_x"] = 2.0 * o.speed * o.stepTime;
    sc.replay["periodic"] = periodic;
  }
  if (!sc.replay["feet"]) {
    YAML::Node feet(YAML::NodeType::Sequence);
    for (const auto& f : sc.soles) feet.push_back(f);
    sc.replay["feet"] = feet;
  }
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
  if (root.has("validation")) sc.validation = root.at("validation").raw();
  if (root.has("render")) sc.render = root.at("render").raw();
  return sc;
}

HumanoidScenarioSolution optimizeHumanoidScenario(
    const std::string& path, int gridOverride, std::function<bool(const IterationInfo&)> progress) {
  const auto start = std::chrono::steady_clock::now();
  HumanoidScenarioSolution out;
  out.scenario = loadHumanoidScenario(path, gridOverride);
  const HumanoidScenario& sc = out.scenario;
  WalkProblem walk = [&] {
    try {
      return buildWalkProblem(sc.options);
    } catch (const ModelError& e) {
      throw InputFileError(sc.file + ": model: " + e.what());
    }
  }();
  CollocationOptions opt = sc.collocation;
  opt.solver.iterationCallback = std::move(progress);
  out.solution = solveWalk(walk, opt);
  out.totalWallSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // the full cycle, phases named after the file's phase
  Trajectory& cycle = out.solution.cycle;
  if (!cycle.phases.empty()) {
    cycle.phases[0].name = sc.phaseName;
    if (cycle.phases.size() > 1) cycle.phases[1].name = sc.phaseName + "_mirror";
  }
  const SolveReport& rep = out.solution.report;
  const Model& model = *walk.model;
  json& doc = out.document;
  doc["scenario"] = {{"name", sc.name}, {"file", sc.file}, {"description", sc.description}};
  doc["model"] = {
      {"name", model.name},    {"urdf", sc.urdf},
      {"floating_base", true}, {"joints", model.jointName},
      {"feet", sc.soles},      {"sole_size", {sc.options.sole.length, sc.options.sole.width}}};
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
  doc["trajectory"] = cycle.toJson();
  return out;
}

}  // namespace colloco::humanoid
