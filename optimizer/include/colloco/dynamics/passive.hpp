// Passive joint torques from the URDF's <dynamics damping="d" friction="f"/>.
//
// Per coordinate i (model.damping, model.coulombFriction, model.frictionSmoothingSpeed):
//   τ_p,i(v_i) = −d_i v_i − f_i tanh(v_i / v_s)
// a viscous term and a smoothed Coulomb term. tanh keeps τ_p and its derivatives continuous at
// v = 0, which a gradient-based optimizer needs; |τ_p,i| tends to d_i |v_i| + f_i for |v_i| ≫ v_s.
//   ∂τ_p,i/∂v_i = −d_i − (f_i / v_s) (1 − tanh²(v_i / v_s)),  and τ_p,i does not depend on q or
// on any other coordinate, so ∂τ_p/∂v is diagonal.
// Coordinates with d_i = f_i = 0 (every floating-base coordinate, and every joint of a URDF
// without <dynamics>) are skipped: their entries are left exactly as they were.
//
// Every vector has dimension model.nv; no function allocates.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "colloco/model/model.hpp"

namespace colloco {

/// tau += τ_p(v). v, tau: dim nv.
void addPassiveTorques(const Model& model, const Eigen::Ref<const VecX>& v, Eigen::Ref<VecX> tau);

/// The diagonal of ∂τ_p/∂v at v into dtau_dv (dim nv; 0 where d_i = f_i = 0).
void passiveTorqueDerivative(const Model& model, const Eigen::Ref<const VecX>& v,
                             Eigen::Ref<VecX> dtau_dv);

/// Second-order chain rule for a scalar weighted by λ (dim nv) through τ = τ_a + τ_p(v):
///   Hvv(i, i) += λ_i ∂²τ_p,i/∂v_i² = λ_i 2 (f_i / v_s²) tanh (1 − tanh²) of v_i / v_s
/// (the viscous term is linear; Hvv: nv × nv, the v–v block of a Hessian).
/// Coordinates with d_i = f_i = 0 are left untouched.
void addPassiveTorqueCurvature(const Model& model, const Eigen::Ref<const VecX>& v,
                               const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> Hvv);

/// Chain rule for a quantity y(q, v, τ) evaluated at τ = τ_a + τ_p(v):
///   dy_dv += dy_dtau · diag(∂τ_p/∂v)   (column i of dy_dv gains ∂τ_p,i/∂v_i · column i of dy_dtau)
/// dy_dtau, dy_dv: the same number of rows (any), nv columns. Columns with d_i = f_i = 0 are
/// left untouched.
void addPassiveTorqueChainRule(const Model& model, const Eigen::Ref<const VecX>& v,
                               const Eigen::Ref<const MatX>& dy_dtau, Eigen::Ref<MatX> dy_dv);

/// Second-order chain rule of a scalar φ(q, v, τ) through τ = S u + τ_p(v), S the selection of
/// the actuated joints (u_c drives joint actuated[c]): from the Hessian Hz of φ over (q, v, τ)
/// and its adjoint λ = ∂φ/∂τ to the Hessian over z = (q, v, u),
///   H = Tᵀ Hz T + diag over v of λ_i ∂²τ_p,i/∂v_i²,   T = ∂(q, v, τ)/∂(q, v, u)
/// (identity on q and v; ∂τ/∂v = diag(∂τ_p/∂v), ∂τ/∂u = S). Workspace for one model and one set
/// of actuated joints; apply() does not allocate.
struct ActuatedTorqueChain {
  ActuatedTorqueChain(const Model& model, std::vector<int> actuated);
  /// Hz: 3 nv × 3 nv (blocks q, v, τ), whose v–τ and τ–τ blocks must vanish (as they do for
  /// q̈ and the contact forces, affine in τ with coefficients of q alone; apply() reads neither);
  /// v, lambda: dim nv; H: at least (2 nv + nu) square, its leading (2 nv + nu) block written
  /// (both triangles).
  void apply(const Model& model, const Eigen::Ref<const VecX>& v, const Eigen::Ref<const MatX>& Hz,
             const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> H);

  std::vector<int> actuated;  ///< the joint of each control
  VecX passive;               ///< the diagonal of ∂τ_p/∂v, dim nv
};

}  // namespace colloco
