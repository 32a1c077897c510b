// The report page of a run (run_page.hpp).
#include "run_page.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace colloco::cli {

namespace {

std::string fmt(const char* format, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), format, a);
  return buf;
}

/// The unit a report.json key names by its suffix ("joint_rms_rad" → "rad"); empty if none.
/// Compound suffixes come first ("ball_speed_m_s" is in m/s, not s).
std::string unitOf(const std::string& key) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_m_s", "m/s"}, {"_rad_s", "rad/s"},     {"_rad", "rad"}, {"_m", "m"},
      {"_s", "s"},     {"_nm", "N·m"},          {"_hz", "Hz"},   {"_kg", "kg"},
      {"_mps", "m/s"}, {"_bw", "× body weight"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    const std::string s = suffix;
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return unit;
  }
  return "";
}

/// A boolean as a word: the fall flags as "fell" / "did not fall", others as "yes" / "no".
std::string booleanWord(const std::string& key, bool b) {
  const std::string last = key.substr(key.find_last_of('.') + 1);
  if (last == "fell" || last == "open_loop_fell") return b ? "fell" : "did not fall";
  return b ? "yes" : "no";
}

std::string scalarText(const nlohmann::json& v) {
  if (v.is_number()) return fmt("%.4g", v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "—";
  return v.dump();
}

/// One row of an unchecked value: numbers with their unit, booleans as words, strings as they
/// are, null as "—" (not applicable to this run), a list of numbers or strings in brackets.
report::MetricRow valueRow(const std::string& name, const nlohmann::json& v, std::string unit) {
  report::MetricRow row;
  row.name = name;
  row.checked = false;
  row.unit = std::move(unit);
  if (v.is_number()) {
    row.value = v.get<double>();
  } else if (v.is_boolean()) {
    row.text = booleanWord(name, v.get<bool>());
  } else if (v.is_null()) {
    row.text = "—";
  } else if (v.is_array() && v.empty()) {
    row.text = "none";
  } else if (v.is_array()) {
    std::string t = "[";
    for (size_t k = 0; k < v.size(); ++k) t += (k ? ", " : "") + scalarText(v[k]);
    row.text = t + "]" + (row.unit.empty() ? "" : " " + row.unit);
  } else {
    row.text = scalarText(v);
  }
  return row;
}

/// The name that identifies an element of a list of objects ("name", "geom", "joint", ...).
std::string elementName(const nlohmann::json& e, size_t index) {
  for (const char* key : {"name", "geom", "joint", "contact", "foot", "factor"})
    if (e.contains(key) && e[key].is_string()) return e[key].get<std::string>();
  return std::to_string(index);
}

/// Rows of `v` under `name`: objects flattened to "name.key", lists of objects to
/// "name.ELEMENT.key" (ELEMENT their name field, else their index); an object's "unit" applies
/// to its numbers.
void flatten(const std::string& name, const nlohmann::json& v, const std::string& unit,
             std::vector<report::MetricRow>& rows) {
  const bool listOfObjects = v.is_array() && !v.empty() && v[0].is_object();
  if (v.is_object()) {
    const std::string inner =
        v.contains("unit") && v["unit"].is_string() ? v["unit"].get<std::string>() : unit;
    for (const auto& [key, x] : v.items())
      flatten(name + "." + key, x, inner.empty() ? unitOf(key) : inner, rows);
  } else if (listOfObjects) {
    for (size_t k = 0; k < v.size(); ++k) {
      const std::string element = elementName(v[k], k);
      if (!v[k].is_object()) {
        rows.push_back(valueRow(name + "." + element, v[k], unit));
        continue;
      }
      const std::string inner = v[k].contains("unit") && v[k]["unit"].is_string()
                                    ? v[k]["unit"].get<std::string>()
                                    : std::string();
      for (const auto& [key, x] : v[k].items())
        flatten(name + "." + element + "." + key, x, inner.empty() ? unitOf(key) : inner, rows);
    }
  } else {
    rows.push_back(valueRow(name, v, unit));
  }
}

/// The checks table from the validation checks: value, limit and result of each; booleans and
/// "equals" limits as words.
std::vector<report::MetricRow> checkRows(const nlohmann::json& validation) {
  std::vector<report::MetricRow> rows;
  for (const auto& c : validation.value("checks", nlohmann::json::array())) {
    report::MetricRow row;
    row.name = c["name"].get<std::string>();
    row.passed = c["passed"].get<bool>();
    row.unit = unitOf(row.name);
    const auto& v = c["value"];
    if (v.is_number()) row.value = v.get<double>();
    if (v.is_boolean()) row.text = booleanWord(row.name, v.get<bool>());
    if (v.is_null()) row.text = "— (not reported)";
    const auto& lim = c["limit"];
    if (lim.contains("min") && lim.contains("max")) {
      row.lowerLimit = lim["min"].get<double>();
      row.limit = lim["max"].get<double>();
      row.comparison = "∈";
    } else if (lim.contains("max")) {
      row.limit = lim["max"].get<double>();
      row.comparison = "≤";
    } else if (lim.contains("min")) {
      row.limit = lim["min"].get<double>();
      row.comparison = "≥";
    } else if (lim.contains("max_abs")) {
      row.limit = lim["max_abs"].get<double>();
      row.comparison = "|·| ≤";
    } else if (lim.contains("equals")) {
      row.comparison = "=";
      row.limitText = booleanWord(row.name, lim["equals"].get<bool>());
    }
    rows.push_back(row);
  }
  return rows;
}

/// The keys of report.json's "replay" that are settings of the replay rather than results.
const std::set<std::string>& settingKeys() {
  static const std::set<std::string> keys = {"mode",
                                             "open_loop",
                                             "duration_s",
                                             "plan_duration_s",
                                             "periodic",
                                             "cycles_requested",
                                             "period_s",
                                             "timestep_s",
                                             "control_rate_hz",
                                             "servo",
                                             "latency_s",
                                             "command_latency_s",
                                             "sensor_noise",
                                             "plant_model",
                                             "plant_mass_kg",
                                             "plan_mass_kg",
                                             "muscle_strength",
                                             "gains",
                                             "torque_bounds_beyond_drive"};
  return keys;
}

bool isOpenLoopResult(const std::string& key) {
  return key.rfind("open_loop_", 0) == 0;
}

const char* integratorName(int integrator) {
  switch (integrator) {
    case mjINT_EULER:
      return "Euler (semi-implicit)";
    case mjINT_RK4:
      return "RK4";
    case mjINT_IMPLICIT:
      return "implicit";
    default:
      return "unknown";
  }
}

/// The scenario's `replay` map on one line (YAML flow style), or a note that it has none.
std::string replayMapText(const YAML::Node& replay) {
  if (!replay || replay.IsNull()) return "none (the defaults)";
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << replay;
  return e.c_str();
}

report::ReportSection robustnessSection(const nlohmann::json& robustness) {
  const bool robust = robustness["passed"].get<bool>();
  report::ReportSection sec;
  sec.title = "Robustness";
  sec.facts = {{"samples", std::to_string(robustness["samples"].get<int>())},
               {"pass rate",
                fmt("%.1f %%", 100 * robustness["pass_rate"].get<double>()) +
                    fmt(" (Wilson 95 %%: %.1f", 100 * robustness["wilson_95"][0].get<double>()) +
                    fmt("–%.1f %%)", 100 * robustness["wilson_95"][1].get<double>())},
               {"breaks first", robustness["breaks_first"].is_null()
                                    ? std::string("no factor within the searched range")
                                    : robustness["breaks_first"].get<std::string>()}};
  if (robustness["min_pass_rate"].is_number())
    sec.facts.push_back(
        {"required pass rate", fmt("%.1f %%", 100 * robustness["min_pass_rate"].get<double>()) +
                                   (robust ? " (met)" : " (NOT met)")});
  for (const auto& m : robustness["margins"]) {
    if (!m.contains("limit")) continue;
    sec.facts.push_back(
        {"margin " + m["factor"].get<std::string>() + " " + m["direction"].get<std::string>(),
         (m["bracketed"].get<bool>() ? "holds to " : "holds at least to ") +
             fmt("%.4g", m["limit"].get<double>()) +
             fmt(" (nominal %.4g)", m["nominal"].get<double>())});
  }
  if (robustness["long_horizon"].is_object()) {
    const auto& lh = robustness["long_horizon"];
    sec.facts.push_back({"long horizon", fmt("%.0f cycles held", lh["cycles"].get<double>()) +
                                             fmt(" of %.0f", lh["cycles_requested"].get<double>()) +
                                             (lh["base_drift_final_m"].is_number()
                                                  ? fmt(", base drift %.3g m at the end",
                                                        lh["base_drift_final_m"].get<double>())
                                                  : std::string())});
  }
  const std::map<std::string, std::string> captions = {
      {"figures/robustness_pass_rate.png", "Pass rate against each factor's sampled value"},
      {"figures/robustness_metrics.png", "Checked metrics over the samples, with their limits"},
      {"figures/robustness_margins.png",
       "One-at-a-time margins as multiples of the sampled range"}};
  for (const auto& f : robustness["figures"]) {
    const auto c = captions.find(f.get<std::string>());
    sec.figures.push_back(
        {f.get<std::string>(), c != captions.end() ? c->second : f.get<std::string>()});
  }
  return sec;
}

}  // namespace

