// Exact first derivatives of the dynamics: RNEA, ABA (forward dynamics), contact dynamics, frame
// kinematics and the centre of mass.
//
// Method (after Carpentier & Mansard 2018, "Analytical derivatives of rigid body dynamics
// algorithms", RSS): a forward pass computes, in the world frame, the joint axes S_j, velocities
// v_i and accelerations a_i of every body; a backward pass accumulates subtree sums (composite
// inertia, a composite "velocity-product" matrix and the transmitted force) from which every
// entry of ∂τ/∂q and ∂τ/∂v with i an ancestor of j or j an ancestor of i follows by two 6-vector
// dot products; the other entries are structurally zero. What does not depend on the
// accelerations (M, ∂τ/∂v, the bias) comes from one pass pair, ∂τ/∂q from a second, lighter one,
// so that forward dynamics solves q̈ in between. Cost O(n·d), d the depth of the tree.
// Forward dynamics: ∂q̈/∂x = −M⁻¹ ∂τ/∂x at a = q̈ and ∂q̈/∂τ = M⁻¹, all three solved at once, row
// by row, with the tree-sparse LᵀDL factor of M (O(n²·d)).
//
// Every argument q, v, a, tau has dimension model.nv. Matrices are nv columns wide, rows indexed
// like the output (nv for generalized quantities). Frame and centre-of-mass quantities are
// world-aligned: world axes, referred to the frame's origin (Pinocchio's LOCAL_WORLD_ALIGNED),
// angular rows first.
//
// All functions are allocation-free once the DerivativeData (and ContactDerivativeData) exist.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/data.hpp"

namespace colloco {

using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Workspace and results of the derivative algorithms for one Model (create once, reuse).
struct DerivativeData {
  explicit DerivativeData(const Model& model);

  // World-frame kinematics of every body (kinematicsDerivatives, rneaDerivatives, ...).
  std::vector<Vec6> oS;  ///< joint axis S_i in the world frame (motion about the world origin)
  std::vector<Vec6> ov;  ///< spatial velocity of body i, world frame
  std::vector<Vec6> oa;  ///< spatial acceleration of body i, world frame, without gravity
  std::vector<Vec6> dv;  ///< v_λ(i) × S_i: ∂v/∂q_i of the subtree beyond the rigid rotation
  std::vector<Vec6> da;  ///< (a_λ(i) + a_g) × S_i + v_λ(i) × dv_i, the same for accelerations

  // RNEA derivative workspace (world frame).
  std::vector<Inertia> oI;  ///< inertia of body i, world frame
  std::vector<Mat6> oYcrb;  ///< composite inertia of subtree i
  std::vector<Mat6> oBcrb;  ///< composite of B_k = (v_k×*) I_k − I_k (v_k×) + [I_k v_k]^f
  std::vector<Vec6> oa0;    ///< spatial acceleration of body i at a = 0, world, no gravity
  std::vector<Vec6> oF0;    ///< subtree force at a = 0 (gravity, velocity products, −fext)
  std::vector<Vec6> oF;     ///< force transmitted by joint i (subtree sum), about world origin
  std::vector<Vec6> YS;     ///< Ycrb_i S_i
  std::vector<Vec6> BtS;    ///< Bcrb_iᵀ S_i
  VecX bias;                ///< scratch: τ at a = 0, dim nv

  // Results of rneaDerivatives (and of abaDerivatives / contactDynamicsDerivatives, which call it).
  MatX dtau_dq;  ///< ∂τ/∂q, nv × nv
  MatX dtau_dv;  ///< ∂τ/∂v, nv × nv
  // ∂τ/∂a is the mass matrix: rneaDerivatives writes it into data.M (both triangles).

  // Results of abaDerivatives.
  MatX dqdd_dq;    ///< ∂q̈/∂q, nv × nv
  MatX dqdd_dv;    ///< ∂q̈/∂v, nv × nv
  MatX dqdd_dtau;  ///< ∂q̈/∂τ = M⁻¹, nv × nv (symmetric)

  /// nv × 3 nv: right-hand sides of M X = B, solved row-wise in place. After abaDerivatives it
  /// holds M⁻¹ [−∂τ/∂q, −∂τ/∂v, I] with the first two blocks' columns interleaved (column 2c is
  /// ∂q̈/∂q_c, 2c + 1 is ∂q̈/∂v_c, 2 nv + c is M⁻¹ e_c); forwardDynamicsWeightedHessian reads it.
  RowMatX rhs;
  std::vector<int> ancestorRows;      ///< scratch for the solve, dim nv
  VecX ancestorCoefficients;          ///< scratch for the solve, dim nv
  std::vector<Vec3> momentumSubtree;  ///< scratch: linear momentum of subtree i, world
};

/// Partial derivatives of inverse dynamics τ = rnea(q, v, a, fext) into ddata.dtau_dq and
/// ddata.dtau_dv (nv × nv), and ∂τ/∂a = M(q) into data.M (nv × nv, both triangles).
/// fext: nullptr or one spatial force per body in the body's frame, as in rnea(); the forces are
/// held fixed in their body frames (they turn with the body when q changes).
/// Also fills data.tau (= τ), data.liMi, data.oMi and the world-frame kinematics of ddata
/// (oS, ov, oa with a as the accelerations, dv, da).
void rneaDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                     const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                     const Eigen::Ref<const VecX>& a, const std::vector<Vec6>* fext = nullptr);

