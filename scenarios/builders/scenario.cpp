#include "colloco/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "colloco/nlp/ipopt_solver.hpp"

namespace colloco::scenario {

namespace fs = std::filesystem;

std::string SourceMark::message(const std::string& what) const {
  std::string where = file + ":" + std::to_string(line);
  if (!key.empty()) where += ": key '" + key + "'";
  return where + ": " + what;
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

SourceMark markOf(const YamlNode& n) {
  return SourceMark{n.file(), n.line(), n.path()};
}

[[noreturn]] void failAt(const SourceMark& m, const std::string& what) {
  throw InputFileError(m.message(what));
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
    r.expectKeys({"tolerance", "max_rounds"});
    phase.refine = true;
    phase.refineTolerance = r.number("tolerance", phase.refineTolerance);
    if (!(phase.refineTolerance > 0)) r.at("tolerance").fail("tolerance must be positive");
    phase.refineMaxRounds = r.integer("max_rounds", phase.refineMaxRounds);
    if (phase.refineMaxRounds < 1) r.at("max_rounds").fail("max_rounds must be at least 1");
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
  n.expectKeys({"time", "effort", "tracking"});
  o.time = n.number("time", 0.0);
  o.effort = n.number("effort", 0.0);
  o.tracking = n.number("tracking", 0.0);
  if (o.time < 0 || o.effort < 0 || o.tracking < 0) n.fail("objective weights must be >= 0");
  if (o.time == 0 && o.effort == 0 && o.tracking == 0) n.fail("all objective weights are zero");
  return o;
}

// CSV: '#' comments, a header "time,<joint>,...", then rows. JSON: {"time": [...],
// "positions": {"<joint>": [...]}}.
void loadReference(const YamlNode& refNode, Tracking& t) {
  const std::string& path = t.reference;
  std::ifstream in(path);
  if (!in) refNode.fail("cannot open the tracking reference '" + path + "'");
  const auto bad = [&](int line, const std::string& what) {
    throw InputFileError(path + ":" + std::to_string(line) + ": " + what);
  };
  if (fs::path(path).extension() == ".json") {
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      bad(1, std::string("not valid JSON: ") + e.what());
    }
    try {
      t.time = j.at("time").get<std::vector<double>>();
      for (const auto& [name, values] : j.at("positions").items())
        t.positions[name] = values.get<std::vector<double>>();
    } catch (const nlohmann::json::exception& e) {
      bad(1, std::string("expected {\"time\": [...], \"positions\": {joint: [...]}}: ") + e.what());
    }
  } else {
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
        (c == 0 ? t.time : t.positions[header[c]]).push_back(x);
      }
    }
    if (header.empty()) bad(lineNo, "no header line");
  }
  if (t.time.size() < 2) bad(1, "a reference needs at least two samples");
  for (size_t i = 1; i < t.time.size(); ++i)
    if (!(t.time[i] > t.time[i - 1])) bad(1, "times must increase");
  for (const auto& [name, values] : t.positions)
    if (values.size() != t.time.size())
      bad(1, "column '" + name + "' has " + std::to_string(values.size()) + " values, time has " +
                 std::to_string(t.time.size()));
}

Tracking parseTracking(const YamlNode& n, const std::string& directory, const ModelNames& names) {
  n.expectKeys({"reference", "weight", "joint_weights", "effort_weight", "duration"});
  Tracking t;
  t.mark = markOf(n);
  const YamlNode ref = n.at("reference");
  t.reference = resolve(directory, ref.asString());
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

ScenarioPhase parsePhase(const YamlNode& n, const ModelNames& names, const Model& model,
                         const MuscleModel* muscles) {
  n.expectKeys({"name", "duration", "grid", "initial", "final", "bounds"});
  ScenarioPhase phase;
  phase.mark = markOf(n);
  phase.name = n.string("name", "phase");
  if (n.has("duration"))
    parseDuration(n.at("duration"), phase);
  else
    n.fail("missing required key 'duration'");
  if (n.has("grid")) parseGrid(n.at("grid"), phase);

  // path bounds: the URDF's limits, then overrides
  std::map<std::string, Range> posLimits, velLimits, calLimits;
  for (int i = 0; i < model.nv; ++i) {
    posLimits[model.jointName[i]] = Range{model.lowerLimit[i], model.upperLimit[i]};
    velLimits[model.jointName[i]] = Range{-model.velocityLimit[i], model.velocityLimit[i]};
  }
  for (const auto& m : names.muscles) calLimits[m] = Range{0.0, 1.0};
  if (n.has("bounds")) {
    const YamlNode b = n.at("bounds");
    b.expectKeys({"positions", "velocities", "calcium", "controls"});
    StateMarks marks;
    if (b.has("positions"))
      phase.bounds.positions =
          parseNamedRanges(b.at("positions"), names.joints, "joint", marks.positions);
    if (b.has("velocities"))
      phase.bounds.velocities =
          parseNamedRanges(b.at("velocities"), names.joints, "joint", marks.velocities);
    if (b.has("calcium")) {
      if (!muscles) b.at("calcium").fail("calcium states need a muscle model (model.muscles)");
      phase.bounds.calcium =
          parseNamedRanges(b.at("calcium"), names.muscles, "muscle", marks.calcium);
    }
    if (b.has("controls")) {
      std::map<std::string, SourceMark> cm;
      phase.controlBounds = parseNamedRanges(b.at("controls"), names.controls,
                                             muscles ? "muscle" : "actuated joint", cm);
    }
    for (const auto& [k, r] : phase.bounds.positions) posLimits[k] = r;
    for (const auto& [k, r] : phase.bounds.velocities) velLimits[k] = r;
    for (const auto& [k, r] : phase.bounds.calcium) calLimits[k] = r;
  }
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
  return phase;
}

}  // namespace

