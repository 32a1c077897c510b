// What every periodic gait builder shares (the quadruped trot here, the humanoid walk in
// colloco::humanoid): one optimized phase of duration T whose successor is its left/right mirror
// image, imposed by the linkage
//   x(0) = P x(T) + o,   o = −a e_x   (a: forward advance of base_x per phase [m]),
// with x = [q; v] (dim 2 nv) and P the signed permutation of the reflection y → −y: left and right
// joints swap, base_y, base_yaw and base_roll (and their rates) change sign. The URDFs mirror the
// legs' joint axes, so every leg angle maps with +1 onto its partner's. Controls u = τ on the
// actuated joints (dim nu) mirror with the same permutation.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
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

/// Samples the states of a guess phase on its grid (N = ph.states.cols() points): node j at
/// t_j = duration · j / (N − 1); configuration(t, q) moves q (dim nv, warm-started from the
/// previous node's, the first from `seed`) to the guess configuration at t [s]; v = (q(t + dt) −
/// q(t − dt)) / 2 dt and, with `accelerations`, a = (q(t + dt) − 2 q(t) + q(t − dt)) / dt².
/// Appends t_j to ph.times and writes ph.states(:, j) = [q; v] and the head of
/// ph.stateDerivatives(:, j) = v, its tail = a only with `accelerations`.
void sampleGuessStates(TrajectoryPhase& ph, const std::function<void(double, VecX&)>& configuration,
                       const VecX& seed, double duration, double dt, bool accelerations);

/// Damped Gauss–Newton inverse kinematics on the N joints `joints` of one leg, at most 100
/// steps: e = error(q) (dim N, the task error after forward kinematics of q; stop when
/// |e| < 1e-12), J = jacobian() (N × nv at the same q), Δq = (J_sᵀ J_s + 1e-8 I)⁻¹ J_sᵀ e on the
/// columns J_s of `joints`, each joint then clamped to its URDF limits. q: dim nv.
template <int N, class Error, class Jacobian>
void dampedLegInverseKinematics(const Model& model, const int (&joints)[N], Error error,
                                Jacobian jacobian, VecX& q) {
  using MatN = Eigen::Matrix<double, N, N>;
  using VecN = Eigen::Matrix<double, N, 1>;
  for (int it = 0; it < 100; ++it) {
    const VecN e = error(q);
    if (e.norm() < 1e-12) break;
    const MatX& Jq = jacobian();
    MatN J;
    for (int k = 0; k < N; ++k) J.col(k) = Jq.col(joints[k]);
    const MatN H = J.transpose() * J + 1e-8 * MatN::Identity();
    const VecN dq = H.ldlt().solve(J.transpose() * e);
    for (int k = 0; k < N; ++k) {
      const int j = joints[k];
      q[j] = std::min(std::max(q[j] + dq[k], model.lowerLimit[j]), model.upperLimit[j]);
    }
  }
}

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
