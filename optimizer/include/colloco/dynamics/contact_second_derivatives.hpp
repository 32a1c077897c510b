// Exact second derivatives of a contact-eliminated forward dynamics (point and rolling-sphere
// contacts of contactDynamics(), contact.hpp; 6-D flat contacts of flatContactDynamics(),
// ocp/flat_contact.hpp), contracted with weights on the accelerations and on the contact forces:
//   H = Σ_k w_k ∂²q̈_k/∂z² + Σ_j ν_j ∂²f_j/∂z²,   z = (q, v, τ),
// with q̈, f the solution of the KKT system
//   G(z, a, f) = [ID(q, v, a) − J_c(q)ᵀ f − τ;  J_c(q) a + J̇_c(q, v) v] = 0
// (ID = rnea without external forces, f in world axes). Each contact's rows of J_c are fixed
// combinations L (3 × 6 or 6 × 6, ContactRowMap) of its frame's six world-aligned rows
// [J_ω; J_p] at the frame origin: a point [0 I], a rolling sphere of radius r [r [e_z]× I]
// (contact.hpp), a flat contact I (its force is the wrench [n; f] at the frame origin).
//
// Method. Differentiating G(z, y(z)) = 0 twice (y = (a, f)) and contracting with the adjoint
// ρ = [λ; μ] that solves G_yᵀ ρ = [w; ν], i.e. M λ + J_cᵀ μ = w and −J_c λ = ν, so that
// μ = A⁻¹ (ν + J_c M⁻¹ w) with A = J_c M⁻¹ J_cᵀ and λ = M⁻¹ (w − J_cᵀ μ), gives
//   H = −Zᵀ ∇²ψ Z,   Z = [I; ∂y/∂z],   ψ = λᵀ ID(q, v, a) − fᵀ J_c(q) λ + μᵀ (J_c a + J̇_c v),
// with ρ held fixed (τ enters G linearly and drops out of ∇²ψ). ∂y/∂z comes from the first
// derivatives (contactDynamicsDerivatives, flatContactDerivatives). The Hessian of λᵀ ID is
// rneaWeightedHessian's (no external forces: the contact forces enter through the second term,
// exactly in world axes). ψ has no a–a, a–f, f–f, v–a or v–f block.
//
// The contact terms in closed form. Per contact, with μ̃ = Lᵀ μ and f̃ = Lᵀ f (6-vectors
// [angular; linear]), the terms are μ̃ᵀ [ω̇; p̈] − f̃ᵀ [ω_λ; ṗ_λ]: the frame's classical
// acceleration and the velocity of its origin p under the rates λ. Written about the world
// origin with the chain's world joint axes S_s (s = 0..d−1 root first; d the depth of the
// contact body) and spatial motion cross products ×:
//   V = Σ S_s v_s,  Λ = Σ S_s λ_s,  𝒜 = Σ S_s a_s + Σ_{r<s} v_r v_s S_r × S_s,
//   ψ_c = 𝒜 · [μ̃_ang + p × μ̃_lin; μ̃_lin] + μ̃_lin · (ω × ṗ) − Λ · [f̃_ang + p × f̃_lin; f̃_lin],
// ω = V_ang, ṗ = V_lin + ω × p. Turning joint t moves everything beyond it rigidly:
// ∂S_s/∂q_t = S_t × S_s for t < s (else 0) and ∂p/∂q_t = j_t = S_t,lin + S_t,ang × p, and since
// × is a Lie bracket (Jacobi identity) the chain's suffix sums X_{>t} = Σ_{s>t} … turn
// covariantly, so that for u ≤ t
//   ∂V/∂q_t = S_t × V_{>t},          ∂²V/∂q_u∂q_t = S_u × (S_t × V_{>t}),
//   ∂𝒜/∂q_t = S_t × 𝒜_{>t} + V_{≤t} × (S_t × V_{>t}),
//   ∂²𝒜/∂q_u∂q_t = S_u × (S_t × 𝒜_{>t}) + (S_u × V_{(u,t]}) × (S_t × V_{>t})
//                   + V_{≤t} × (S_u × (S_t × V_{>t})),
//   ∂²p/∂q_u∂q_t = S_u,ang × j_t,
// (𝒜_{>t} = Σ_{s>t} S_s a_s + Σ_{t<r<s} v_r v_s S_r × S_s), and likewise in v and a. Each
// entry of the contact blocks is then a few cross products of prefix and suffix sums, O(d²)
// per contact in all. No differences anywhere: exact to round-off.
//
// Dimensions: q, v, tau, w have dimension model.nv, ν dimension m = Σ rows (three per point or
// rolling contact, six per flat contact, in the order of the contact set), H is 3 nv × 3 nv
// (blocks ordered q, v, τ; entry (r, c) in the units of w·q̈ (or ν·f) per unit of z_r and z_c;
// the v–τ and τ–τ blocks are zero: q̈ and f are linear in τ with q-dependent coefficients).
// Allocation-free once the workspaces exist.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/second_derivatives.hpp"