report::ReportPage runReportPage(const RunPageInput& in, report::ViewerSummary* viewer) {
  const RunScenario& sc = in.scenario;
  const SolveReport& r = in.solve;
  report::ReportPage page;
  page.title = "colloco: " + sc.name;
  page.subtitle = sc.description.empty() ? sc.file : sc.description + " (" + sc.file + ")";
  page.passed = in.passed;

  // the checks, then every other result of the replay
  const nlohmann::json& validation = in.report.value("validation", nlohmann::json::object());
  page.metrics = checkRows(validation);
  std::set<std::string> checked;
  for (const report::MetricRow& row : page.metrics) checked.insert(row.name);
  const nlohmann::json& replay = in.report.value("replay", nlohmann::json::object());
  report::ReportSection settings, openLoop;
  settings.title = "Replay settings";
  openLoop.title = "Open loop";
  for (const auto& [key, v] : replay.items()) {
    if (checked.count(key)) continue;
    std::vector<report::MetricRow>& rows = settingKeys().count(key) ? settings.metrics
                                           : isOpenLoopResult(key)  ? openLoop.metrics
                                                                    : page.metrics;
    flatten(key, v, unitOf(key), rows);
  }

  page.facts = {{"NLP variables", std::to_string(r.sizes.variables)},
                {"equality constraints", std::to_string(r.sizes.equalityConstraints)},
                {"inequality constraints", std::to_string(r.sizes.inequalityConstraints)},
                {"grid points", std::to_string(r.sizes.gridPoints)},
                {"Ipopt status", r.status},
                {"iterations", std::to_string(r.iterations)},
                {"solve time", fmt("%.3f s", r.wallSeconds)},
                {"objective", fmt("%.6g", r.objective)},
                {"run id", in.runId}};
  if (validation.value("recommended", false))
    page.facts.push_back({"checks", "the recommended ones (the scenario has no validation map)"});

  if (in.m) {
    settings.facts = {{"MuJoCo integrator", integratorName(in.m->opt.integrator)},
                      {"MuJoCo timestep", fmt("%.6g s", in.m->opt.timestep)},
                      {"MuJoCo solver iterations", std::to_string(in.m->opt.iterations)},
                      {"MuJoCo no-slip iterations", std::to_string(in.m->opt.noslip_iterations)}};
  }
  settings.facts.push_back({"scenario replay map", replayMapText(sc.replay)});
  page.details.push_back(settings);
  if (!openLoop.metrics.empty()) {
    const nlohmann::json rms = replay.value("joint_rms_rad", nlohmann::json());
    const nlohmann::json open = replay.value("open_loop_joint_rms_rad", nlohmann::json());
    if (rms.is_number() && open.is_number() && rms.get<double>() > 0)
      openLoop.facts.push_back(
          {"joint RMS, feedforward only against PD + feedforward",
           fmt("%.4g rad", open.get<double>()) + fmt(" against %.4g rad", rms.get<double>()) +
               fmt(" (%.3g× the closed loop's)", open.get<double>() / rms.get<double>())});
    page.details.push_back(openLoop);
  }

  if (in.m)
    page.viewer = in.frames ? report::viewerJson(in.model, in.m, *in.frames, {}, viewer)
                            : report::viewerJson(in.model, in.m, in.replay, {}, viewer);
  page.video = in.video;
  page.filmstrip = in.filmstrip;
  page.figures = in.figures;
  if (in.robustness.is_object()) page.sections.push_back(robustnessSection(in.robustness));
  return page;
}

}  // namespace colloco::cli
