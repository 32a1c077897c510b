// Recursive Newton–Euler inverse dynamics.
#pragma once

#include "colloco/dynamics/data.hpp"

namespace colloco {

/// Generalized forces τ = M(q) a + C(q, v) v + g(q) − Σ Jᵢᵀ fextᵢ into data.tau (dim nv).
/// q, v, a: dim nv. fext: nullptr, or one spatial force per body, acting on that body, expressed
/// in the body's frame (moment about the body frame's origin, angular part first).
/// Also fills data.liMi, oMi, v, ag (acceleration with the gravity offset, body frames) and f
/// (force transmitted by each joint, body frames).
const VecX& rnea(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                 const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a,
                 const std::vector<Vec6>* fext = nullptr);

/// Bias forces C(q, v) v + g(q) into data.nle (dim nv): rnea with a = 0, no external force.
const VecX& nonLinearEffects(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                             const Eigen::Ref<const VecX>& v);

/// Gravity forces g(q) into data.nle (dim nv).
const VecX& gravityForces(const Model& model, Data& data, const Eigen::Ref<const VecX>& q);

/// The spatial force (body frame of `frame`'s body) equivalent to a world-frame force `f` applied
/// at the origin of `frame`. Needs data.oMi.
Vec6 pointForceOnBody(const Model& model, const Data& data, int frame, const Vec3& f);

}  // namespace colloco
