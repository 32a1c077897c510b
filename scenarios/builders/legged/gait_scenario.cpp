#include "colloco/legged/gait_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/nlp/report_json.hpp"

namespace colloco::legged {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string resolve(const std::string& directory, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? p.string() : (fs::path(directory) / p).lexically_normal().string();
}

}  // namespace

bool isGaitScenario(const std::string& path, const std::string& type) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (type.empty()) return root.IsMap() && root["gait"].IsDefined();
    if (!root.IsMap() || !root["gait"].IsMap()) return false;
    const YAML::Node t = root["gait"]["type"];
    return t.IsScalar() && t.as<std::string>() == type;
  } catch (const std::exception&) {
    return false;
  }
}

double positiveNumber(const YamlNode& parent, const std::string& key, double fallback) {
  const double v = parent.number(key, fallback);
  if (!(v > 0) || !std::isfinite(v)) parent.at(key).fail("expected a positive number");
  return v;
}

double nonNegativeNumber(const YamlNode& parent, const std::string& key, double fallback) {
  const double v = parent.number(key, fallback);
  if (!(v >= 0) || !std::isfinite(v)) parent.at(key).fail("expected a number >= 0");
  return v;
}

std::set<std::string> stringSet(const YamlNode& n) {
  std::set<std::string> out;
  for (const YamlNode& e : n.elements()) out.insert(e.asString());
  return out;
}

YamlNode openGaitScenario(const std::string& path, GaitScenario& sc) {
  const YamlNode root = YamlNode::load(path);
  root.expectKeys({"name", "description", "model", "gait", "constraints", "objective", "guess",
                   "solver", "replay", "validation", "render"});
  sc.file = path;
  sc.name = root.string("name", fs::path(path).stem().string());
  sc.description = root.string("description", "");
  return root;
}

YamlNode readGaitModel(const YamlNode& root, GaitScenario& sc, const char* feetKey,
                       const std::string& floatingBaseMessage) {
  const YamlNode model = root.at("model");
  model.expectKeys({"urdf", "floating_base", feetKey});
  sc.urdf = resolve(fs::path(sc.file).parent_path().string(), model.string("urdf"));
  if (!fs::is_regular_file(sc.urdf)) model.at("urdf").fail("no such file '" + sc.urdf + "'");
  if (!model.boolean("floating_base", true)) model.at("floating_base").fail(floatingBaseMessage);
  return model;
}

double readGaitSpeed(const YamlNode& gait, double fallback) {
  const double speed = gait.number("speed", fallback);
  if (!std::isfinite(speed)) gait.at("speed").fail("expected a number [m/s]");
  return speed;
}

void readGaitPhase(const YamlNode& gait, GaitScenario& sc, const std::string& defaultName,
                   const std::string& onePhaseMessage, int& gridPoints, int gridOverride,
                   const std::function<void(const YamlNode& stance)>& readStance) {
  sc.phaseName = defaultName;
  if (gait.has("phases")) {
    const std::vector<YamlNode> phases = gait.at("phases").elements();
    if (phases.size() != 1) gait.at("phases").fail(onePhaseMessage);
    const YamlNode& ph = phases[0];
    ph.expectKeys({"name", "stance", "grid_points"});
    sc.phaseName = ph.string("name", sc.phaseName);
    gridPoints = ph.integer("grid_points", gridPoints);
    if (gridPoints < 3 || gridPoints > 1000) ph.at("grid_points").fail("expected 3..1000");
    if (ph.has("stance")) readStance(ph.at("stance"));
  }
  if (gridOverride > 0) gridPoints = std::max(3, gridOverride);
}

void checkGaitMirror(const YamlNode& gait, const std::set<std::set<std::string>>& expectedPairs,
                     const std::string& pairsMessage) {
  if (!gait.has("mirror")) return;
  // the builder's mirror is the URDF's left/right reflection; the file states it for the reader
  // and is checked against it
  const YamlNode m = gait.at("mirror");
  m.expectKeys({"pairs", "flip"});
  if (m.has("pairs")) {
    std::set<std::set<std::string>> pairs;
    for (const YamlNode& p : m.at("pairs").elements()) pairs.insert(stringSet(p));
    if (pairs != expectedPairs) m.at("pairs").fail(pairsMessage);
  }
  if (m.has("flip") &&
      stringSet(m.at("flip")) != std::set<std::string>{"base_y", "base_yaw", "base_roll"})
    m.at("flip").fail("the left/right reflection flips exactly base_y, base_yaw, base_roll");
}

