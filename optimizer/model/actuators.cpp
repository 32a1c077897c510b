#include "colloco/model/actuators.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace colloco {

namespace fs = std::filesystem;

namespace {

struct Field {
  const char* key;
  double Actuator::*member;
  bool positive;  ///< > 0 required (else >= 0)
};
const Field kFields[] = {
    {"gear", &Actuator::gear, true},
    {"rotor_inertia", &Actuator::rotorInertia, false},
    {"damping", &Actuator::damping, false},
    {"friction", &Actuator::friction, false},
    {"peak_torque", &Actuator::peakTorque, true},
    {"stall_torque", &Actuator::stallTorque, true},
    {"no_load_speed", &Actuator::noLoadSpeed, true},
};

Actuator readType(const YamlNode& node, const std::string& name) {
  if (!node.isMap()) node.fail("expected a map of drive values (gear, rotor_inertia, ...)");
  node.expectKeys({"gear", "rotor_inertia", "damping", "friction", "peak_torque", "stall_torque",
                   "no_load_speed"});
  Actuator a;
  a.type = name;
  for (const Field& f : kFields) {
    if (!node.has(f.key)) continue;
    const YamlNode v = node.at(f.key);
    const double x = v.asNumber();
    if (!std::isfinite(x) || x < 0.0 || (f.positive && x == 0.0))
      v.fail(f.positive ? "expected a finite number > 0" : "expected a finite number >= 0");
    a.*(f.member) = x;
  }
  if (std::isfinite(a.stallTorque) != std::isfinite(a.noLoadSpeed))
    node.fail("a torque-speed limit needs both stall_torque and no_load_speed");
  return a;
}

ActuatorMap readTable(const YamlNode& node, const Model& model) {
  if (!node.isMap()) node.fail("expected a map with keys types and joints");
  node.expectKeys({"types", "joints"});
  std::map<std::string, Actuator> types;
  const YamlNode typesNode = node.at("types");
  if (!typesNode.isMap()) typesNode.fail("expected a map {name: {gear: ..., ...}}");
  for (const std::string& name : typesNode.keys())
    types.emplace(name, readType(typesNode.at(name), name));
  const YamlNode joints = node.at("joints");
  if (!joints.isMap()) joints.fail("expected a map {joint: type}, \"*\" for every other joint");
  ActuatorMap out;
  const auto typeOf = [&](const YamlNode& v) {
    const std::string t = v.asString();
    const auto it = types.find(t);
    if (it == types.end()) v.fail("unknown drive type '" + t + "' (not under types)");
    return it->second;
  };
  for (const std::string& joint : joints.keys()) {
    if (joint == "*") continue;
    const int i = model.jointIndex(joint);
    if (i < 0) joints.at(joint).fail("the model has no joint '" + joint + "'");
    if (!model.actuated[i]) joints.at(joint).fail("joint '" + joint + "' is not actuated");
    out[joint] = typeOf(joints.at(joint));
  }
  if (joints.has("*")) {
    const Actuator a = typeOf(joints.at("*"));
    for (int i = 0; i < model.nv; ++i)
      if (model.actuated[i] && !out.count(model.jointName[i])) out[model.jointName[i]] = a;
  }
  return out;
}

}  // namespace

bool Actuator::hasTorqueSpeedLimit() const {
  return std::isfinite(stallTorque) && std::isfinite(noLoadSpeed);
}

ActuatorMap readActuators(const YamlNode& node, const Model& model, const std::string& directory) {
  if (!node.isScalar()) return readTable(node, model);
  fs::path file(node.asString());
  if (file.is_relative()) file = fs::path(directory) / file;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) node.fail("actuator file '" + file.string() + "' not found");
  return readTable(YamlNode::load(file.string()), model);
}

void applyActuators(Model& model, const ActuatorMap& actuators) {
  for (const auto& [joint, a] : actuators) {
    const int i = model.jointIndex(joint);
    if (i < 0) throw ModelError(model.name + ": a drive names an unknown joint '" + joint + "'");
    if (!model.actuated[i])
      throw ModelError(model.name + ": a drive names joint '" + joint + "', which is not actuated");
    model.armature[i] += a.armature();
    model.damping[i] += a.damping;
    model.coulombFriction[i] += a.friction;
    model.effortLimit[i] = std::min(model.effortLimit[i], a.peakTorque);
    model.stallTorque[i] = a.stallTorque;
    model.noLoadSpeed[i] = a.noLoadSpeed;
  }
}

void torqueSpeedBounds(const Model& model, int i, double v, double& lo, double& hi) {
  const double e = model.effortLimit[i];
  lo = -e;
  hi = e;
  const double ts = model.stallTorque[i], w0 = model.noLoadSpeed[i];
  if (!std::isfinite(ts) || !std::isfinite(w0)) return;
  const double kv = ts / w0 * v;
  lo = std::max(lo, -ts - kv);
  hi = std::min(hi, ts - kv);
}

std::map<std::string, std::map<std::string, double>> actuatorValues(const ActuatorMap& actuators) {
  std::map<std::string, std::map<std::string, double>> out;
  for (const auto& [joint, a] : actuators) {
    auto& v = out[joint];
    for (const Field& f : kFields)
      if (std::isfinite(a.*(f.member))) v[f.key] = a.*(f.member);
  }
  return out;
}

ActuatorMap actuatorsFromValues(const std::map<std::string, std::map<std::string, double>>& values,
                                const std::map<std::string, std::string>& types) {
  ActuatorMap out;
  for (const auto& [joint, v] : values) {
    Actuator a;
    const auto t = types.find(joint);
    if (t != types.end()) a.type = t->second;
    for (const auto& [key, x] : v) {
      const Field* field = nullptr;
      for (const Field& f : kFields)
        if (key == f.key) field = &f;
      if (!field)
        throw std::invalid_argument("drive of '" + joint + "': unknown key '" + key + "'");
      if (!std::isfinite(x) || x < 0.0 || (field->positive && x == 0.0))
        throw std::invalid_argument("drive of '" + joint + "': " + key + " out of range");
      a.*(field->member) = x;
    }
    out[joint] = a;
  }
  return out;
}

}  // namespace colloco