/// Forward dynamics q̈ (the same as aba(q, v, τ, fext), here solved as q̈ = M⁻¹ (τ − τ(a = 0))
/// with the LᵀDL factor) into data.qdd and its partial derivatives into
/// ddata.dqdd_dq = −M⁻¹ ∂τ/∂q|_{a=q̈}, ddata.dqdd_dv = −M⁻¹ ∂τ/∂v and
/// ddata.dqdd_dtau = M⁻¹ (each nv × nv). fext as in rneaDerivatives (fixed in body frames).
/// Also fills everything rneaDerivatives fills (at a = q̈), data.M and its factor data.Mfac.
void abaDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                    const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                    const Eigen::Ref<const VecX>& tau, const std::vector<Vec6>* fext = nullptr);

/// World-frame kinematics needed by the frame and centre-of-mass derivatives below: data.liMi,
/// data.oMi and ddata.oS, ov, oa (accelerations a, no gravity), dv, da. O(n).
void kinematicsDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                           const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                           const Eigen::Ref<const VecX>& a);

// Frame position: ∂p/∂q of a frame origin is framePointJacobian() (kinematics.hpp), and the
// orientation's is the angular rows of frameJacobian().

/// Derivatives of the world-aligned velocity [ω; ṗ] of `frame`'s origin (frameVelocity()):
/// dv_dq = ∂[ω; ṗ]/∂q and dv_dv = ∂[ω; ṗ]/∂v = frameJacobian(), each 6 × nv, angular rows first.
/// Needs kinematicsDerivatives (or rneaDerivatives / abaDerivatives) at the same q, v.
void frameVelocityDerivatives(const Model& model, const Data& data, const DerivativeData& ddata,
                              int frame, Eigen::Ref<MatX> dv_dq, Eigen::Ref<MatX> dv_dv);

/// Derivatives of the world-aligned classical acceleration [ω̇; p̈] of `frame`'s origin
/// (frameClassicalAcceleration()): da_dq = ∂/∂q, da_dv = ∂/∂v and da_da = ∂/∂a = frameJacobian(),
/// each 6 × nv, angular rows first. Needs kinematicsDerivatives with the same q, v, a (or
/// rneaDerivatives with a, or abaDerivatives, where a = q̈).
void frameAccelerationDerivatives(const Model& model, const Data& data, const DerivativeData& ddata,
                                  int frame, Eigen::Ref<MatX> da_dq, Eigen::Ref<MatX> da_dv,
                                  Eigen::Ref<MatX> da_da);

/// Derivatives of the centre-of-mass velocity ċ = Jcom(q) v (world): dcv_dq = ∂ċ/∂q and
/// dcv_dv = ∂ċ/∂v = Jcom (each 3 × nv); ∂c/∂q is Jcom as well (centerOfMassJacobian()).
/// Needs kinematicsDerivatives at the same q, v. Also fills data.com, data.mass and the subtree
/// centres of mass of data.
void centerOfMassVelocityDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                                     Eigen::Ref<MatX> dcv_dq, Eigen::Ref<MatX> dcv_dv);

/// Workspace and results of contactDynamicsDerivatives for one contact set (k points).
struct ContactDerivativeData {
  ContactDerivativeData(const Model& model, const ContactData& cdata);

  MatX dqdd_dq, dqdd_dv, dqdd_dtau;  ///< ∂q̈/∂(q, v, τ), each nv × nv
  MatX df_dq, df_dv, df_dtau;        ///< ∂f_c/∂(q, v, τ), each 3k × nv (world axes)

  MatX dacc_dq, dacc_dv;  ///< 3k × nv: ∂(J q̈ + J̇ v)/∂(q, v) at fixed q̈, world axes
  MatX frameDq, frameDv, frameDa;  ///< 6 × nv scratch
  MatX coupling;                   ///< 3k × 3nv scratch: contact-space right-hand sides
  std::vector<Vec6> fext;          ///< contact forces as body-frame spatial forces
};

/// Constrained forward dynamics (contactDynamics(): q̈ into data.qdd, f_c into cdata.force) and
/// their derivatives with respect to q, v and τ into cddata, by differentiating the KKT system
///   M q̈ − J_cᵀ f_c = τ − C v − g,   J_c q̈ + J̇_c v = 0
/// at the solution: [M −J_cᵀ; J_c 0] [dq̈; df] = −[∂τ_rnea/∂x; ∂(J_c q̈ + J̇_c v)/∂x] for
/// x = q, v (τ_rnea with the contact forces as external forces held fixed in world axes), and
/// [I; 0] for x = τ. Also fills what contactDynamics and rneaDerivatives (at a = q̈) fill;
/// ddata.dtau_dq then holds ∂τ_rnea/∂q with the contact forces fixed in world axes.
/// Throws ContactError like contactDynamics.
void contactDynamicsDerivatives(const Model& model, Data& data, ContactData& cdata,
                                DerivativeData& ddata, ContactDerivativeData& cddata,
                                const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                                const Eigen::Ref<const VecX>& tau);

}  // namespace colloco