void readClearance(const YamlNode& constraints, double& height, double& margin) {
  if (!constraints.has("clearance")) return;
  const YamlNode cl = constraints.at("clearance");
  cl.expectKeys({"height", "margin"});
  height = nonNegativeNumber(cl, "height", height);
  margin = nonNegativeNumber(cl, "margin", margin);
}

void checkTouchdown(const YamlNode& constraints) {
  const std::string td = constraints.string("touchdown", "zero_velocity");
  if (td != "zero_velocity")
    constraints.at("touchdown").fail("unknown touchdown '" + td + "' (expected zero_velocity)");
}

std::optional<YamlNode> readTypedSection(const YamlNode& root, const std::string& section,
                                         std::initializer_list<const char*> keys,
                                         const std::string& type) {
  if (!root.has(section)) return std::nullopt;
  const YamlNode n = root.at(section);
  n.expectKeys(keys);
  const std::string t = n.string("type", type);
  if (t != type) n.at("type").fail("unknown " + section + " '" + t + "' (expected " + type + ")");
  return n;
}

void readGaitSolver(const YamlNode& root, GaitScenario& sc, const std::string& hessianMessage) {
  if (!root.has("solver")) return;
  const YamlNode s = root.at("solver");
  s.expectKeys({"hessian", "ipopt", "verbose"});
  const std::string h = s.string("hessian", "limited_memory");
  if (h != "limited_memory") s.at("hessian").fail(hessianMessage);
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

void readGaitStages(const YamlNode& root, GaitScenario& sc, double period, double shift,
                    const std::vector<std::string>& feet) {
  // edited in place: the file's nodes keep their line marks for the replay's messages
  sc.replay = root.has("replay") ? root.at("replay").raw() : YAML::Node();
  if (sc.replay && !sc.replay.IsNull() && !sc.replay.IsMap())
    root.at("replay").fail("expected a map");
  if (!sc.replay || sc.replay.IsNull()) sc.replay = YAML::Node(YAML::NodeType::Map);
  if (!sc.replay["periodic"]) {
    YAML::Node periodic(YAML::NodeType::Map);
    periodic["period"] = period;
    periodic["shift"]["base_x"] = shift;
    sc.replay["periodic"] = periodic;
  }
  if (!sc.replay["feet"]) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& f : feet) list.push_back(f);
    sc.replay["feet"] = list;
  }
  if (root.has("validation")) sc.validation = root.at("validation").raw();
  if (root.has("render")) sc.render = root.at("render").raw();
}

json gaitSolutionDocument(const GaitScenario& sc, const Model& model,
                          const std::vector<std::string>& feet, Trajectory& cycle,
                          const SolveReport& report, double totalWallSeconds) {
  // the full cycle, phases named after the file's phase
  if (!cycle.phases.empty()) {
    cycle.phases[0].name = sc.phaseName;
    if (cycle.phases.size() > 1) cycle.phases[1].name = sc.phaseName + "_mirror";
  }
  json doc;
  doc["scenario"] = {{"name", sc.name}, {"file", sc.file}, {"description", sc.description}};
  doc["model"] = {{"name", model.name},
                  {"urdf", sc.urdf},
                  {"floating_base", true},
                  {"joints", model.jointName},
                  {"feet", feet}};
  doc["nlp"] = nlpSizesJson(report.sizes);
  doc["solve"] = solveReportJson(report);
  doc["solve"]["total_wall_s"] = totalWallSeconds;
  doc["phases"] = json::array();
  for (const auto& ph : cycle.phases)
    doc["phases"].push_back({{"name", ph.name},
                             {"start_time", ph.startTime},
                             {"duration", ph.duration()},
                             {"grid_points", ph.gridPoints()},
                             {"contacts", ph.contacts},
                             {"optimized", &ph == &cycle.phases.front()}});
  doc["trajectory"] = cycle.toJson();
  return doc;
}

}  // namespace colloco::legged
