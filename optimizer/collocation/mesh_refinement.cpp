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
    out.result = solveCollocation(problem, co, start);
    r.report = out.result.report;
    if (!out.result.report.converged) {
      out.rounds.push_back(std::move(r));
      break;
    }
    r.errors = intervalErrors(problem, out.result.trajectory, options.samples);
    for (const auto& e : r.errors)
      for (double v : e) r.maxError = std::max(r.maxError, v);
    if (r.maxError <= options.tolerance) {
      out.toleranceMet = true;
      out.rounds.push_back(std::move(r));
      break;
    }
    // bisect every interval above the tolerance
    PhaseGrids next;
    for (size_t k = 0; k < co.grids.size(); ++k) {
      const auto& g = co.grids[k];
      std::vector<double> ng{g[0]};
      const int room = options.maxGridPoints - static_cast<int>(g.size());
      int added = 0;
      for (size_t j = 0; j + 1 < g.size(); ++j) {
        if (r.errors[k][j] > options.tolerance && added < room) {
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
