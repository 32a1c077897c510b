#include "colloco/trajectory/trajectory.hpp"
#include "colloco/util/file_io.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace colloco {

int TrajectoryPhase::interval(double t) const {
  const int n = gridPoints();
  if (n < 2) return 0;
  auto it = std::upper_bound(times.begin(), times.end(), t);
  int j = static_cast<int>(it - times.begin()) - 1;
  return std::clamp(j, 0, n - 2);
}

void TrajectoryPhase::state(double t, Eigen::Ref<Eigen::VectorXd> x) const {
  if (gridPoints() == 1) {
    x = states.col(0);
    return;
  }
  const int j = interval(t);
  const double h = times[j + 1] - times[j];
  const double s = h > 0 ? std::clamp((t - times[j]) / h, 0.0, 1.0) : 0.0;
  const double s2 = s * s, s3 = s2 * s;
  // cubic Hermite basis
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  x = h00 * states.col(j) + h10 * h * stateDerivatives.col(j) + h01 * states.col(j + 1) +
      h11 * h * stateDerivatives.col(j + 1);
}

void TrajectoryPhase::stateRate(double t, Eigen::Ref<Eigen::VectorXd> xdot) const {
  if (gridPoints() == 1) {
    xdot = stateDerivatives.col(0);
    return;
  }
  const int j = interval(t);
  const double h = times[j + 1] - times[j];
  if (h <= 0) {
    xdot = stateDerivatives.col(j);
    return;
  }
  const double s = std::clamp((t - times[j]) / h, 0.0, 1.0), s2 = s * s;
  const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h,
               d11 = 3 * s2 - 2 * s;
  xdot = d00 * states.col(j) + d10 * stateDerivatives.col(j) + d01 * states.col(j + 1) +
         d11 * stateDerivatives.col(j + 1);
}

void TrajectoryPhase::control(double t, Eigen::Ref<Eigen::VectorXd> u) const {
  if (gridPoints() == 1) {
    u = controls.col(0);
    return;
  }
  const int j = interval(t);
  const double h = times[j + 1] - times[j];
  const double s = h > 0 ? std::clamp((t - times[j]) / h, 0.0, 1.0) : 0.0;
  u = (1 - s) * controls.col(j) + s * controls.col(j + 1);
}

int Trajectory::phaseAt(double t) const {
  int k = 0;
  for (size_t i = 1; i < phases.size(); ++i)
    if (t >= phases[i].startTime) k = static_cast<int>(i);
  return k;
}

Eigen::VectorXd Trajectory::state(double t) const {
  const auto& ph = phases.at(phaseAt(t));
  Eigen::VectorXd x(ph.nx());
  ph.state(t, x);
  return x;
}

Eigen::VectorXd Trajectory::control(double t) const {
  const auto& ph = phases.at(phaseAt(t));
  Eigen::VectorXd u(ph.nu());
  ph.control(t, u);
  return u;
}

namespace {
[[noreturn]] void invalid(const std::string& what) {
  throw std::invalid_argument("trajectory: " + what);
}
}  // namespace

void Trajectory::validate() const {
  if (phases.empty()) invalid("no phases");
  if (!parameterNames.empty() && static_cast<int>(parameterNames.size()) != parameters.size())
    invalid("parameter_names has " + std::to_string(parameterNames.size()) + " entries, " +
            std::to_string(parameters.size()) + " parameters");
  if (!parameters.allFinite()) invalid("parameters contain NaN or infinity");
  for (size_t k = 0; k < phases.size(); ++k) {
    const auto& ph = phases[k];
    const std::string where = "phases[" + std::to_string(k) + "]";
    const int n = ph.gridPoints();
    if (n < 1) invalid(where + ".time is empty");
    if (ph.states.cols() != n || ph.stateDerivatives.cols() != n || ph.controls.cols() != n)
      invalid(where + ": states, state_derivatives and controls need " + std::to_string(n) +
              " grid points");
    if (ph.stateDerivatives.rows() != ph.states.rows())
      invalid(where + ": state_derivatives and states differ in dimension");
    if (!ph.stateNames.empty() && static_cast<int>(ph.stateNames.size()) != ph.nx())
      invalid(where + ".state_names has " + std::to_string(ph.stateNames.size()) + " names for " +
              std::to_string(ph.nx()) + " states");
    if (!ph.controlNames.empty() && static_cast<int>(ph.controlNames.size()) != ph.nu())
      invalid(where + ".control_names has " + std::to_string(ph.controlNames.size()) +
              " names for " + std::to_string(ph.nu()) + " controls");
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(ph.times[j])) invalid(where + ".time[" + std::to_string(j) + "] is NaN");
      if (j > 0 && !(ph.times[j] > ph.times[j - 1]))
        invalid(where + ".time does not increase at " + std::to_string(j));
    }
    if (!ph.states.allFinite()) invalid(where + ".states contains NaN or infinity");
    if (!ph.stateDerivatives.allFinite())
      invalid(where + ".state_derivatives contains NaN or infinity");
    if (!ph.controls.allFinite()) invalid(where + ".controls contains NaN or infinity");
    if (!std::isfinite(ph.startTime)) invalid(where + ".start_time is NaN");
  }
}

