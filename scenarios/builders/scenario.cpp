#include "colloco/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "colloco/model/actuators.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/util/file_io.hpp"

namespace colloco::scenario {

namespace fs = std::filesystem;

std::string SourceMark::message(const std::string& what) const {
  std::string where = file + ":" + std::to_string(line);
  if (!key.empty()) where += ": key '" + key + "'";
  return where + ": " + what;
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A mirror admits an asymmetry of 1e-3 of the model's size (1 mm on a 1 m robot): published
// URDFs carry CAD-level differences between their sides (the biped's head sits 0.3 mm off the
// plane), while a robot that is not a mirror image is off by centimetres.
constexpr double kMirrorTolerance = 1e-3;

SourceMark markOf(const YamlNode& n) {
  return SourceMark{n.file(), n.line(), n.path()};
}

[[noreturn]] void failAt(const SourceMark& m, const std::string& what) {
  throw InputFileError(m.message(what));
}

// Whether `path` names a regular file; a name the system refuses (too long, a loop of links)
// counts as no file, so the caller's message names the key.
bool isFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::string resolve(const std::string& directory, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? p.string() : (fs::path(directory) / p).lexically_normal().string();
}

std::string formatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// A number (fixed value) or {min, max} (either may be omitted: open side).
Range parseRange(const YamlNode& n) {
  if (n.isScalar()) {
    const double x = n.asNumber();
    return Range{x, x};
  }
  if (!n.isMap()) n.fail("expected a number or a map {min, max}");
  n.expectKeys({"min", "max"});
  Range r{n.number("min", -kInfinity), n.number("max", kInfinity)};
  if (r.min > r.max)
    n.fail("infeasible bounds: min " + formatNumber(r.min) + " > max " + formatNumber(r.max));
  return r;
}

bool isRangeMap(const YamlNode& n) {
  if (!n.isMap()) return false;
  for (const auto& k : n.keys())
    if (k != "min" && k != "max") return false;
  return true;
}

// {name: value-or-range, ...} with names from `allowed` (kind says what they are), or one
// value-or-range for every name.
std::map<std::string, Range> parseNamedRanges(const YamlNode& n,
                                              const std::vector<std::string>& allowed,
                                              const std::string& kind,
                                              std::map<std::string, SourceMark>& marks) {
  std::map<std::string, Range> out;
  if (n.isScalar() || isRangeMap(n)) {
    const Range r = parseRange(n);
    for (const auto& name : allowed) {
      out[name] = r;
      marks[name] = markOf(n);
    }
    return out;
  }
  if (!n.isMap()) n.fail("expected a map of " + kind + " names to values");
  for (const auto& key : n.keys()) {
    const YamlNode child = n.at(key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      child.fail("unknown " + kind + " '" + key +
                 "' (the model has: " + (list.empty() ? "none" : list) + ")");
    }
    out[key] = parseRange(child);
    marks[key] = markOf(child);
  }
  return out;
}

struct ModelNames {
  std::vector<std::string> joints, muscles, controls;
};

// Per-entry source marks of a StateRanges, for the checks against the model's limits.
struct StateMarks {
  std::map<std::string, SourceMark> positions, velocities, calcium;
};

StateRanges parseStateRanges(const YamlNode& n, const ModelNames& names, StateMarks& marks) {
  n.expectKeys({"positions", "velocities", "calcium"});
  StateRanges s;
  if (n.has("positions"))
    s.positions = parseNamedRanges(n.at("positions"), names.joints, "joint", marks.positions);
  if (n.has("velocities"))
    s.velocities = parseNamedRanges(n.at("velocities"), names.joints, "joint", marks.velocities);
  if (n.has("calcium")) {
    if (names.muscles.empty())
      n.at("calcium").fail("calcium states need a muscle model (model.muscles)");
    s.calcium = parseNamedRanges(n.at("calcium"), names.muscles, "muscle", marks.calcium);
  }
  return s;
}

// Checks boundary values against path bounds: a fixed value must lie inside, a range must meet.
void checkWithin(const std::map<std::string, Range>& values,
                 const std::map<std::string, SourceMark>& marks,
                 const std::map<std::string, Range>& limits, const std::string& what) {
  for (const auto& [name, r] : values) {
    const auto lim = limits.find(name);
    if (lim == limits.end()) continue;
    const Range& L = lim->second;
    const std::string span = "[" + formatNumber(L.min) + ", " + formatNumber(L.max) + "]";
    if (r.fixed() && (r.min < L.min || r.min > L.max))
      failAt(marks.at(name), "infeasible bounds: " + what + " of '" + name +
                                 "' = " + formatNumber(r.min) + " is outside its limits " + span);
    if (!r.fixed() && (r.max < L.min || r.min > L.max))
      failAt(marks.at(name), "infeasible bounds: " + what + " range of '" + name +
                                 "' does not meet its limits " + span);
  }
}

void parseDuration(const YamlNode& n, ScenarioPhase& phase) {
  if (n.isScalar()) {
    const double T = n.asNumber();
    if (!(T > 0)) n.fail("duration must be positive, got " + formatNumber(T));
    phase.duration = Range{T, T};
    phase.durationGuess = T;
    return;
  }
  n.expectKeys({"min", "max", "guess"});
  const YamlNode minNode = n.at("min"), maxNode = n.at("max");
  Range r{minNode.asNumber(), maxNode.asNumber()};
  if (!(r.min > 0)) minNode.fail("duration min must be positive, got " + formatNumber(r.min));
  if (r.min > r.max)
    n.fail("infeasible bounds: min " + formatNumber(r.min) + " > max " + formatNumber(r.max));
  phase.duration = r;
  phase.durationGuess = n.number("guess", 0.5 * (r.min + r.max));
  if (phase.durationGuess < r.min || phase.durationGuess > r.max)
    n.at("guess").fail("guess " + formatNumber(phase.durationGuess) + " is outside [min, max]");
}

void parseGrid(const YamlNode& n, ScenarioPhase& phase) {
  n.expectKeys({"points", "scheme", "refinement"});
  if (n.has("points")) {
    phase.gridPoints = n.at("points").asInt();
    if (phase.gridPoints < 2) n.at("points").fail("a grid needs at least 2 points");
  }
  if (n.has("scheme")) {
    const std::string s = n.string("scheme");
    if (s == "hermite_simpson")
      phase.scheme = Scheme::HermiteSimpson;
    else if (s == "trapezoidal")
      phase.scheme = Scheme::Trapezoidal;
    else
      n.at("scheme").fail("unknown scheme '" + s + "' (expected hermite_simpson or trapezoidal)");
  }
  if (n.has("refinement")) {
    const YamlNode r = n.at("refinement");
    r.expectKeys({"tolerance", "max_rounds", "switch_fraction"});
    phase.refine = true;
    phase.refineTolerance = r.number("tolerance", phase.refineTolerance);
    if (!(phase.refineTolerance > 0)) r.at("tolerance").fail("tolerance must be positive");
    phase.refineMaxRounds = r.integer("max_rounds", phase.refineMaxRounds);
    if (phase.refineMaxRounds < 1) r.at("max_rounds").fail("max_rounds must be at least 1");
    phase.refineSwitchFraction = r.number("switch_fraction", phase.refineSwitchFraction);
    if (!(phase.refineSwitchFraction >= 0 && phase.refineSwitchFraction <= 1))
      r.at("switch_fraction").fail("switch_fraction must be in [0, 1] (0: switches not refined)");
  }
}

Objective parseObjective(const YamlNode& n) {
  Objective o;
  o.mark = markOf(n);
  if (n.isScalar()) {
    const std::string s = n.asString();
    if (s == "time")
      o.time = 1.0;
    else if (s == "effort")
      o.effort = 1.0;
    else if (s == "tracking")
      o.tracking = 1.0;
    else
      n.fail("unknown objective '" + s + "' (expected time, effort, tracking or a map of weights)");
    return o;
  }
  n.expectKeys({"time", "effort", "tracking", "velocity"});
  o.time = n.number("time", 0.0);
  o.effort = n.number("effort", 0.0);
  o.tracking = n.number("tracking", 0.0);
  o.velocity = n.number("velocity", 0.0);
  if (o.time < 0 || o.effort < 0 || o.tracking < 0 || o.velocity < 0)
    n.fail("objective weights must be >= 0");
  if (o.time == 0 && o.effort == 0 && o.tracking == 0 && o.velocity == 0)
    n.fail("all objective weights are zero");
  return o;
}

// The tracking reference `t.reference` (parseReference).
void loadReference(const YamlNode& refNode, Tracking& t) {
  std::string text;
  const std::string error = readWholeFile(t.reference, text);
  if (!error.empty())
    refNode.fail("cannot read the tracking reference '" + t.reference + "': " + error);
  parseReference(text, t.reference, t.time, t.positions);
}

Tracking parseTracking(const YamlNode& n, const std::string& directory, const ModelNames& names) {
  n.expectKeys({"reference", "weight", "joint_weights", "effort_weight", "duration"});
  Tracking t;
  t.mark = markOf(n);
  const YamlNode ref = n.at("reference");
  t.reference = resolve(directory, ref.asString());
  if (!isFile(t.reference)) ref.fail("tracking reference '" + t.reference + "' not found");
  t.weight = n.number("weight", 1.0);
  t.effortWeight = n.number("effort_weight", 0.0);
  if (t.weight < 0) n.at("weight").fail("weight must be >= 0");
  if (t.effortWeight < 0) n.at("effort_weight").fail("effort_weight must be >= 0");
  if (n.has("duration")) {
    const YamlNode d = n.at("duration");
    if (d.asString() != "reference") d.fail("expected 'reference' (the reference's time span)");
    t.durationFromReference = true;
  }
  loadReference(ref, t);
  for (const auto& [joint, values] : t.positions) {
    (void)values;
    if (std::find(names.joints.begin(), names.joints.end(), joint) == names.joints.end())
      ref.fail("the reference's column '" + joint + "' is not a joint of the model");
    t.weights[joint] = 1.0;
  }
  if (n.has("joint_weights")) {
    const YamlNode jw = n.at("joint_weights");
    for (const auto& key : jw.keys()) {
      const YamlNode w = jw.at(key);
      if (!t.positions.count(key)) w.fail("joint '" + key + "' is not a column of the reference");
      t.weights[key] = w.asNumber();
      if (t.weights[key] < 0) w.fail("weights must be >= 0");
    }
  }
  return t;
}

// Path-bound overrides of a `bounds` map into `bounds` and `controlBounds` (later calls override
// earlier ones entry by entry).
void parseBounds(const YamlNode& b, const ModelNames& names, const MuscleModel* muscles,
                 StateRanges& bounds, std::map<std::string, Range>& controlBounds) {
  b.expectKeys({"positions", "velocities", "calcium", "controls"});
  StateMarks marks;
  const auto merge = [](std::map<std::string, Range>& into, const std::map<std::string, Range>& r) {
    for (const auto& [k, v] : r) into[k] = v;
  };
  if (b.has("positions"))
    merge(bounds.positions,
          parseNamedRanges(b.at("positions"), names.joints, "joint", marks.positions));
  if (b.has("velocities"))
    merge(bounds.velocities,
          parseNamedRanges(b.at("velocities"), names.joints, "joint", marks.velocities));
  if (b.has("calcium")) {
    if (!muscles) b.at("calcium").fail("calcium states need a muscle model (model.muscles)");
    merge(bounds.calcium,
          parseNamedRanges(b.at("calcium"), names.muscles, "muscle", marks.calcium));
  }
  if (b.has("controls")) {
    std::map<std::string, SourceMark> cm;
    merge(controlBounds, parseNamedRanges(b.at("controls"), names.controls,
                                          muscles ? "muscle" : "actuated joint", cm));
  }
}

std::optional<double> optionalNumber(const YamlNode& n, const std::string& key, bool positive,
                                     std::optional<double> fallback) {
  if (!n.has(key)) return fallback;
  const YamlNode v = n.at(key);
  const double x = v.asNumber();
  if (!std::isfinite(x) || (positive ? !(x > 0) : !(x >= 0)))
    v.fail(std::string("expected a finite number ") + (positive ? "> 0" : ">= 0") + ", got " +
           formatNumber(x));
  return x;
}

// `constraints` of a phase (or the top-level defaults), on top of `base`.
PhaseConstraints parseConstraints(const YamlNode& n, const PhaseConstraints& base,
                                  const std::vector<std::string>& frames) {
  n.expectKeys({"friction", "min_normal_force", "cop_margin", "torsional_friction", "clearance",
                "touchdown", "lateral_separation"});
  PhaseConstraints c = base;
  c.mark = markOf(n);
  c.friction = optionalNumber(n, "friction", true, c.friction);
  c.minNormalForce = optionalNumber(n, "min_normal_force", false, c.minNormalForce);
  c.copMargin = optionalNumber(n, "cop_margin", false, c.copMargin);
  c.torsionalFriction = optionalNumber(n, "torsional_friction", false, c.torsionalFriction);
  if (n.has("clearance")) {
    const YamlNode cl = n.at("clearance");
    cl.expectKeys({"height", "margin"});
    c.clearanceHeight = optionalNumber(cl, "height", false, 0.0);
    c.clearanceMargin = optionalNumber(cl, "margin", false, 0.0);
  }
  if (n.has("touchdown")) {
    const YamlNode t = n.at("touchdown");
    if (t.asString() != "zero_velocity")
      t.fail("unknown touchdown '" + t.asString() +
             "' (expected zero_velocity: a contact lands at rest on the ground)");
  }
  if (n.has("lateral_separation")) {
    const YamlNode ls = n.at("lateral_separation");
    ls.expectKeys({"frames", "min"});
    const YamlNode fr = ls.at("frames");
    std::vector<std::string> names;
    for (const auto& e : fr.elements()) names.push_back(e.asString());
    if (names.size() != 2) fr.fail("expected two frames [left, right]");
    for (const auto& f : names)
      if (std::find(frames.begin(), frames.end(), f) == frames.end())
        fr.fail("'" + f + "' is not a frame of the model");
    c.separationFrames = names;
    const YamlNode m = ls.at("min");
    c.lateralSeparation = m.asNumber();
    if (!std::isfinite(*c.lateralSeparation)) m.fail("expected a finite number [m]");
  }
  return c;
}

ScenarioPhase parsePhase(const YamlNode& n, const ModelNames& names, const Model& model,
                         const MuscleModel* muscles, const std::optional<YamlNode>& globalBounds,
                         const PhaseConstraints& globalConstraints,
                         const std::vector<ContactSpec>& contacts) {
  n.expectKeys(
      {"name", "duration", "grid", "initial", "final", "bounds", "contacts", "constraints"});
  ScenarioPhase phase;
  phase.mark = markOf(n);
  phase.name = n.string("name", "phase");
  if (n.has("duration"))
    parseDuration(n.at("duration"), phase);
  else
    n.fail("missing required key 'duration'");
  if (n.has("grid")) parseGrid(n.at("grid"), phase);
  if (n.has("contacts")) {
    const YamlNode cn = n.at("contacts");
    for (const auto& e : cn.elements()) {
      const std::string c = e.asString();
      const bool known = std::any_of(contacts.begin(), contacts.end(),
                                     [&](const ContactSpec& s) { return s.frame == c; });
      if (!known) {
        std::string list;
        for (const auto& s : contacts) list += (list.empty() ? "" : ", ") + s.frame;
        e.fail("unknown contact '" + c +
               "' (model.contacts declares: " + (list.empty() ? "none" : list) + ")");
      }
      if (std::find(phase.contacts.begin(), phase.contacts.end(), c) != phase.contacts.end())
        e.fail("contact '" + c + "' is listed twice");
      phase.contacts.push_back(c);
    }
  }
  std::vector<std::string> frames;
  for (const auto& f : model.frames) frames.push_back(f.name);
  phase.constraints = n.has("constraints")
                          ? parseConstraints(n.at("constraints"), globalConstraints, frames)
                          : globalConstraints;

  // path bounds: the URDF's limits, then the file's overrides (top level, then the phase's)
  std::map<std::string, Range> posLimits, velLimits, calLimits;
  for (int i = 0; i < model.nv; ++i) {
    posLimits[model.jointName[i]] = Range{model.lowerLimit[i], model.upperLimit[i]};
    velLimits[model.jointName[i]] = Range{-model.velocityLimit[i], model.velocityLimit[i]};
  }
  for (const auto& m : names.muscles) calLimits[m] = Range{0.0, 1.0};
  if (globalBounds) parseBounds(*globalBounds, names, muscles, phase.bounds, phase.controlBounds);
  if (n.has("bounds"))
    parseBounds(n.at("bounds"), names, muscles, phase.bounds, phase.controlBounds);
  for (const auto& [k, r] : phase.bounds.positions) posLimits[k] = r;
  for (const auto& [k, r] : phase.bounds.velocities) velLimits[k] = r;
  for (const auto& [k, r] : phase.bounds.calcium) calLimits[k] = r;
  const auto boundary = [&](const char* key, StateRanges& out) {
    if (!n.has(key)) return;
    StateMarks marks;
    out = parseStateRanges(n.at(key), names, marks);
    const std::string which = key;
    checkWithin(out.positions, marks.positions, posLimits, which + " position");
    checkWithin(out.velocities, marks.velocities, velLimits, which + " velocity");
    checkWithin(out.calcium, marks.calcium, calLimits, which + " calcium");
  };
  boundary("initial", phase.initial);
  boundary("final", phase.final);
  if (!n.has("grid"))
    n.fail("missing required key 'grid' (a phase needs its grid, e.g. grid: {points: 20})");
  return phase;
}

// model.contacts: {frame: {type: point, radius: r, rolling: false} |
//                  {type: flat, size: [length, width]}}.
std::vector<ContactSpec> parseContacts(const YamlNode& n, const Model& model) {
  if (!n.isMap()) n.fail("expected a map of contact frames to {type: point|flat, ...}");
  std::vector<ContactSpec> out;
  for (const auto& frame : n.keys()) {
    const YamlNode c = n.at(frame);
    ContactSpec s;
    s.frame = frame;
    s.mark = markOf(c);
    if (model.frameIndex(frame) < 0) {
      std::string list;
      for (const auto& f : model.frames)
        if (f.isLink) list += (list.empty() ? "" : ", ") + f.name;
      c.fail("contact frame '" + frame + "' is not a frame of the model (its links: " + list + ")");
    }
    if (!c.isMap()) c.fail("expected {type: point, radius: r} or {type: flat, size: [l, w]}");
    const std::string type = c.has("type") ? c.string("type") : "";
    if (type == "point") {
      c.expectKeys({"type", "radius", "rolling"});
      s.type = ContactSpec::Type::Point;
      s.radius = c.number("radius", 0.0);
      if (!(std::isfinite(s.radius) && s.radius >= 0))
        c.at("radius").fail("expected a sphere radius >= 0 [m]");
      s.rolling = c.boolean("rolling", false);
      if (s.rolling && !(s.radius > 0))
        c.at("rolling").fail("a rolling contact needs a sphere radius > 0");
    } else if (type == "flat") {
      c.expectKeys({"type", "size"});
      s.type = ContactSpec::Type::Flat;
      const YamlNode size = c.at("size");
      const std::vector<double> lw = size.asNumbers();
      if (lw.size() != 2 || !(lw[0] > 0) || !(lw[1] > 0) || !std::isfinite(lw[0]) ||
          !std::isfinite(lw[1]))
        size.fail("expected the sole size [length, width] > 0 [m]");
      s.length = lw[0];
      s.width = lw[1];
    } else {
      (c.has("type") ? c.at("type") : c)
          .fail("expected type point (a sphere) or flat (a sole, 6-D contact)");
    }
    out.push_back(s);
  }
  return out;
}

// {joint: value} or a list of nv values in model order (the shift of a linkage).
std::vector<double> parseShift(const YamlNode& n, const Model& model) {
  std::vector<double> shift(model.nv, 0.0);
  if (n.isSequence()) {
    const std::vector<double> v = n.asNumbers();
    if (static_cast<int>(v.size()) != model.nv)
      n.fail("the shift has " + std::to_string(v.size()) + " values, but the state has " +
             std::to_string(model.nv) + " joint positions (give a map {joint: value} or " +
             std::to_string(model.nv) + " values in model order)");
    return v;
  }
  if (!n.isMap()) n.fail("expected a map {joint: value}");
  for (const auto& key : n.keys()) {
    const int j = model.jointIndex(key);
    if (j < 0) n.at(key).fail("unknown joint '" + key + "'");
    shift[j] = n.at(key).asNumber();
  }
  return shift;
}

// The replay keys a contact motion implies, where the file does not give them: the cycle
// (`periodic`) from a linkage into the first phase, the contact spheres' radius, the soles' boxes.
void completeReplayDefaults(Scenario& sc) {
  if (sc.contacts.empty()) return;
  if (!sc.replay || sc.replay.IsNull()) sc.replay = YAML::Node(YAML::NodeType::Map);
  const Model& model = *sc.model;
  double total = 0.0;
  bool fixed = true;
  for (const auto& ph : sc.phases) {
    total += ph.duration.min;
    fixed = fixed && ph.duration.fixed();
  }
  for (const auto& l : sc.linkages) {
    if (l.to != 0 || sc.replay["periodic"] || !fixed) continue;
    std::vector<double> shift = l.shift;
    double period = total;
    if (l.type == LinkageSpec::Type::Mirror) {
      period = 2 * total;
      for (int i = 0; i < model.nv; ++i)
        shift[i] = l.shift[i] + sc.mirror->jointSign[i] * l.shift[sc.mirror->jointPartner[i]];
    }
    YAML::Node periodic(YAML::NodeType::Map);
    periodic["period"] = period;
    YAML::Node s(YAML::NodeType::Map);
    for (int i = 0; i < model.nv; ++i)
      if (shift[i] != 0.0) s[model.jointName[i]] = shift[i];
    periodic["shift"] = s;
    sc.replay["periodic"] = periodic;
  }
  bool allPoints = true, allFlat = true;
  for (const auto& c : sc.contacts) {
    allPoints =
        allPoints && c.type == ContactSpec::Type::Point && c.radius == sc.contacts.front().radius;
    allFlat = allFlat && c.type == ContactSpec::Type::Flat &&
              c.length == sc.contacts.front().length && c.width == sc.contacts.front().width;
  }
  if (allPoints && !sc.replay["foot_radius"] && sc.contacts.front().radius > 0)
    sc.replay["foot_radius"] = sc.contacts.front().radius;
  if (allFlat && !sc.replay["foot_boxes"]) {
    // box soles 8 mm thick with the bottom face on the contact frame's x-y plane
    YAML::Node half(YAML::NodeType::Sequence);
    half.push_back(0.5 * sc.contacts.front().length);
    half.push_back(0.5 * sc.contacts.front().width);
    half.push_back(0.004);
    sc.replay["foot_boxes"]["half_size"] = half;
  }
}

}  // namespace

void parseReference(const std::string& text, const std::string& path, std::vector<double>& time,
                    std::map<std::string, std::vector<double>>& positions) {
  time.clear();
  positions.clear();
  const auto bad = [&](int line, const std::string& what) {
    throw InputFileError(path + ":" + std::to_string(line) + ": " + what);
  };
  const size_t invalid = firstInvalidUtf8(text);
  if (invalid != std::string::npos)
    bad(lineAt(text, invalid), "not valid UTF-8 (byte offset " + std::to_string(invalid) + ")");
  if (fs::path(path).extension() == ".json") {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      bad(1, std::string("not valid JSON: ") + e.what());
    }
    try {
      time = j.at("time").get<std::vector<double>>();
      for (const auto& [name, values] : j.at("positions").items())
        positions[name] = values.get<std::vector<double>>();
    } catch (const nlohmann::json::exception& e) {
      bad(1, std::string("expected {\"time\": [...], \"positions\": {joint: [...]}}: ") + e.what());
    }
    if (positions.empty()) bad(1, "no joint positions");
  } else {
    std::istringstream in(text);
    std::string line;
    std::vector<std::string> header;
    int lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) {
        const auto a = cell.find_first_not_of(" \t"), b = cell.find_last_not_of(" \t");
        cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      }
      if (header.empty()) {
        header = cells;
        if (header.empty() || header[0] != "time") bad(lineNo, "the first column must be 'time'");
        if (header.size() < 2) bad(lineNo, "no joint columns");
        for (size_t c = 1; c < header.size(); ++c)
          if (std::find(header.begin(), header.begin() + c, header[c]) != header.begin() + c)
            bad(lineNo, "column '" + header[c] + "' appears twice");
        continue;
      }
      if (cells.size() != header.size())
        bad(lineNo, "expected " + std::to_string(header.size()) + " values, got " +
                        std::to_string(cells.size()));
      for (size_t c = 0; c < cells.size(); ++c) {
        double x;
        try {
          size_t used = 0;
          x = std::stod(cells[c], &used);
          if (used != cells[c].size()) throw std::invalid_argument(cells[c]);
        } catch (const std::exception&) {
          bad(lineNo, "column '" + header[c] + "': expected a number, got '" + cells[c] + "'");
        }
        if (!std::isfinite(x))
          bad(lineNo,
              "column '" + header[c] + "': expected a finite number, got '" + cells[c] + "'");
        (c == 0 ? time : positions[header[c]]).push_back(x);
      }
    }
    if (header.empty()) bad(lineNo, "no header line");
  }
  if (time.size() < 2) bad(1, "a reference needs at least two samples");
  for (size_t i = 1; i < time.size(); ++i)
    if (!(time[i] > time[i - 1])) bad(1, "times must increase");
  for (const auto& [name, values] : positions)
    if (values.size() != time.size())
      bad(1, "column '" + name + "' has " + std::to_string(values.size()) + " values, time has " +
                 std::to_string(time.size()));
}

