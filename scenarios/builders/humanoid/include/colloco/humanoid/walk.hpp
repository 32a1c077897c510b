// An optimal periodic walk of a small humanoid (the paper's second robot, Sections II-A, V-A).
//
// One step is optimized; the next is its left/right mirror image:
//   phase "step_left_stance" (duration T_step): left sole flat on the ground (6-D contact,
//   sole_contact.hpp), right foot in swing; the support transfers instantaneously at the phase
//   boundary (no double-support phase): the swing foot touches down at rest and flat, which the
//   mirror map makes the next step's stance foot at its start, while the old stance foot lifts
//   off with zero velocity (no impact).
//   mirror periodicity: x(0) = P x(T_step) + o, P swapping l_/r_ joints and flipping base_y,
//   base_yaw, base_roll (and rates); o = −L on base_x (L = step length = speed · T_step).
//
// Constraints (exact Jacobians):
//   dynamics    ẋ = [v; q̈(q, v, τ)], the stance wrench eliminated (18 dof, 12 actuated);
//   wrench      f_z ≥ f_min, |f_x|, |f_y| ≤ μ f_z, centre of pressure inside the sole minus a
//               margin, |n_z| ≤ c_t f_z, at every grid point;
//   stance      left sole at z = 0, flat, at rest at the phase start (zero acceleration then);
//   clearance   the four corners of the swing sole z ≥ h(t) = h_max sin(π t/T) − margin (1 − sin);
//   collision   lateral separation y_l − y_r ≥ d_min of the sole centres at every grid point;
//   limits      joint positions and velocities, torques (URDF), base rotations within ±0.5 rad;
//   speed       base_x(0) = 0, base_x(T) = L via the linkage offset; T fixed.
// Objective: ∫ τᵀτ dt + w_v ∫ vᵀv dt (effort plus a small velocity regularisation).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/humanoid/sole_contact.hpp"
#include "colloco/legged/periodic_gait.hpp"
#include "colloco/model/model.hpp"
#include "colloco/ocp/problem.hpp"
#include "colloco/trajectory/trajectory.hpp"

namespace colloco::humanoid {

struct WalkOptions {
  std::string urdf;                 ///< models/humanoid/humanoid.urdf
  double speed = 0.125;             ///< target average forward speed [m/s]
  double stepTime = 0.4;            ///< duration of one step (half a gait cycle) [s]
  int gridPoints = 12;              ///< grid points of the step phase
  double bodyHeight = 0.24;         ///< torso frame (hip-yaw level) height of the guess [m]
  double footY = 0.04;              ///< lateral sole position of the guess (±) [m]
  double swayGuess = 0.01;          ///< lateral torso sway amplitude of the guess [m]
  SoleLimits sole;                  ///< sole size, friction, CoP margin
  double clearance = 0.02;          ///< swing corners' height at mid-swing [m]
  double clearanceMargin = 0.002;   ///< allowed dip at lift-off / touchdown [m]
  double footSeparation = 0.07;     ///< minimum y_l − y_r of the sole centres [m] (> width)
  double effortWeight = 1.0;        ///< W = weight · I in ∫ τᵀ W τ dt
  double velocityWeight = 1e-3;     ///< regularisation ∫ w vᵀv dt
  double velocityLimitScale = 1.0;  ///< scales the URDF joint velocity limits
};

/// A built walk: the problem (one phase, a step, with mirror periodicity), its model (18 dof
/// floating base, with the sole corner frames added), mirror maps and guess (the
/// legged::PeriodicGaitProblem parts), and what is needed to read the solution.
struct WalkProblem : legged::PeriodicGaitProblem {
  WalkOptions options;
  double stepLength = 0.0;  ///< L = speed · stepTime [m]
  /// Stance / swing sole per step: [0] the optimized step (l_sole / r_sole), [1] its mirror.
  std::vector<std::string> stanceSole, swingSole;
};

/// The corner frames added to each sole: "<side>_sole_<fl|fr|hl|hr>" (front/hind, left/right).
std::vector<std::string> soleCorners(const std::string& side);

/// Loads the model (floating base), adds the sole corner frames, builds problem and guess.
/// Throws ModelError for a bad model or a missing joint / sole frame.
WalkProblem buildWalkProblem(const WalkOptions& options);

/// Left/right mirror of the coordinates: (P q)[i] = sign[i] q[perm[i]], "l_*" ↔ "r_*".
void humanoidMirrorMap(const Model& model, std::vector<int>& perm, std::vector<double>& sign);

/// The default guess: torso at bodyHeight moving linearly along x with a small lateral sway,
/// stance sole fixed, swing sole on a (1 − cos) / sine arc, both flat; joint angles by 6-D
/// per-leg inverse kinematics; velocities by differentiation; torques from inverse dynamics with
/// the base rows balanced by the stance wrench.
Trajectory walkInitialGuess(const WalkProblem& walk);

struct WalkSolution {
  Trajectory step;   ///< the optimized step
  Trajectory cycle;  ///< two steps: the step, then its mirror (a full gait cycle)
  SolveReport report;
};

/// Solves from walk.guess (defaults: tol 1e-4, constr_viol_tol 1e-6, limited-memory Hessian,
/// max_iter 1000, mu_strategy adaptive; options.solver overrides).
WalkSolution solveWalk(WalkProblem& walk, const CollocationOptions& options = {});

/// The cycle from a solved step: step 2 = P x(t − T) + L on base_x, mirrored controls.
Trajectory mirroredCycle(const WalkProblem& walk, const Trajectory& step);

}  // namespace colloco::humanoid
