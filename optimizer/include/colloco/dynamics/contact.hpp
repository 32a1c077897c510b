// Forward dynamics under holonomic point contacts (the paper's J_c, f_c).
//
// Each contact point is a frame whose origin is held with zero acceleration in the world:
//   M q̈ + C v + g = τ + J_cᵀ f_c,   J_c q̈ + J̇_c v = 0,
// with J_c (3k × nv) the stacked world-aligned point Jacobians and f_c (3k) the contact forces in
// world axes, three per point, in the order of the contact set. Method: q̈₀ = M⁻¹(τ − C v − g)
// through CRBA and the tree-sparse LᵀDL factor, then the contact-space inverse inertia
// A = J_c M⁻¹ J_cᵀ (3k × 3k, Cholesky), f_c = −A⁻¹ (J_c q̈₀ + J̇_c v) and q̈ = q̈₀ + M⁻¹ J_cᵀ f_c.
// The constraint rows must be independent (A positive definite), otherwise ContactError.
#pragma once

#include <stdexcept>
#include <vector>

#include "colloco/dynamics/data.hpp"

namespace colloco {

class ContactError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Workspace for one set of contact frames.
struct ContactData {
  ContactData(const Model& model, std::vector<int> contactFrames);

  std::vector<int> frames;  ///< contact frames (their origins are the contact points)
  MatX J;                   ///< 3k × nv stacked point Jacobians, world axes
  VecX gamma;               ///< 3k, J̇ v: point accelerations at q̈ = 0, world axes
  MatX MinvJt;              ///< nv × 3k, M⁻¹ J_cᵀ
  MatX A;                   ///< 3k × 3k, J_c M⁻¹ J_cᵀ, then its Cholesky factor
  VecX force;               ///< 3k, contact forces f_c, world axes
  VecX rhs;                 ///< 3k scratch
  VecX zero;                ///< nv zeros
};

/// Constrained accelerations into data.qdd (dim nv) and contact forces into cdata.force (3k).
/// Also fills data.M, data.Mfac (factor of M), data.nle and cdata.J, gamma, MinvJt, A.
void contactDynamics(const Model& model, Data& data, ContactData& cdata,
                     const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                     const Eigen::Ref<const VecX>& tau);

}  // namespace colloco
