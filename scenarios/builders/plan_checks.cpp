#include "colloco/scenario/plan_checks.hpp"

#include <algorithm>
#include <cmath>

#include "colloco/shooting/rk45.hpp"

namespace colloco::scenario {

namespace {

double excess(double value, double lo, double hi) {
  return std::max({lo - value, value - hi, 0.0});
}

bool violates(double value, double lo, double hi) {
  const double e = excess(value, lo, hi);
  if (e <= 0.0) return false;
  const double bound = value < lo ? lo : hi;
  return e > 1e-6 + 1e-3 * std::abs(bound);
}

struct Tally {
  long samples = 0, violated = 0;
  double maxExcess = 0.0;
  std::string worst;
  void add(bool bad, double e, const std::string& what) {
    ++samples;
    violated += bad;
    if (e > maxExcess) {
      maxExcess = e;
      worst = what;
    }
  }
  nlohmann::json json() const {
    nlohmann::json j = {{"violated_fraction", samples > 0 ? double(violated) / samples : 0.0},
                        {"max_excess", maxExcess}};
    if (!worst.empty()) j["worst"] = worst;
    return j;
  }
};

}  // namespace

nlohmann::json planChecks(const BuiltProblem& built, const Trajectory& solved, int positions,
                          int samplesPerInterval) {
  using nlohmann::json;
  const auto& phases = built.problem.phases;
  Tally states, controls;
  std::map<std::string, Tally> constraints;
  long pathSamples = 0, pathViolated = 0;
  json reintegration = {{"phases", json::array()}};
  double drift = 0.0;
  const size_t count = std::min(phases.size(), solved.phases.size());
  for (size_t p = 0; p < count; ++p) {
    const Phase& ph = phases[p];
    const TrajectoryPhase& tp = solved.phases[p];
    if (tp.nx() != ph.nx() || tp.nu() != ph.nu()) continue;
    const int nx = ph.nx(), nu = ph.nu();
    Eigen::VectorXd x(nx), u(nu), param(0), xi(nx), xdot(nx);
    const double t0 = tp.times.front();
    std::vector<double> samples;
    for (int j = 0; j + 1 < tp.gridPoints(); ++j)
      for (int s = 0; s < samplesPerInterval; ++s)
        samples.push_back(tp.times[j] +
                          (tp.times[j + 1] - tp.times[j]) * s / double(samplesPerInterval));
    samples.push_back(tp.times.back());
    const auto name = [&](const std::vector<std::string>& names, int i, const char* kind) {
      return i < static_cast<int>(names.size()) ? names[i] : std::string(kind) + std::to_string(i);
    };
    for (double t : samples) {
      tp.state(t, x);
      tp.control(t, u);
      for (int i = 0; i < nx; ++i)
        states.add(violates(x[i], ph.stateLower[i], ph.stateUpper[i]),
                   excess(x[i], ph.stateLower[i], ph.stateUpper[i]), name(tp.stateNames, i, "x"));
      for (int i = 0; i < nu; ++i)
        controls.add(violates(u[i], ph.controlLower[i], ph.controlUpper[i]),
                     excess(u[i], ph.controlLower[i], ph.controlUpper[i]),
                     name(tp.controlNames, i, "u"));
      bool anyBad = false;
      for (const auto& c : ph.pathConstraints) {
        Eigen::VectorXd g(c->size());
        c->eval(t - t0, x, u, param, g);
        Tally& tally = constraints[c->name()];
        bool bad = false;
        double worst = 0.0;
        for (int r = 0; r < g.size(); ++r) {
          bad = bad || violates(g[r], c->lower[r], c->upper[r]);
          worst = std::max(worst, excess(g[r], c->lower[r], c->upper[r]));
        }
        tally.add(bad, worst, "");
        anyBad = anyBad || bad;
      }
      ++pathSamples;
      pathViolated += anyBad;
    }

    // re-integration from x(0) under the interpolated controls
    Rk45Options ro;
    ro.relativeTolerance = ro.absoluteTolerance = 1e-9;
    Rk45 rk(ro);
    Dynamics& dyn = *ph.dynamics;
    Eigen::VectorXd uc(nu);
    const auto rhs = [&](double t, const Eigen::VectorXd& xs, Eigen::VectorXd& f) {
      tp.control(t, uc);
      dyn.eval(t - t0, xs, uc, param, f);
    };
    tp.state(samples.front(), xi);
    const int nq = std::min(positions, nx);  // the states begin with the positions
    double phaseDrift = 0.0;
    bool ok = true;
    for (size_t k = 1; k < samples.size() && ok; ++k) {
      ok = rk.integrate(rhs, samples[k - 1], samples[k], xi);
      tp.state(samples[k], x);
      if (ok) phaseDrift = std::max(phaseDrift, (xi.head(nq) - x.head(nq)).cwiseAbs().maxCoeff());
    }
    drift = std::max(drift, phaseDrift);
    reintegration["phases"].push_back(
        {{"name", tp.name}, {"position_drift_max", phaseDrift}, {"ok", ok}});
  }
  json out;
  out["samples_per_interval"] = samplesPerInterval;
  out["state_bounds"] = states.json();
  out["control_bounds"] = controls.json();
  out["constraints"] = json::object();
  for (const auto& [n, t] : constraints) out["constraints"][n] = t.json();
  out["path_violated_fraction"] = pathSamples > 0 ? double(pathViolated) / pathSamples : 0.0;
  reintegration["position_drift_max"] = drift;
  out["reintegration"] = reintegration;
  return out;
}

}  // namespace colloco::scenario
