// A whole-body optimal trot of a quadruped (the paper's formulation, Sections II-A and V-A).
//
// One half cycle is optimized; the other half is its left/right mirror image:
//   phase "trot_half" (duration T/2): diagonal pair FL + HR in stance (holonomic point contacts
//   at the foot-sphere centres), FR + HL in swing;
//   mirror periodicity: x(0) = P x(T/2) + o, P the signed permutation that swaps left and right
//   legs and flips the lateral quantities (base_y, base_yaw, base_roll and their rates), o the
//   forward advance −D/2 on base_x (D = stride length = speed · period). The next half cycle,
//   FR + HL in stance, is then the mirror of the solved one, and the whole cycle is periodic.
//
// Constraints (exact Jacobians):
//   dynamics    ẋ = [v; q̈(q, v, τ)] with the stance contact forces eliminated;
//   forces      f_z ≥ f_min and |f_x|, |f_y| ≤ μ f_z (linearized pyramid) at every grid point;
//   stance      stance feet at ground height (z = sphere radius) with zero velocity at the phase
//               start; zero contact acceleration then keeps them there (drift O(h⁴));
//   touchdown   at zero foot velocity, no impact: the swing feet land at the end of the half
//               cycle where the mirror map makes them the next half's stance feet at rest;
//   clearance   swing feet z ≥ r + h(t), h(t) = h_max sin(π t/(T/2)) − margin (1 − sin(...));
//   limits      joint positions and velocities (state bounds) and torques (control bounds) from
//               the URDF;
//   speed       base_x(0) = 0, base_x(T/2) = D/2 through the linkage offset, T fixed.
// Objective: effort ∫ τᵀτ dt over the half cycle (= half the cycle's effort by symmetry), with the
// period fixed (a chosen gait frequency; a free period with an effort objective drifts to the
// longest stride the limits allow).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/legged/periodic_gait.hpp"
#include "colloco/model/model.hpp"
#include "colloco/ocp/problem.hpp"
#include "colloco/trajectory/trajectory.hpp"

namespace colloco::legged {

struct TrotOptions {
  std::string urdf;               ///< path of the quadruped URDF (models/quadruped/quadruped.urdf)
  double speed = 0.1;             ///< target average forward speed [m/s]
  double period = 0.5;            ///< full gait cycle T [s] (two half cycles)
  int gridPoints = 12;            ///< grid points of the half-cycle phase
  double bodyHeight = 0.10;       ///< nominal base height of the initial guess [m]
  double footRadius = 0.01396;    ///< foot sphere radius: stance feet centres at this height [m]
  double friction = 0.5;          ///< μ of the friction pyramid (conservative vs. the floor's)
  double minNormalForce = 0.5;    ///< f_min [N]
  double clearance = 0.015;       ///< h_max, swing-foot clearance at mid-swing [m]
  double clearanceMargin = 1e-3;  ///< allowed dip of the profile at lift-off / touchdown [m]
  double velocityLimitScale = 1;  ///< scales the URDF joint velocity limits (1: as in the URDF)
  double effortWeight = 1.0;      ///< W = weight · I in ∫ τᵀ W τ dt
  /// Leg prefixes and mirror partners: fl ↔ fr, hl ↔ hr; feet are "<leg>_foot".
  std::vector<std::string> stanceLegs = {"fl", "hr"};
  std::vector<std::string> swingLegs = {"fr", "hl"};
};

/// A built trot: the problem (one phase, the half cycle, with mirror periodicity), its model
/// (floating base, 18 dof), mirror maps and guess (PeriodicGaitProblem), and what is needed to read
/// the solution.
struct TrotProblem : PeriodicGaitProblem {
  TrotOptions options;
  double strideLength = 0.0;  ///< D = speed · period [m]
  /// Contact frames in stance per half cycle: [0] the optimized phase, [1] its mirror.
  std::vector<std::vector<std::string>> stanceFeet;
  std::vector<std::vector<std::string>> swingFeet;
};

/// Loads the model (floating base) and builds the problem and its initial guess.
/// Throws ModelError for a bad model file or a missing leg joint / foot frame.
TrotProblem buildTrotProblem(const TrotOptions& options);

/// Mirror map of the joint coordinates of a quadruped with legs fl, fr, hl, hr whose joint names
/// are "<leg>_<joint>": perm[i], sign[i] with (P q)[i] = sign[i] q[perm[i]] (dim nv).
void jointMirrorMap(const Model& model, std::vector<int>& perm, std::vector<double>& sign);

/// The default initial guess: base at the nominal height moving linearly along x at the target
/// speed, stance feet fixed on the ground, swing feet on a sine arc, joint angles by per-foot
/// inverse kinematics, velocities by differentiation, torques from quasi-static gravity
/// compensation with the weight split over the stance feet (least squares).
Trajectory trotInitialGuess(const TrotProblem& trot);

struct TrotSolution {
  Trajectory halfCycle;  ///< the optimized phase
  Trajectory cycle;      ///< the full cycle: the half cycle, then its mirror (contacts per phase)
  SolveReport report;
};

/// Solves the trot from trot.guess with Ipopt (options.solver passes through; defaults:
/// tol 1e-4, constr_viol_tol 1e-6, limited-memory Hessian, max_iter 1000, mu_strategy adaptive).
TrotSolution solveTrot(TrotProblem& trot, const CollocationOptions& options = {});

/// The full cycle from a solved half: phase 1 = P x(t − T/2) + D/2 on base_x, mirrored controls.
Trajectory mirroredCycle(const TrotProblem& trot, const Trajectory& halfCycle);

}  // namespace colloco::legged
