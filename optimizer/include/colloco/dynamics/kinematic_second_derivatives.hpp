// Exact second derivatives of a frame's world pose and of its world-aligned velocity, contracted
// with weights, for the Hessians of kinematic constraints (heights, orientations, velocities of
// contact frames).
//
// Method. For the chain of joints from the root to the frame's body (every joint one-dof,
// revolute or prismatic), joint s has the world angular axis ω_s (0 for a prismatic joint) and
// moves a point p it carries by j_s(p) = ∂p/∂q_s (ω_s × (p − o_s) for a revolute joint about the
// axis through o_s, the world axis for a prismatic one). Turning joint t moves its subtree
// rigidly, so with a = min(s, t), b = max(s, t) in chain order (ancestors first):
//   ∂j_s/∂q_t = ω_a × j_b,   ∂ω_s/∂q_t = ω_t × ω_s (t a strict ancestor of s, else 0),
//   ∂²r/∂q_s∂q_t = ω_a × (ω_b × r) for a direction r fixed in the frame (an axis of R),
// and the third derivatives of p, needed for the velocity ṗ = Σ_s j_s v_s, are
//   ∂³p/∂q_a∂q_b∂q_c = ω_a × (ω_b × j_c),  a ≤ b ≤ c.
// Prefix sums of the velocity over the chain make each Hessian O(d²) for a chain of depth d.
// Coordinates not on the chain do not move the frame: their rows and columns are left alone.
// No differences anywhere: exact to round-off. Allocation-free once the workspace exists.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "colloco/dynamics/data.hpp"

namespace colloco {

/// Workspace of the frame second derivatives for one Model (create once, reuse).
struct KinematicSecondDerivativeData {
  explicit KinematicSecondDerivativeData(const Model& model);

  std::vector<int> chain;   ///< bodies from the root to the frame's body (root first), dim ≤ nv
  std::vector<Vec3> omega;  ///< ω_s: world angular axis of each chain joint (0 if prismatic)
  std::vector<Vec3> jp;     ///< j_s: ∂p/∂q_s of the frame origin, world axes [m/rad or 1]
  std::vector<Vec3> jr;     ///< scratch: ω_s × r for one direction r, per chain joint
  std::vector<Vec3> Omega;  ///< Σ_{r≤s} ω_r v_r over the chain (inclusive prefix), [rad/s]
  std::vector<Vec3> Pdot;   ///< Σ_{r≤s} j_r v_r over the chain (inclusive prefix), [m/s]
};

/// Adds to Hqq (nv × nv, both triangles) the Hessian in q of
///   wPos · p(q) + Σ_c wAxes.col(c) · R(q).col(c),
/// p the world position of `frame`'s origin [m] and R its world orientation (columns: the
/// frame's axes in world coordinates); wPos: weights per world component of p, wAxes (3 × 3):
/// column c the weights on the world components of the frame's axis c. Needs data.oMi at q
/// (forwardKinematics). A frame on the world (body −1) adds nothing.
void addFramePoseHessian(const Model& model, const Data& data, KinematicSecondDerivativeData& kd,
                         int frame, const Vec3& wPos, const Mat3& wAxes, Eigen::Ref<MatX> Hqq);

/// Adds to H (2 nv × 2 nv over (q, v), both triangles) the Hessian of
///   wAng · ω(q, v) + wLin · ṗ(q, v),
/// [ω; ṗ] = J(q) v the world-aligned spatial velocity of `frame`'s origin (frameVelocity:
/// angular [rad/s], linear [m/s]); the v–v block is zero. v: dim nv. Needs data.oMi at q
/// (forwardKinematics). A frame on the world adds nothing.
void addFrameVelocityHessian(const Model& model, const Data& data,
                             KinematicSecondDerivativeData& kd, int frame,
                             const Eigen::Ref<const VecX>& v, const Vec3& wAng, const Vec3& wLin,
                             Eigen::Ref<MatX> H);

}  // namespace colloco
