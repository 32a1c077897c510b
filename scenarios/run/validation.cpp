#include "colloco/run/run.hpp"

#include <cmath>

namespace colloco::run {

nlohmann::json validateReplay(const nlohmann::json& replay, const YamlNode& validation) {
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

}  // namespace colloco::run