namespace {

nlohmann::json matrixToJson(const Eigen::MatrixXd& m) {
  // one array per grid point
  nlohmann::json a = nlohmann::json::array();
  for (int j = 0; j < m.cols(); ++j) {
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < m.rows(); ++i) row.push_back(m(i, j));
    a.push_back(row);
  }
  return a;
}

Eigen::MatrixXd matrixFromJson(const nlohmann::json& a, const std::string& where) {
  if (!a.is_array()) invalid(where + " must be an array of grid points");
  const int n = static_cast<int>(a.size());
  const int dim = n > 0 && a[0].is_array() ? static_cast<int>(a[0].size()) : 0;
  Eigen::MatrixXd m(dim, n);
  for (int j = 0; j < n; ++j) {
    if (!a[j].is_array() || static_cast<int>(a[j].size()) != dim)
      invalid(where + "[" + std::to_string(j) + "] must be an array of " + std::to_string(dim) +
              " numbers");
    for (int i = 0; i < dim; ++i) {
      const auto& v = a[j][i];
      if (v.is_null())
        invalid(where + "[" + std::to_string(j) + "][" + std::to_string(i) + "] is null (NaN?)");
      if (!v.is_number())
        invalid(where + "[" + std::to_string(j) + "][" + std::to_string(i) + "] is not a number");
      m(i, j) = v.get<double>();
    }
  }
  return m;
}

template <class T>
T field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) invalid(where + ": missing key '" + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    invalid(where + "." + key + " has the wrong type");
  }
}

}  // namespace

nlohmann::json Trajectory::toJson() const {
  nlohmann::json j;
  j["converged"] = converged;
  j["status"] = status;
  j["parameters"] = std::vector<double>(parameters.data(), parameters.data() + parameters.size());
  j["parameter_names"] = parameterNames;
  j["phases"] = nlohmann::json::array();
  for (const auto& ph : phases) {
    nlohmann::json p;
    p["name"] = ph.name;
    p["start_time"] = ph.startTime;
    p["duration"] = ph.duration();
    p["contacts"] = ph.contacts;
    p["state_names"] = ph.stateNames;
    p["control_names"] = ph.controlNames;
    p["time"] = ph.times;
    p["states"] = matrixToJson(ph.states);
    p["state_derivatives"] = matrixToJson(ph.stateDerivatives);
    p["controls"] = matrixToJson(ph.controls);
    j["phases"].push_back(p);
  }
  return j;
}

Trajectory Trajectory::fromJson(const nlohmann::json& j) {
  Trajectory t;
  if (!j.is_object()) invalid("top level must be an object");
  t.converged = j.value("converged", false);
  t.status = j.value("status", std::string());
  auto params = j.contains("parameters") ? field<std::vector<double>>(j, "parameters", "trajectory")
                                         : std::vector<double>{};
  t.parameters = Eigen::Map<Eigen::VectorXd>(params.data(), params.size());
  if (j.contains("parameter_names"))
    t.parameterNames = field<std::vector<std::string>>(j, "parameter_names", "trajectory");
  if (!j.contains("phases") || !j["phases"].is_array()) invalid("missing array 'phases'");
  int k = 0;
  for (const auto& p : j["phases"]) {
    const std::string where = "phases[" + std::to_string(k++) + "]";
    TrajectoryPhase ph;
    ph.name = p.value("name", std::string("phase"));
    ph.startTime = field<double>(p, "start_time", where);
    if (p.contains("contacts")) ph.contacts = field<std::vector<std::string>>(p, "contacts", where);
    if (p.contains("state_names"))
      ph.stateNames = field<std::vector<std::string>>(p, "state_names", where);
    if (p.contains("control_names"))
      ph.controlNames = field<std::vector<std::string>>(p, "control_names", where);
    if (!p.contains("time") || !p["time"].is_array()) invalid(where + ": missing array 'time'");
    for (size_t i = 0; i < p["time"].size(); ++i) {
      if (!p["time"][i].is_number())
        invalid(where + ".time[" + std::to_string(i) + "] is not a number");
      ph.times.push_back(p["time"][i].get<double>());
    }
    for (const char* key : {"states", "state_derivatives", "controls"})
      if (!p.contains(key)) invalid(where + ": missing key '" + key + "'");
    ph.states = matrixFromJson(p["states"], where + ".states");
    ph.stateDerivatives = matrixFromJson(p["state_derivatives"], where + ".state_derivatives");
    ph.controls = matrixFromJson(p["controls"], where + ".controls");
    t.phases.push_back(std::move(ph));
  }
  t.validate();
  return t;
}

void Trajectory::save(const std::string& path) const {
  writeFileAtomically(path, toJson().dump(1) + "\n");
}

Trajectory Trajectory::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open trajectory file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  try {
    return fromJson(j);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace colloco
