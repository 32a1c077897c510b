#include "colloco/collocation/mesh_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace colloco {

std::vector<std::vector<double>> intervalErrors(OptimalControlProblem& problem,
                                                const Trajectory& trajectory, int samples) {
  if (samples < 2 || samples % 2 != 0)
    throw std::invalid_argument("intervalErrors: samples must be even and >= 2");
  if (trajectory.phases.size() != problem.phases.size())
    throw std::invalid_argument("intervalErrors: trajectory and problem differ in phases");
  std::vector<std::vector<double>> errors;
  for (size_t k = 0; k < problem.phases.size(); ++k) {
    Dynamics& dyn = *problem.phases[k].dynamics;
    const TrajectoryPhase& ph = trajectory.phases[k];
    const int nx = ph.nx(), nu = ph.nu();
    Eigen::VectorXd x(nx), xdot(nx), f(nx), u(nu), residual(nx);
    Eigen::VectorXd p = trajectory.parameters;
    const Eigen::ArrayXd scale = 1.0 + ph.states.cwiseAbs().rowwise().maxCoeff().array();
    std::vector<double> e(ph.gridPoints() - 1, 0.0);
    for (int j = 0; j + 1 < ph.gridPoints(); ++j) {
      const double t0 = ph.times[j], h = ph.times[j + 1] - t0;
      Eigen::ArrayXd integral = Eigen::ArrayXd::Zero(nx);
      for (int s = 0; s <= samples; ++s) {
        const double t = t0 + h * s / samples;
        ph.state(t, x);
        ph.stateRate(t, xdot);
        ph.control(t, u);
        dyn.eval(t - ph.startTime, x, u, p, f);
        const double w = (s == 0 || s == samples) ? 1.0 : (s % 2 == 1 ? 4.0 : 2.0);
        integral += w * (xdot - f).array().abs();
      }
      integral *= h / (3.0 * samples);
      e[j] = (integral / scale).maxCoeff();
    }
    errors.push_back(std::move(e));
  }
  return errors;
}

