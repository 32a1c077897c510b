#pragma once
// A multi-phase optimal control problem, independent of any transcription or solver.
//
//   min  sum_k [ phi_k(T_k, x_k(T_k), p) + int_0^T_k L_k(t, x_k, u_k, p) dt ]
//   s.t. xdot_k = f_k(t, x_k, u_k, p)              on each phase k, t in [0, T_k]
//        state, control, parameter and duration bounds; initial/final state bounds
//        lower <= c(t, x, u, p) <= upper           path (every grid point) and boundary
//        x_to(0) = P x_from(T_from) + offset       phase linkages (continuity, periodicity)
//
// Time t inside a phase is measured from the phase's start; phase k starts at
// startTime + T_0 + ... + T_{k-1}.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "colloco/ocp/constraints.hpp"
#include "colloco/ocp/costs.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// One phase: its dynamics, bounds, constraints, costs and discretisation size.
/// A bound with lower == upper fixes the quantity; the transcription removes fixed variables
/// from the NLP.
struct Phase {
  std::string name = "phase";
  std::shared_ptr<Dynamics> dynamics;
  std::vector<std::string> stateNames, controlNames;  ///< optional, dim nx / nu
  std::vector<std::string> contacts;                  ///< contact schedule: active contacts

  // bounds (dims nx, nu); default unbounded
  Eigen::VectorXd stateLower, stateUpper;
  Eigen::VectorXd controlLower, controlUpper;
  /// bounds on x(0) and x(T), intersected with the state bounds; default unbounded
  Eigen::VectorXd initialLower, initialUpper, finalLower, finalUpper;
  double durationLower = 1.0, durationUpper = 1.0;  ///< T bounds; equal means fixed duration

  std::vector<std::shared_ptr<PointConstraint>> pathConstraints;     ///< at every grid point
  std::vector<std::shared_ptr<PointConstraint>> initialConstraints;  ///< at t = 0
  std::vector<std::shared_ptr<PointConstraint>> finalConstraints;    ///< at t = T
  std::vector<std::shared_ptr<MayerCost>> mayerCosts;
  std::vector<std::shared_ptr<LagrangeCost>> lagrangeCosts;

  int gridPoints = 20;  ///< grid points (>= 2) of the default uniform grid

  // initial guess: states linear from guessInitial to guessFinal, controls constant
  Eigen::VectorXd guessInitial, guessFinal, guessControl;
  double guessDuration = 1.0;

  /// Creates a phase with nx states and nu controls, all bounds infinite, guess zero.
  Phase(std::shared_ptr<Dynamics> dynamics, std::string name = "phase");
  Phase() = default;
  int nx() const { return dynamics ? dynamics->nx() : 0; }
  int nu() const { return dynamics ? dynamics->nu() : 0; }

  /// Fix x_i(0) = value.
  Phase& fixInitialState(int i, double value);
  /// Fix x_i(T) = value.
  Phase& fixFinalState(int i, double value);
  /// Fix all of x(0) (dim nx).
  Phase& fixInitialState(const Eigen::VectorXd& x0);
  /// Fix all of x(T) (dim nx).
  Phase& fixFinalState(const Eigen::VectorXd& xf);
  /// Fixed duration T (and its guess).
  Phase& fixDuration(double T);
  /// Free duration in [lower, upper], guess in between.
  Phase& freeDuration(double lower, double upper, double guess);
};

/// The whole problem: phases, shared parameters and linkages.
struct OptimalControlProblem {
  std::vector<Phase> phases;
  double startTime = 0.0;  ///< absolute time of the start of phase 0 (for trajectories)

  // parameters shared by all phases, dim np (may be 0)
  Eigen::VectorXd parameterLower, parameterUpper, parameterGuess;
  std::vector<std::string> parameterNames;

  std::vector<PhaseLinkage> linkages;

  int np() const { return static_cast<int>(parameterGuess.size()); }
  /// Adds a phase and returns its index.
  int addPhase(Phase phase);
  /// Adds continuity x_{k+1}(0) = x_k(T) between every pair of consecutive phases.
  void linkConsecutivePhases();
  /// Declares np parameters with bounds and guess (all dim np).
  void setParameters(Eigen::VectorXd lower, Eigen::VectorXd upper, Eigen::VectorXd guess);

  /// Throws std::invalid_argument naming the phase and the field if a dimension is wrong, a
  /// lower bound exceeds an upper bound, a guess is not finite or a linkage is out of range.
  void validate() const;
};

}  // namespace colloco