Scenario parseScenario(const std::string& text, const std::string& file,
                       const std::string& directory) {
  const YamlNode root = YamlNode::parse(text, file);
  if (!root.isMap()) root.fail("a scenario file must be a map of keys");
  root.expectKeys({"name", "description", "model", "phase", "phases", "bounds", "constraints",
                   "linkages", "objective", "tracking", "solver", "guess", "replay", "validation",
                   "render", "robustness"});
  Scenario sc;
  sc.file = file;
  sc.name = root.string("name", fs::path(file).stem().string());
  sc.description = root.string("description", "");

  // model
  const YamlNode modelNode = root.at("model");
  modelNode.expectKeys({"urdf", "floating_base", "muscles", "contacts", "mirror", "locked_joints",
                        "balance_inertia", "actuators"});
  const YamlNode urdfNode = modelNode.at("urdf");
  sc.urdf = resolve(directory, urdfNode.asString());
  sc.floatingBase = modelNode.boolean("floating_base", false);
  if (!isFile(sc.urdf)) urdfNode.fail("model file '" + sc.urdf + "' not found");
  UrdfOptions opts;
  opts.floatingBase = sc.floatingBase;
  opts.balanceInertia = modelNode.boolean("balance_inertia", false);
  if (modelNode.has("locked_joints")) {
    const YamlNode lj = modelNode.at("locked_joints");
    if (!lj.isMap()) lj.fail("expected a map {joint: value}");
    for (const auto& key : lj.keys()) opts.lockedJoints[key] = lj.at(key).asNumber();
  }
  try {
    Model model = loadUrdf(sc.urdf, opts);
    if (modelNode.has("actuators")) {
      sc.actuators = readActuators(modelNode.at("actuators"), model, directory);
      applyActuators(model, sc.actuators);
    }
    sc.model = std::make_shared<const Model>(std::move(model));
  } catch (const ModelError& e) {
    // a locked joint the URDF does not have is the file's key, not the URDF's fault
    const std::string what = e.what();
    if (modelNode.has("locked_joints"))
      for (const auto& [name, value] : opts.lockedJoints) {
        (void)value;
        if (what.find("'" + name + "'") != std::string::npos)
          modelNode.at("locked_joints").at(name).fail(std::string("cannot lock: ") + what);
      }
    urdfNode.fail(std::string("cannot use the model: ") + what);
  }
  sc.lockedJoints = opts.lockedJoints;
  sc.balanceInertia = opts.balanceInertia;
  ModelNames names;
  names.joints = sc.model->jointName;
  if (modelNode.has("muscles")) {
    const YamlNode mNode = modelNode.at("muscles");
    sc.muscles = resolve(directory, mNode.asString());
    if (!isFile(sc.muscles)) mNode.fail("muscle file '" + sc.muscles + "' not found");
    try {
      sc.muscleModel = std::make_shared<const MuscleModel>(loadMuscles(sc.muscles, *sc.model));
    } catch (const MuscleError& e) {
      mNode.fail(std::string("cannot use the muscle file: ") + e.what());
    } catch (const InputFileError& e) {
      mNode.fail(std::string("cannot use the muscle file: ") + e.what());
    }
    if (sc.floatingBase) mNode.fail("muscle models need a fixed base (floating_base: false)");
    for (const auto& m : sc.muscleModel->muscles) names.muscles.push_back(m.name);
    names.controls = names.muscles;
  } else {
    for (int i = 0; i < sc.model->nv; ++i)
      if (sc.model->actuated[i]) names.controls.push_back(sc.model->jointName[i]);
  }

  // contacts
  if (modelNode.has("contacts")) {
    sc.contacts = parseContacts(modelNode.at("contacts"), *sc.model);
    if (sc.muscleModel)
      modelNode.at("contacts").fail("contacts need a torque-driven model (no model.muscles)");
  }

  // phases
  if (root.has("phase") == root.has("phases"))
    root.fail(root.has("phase") ? "give either 'phase' or 'phases', not both"
                                : "missing required key 'phase' (or 'phases')");
  std::vector<YamlNode> phaseNodes;
  if (root.has("phase"))
    phaseNodes.push_back(root.at("phase"));
  else
    phaseNodes = root.at("phases").elements();
  if (phaseNodes.empty()) root.at("phases").fail("no phases");
  std::optional<YamlNode> globalBounds;
  if (root.has("bounds")) globalBounds = root.at("bounds");
  PhaseConstraints globalConstraints;
  {
    std::vector<std::string> frames;
    for (const auto& f : sc.model->frames) frames.push_back(f.name);
    if (root.has("constraints"))
      globalConstraints = parseConstraints(root.at("constraints"), PhaseConstraints{}, frames);
  }
  for (const auto& pn : phaseNodes) {
    sc.phases.push_back(parsePhase(pn, names, *sc.model, sc.muscleModel.get(), globalBounds,
                                   globalConstraints, sc.contacts));
    for (size_t k = 0; k + 1 < sc.phases.size(); ++k)
      if (sc.phases[k].name == sc.phases.back().name)
        pn.at("name").fail("phase name '" + sc.phases.back().name + "' is used twice");
  }
  for (const auto& ph : sc.phases)
    if (ph.refine && sc.phases.size() > 1)
      failAt(ph.mark, "mesh refinement is available for single-phase problems only");

  // mirror naming rule and tolerance
  double mirrorTolerance = kMirrorTolerance;
  if (modelNode.has("mirror")) {
    const YamlNode m = modelNode.at("mirror");
    m.expectKeys({"pairs", "tolerance"});
    if (m.has("pairs")) {
      MirrorNaming naming;
      for (const auto& pair : m.at("pairs").elements()) {
        const std::vector<YamlNode> two = pair.elements();
        if (two.size() != 2) pair.fail("expected a pair of name tokens [left, right]");
        naming.pairs.emplace_back(two[0].asString(), two[1].asString());
      }
      sc.mirrorNaming = naming;
    }
    if (m.has("tolerance")) {
      mirrorTolerance = m.number("tolerance");
      if (!(mirrorTolerance > 0 && mirrorTolerance < 0.1))
        m.at("tolerance").fail("expected a relative tolerance in (0, 0.1)");
    }
  }

  // linkages
  if (root.has("linkages")) {
    const YamlNode ln = root.at("linkages");
    const auto phaseIndex = [&](const YamlNode& l, const char* key, int fallback) {
      if (!l.has(key)) return fallback;
      const YamlNode v = l.at(key);
      const std::string name = v.asString();
      for (size_t k = 0; k < sc.phases.size(); ++k)
        if (sc.phases[k].name == name) return static_cast<int>(k);
      std::string list;
      for (const auto& ph : sc.phases) list += (list.empty() ? "" : ", ") + ph.name;
      v.fail("unknown phase '" + name + "' (the phases: " + list + ")");
    };
    for (const auto& l : ln.elements()) {
      l.expectKeys({"type", "from", "to", "shift"});
      LinkageSpec spec;
      spec.mark = markOf(l);
      const YamlNode type = l.at("type");
      if (type.asString() == "periodic")
        spec.type = LinkageSpec::Type::Periodic;
      else if (type.asString() == "mirror")
        spec.type = LinkageSpec::Type::Mirror;
      else
        type.fail("unknown linkage type '" + type.asString() +
                  "' (expected periodic or mirror; consecutive phases are always continuous)");
      const int last = static_cast<int>(sc.phases.size()) - 1;
      spec.from = phaseIndex(l, "from", last);
      spec.to = phaseIndex(l, "to", 0);
      spec.shift = l.has("shift") ? parseShift(l.at("shift"), *sc.model)
                                  : std::vector<double>(sc.model->nv, 0.0);
      if (spec.type == LinkageSpec::Type::Mirror) {
        try {
          const MirrorNaming naming =
              sc.mirrorNaming ? *sc.mirrorNaming : detectMirrorNaming(*sc.model, mirrorTolerance);
          sc.mirrorNaming = naming;
          sc.mirror = mirrorFromKinematics(*sc.model, naming, mirrorTolerance);
        } catch (const ModelError& e) {
          (modelNode.has("mirror") ? modelNode.at("mirror") : type)
              .fail(std::string("no left/right mirror of the model: ") + e.what() +
                    " (model.mirror.pairs names the tokens; model.mirror.tolerance, relative to "
                    "the model's size, admits a small asymmetry)");
        }
        for (const auto& c : sc.contacts) {
          const std::string partner = mirrorName(*sc.mirrorNaming, c.frame);
          if (!sc.contact(partner))
            type.fail("the mirror of contact '" + c.frame + "' is '" + partner +
                      "', which model.contacts does not declare");
        }
      }
      sc.linkages.push_back(spec);
    }
  }

  // objective and tracking
  Objective objective;
  if (root.has("objective"))
    objective = parseObjective(root.at("objective"));
  else
    root.fail("missing required key 'objective'");
  std::optional<Tracking> tracking;
  if (root.has("tracking")) tracking = parseTracking(root.at("tracking"), directory, names);
  if (objective.tracking > 0 && !tracking)
    root.at("objective").fail("a tracking objective needs a 'tracking' section");
  if (tracking && objective.tracking == 0)
    root.at("tracking").fail("a 'tracking' section needs a tracking objective");
  for (auto& ph : sc.phases) {
    ph.objective = objective;
    ph.tracking = tracking;
    if (tracking && tracking->durationFromReference) {
      const double T = tracking->time.back() - tracking->time.front();
      ph.duration = Range{T, T};
      ph.durationGuess = T;
    }
    if (objective.time > 0 && ph.duration.fixed())
      failAt(objective.mark,
             "a time objective needs a free duration {min, max} in phase '" + ph.name + "'");
  }

  // solver
  if (root.has("solver")) {
    const YamlNode s = root.at("solver");
    s.expectKeys({"hessian", "ipopt", "verbose", "max_wall_time"});
    if (s.has("max_wall_time")) {
      sc.solver.maxWallTime = s.number("max_wall_time");
      if (!(sc.solver.maxWallTime > 0))
        s.at("max_wall_time").fail("the solve's wall-clock limit must be > 0 seconds");
    }
    sc.solver.hessian = s.string("hessian", sc.solver.hessian);
    if (sc.solver.hessian != "limited_memory" && sc.solver.hessian != "jacobian_differences" &&
        sc.solver.hessian != "exact")
      s.at("hessian").fail("unknown hessian '" + sc.solver.hessian +
                           "' (expected limited_memory, jacobian_differences or exact)");
    sc.solver.verbose = s.boolean("verbose", false);
    if (s.has("ipopt")) {
      const YamlNode ip = s.at("ipopt");
      SolverOptions check;
      for (const auto& key : ip.keys()) {
        const YamlNode v = ip.at(key);
        const std::string value = v.asString();
        const std::string error = setIpoptOptionFromText(check, key, value);
        if (!error.empty()) v.fail(error);
        // Ipopt lists the HSL solvers, but Debian's build loads none of them at run time
        if (key == "linear_solver" && value != "ma27" && value != "mumps")
          v.fail("linear solver '" + value +
                 "' is not available in this build (expected ma27, which is colloco's sparse "
                 "LDLᵀ, or mumps)");
        sc.solver.ipopt[key] = value;
      }
    }
  }

  // guess
  if (root.has("guess")) {
    const YamlNode g = root.at("guess");
    g.expectKeys({"trajectory", "controls", "base_height", "sway", "pose"});
    sc.guess.mark = markOf(g);
    sc.contactGuess.baseHeight = optionalNumber(g, "base_height", true, std::nullopt);
    sc.contactGuess.sway = g.number("sway", 0.0);
    if (g.has("pose")) {
      const YamlNode pose = g.at("pose");
      for (const auto& key : pose.keys()) {
        if (sc.model->jointIndex(key) < 0) pose.at(key).fail("unknown joint '" + key + "'");
        sc.contactGuess.pose[key] = pose.at(key).asNumber();
      }
    }
    if (g.has("trajectory")) {
      const YamlNode t = g.at("trajectory");
      sc.guess.trajectory = resolve(directory, t.asString());
      if (!isFile(sc.guess.trajectory))
        t.fail("guess trajectory '" + sc.guess.trajectory + "' not found");
    }
    if (g.has("controls")) {
      const YamlNode c = g.at("controls");
      if (c.isScalar()) {
        sc.guess.allControls = c.asNumber();
      } else {
        for (const auto& key : c.keys()) {
          const YamlNode v = c.at(key);
          if (std::find(names.controls.begin(), names.controls.end(), key) == names.controls.end())
            v.fail("unknown control '" + key + "'");
          sc.guess.controls[key] = v.asNumber();
        }
      }
    }
  }

  // sections owned by later stages
  const auto opaque = [&](const char* key, YAML::Node& out) {
    if (!root.has(key)) return;
    const YamlNode n = root.at(key);
    if (!n.isMap()) n.fail("expected a map");
    out = n.raw();
  };
  opaque("replay", sc.replay);
  opaque("validation", sc.validation);
  if (root.has("validation") && sc.validation.size() == 0)
    root.at("validation")
        .fail(
            "a validation must list at least one check (leave the key out for the recommended "
            "checks)");
  opaque("render", sc.render);
  opaque("robustness", sc.robustness);
  completeReplayDefaults(sc);
  return sc;
}

const ContactSpec* Scenario::contact(const std::string& frame) const {
  for (const auto& c : contacts)
    if (c.frame == frame) return &c;
  return nullptr;
}

Scenario loadScenario(const std::string& path) {
  std::string text;
  const std::string error = readWholeFile(path, text);
  if (!error.empty()) throw InputFileError(path + ": cannot read the scenario file: " + error);
  const std::string dir = fs::path(path).parent_path().string();
  return parseScenario(text, path, dir.empty() ? "." : dir);
}

}  // namespace colloco::scenario
