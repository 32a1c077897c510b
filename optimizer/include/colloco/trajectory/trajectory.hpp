#pragma once
// A piecewise-polynomial trajectory over one or more phases: states cubic Hermite between grid
// points (from the stored states and state derivatives), controls linear. JSON I/O.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace colloco {

/// One phase of a trajectory. Column j of states/stateDerivatives/controls is grid point j.
struct TrajectoryPhase {
  std::string name = "phase";
  double startTime = 0.0;            ///< absolute time of the phase start
  std::vector<double> times;         ///< absolute grid times, increasing, dim N (>= 2)
  Eigen::MatrixXd states;            ///< nx x N
  Eigen::MatrixXd stateDerivatives;  ///< nx x N, f(t, x, u, p) at the grid points
  Eigen::MatrixXd controls;          ///< nu x N
  std::vector<std::string> stateNames, controlNames;  ///< dim nx / nu (may be empty)
  std::vector<std::string> contacts;                  ///< active contacts in this phase

  int nx() const { return static_cast<int>(states.rows()); }
  int nu() const { return static_cast<int>(controls.rows()); }
  int gridPoints() const { return static_cast<int>(times.size()); }
  double duration() const { return times.empty() ? 0.0 : times.back() - times.front(); }
  double endTime() const { return times.empty() ? startTime : times.back(); }

  /// State at absolute time t (clamped to the phase), x: dim nx. Cubic Hermite on the interval.
  void state(double t, Eigen::Ref<Eigen::VectorXd> x) const;
  /// Time derivative of the cubic at t, xdot: dim nx.
  void stateRate(double t, Eigen::Ref<Eigen::VectorXd> xdot) const;
  /// Control at t, linear between grid points, u: dim nu.
  void control(double t, Eigen::Ref<Eigen::VectorXd> u) const;
  /// Index j of the interval [times[j], times[j+1]] containing t (clamped).
  int interval(double t) const;
};

/// A multi-phase trajectory, the output of an optimisation.
struct Trajectory {
  std::vector<TrajectoryPhase> phases;
  Eigen::VectorXd parameters;               ///< dim np
  std::vector<std::string> parameterNames;  ///< dim np (may be empty)
  bool converged = false;                   ///< whether the solver converged
  std::string status;                       ///< solver status string, if any

  double startTime() const { return phases.empty() ? 0.0 : phases.front().startTime; }
  double endTime() const { return phases.empty() ? 0.0 : phases.back().endTime(); }
  /// Index of the phase containing absolute time t (the later phase at a boundary).
  int phaseAt(double t) const;
  /// State / control at absolute time t in the phase containing t (dims of that phase).
  Eigen::VectorXd state(double t) const;
  Eigen::VectorXd control(double t) const;

  /// Throws std::invalid_argument if sizes disagree, times do not increase, or a value is NaN.
  void validate() const;

  nlohmann::json toJson() const;
  /// Parses and validates; throws std::invalid_argument naming the offending field.
  static Trajectory fromJson(const nlohmann::json& j);
  /// Writes toJson() to `path` (throws std::runtime_error if it cannot be written).
  void save(const std::string& path) const;
  /// Reads a file written by save(); errors name the file and the field.
  static Trajectory load(const std::string& path);
};

}  // namespace colloco
