// Forward dynamics under holonomic point contacts (the paper's J_c, f_c).
//
// Each contact point is a frame whose origin is held with zero acceleration in the world:
//   M q̈ + C v + g = τ + J_cᵀ f_c,   J_c q̈ + J̇_c v = 0,
// with J_c (3k × nv) the stacked world-aligned point Jacobians and f_c (3k) the contact forces in
// world axes, three per point, in the order of the contact set. Method: q̈₀ = M⁻¹(τ − C v − g)
// through CRBA and the tree-sparse LᵀDL factor, then the contact-space inverse inertia
// A = J_c M⁻¹ J_cᵀ (3k × 3k, Cholesky), f_c = −A⁻¹ (J_c q̈₀ + J̇_c v) and q̈ = q̈₀ + M⁻¹ J_cᵀ f_c.
// The constraint rows must be independent (A positive definite), otherwise ContactError.
//
// A contact may instead be a sphere of radius r centred at the frame's origin that rolls without
// slipping on the ground (world z up): the material point at the sphere's bottom, p − r e_z, is
// at rest, ṗ + r e_z × ω = 0, which is the rolling constraint for a flat ground at any instant
// and, differentiated with e_z constant, p̈ + r e_z × ω̇ = 0. Its rows are the frame's
// world-aligned Jacobian rows combined as J_p + r [e_z]× J_ω, its force acts at the bottom point,
// and the sphere's centre moves by r × (rotation) as it rolls instead of being pinned.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "colloco/dynamics/data.hpp"

namespace colloco {

class ContactError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A contact-space inertia J M⁻¹ Jᵀ that is singular at the state evaluated: a numerical
/// failure at that state rather than a bad contact set-up.
class SingularContactError : public ContactError {
 public:
  using ContactError::ContactError;
};

/// The message of a SingularContactError for a singular contact-space inertia J M⁻¹ Jᵀ at the state
/// q (dim nq): "KIND: model NAME (FILE): contact frames 'a', 'b': J M⁻¹ Jᵀ is singular at q =
/// {joint: value, ...}". Builds a string: for the error path only.
std::string singularContactMessage(const std::string& kind, const Model& model,
                                   const std::vector<int>& frames, const Eigen::Ref<const VecX>& q);

/// Workspace for one set of contact frames.
struct ContactData {
  /// rollingRadii: per contact frame, the radius of a rolling sphere centred at its origin, or 0
  /// for a point held at rest (empty: every contact a point).
  ContactData(const Model& model, std::vector<int> contactFrames,
              std::vector<double> rollingRadii = {});

  std::vector<int> frames;      ///< contact frames (their origins are the contact points)
  std::vector<double> rolling;  ///< per contact: rolling sphere radius [m], 0 for a fixed point
  MatX J6;                      ///< 6 × nv scratch: a frame's Jacobian
  MatX J;                       ///< 3k × nv stacked point (or rolling) Jacobians, world axes
  VecX gamma;   ///< 3k, J̇ v: point (or rolling) accelerations at q̈ = 0, world axes
  MatX MinvJt;  ///< nv × 3k, M⁻¹ J_cᵀ
  MatX A;       ///< 3k × 3k, J_c M⁻¹ J_cᵀ, then its Cholesky factor
  VecX force;   ///< 3k, contact forces f_c, world axes
  VecX rhs;     ///< 3k scratch
  VecX zero;    ///< nv zeros
};

/// Constrained accelerations into data.qdd (dim nv) and contact forces into cdata.force (3k).
/// Also fills data.M, data.Mfac (factor of M), data.nle and cdata.J, gamma, MinvJt, A.
void contactDynamics(const Model& model, Data& data, ContactData& cdata,
                     const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                     const Eigen::Ref<const VecX>& tau);

/// The rolling constraint's 3 rows from a frame's 6 world-aligned rows [angular; linear]
/// (six: 6 × n): out (3 × n) = linear + r [e_z]× angular.
template <typename Six, typename Out>
void rollingRows(const Six& six, double r, Out&& out) {
  out.row(0) = six.row(3) - r * six.row(1);
  out.row(1) = six.row(4) + r * six.row(0);
  out.row(2) = six.row(5);
}

}  // namespace colloco