namespace colloco {

/// The rows of one contact as combinations of its frame's six world-aligned Jacobian rows
/// [J_ω; J_p] at the frame origin: row i of the contact's J_c is map.row(i) · [J_ω; J_p],
/// i < rows (the other rows of map are unused).
struct ContactRowMap {
  int rows = 3;
  Mat6 map = Mat6::Zero();
  /// A point held at rest (rollingRadius = 0) or a sphere of that radius [m] rolling on the
  /// ground: [r [e_z]×  I] (3 rows, rollingRows() in contact.hpp).
  static ContactRowMap point(double rollingRadius);
  /// A frame held flat: all six rows, force = wrench [n; f] at the frame origin.
  static ContactRowMap flat();
};

/// Workspace and intermediate results of the contact Hessian for one Model and one contact set
/// (create once, reuse).
struct ContactSecondDerivativeData {
  /// The point or rolling contacts of cdata (ContactRowMap::point with cdata.rolling).
  ContactSecondDerivativeData(const Model& model, const ContactData& cdata);
  /// Any contact set: contact frames and the row map of each (one per frame).
  ContactSecondDerivativeData(const Model& model, std::vector<int> contactFrames,
                              std::vector<ContactRowMap> rowMaps);

  std::vector<int> frames;          ///< contact frames, in the order of the stacked rows
  std::vector<ContactRowMap> rows;  ///< per contact
  std::vector<int> rowOffset;       ///< first row of contact c in the stacked rows, dim k + 1
  int m = 0;                        ///< number of contact rows

  VecX lambda;  ///< adjoint of the dynamics rows, M⁻¹ (w − J_cᵀ μ), dim nv
  VecX mu;      ///< adjoint of the contact rows, A⁻¹ (ν + J_c M⁻¹ w), dim m
  VecX qdd;     ///< the constrained accelerations q̈, dim nv
  // Blocks of ∇²ψ (see the header comment).
  MatX psi_qq, psi_qv, psi_vv, psi_qa;  ///< nv × nv each (entry (i, j) = ∂²ψ/∂q_i∂v_j, ...)
  MatX psi_qf;                          ///< nv × m: ∂²ψ/∂q_i∂f_j
  MatX K;                               ///< nv × 3 nv: ψ_qa ∂q̈/∂z + ψ_qf ∂f/∂z

  // Per-contact chain scratch (chain positions s root first), each of dimension nv: the bodies
  // (chain), world axes S_s (axis), prefix sums V_{≤s} (Vle), suffix sums V_{>s}, Λ_{>s} (Vgt,
  // Lgt), S_s × 𝒜_{>s} (Xa), the first derivatives in q_s of V, Λ, 𝒜 and [ω; ṗ] (dV, dL, dA,
  // dPd), and the velocity j_s of the contact point under joint s (pointDq).
  std::vector<int> chain;
  std::vector<Vec6> axis, Vle, Vgt, Lgt, Xa, dV, dL, dA, dPd;
  std::vector<Vec3> pointDq;
};

/// The shared core of the contact Hessians: H (3 nv × 3 nv, both triangles) from a solved and
/// differentiated contact-eliminated dynamics, with c2.lambda, c2.mu (the adjoint for the
/// weights, see the header comment) and c2.qdd = q̈ already set. Needs the world-frame
/// kinematics of ddata (oS, oI, oYcrb, oBcrb) and data.oMi at q, v of the first-derivative call
/// (rneaDerivatives or contactDynamicsDerivatives); calls rneaWeightedHessian (d2data) with them
/// at a = q̈, λ. force: the contact forces (dim m, the stacked
/// rows of c2); dqdd_*: nv × nv and df_*: m × nv, the first derivatives of q̈ and f in q, v, τ.
void contactEliminatedWeightedHessian(const Model& model, Data& data, const DerivativeData& ddata,
                                      SecondDerivativeData& d2data, ContactSecondDerivativeData& c2,
                                      const Eigen::Ref<const VecX>& q,
                                      const Eigen::Ref<const VecX>& v,
                                      const Eigen::Ref<const VecX>& force, const MatX& dqdd_dq,
                                      const MatX& dqdd_dv, const MatX& dqdd_dtau, const MatX& df_dq,
                                      const MatX& df_dv, const MatX& df_dtau, Eigen::Ref<MatX> H);

/// H = Σ_k w_k ∂²q̈_k/∂z² + Σ_j ν_j ∂²f_j/∂z² over z = (q, v, τ) of the point-contact dynamics
/// (contactDynamics), exact, into H (3 nv × 3 nv, both triangles; the v–τ and τ–τ blocks are
/// zero). With w = 0 it is the Hessian of νᵀ f alone (e.g. of constraints linear in the contact
/// forces). Calls contactDynamicsDerivatives (data.qdd, cdata.force and cddata hold q̈, f and
/// their first derivatives at this state afterwards) and rneaWeightedHessian (d2data) at a = q̈,
/// λ; c2data.lambda holds wᵀ ∂q̈/∂τ + νᵀ ∂f/∂τ afterwards (dim nv). w: dim nv, nu: dim 3k.
/// Throws std::invalid_argument for wrong dimensions and ContactError like contactDynamics.
void contactDynamicsWeightedHessian(
    const Model& model, Data& data, DerivativeData& ddata, ContactData& cdata,
    ContactDerivativeData& cddata, SecondDerivativeData& d2data,
    ContactSecondDerivativeData& c2data, const Eigen::Ref<const VecX>& q,
    const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
    const Eigen::Ref<const VecX>& w, const Eigen::Ref<const VecX>& nu, Eigen::Ref<MatX> H);

}  // namespace colloco
