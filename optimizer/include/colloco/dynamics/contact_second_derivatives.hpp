// Exact second derivatives of the point-contact (contact-eliminated) forward dynamics, contracted
// with weights on the accelerations and on the contact forces:
//   H = Σ_k w_k ∂²q̈_k/∂z² + Σ_j ν_j ∂²f_j/∂z²,   z = (q, v, τ),
// with q̈, f the solution of the KKT system of contactDynamics() (contact.hpp)
//   G(z, a, f) = [ID(q, v, a) − J_c(q)ᵀ f − τ;  J_c(q) a + J̇_c(q, v) v] = 0
// (ID = rnea without external forces, J_c the stacked point or rolling-sphere rows, f in world
// axes).
//
// Method. Differentiating G(z, y(z)) = 0 twice (y = (a, f)) and contracting with the adjoint
// ρ = [λ; μ] that solves G_yᵀ ρ = [w; ν], i.e. M λ + J_cᵀ μ = w and −J_c λ = ν, so that
// μ = A⁻¹ (ν + J_c M⁻¹ w) with A = J_c M⁻¹ J_cᵀ and λ = M⁻¹ (w − J_cᵀ μ), gives
//   H = −Zᵀ ∇²ψ Z,   Z = [I; ∂y/∂z],   ψ = λᵀ ID(q, v, a) − fᵀ J_c(q) λ + μᵀ (J_c a + J̇_c v),
// with ρ held fixed (τ enters G linearly and drops out of ∇²ψ). ∂y/∂z comes from
// contactDynamicsDerivatives. The Hessian of λᵀ ID is rneaWeightedHessian's (no external
// forces: the contact forces enter through the second term, exactly in world axes). The contact
// terms of ψ depend only on the joints on the path from the root to each contact body; their
// exact second derivatives come from evaluating them in hyper-dual arithmetic (value, two
// first-order parts, their mixed second-order part) over that chain, once per pair of variables,
// with the chain's world-frame joint axes S_j and contact point p seeded with their exact first
// and second derivatives in q: turning joint t moves its subtree rigidly, so
//   ∂S_s/∂q_t = S_t × S_s (t a strict ancestor of s, else 0),  ∂p/∂q_t = S_t,lin + S_t,ang × p,
// and the second derivatives follow by differentiating these once more with the same rule. No
// differences anywhere: exact to round-off. Cost per contact O(d³) (d the depth of the contact
// body) on top of one contactDynamicsDerivatives and one rneaWeightedHessian.
//
// Dimensions: q, v, tau, w have dimension model.nv, ν dimension 3k (k contacts, three world-axis
// force components per contact in the order of cdata.frames), H is 3 nv × 3 nv (blocks ordered
// q, v, τ; entry (r, c) in the units of w·q̈ (or ν·f) per unit of z_r and z_c).
// Allocation-free once the workspaces exist.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/second_derivatives.hpp"

namespace colloco {

/// Workspace and intermediate results of contactDynamicsWeightedHessian for one Model and one
/// contact set (create once, reuse).
struct ContactSecondDerivativeData {
  ContactSecondDerivativeData(const Model& model, const ContactData& cdata);

  VecX lambda;  ///< adjoint of the dynamics rows, M⁻¹ (w − J_cᵀ μ), dim nv
  VecX mu;      ///< adjoint of the contact rows, A⁻¹ (ν + J_c M⁻¹ w), dim 3k
  VecX qdd;     ///< the constrained accelerations q̈, dim nv
  // Blocks of ∇²ψ (see the header comment).
  MatX psi_qq, psi_qv, psi_vv, psi_qa;  ///< nv × nv each (entry (i, j) = ∂²ψ/∂q_i∂v_j, ...)
  MatX psi_qf;                          ///< nv × 3k: ∂²ψ/∂q_i∂f_j
  MatX K;                               ///< nv × 3 nv: ψ_qa ∂q̈/∂z + ψ_qf ∂f/∂z

  // Per-contact chain (root first) of the contact body: bodies, world axes, ∂p/∂q.
  std::vector<int> chain;     ///< dim ≤ nv
  std::vector<Vec6> axis;     ///< S of each chain joint (world, about the world origin)
  std::vector<Vec3> pointDq;  ///< ∂p/∂q of each chain joint
  /// Σ_{r<s} S_r λ_r, the velocity Σ_{r<s} S_r v_r and acceleration (a = q̈, no gravity) of the
  /// chain's first s joints (world, about the world origin), s = 0..d, dim nv + 1
  std::vector<Vec6> prefixL, prefixV, prefixA;
};

/// H = Σ_k w_k ∂²q̈_k/∂z² + Σ_j ν_j ∂²f_j/∂z² over z = (q, v, τ) of the point-contact dynamics
/// (contactDynamics), exact, into H (3 nv × 3 nv, both triangles; the v–τ and τ–τ blocks are
/// zero). Calls contactDynamicsDerivatives (data.qdd, cdata.force and cddata hold q̈, f and their
/// first derivatives at this state afterwards) and rneaWeightedHessian (d2data) at a = q̈, λ.
/// w: dim nv, nu: dim 3k. Throws std::invalid_argument for wrong dimensions and ContactError
/// like contactDynamics.
void contactDynamicsWeightedHessian(
    const Model& model, Data& data, DerivativeData& ddata, ContactData& cdata,
    ContactDerivativeData& cddata, SecondDerivativeData& d2data,
    ContactSecondDerivativeData& c2data, const Eigen::Ref<const VecX>& q,
    const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
    const Eigen::Ref<const VecX>& w, const Eigen::Ref<const VecX>& nu, Eigen::Ref<MatX> H);

}  // namespace colloco
