// Articulated-body algorithm: forward dynamics in O(n).
#pragma once

#include "colloco/dynamics/data.hpp"

namespace colloco {

/// Accelerations q̈ = M⁻¹ (τ − C v − g + Σ Jᵢᵀ fextᵢ) into data.qdd (dim nv).
/// q, v, tau: dim nv. fext as in rnea (body frames), or nullptr.
/// Also fills data.liMi, oMi, and the world-frame quantities data.oS, ov (velocities) and oa
/// (accelerations with the gravity offset), all at the world origin. It does not fill data.v.
const VecX& aba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                const std::vector<Vec6>* fext = nullptr);

}  // namespace colloco