std::vector<std::vector<double>> intervalViolations(OptimalControlProblem& problem,
                                                    const Trajectory& trajectory, int samples) {
  if (samples < 1) throw std::invalid_argument("intervalViolations: samples must be >= 1");
  if (trajectory.phases.size() != problem.phases.size())
    throw std::invalid_argument("intervalViolations: trajectory and problem differ in phases");
  const auto relative = [](double value, double lo, double hi) {
    if (value < lo) return (lo - value) / (1.0 + std::abs(lo));
    if (value > hi) return (value - hi) / (1.0 + std::abs(hi));
    return 0.0;
  };
  std::vector<std::vector<double>> out;
  for (size_t k = 0; k < problem.phases.size(); ++k) {
    const Phase& phase = problem.phases[k];
    const TrajectoryPhase& ph = trajectory.phases[k];
    const int nx = ph.nx(), nu = ph.nu();
    Eigen::VectorXd x(nx), u(nu), g;
    const Eigen::VectorXd& p = trajectory.parameters;
    std::vector<double> v(ph.gridPoints() - 1, 0.0);
    for (int j = 0; j + 1 < ph.gridPoints(); ++j) {
      const double t0 = ph.times[j], h = ph.times[j + 1] - t0;
      for (int s = 1; s < samples; ++s) {
        const double t = t0 + h * s / samples;
        ph.state(t, x);
        ph.control(t, u);
        double worst = 0.0;
        for (int i = 0; i < nx && i < phase.stateLower.size(); ++i)
          worst = std::max(worst, relative(x[i], phase.stateLower[i], phase.stateUpper[i]));
        for (int i = 0; i < nu && i < phase.controlLower.size(); ++i)
          worst = std::max(worst, relative(u[i], phase.controlLower[i], phase.controlUpper[i]));
        for (const auto& c : phase.pathConstraints) {
          g.resize(c->size());
          c->eval(t - ph.startTime, x, u, p, g);
          for (int r = 0; r < g.size(); ++r)
            worst = std::max(worst, relative(g[r], c->lower[r], c->upper[r]));
        }
        v[j] = std::max(v[j], worst);
      }
    }
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<std::vector<bool>> switchingIntervals(const OptimalControlProblem& problem,
                                                  const Trajectory& trajectory, double fraction) {
  if (trajectory.phases.size() != problem.phases.size())
    throw std::invalid_argument("switchingIntervals: trajectory and problem differ in phases");
  std::vector<std::vector<bool>> out;
  for (size_t k = 0; k < problem.phases.size(); ++k) {
    const Phase& phase = problem.phases[k];
    const TrajectoryPhase& ph = trajectory.phases[k];
    std::vector<bool> s(ph.gridPoints() - 1, false);
    for (int i = 0; i < ph.nu() && i < phase.controlLower.size(); ++i) {
      const double range = phase.controlUpper[i] - phase.controlLower[i];
      if (!std::isfinite(range) || range <= 0.0) continue;
      for (int j = 0; j + 1 < ph.gridPoints(); ++j)
        if (std::abs(ph.controls(i, j + 1) - ph.controls(i, j)) > fraction * range) s[j] = true;
    }
    out.push_back(std::move(s));
  }
  return out;
}

MeshRefinementResult solveWithMeshRefinement(OptimalControlProblem& problem,
                                             const MeshRefinementOptions& options,
                                             const Trajectory* guess) {
  MeshRefinementResult out;
  CollocationOptions co = options.collocation;
  if (co.grids.empty()) co.grids = uniformGrids(problem);
  Trajectory warm;
  const Trajectory* start = guess;
  for (int round = 0; round < options.maxRounds; ++round) {
    MeshRound r;
    r.grids = co.grids;
    const bool warmStart = round > 0 && options.warmStartMultipliers;
    CollocationResult previous = std::move(out.result);
    out.result = solveCollocation(problem, co, start, warmStart ? &previous : nullptr);
    r.report = out.result.report;
    if (!out.result.report.converged) {
      out.rounds.push_back(std::move(r));
      break;
    }
    const Trajectory& solved = out.result.trajectory;
    r.errors = intervalErrors(problem, solved, options.samples);
    for (const auto& e : r.errors)
      for (double v : e) r.maxError = std::max(r.maxError, v);
    std::vector<std::vector<double>> violations;
    if (options.checkSamples > 0) {
      violations = intervalViolations(problem, solved, options.checkSamples);
      for (const auto& e : violations)
        for (double v : e) r.maxViolation = std::max(r.maxViolation, v);
    }
    std::vector<std::vector<bool>> switching;
    if (options.switchFraction > 0)
      switching = switchingIntervals(problem, solved, options.switchFraction);
    // a switching interval still longer than the shortest one refined
    const auto longSwitch = [&](size_t k, size_t j) {
      if (switching.empty() || !switching[k][j]) return false;
      const TrajectoryPhase& ph = solved.phases[k];
      return ph.times[j + 1] - ph.times[j] > options.minSwitchInterval * ph.duration();
    };
    // an interval is refined when any reason holds for it
    const auto refine = [&](size_t k, size_t j) {
      return r.errors[k][j] > options.tolerance ||
             (!violations.empty() && violations[k][j] > options.tolerance) || longSwitch(k, j);
    };
    for (size_t k = 0; k < co.grids.size(); ++k)
      for (size_t j = 0; j + 1 < co.grids[k].size(); ++j) r.switchingIntervals += longSwitch(k, j);
    if (r.maxError <= options.tolerance && r.maxViolation <= options.tolerance &&
        r.switchingIntervals == 0) {
      out.toleranceMet = true;
      out.rounds.push_back(std::move(r));
      break;
    }
    // bisect every interval that needs it
    PhaseGrids next;
    for (size_t k = 0; k < co.grids.size(); ++k) {
      const auto& g = co.grids[k];
      std::vector<double> ng{g[0]};
      const int room = options.maxGridPoints - static_cast<int>(g.size());
      int added = 0;
      for (size_t j = 0; j + 1 < g.size(); ++j) {
        if (refine(k, j) && added < room) {
          ng.push_back(0.5 * (g[j] + g[j + 1]));
          ++added;
        }
        ng.push_back(g[j + 1]);
      }
      r.intervalsRefined += added;
      next.push_back(std::move(ng));
    }
    const bool grew = r.intervalsRefined > 0;
    out.rounds.push_back(std::move(r));
    if (!grew) break;
    co.grids = std::move(next);
    warm = out.result.trajectory;
    start = &warm;
  }
  return out;
}

}  // namespace colloco
