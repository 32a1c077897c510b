// What every periodic gait builder shares (the quadruped trot here, the humanoid walk in
// colloco::humanoid): one optimized phase of duration T whose successor is its left/right mirror
// image, imposed by the linkage
//   x(0) = P x(T) + o,   o = −a e_x   (a: forward advance of base_x per phase [m]),
// with x = [q; v] (dim 2 nv) and P the signed permutation of the reflection y → −y: left and right
// joints swap, base_y, base_yaw and base_roll (and their rates) change sign. The URDFs mirror the
// legs' joint axes, so every leg angle maps with +1 onto its partner's. Controls u = τ on the
// actuated joints (dim nu) mirror with the same permutation.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/model/model.hpp"
#include "colloco/ocp/problem.hpp"
#include "colloco/trajectory/trajectory.hpp"

namespace colloco::legged {

/// The parts of a built periodic gait that do not depend on the robot.
struct PeriodicGaitProblem {
  OptimalControlProblem problem;       ///< one phase with mirror periodicity
  std::shared_ptr<const Model> model;  ///< floating-base model (base joints first)
  /// Mirror map of the state: (P x)[i] = mirrorSign[i] · x[mirrorPermutation[i]], dim 2 nv.
  std::vector<int> mirrorPermutation;
  std::vector<double> mirrorSign;
  /// The same for the controls (actuated joints in model order), dim nu.
  std::vector<int> controlPermutation;
  std::vector<double> controlSign;
  Trajectory guess;  ///< default initial guess on the phase's uniform grid
};

/// Mirror map of the joint coordinates under the reflection y → −y: perm[i] is the index of the
/// joint `partner(model.jointName[i])`, sign[i] = −1 for base_y, base_yaw, base_roll and +1 for
/// every other joint (dim nv each). Throws ModelError when a partner joint is missing.
void reflectionJointMap(const Model& model,
                        const std::function<std::string(const std::string&)>& partner,
                        std::vector<int>& perm, std::vector<double>& sign);

/// Fills gait's state mirror map (dim 2 nv: q and v alike) and control mirror map (dim nu) from
/// the joint map perm, sign (dim gait.model->nv) of reflectionJointMap().
void setMirrorMaps(PeriodicGaitProblem& gait, const std::vector<int>& perm,
                   const std::vector<double>& sign);

/// Bounds of a gait phase besides the URDF's.
struct GaitPhaseBounds {
  double velocityLimitScale = 1.0;  ///< scales the URDF joint velocity limits
  double baseHeightMin = 0.0;       ///< base_z lower bound [m]
  double baseHeightMax = 1.0;       ///< base_z upper bound [m]
};

/// One phase of a gait with `dynamics` (x = [q; v], u = τ on the actuated joints): states named
/// "<joint>" and "<joint>_velocity", controls "<joint>_effort"; bounds: URDF position limits and
/// scaled velocity limits on the actuated joints, base_z within [baseHeightMin, baseHeightMax],
/// base_yaw, base_pitch, base_roll within ±0.5 rad, torques within the URDF effort limits;
/// duration fixed to `duration` [s], base_x(0) = 0, `gridPoints` grid points, `contacts` the
/// stance frames. Throws ModelError when a base joint is missing.
Phase periodicGaitPhase(const Model& model, std::shared_ptr<Dynamics> dynamics,
                        const std::string& name, const std::vector<std::string>& contacts,
                        const GaitPhaseBounds& bounds, double duration, int gridPoints);

/// Adds `phase` as gait.problem's only phase and the linkage "mirror_periodicity"
/// x(0) = P x(T) − advance e_x (advance: base_x advance over the phase [m]).
void addMirroredPhase(PeriodicGaitProblem& gait, Phase phase, double advance);

/// Sets gait.guess to `guess` (one phase) and phase 0's initial and final state, first control
/// and duration (`duration` [s]) guesses from it, then validates gait.problem.
void setGaitGuess(PeriodicGaitProblem& gait, Trajectory guess, double duration);

/// An initial-guess phase of gait.model on `gridPoints` points: states and their derivatives
/// 2 nv × N (derivatives zero), controls nu × N (to be filled), no times; state and control names
/// those of gait.problem's phase 0 when it has one, `contacts` the stance frames.
TrajectoryPhase guessPhase(const PeriodicGaitProblem& gait, const std::string& name, int gridPoints,
                           const std::vector<std::string>& contacts);

/// The successor of a solved phase a (name and contacts copied; the caller sets them): its mirror
/// image one phase later, x_b(t) = P x_a(t − T) + advance e_x, ẋ_b likewise without the advance,
/// u_b = P_u u_a (T = a's duration, advance [m] on base_x).
TrajectoryPhase mirroredPhase(const PeriodicGaitProblem& gait, const TrajectoryPhase& a,
                              double advance);

/// Solves gait.problem from gait.guess with Ipopt; options.solver passes through, with the gait
/// defaults where it sets nothing: tol 1e-4 (scaled), constr_viol_tol 1e-6 (absolute),
/// max_iter 1000, mu_strategy adaptive.
CollocationResult solvePeriodicGait(PeriodicGaitProblem& gait, const CollocationOptions& options);

}  // namespace colloco::legged
