// Exact second derivatives of the dynamics, contracted with a weight vector: the Hessian of the
// weighted inverse dynamics φ = λᵀ τ(q, v, a) and the weighted Hessian of forward dynamics
// Σ_k w_k ∂²q̈_k/∂z² over z = (q, v, τ), the blocks the collocation's exact Lagrangian Hessian
// needs per node.
//
// Method. φ(q, v, a) = Σ_i λ_i S_iᵀ F_i (F_i the force transmitted by joint i) equals
// Σ_i u_iᵀ f_i + Σ_i armature_i λ_i a_i, where f_i = I_i a_i + v_i ×* I_i v_i − fext_i is body
// i's own net force and u_i = Σ_{j ancestor of i or i} S_j λ_j is the velocity body i would have
// with the joint rates λ. A reverse (adjoint) sweep of this sum over the Newton–Euler recursion
// gives the gradient ∇φ in O(n). Its exact derivative in the direction of one coordinate q_j or
// v_j (the forward-mode tangent of the adjoint sweep, derived by hand): turning the subtree of j
// changes, in axes that turn with it, only what the subtree does not carry along, by the same
// three 6-vectors for every body of the subtree; the adjoints' tangents are then linear in those
// through subtree composites of 6×6 matrices, so that each Hessian entry (i, j) with i in the
// subtree of j is a few 6-vector dot products with vectors precomputed per body i, and each
// entry with i an ancestor of j a few more. Cost O(n) 6×6 products plus O(n·d) dot products
// (d the depth of the tree), like the first derivatives (Carpentier & Mansard's pattern). All
// sweep quantities are world-frame spatial vectors about the world origin.
//
// Forward dynamics. Differentiating ID(q, v, FD(q, v, τ)) = τ twice and contracting with λ =
// M⁻¹ w (λ held fixed, M symmetric so λᵀ ∂ID/∂a = wᵀ) gives
//   Σ_k w_k ∂²q̈_k/∂z² = −(∇²φ + Ĉ a_z + a_zᵀ Ĉᵀ),
// with ∇²φ the Hessian of φ in (q, v) at a = q̈ (φ has no a–a block: ID is linear in a),
// Ĉ = ∂²φ/∂z∂a (only its q rows are non-zero: Ĉ_ij = λᵀ ∂M/∂q_i e_j, the block phi_qa) and
// a_z = [∂q̈/∂q, ∂q̈/∂v, M⁻¹] from abaDerivatives.
//
// Every argument q, v, a, tau, lambda, w has dimension model.nv; the outputs are generalized
// quantities (matrices indexed by coordinates). The floating base is six 1-dof joints like the
// others, so no Lie-group terms arise. Armature enters M's diagonal only, hence only the gradient,
// not the Hessian. All functions are allocation-free once the SecondDerivativeData (and the Data,
// DerivativeData) exist.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"

namespace colloco {

/// Workspace and results of the second-derivative algorithms for one Model (create once, reuse).
struct SecondDerivativeData {
  explicit SecondDerivativeData(const Model& model);

  // Results of rneaWeightedHessian: blocks of the Hessian of φ = λᵀ τ(q, v, a), each nv × nv.
  MatX phi_qq;  ///< ∂²φ/∂q∂q (symmetric)
  MatX phi_qv;  ///< ∂²φ/∂q∂v: entry (i, j) = ∂²φ/∂q_i∂v_j
  MatX phi_vv;  ///< ∂²φ/∂v∂v (symmetric; independent of q̈)
  MatX phi_qa;  ///< ∂²φ/∂q∂a: entry (i, j) = λᵀ ∂M/∂q_i e_j (φ_va = φ_aa = 0)
  // Also of rneaWeightedHessian: the gradient of φ, each dim nv.
  VecX phi_q;  ///< ∂φ/∂q = (∂τ/∂q)ᵀ λ
  VecX phi_v;  ///< ∂φ/∂v = (∂τ/∂v)ᵀ λ
  VecX phi_a;  ///< ∂φ/∂a = M λ (armature included)

  // World-frame sweep quantities of body i (spatial vectors about the world origin).
  std::vector<Vec6> S;           ///< joint axis S_i
  std::vector<Vec6> v, a, u;     ///< velocity, acceleration (with gravity), λ-velocity u_i
  std::vector<Vec6> vp, ap, up;  ///< the same of the parent (0, gravity offset, 0 at the root)
  std::vector<Vec6> h, f;        ///< momentum I_i v_i, net force of body i
  std::vector<Vec6> abar, vbar, ubar;  ///< adjoints ∂φ/∂a_i, ∂φ/∂v_i, ∂φ/∂u_i (subtree sums)
  std::vector<Vec6> fa, fv, fu;  ///< S_i ×* of the three adjoints
  /// S_i × a_λ(i) + v_λ(i) × (S_i × v_i), S_i × v_i, S_i × u_i, v_i × S_i
  std::vector<Vec6> sa, sv, su, vxS;
  using Mat63 = Eigen::Matrix<double, 6, 3>;
  std::vector<Mat6> Y, D, F;  ///< composite matrices of subtree i (see the source)
  std::vector<Mat63> B;       ///< the same, left column blocks (the right ones vanish)
  std::vector<Vec6> Qv;       ///< a per-body functional (see the source)
  /// nv × 36: row i = the functionals [Pq Qq Rq Pv Qv Y_i S_i] of body i (see the source)
  RowMatX W;
  MatX phi_vq, phi_aq;  ///< phi_qvᵀ and phi_qaᵀ, as the columns j fill them

