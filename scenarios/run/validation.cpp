#include "colloco/run/run.hpp"

#include <cmath>

namespace colloco::run {

nlohmann::json validateReplay(const nlohmann::json& replay, const YamlNode& validation) {
  if (!validation.isMap() || validation.keys().empty())
    validation.fail(
        "a validation must list at least one check, e.g. fell: {equals: false} (leave the key "
        "out for the recommended checks)");
  nlohmann::json result;
  result["checks"] = nlohmann::json::array();
  bool all = true;
  for (const std::string& name : validation.keys()) {
    const YamlNode bound = validation.at(name);
    bound.expectKeys({"max", "min", "max_abs", "equals"});
    const nlohmann::json value = replay.contains(name) ? replay.at(name) : nlohmann::json(nullptr);
    nlohmann::json check;
    check["name"] = name;
    check["value"] = value;
    bool passed = true;
    nlohmann::json limit = nlohmann::json::object();
    if (bound.has("equals")) {
      const bool expected = bound.at("equals").asBool();
      limit["equals"] = expected;
      passed = value.is_boolean() && value.get<bool>() == expected;
    }
    auto numeric = [&](const char* key, auto pass) {
      if (!bound.has(key)) return;
      const double lim = bound.number(key);
      limit[key] = lim;
      passed = passed && value.is_number() && std::isfinite(value.get<double>()) &&
               pass(value.get<double>(), lim);
    };
    numeric("max", [](double v, double l) { return v <= l; });
    numeric("min", [](double v, double l) { return v >= l; });
    numeric("max_abs", [](double v, double l) { return std::abs(v) <= l; });
    if (limit.empty()) bound.fail("expected one of max, min, max_abs, equals");
    check["limit"] = limit;
    check["passed"] = passed;
    all = all && passed;
    result["checks"].push_back(check);
  }
  result["passed"] = all;
  return result;
}

YAML::Node recommendedValidation(const nlohmann::json& replay) {
  YAML::Node v;
  const auto has = [&](const char* key) {
    return replay.contains(key) && !replay.at(key).is_null();
  };
  v["fell"]["equals"] = false;
  v["joint_rms_rad"]["max"] = 0.05;
  v["feedforward_beyond_drive_fraction"]["max"] = 0.0;
  v["feedback_ratio"]["max"] = 1.0;
  if (has("base_orientation_rms_rad")) v["base_orientation_rms_rad"]["max"] = 0.05;
  if (replay.value("periodic", false) && has("cycles_requested"))
    v["cycles"]["min"] = replay.at("cycles_requested").get<double>();
  if (has("contact_agreement")) v["contact_agreement"]["min"] = 0.9;
  if (has("support_force_ratio")) {
    v["support_force_ratio"]["min"] = 0.9;
    v["support_force_ratio"]["max"] = 1.1;
  }
  if (has("friction_ratio")) v["friction_ratio"]["min"] = 1.0;
  if (has("reserve_to_muscle_ratio")) v["reserve_to_muscle_ratio"]["max"] = 0.1;
  return v;
}

nlohmann::json validateScenarioReplay(const nlohmann::json& replay, const YAML::Node& validation,
                                      const std::string& file) {
  if (validation && !validation.IsNull()) {
    nlohmann::json result = validateReplay(replay, YamlNode(validation, file, "validation"));
    result["recommended"] = false;
    return result;
  }
  nlohmann::json result =
      validateReplay(replay, YamlNode(recommendedValidation(replay), file, "validation"));
  result["recommended"] = true;
  return result;
}

}  // namespace colloco::run