Scenario parseScenario(const std::string& text, const std::string& file,
                       const std::string& directory) {
  const YamlNode root = YamlNode::parse(text, file);
  if (!root.isMap()) root.fail("a scenario file must be a map of keys");
  root.expectKeys({"name", "description", "model", "phase", "phases", "objective", "tracking",
                   "solver", "guess", "replay", "validation", "render"});
  Scenario sc;
  sc.file = file;
  sc.name = root.string("name", fs::path(file).stem().string());
  sc.description = root.string("description", "");

  // model
  const YamlNode modelNode = root.at("model");
  modelNode.expectKeys({"urdf", "floating_base", "muscles"});
  const YamlNode urdfNode = modelNode.at("urdf");
  sc.urdf = resolve(directory, urdfNode.asString());
  sc.floatingBase = modelNode.boolean("floating_base", false);
  if (!fs::is_regular_file(sc.urdf)) urdfNode.fail("model file '" + sc.urdf + "' not found");
  try {
    UrdfOptions opts;
    opts.floatingBase = sc.floatingBase;
    sc.model = std::make_shared<const Model>(loadUrdf(sc.urdf, opts));
  } catch (const ModelError& e) {
    urdfNode.fail(std::string("cannot use the model: ") + e.what());
  }
  ModelNames names;
  names.joints = sc.model->jointName;
  if (modelNode.has("muscles")) {
    const YamlNode mNode = modelNode.at("muscles");
    sc.muscles = resolve(directory, mNode.asString());
    if (!fs::is_regular_file(sc.muscles)) mNode.fail("muscle file '" + sc.muscles + "' not found");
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
  if (phaseNodes.size() > 1)
    root.at("phases").fail("only single-phase problems are supported in this version");
  for (const auto& pn : phaseNodes)
    sc.phases.push_back(parsePhase(pn, names, *sc.model, sc.muscleModel.get()));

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
    s.expectKeys({"hessian", "ipopt", "verbose"});
    sc.solver.hessian = s.string("hessian", sc.solver.hessian);
    if (sc.solver.hessian == "exact")
      s.at("hessian").fail(
          "hessian 'exact' needs second derivatives of the dynamics, which the Dynamics "
          "interface does not supply yet; use jacobian_differences (differences of the exact "
          "Jacobians) or limited_memory");
    if (sc.solver.hessian != "limited_memory" && sc.solver.hessian != "jacobian_differences")
      s.at("hessian").fail("unknown hessian '" + sc.solver.hessian +
                           "' (expected limited_memory or jacobian_differences)");
    sc.solver.verbose = s.boolean("verbose", false);
    if (s.has("ipopt")) {
      const YamlNode ip = s.at("ipopt");
      SolverOptions check;
      for (const auto& key : ip.keys()) {
        const YamlNode v = ip.at(key);
        const std::string value = v.asString();
        const std::string error = setIpoptOptionFromText(check, key, value);
        if (!error.empty()) v.fail(error);
        sc.solver.ipopt[key] = value;
      }
    }
  }

  // guess
  if (root.has("guess")) {
    const YamlNode g = root.at("guess");
    g.expectKeys({"trajectory", "controls"});
    sc.guess.mark = markOf(g);
    if (g.has("trajectory")) {
      const YamlNode t = g.at("trajectory");
      sc.guess.trajectory = resolve(directory, t.asString());
      if (!fs::is_regular_file(sc.guess.trajectory))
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
  opaque("render", sc.render);
  return sc;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputFileError(path + ": cannot open the scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string dir = fs::path(path).parent_path().string();
  return parseScenario(buffer.str(), path, dir.empty() ? "." : dir);
}

}  // namespace colloco::scenario