  /// Number t of leading coordinates that translate the whole model rigidly (a floating base's
  /// x, y, z): joints 0 … t−1 are prismatic, each the only child of the one before, joint 0 the
  /// root of every body. Under uniform gravity, with fext fixed in the body frames, τ and q̈ do not
  /// depend on q_0 … q_{t−1}, so their rows and columns of φ_qq, their rows of φ_qv and φ_qa,
  /// and their q rows and columns of the forward-dynamics Hessian are exactly zero; those are set
  /// to zero instead of computed. Set by the constructor; setting it to 0 computes them like the
  /// others (then zero to round-off).
  int rootTranslations = 0;

  // forwardDynamicsWeightedHessian workspace.
  VecX lambda;  ///< M⁻¹ w, dim nv
  /// phi_qa · [∂q̈/∂q, ∂q̈/∂v, M⁻¹], nv × 3 nv, the columns of ∂q̈/∂q_c and ∂q̈/∂v_c interleaved
  /// (columns 2c, 2c + 1; those of M⁻¹ from 2 nv on)
  RowMatX K;
  std::vector<const double*> relatedRows;   ///< scratch: rows of K's right factor, dim nv
  std::vector<double> relatedCoefficients;  ///< scratch: their weights from phi_qa, dim nv
};

/// Hessian of the weighted inverse dynamics φ(q, v, a) = λᵀ rnea(q, v, a, fext) with λ held
/// fixed, into d2data.phi_qq, phi_qv, phi_vv and phi_qa (each nv × nv; the a–a and v–a blocks are
/// zero), and its gradient into d2data.phi_q, phi_v, phi_a (dim nv). Exact to round-off.
/// fext: nullptr or one spatial force per body in the body's frame, as in rnea(), held fixed in
/// the body frames. Uses data.liMi, oMi, sinq, cosq as workspace (left at q).
void rneaWeightedHessian(const Model& model, Data& data, SecondDerivativeData& d2data,
                         const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                         const Eigen::Ref<const VecX>& a, const Eigen::Ref<const VecX>& lambda,
                         const std::vector<Vec6>* fext = nullptr);

/// rneaWeightedHessian with the kinematics of a first-derivative call: ddata and data as left by
/// rneaDerivatives, abaDerivatives or contactDynamicsDerivatives at the same q and v (any a and
/// fext), whose placements data.oMi, world axes ddata.oS, world inertias ddata.oI and subtree
/// composites ddata.oYcrb, oBcrb are read instead of recomputed. Same results to round-off; at
/// another q or v the results are wrong.
void rneaWeightedHessian(const Model& model, Data& data, const DerivativeData& ddata,
                         SecondDerivativeData& d2data, const Eigen::Ref<const VecX>& q,
                         const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a,
                         const Eigen::Ref<const VecX>& lambda,
                         const std::vector<Vec6>* fext = nullptr);

/// Weighted Hessian of forward dynamics H = Σ_k w_k ∂²q̈_k/∂z∂z over z = (q, v, τ), into H
/// (3 nv × 3 nv, symmetric to round-off, blocks ordered q, v, τ; the v–τ and τ–τ blocks are
/// zero). q̈ = aba(q, v, τ, fext), fext as in rneaWeightedHessian. Calls abaDerivatives (so data
/// and ddata hold q̈ = data.qdd, M, its factor and ∂q̈/∂(q, v, τ) at this state afterwards) and
/// rneaWeightedHessian at a = q̈, λ = M⁻¹ w (d2data.lambda). Entry (r, c) of H has the units of
/// w·q̈ divided by those of z_r and z_c. Throws std::invalid_argument unless H is 3 nv × 3 nv.
void forwardDynamicsWeightedHessian(const Model& model, Data& data, DerivativeData& ddata,
                                    SecondDerivativeData& d2data, const Eigen::Ref<const VecX>& q,
                                    const Eigen::Ref<const VecX>& v,
                                    const Eigen::Ref<const VecX>& tau,
                                    const Eigen::Ref<const VecX>& w, Eigen::Ref<MatX> H,
                                    const std::vector<Vec6>* fext = nullptr);

}  // namespace colloco
