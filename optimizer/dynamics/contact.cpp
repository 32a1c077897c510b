#include "colloco/dynamics/contact.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <string>

#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"

namespace colloco {

std::string singularContactMessage(const std::string& kind, const Model& model,
                                   const std::vector<int>& frames,
                                   const Eigen::Ref<const VecX>& q) {
  std::string m = kind + ": model " + model.name;
  if (!model.sourceFile.empty()) m += " (" + model.sourceFile + ")";
  m += ": contact frame" + std::string(frames.size() == 1 ? " " : "s ");
  for (size_t c = 0; c < frames.size(); ++c) {
    const int f = frames[c];
    m += (c ? ", '" : "'") +
         (f >= 0 && f < static_cast<int>(model.frames.size()) ? model.frames[f].name
                                                              : std::to_string(f)) +
         "'";
  }
  m += ": J M⁻¹ Jᵀ is singular (the contact constraints are not independent) at q = {";
  for (int i = 0; i < q.size() && i < static_cast<int>(model.jointName.size()); ++i) {
    char value[32];
    std::snprintf(value, sizeof(value), "%.6g", q[i]);
    m += (i ? ", " : "") + model.jointName[i] + ": " + value;
  }
  return m + "}";
}

ContactData::ContactData(const Model& model, std::vector<int> contactFrames,
                         std::vector<double> rollingRadii)
    : frames(std::move(contactFrames)), rolling(std::move(rollingRadii)) {
  const int k = static_cast<int>(frames.size());
  if (rolling.empty()) rolling.assign(frames.size(), 0.0);
  if (rolling.size() != frames.size())
    throw ContactError("rolling radii: " + std::to_string(rolling.size()) + " for " +
                       std::to_string(frames.size()) + " contact frames");
  for (double r : rolling)
    if (!(r >= 0.0) || !std::isfinite(r))
      throw ContactError("a rolling radius must be finite and >= 0");
  for (int f : frames) {
    if (f < 0 || f >= static_cast<int>(model.frames.size())) {
      throw ContactError("contact frame index " + std::to_string(f) + " is out of range");
    }
    if (model.frames[f].body < 0) {
      throw ContactError("contact frame '" + model.frames[f].name +
                         "' is fixed to the world and cannot be a contact");
    }
  }
  J6 = MatX::Zero(6, model.nv);
  J = MatX::Zero(3 * k, model.nv);
  gamma = VecX::Zero(3 * k);
  MinvJt = MatX::Zero(model.nv, 3 * k);
  A = MatX::Zero(3 * k, 3 * k);
  force = VecX::Zero(3 * k);
  rhs = VecX::Zero(3 * k);
  zero = VecX::Zero(model.nv);
}

void contactDynamics(const Model& model, Data& data, ContactData& cdata,
                     const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                     const Eigen::Ref<const VecX>& tau) {
  const int k = static_cast<int>(cdata.frames.size());
  // unconstrained accelerations q̈₀ = M⁻¹ (τ − nle)
  crba(model, data, q);
  choleskyFactor(model, data);
  forwardKinematics(model, data, q, v, cdata.zero);  // data.a: accelerations at q̈ = 0
  nonLinearEffects(model, data, q, v);
  data.qdd = tau - data.nle;
  choleskySolve(model, data, data.qdd);
  if (k == 0) return;
  // contact Jacobian and J̇ v
  for (int c = 0; c < k; ++c) {
    const int frame = cdata.frames[c];
    const double r = cdata.rolling[c];
    const Vec6 a0 = frameClassicalAcceleration(model, data, frame);
    if (r == 0.0) {
      framePointJacobian(model, data, frame, cdata.J.middleRows(3 * c, 3));
      cdata.gamma.segment<3>(3 * c) = a0.tail<3>();
    } else {
      frameJacobian(model, data, frame, cdata.J6);
      rollingRows(cdata.J6, r, cdata.J.middleRows(3 * c, 3));
      cdata.gamma.segment<3>(3 * c) = a0.tail<3>() + r * Vec3::UnitZ().cross(a0.head<3>());
    }
  }
  // A = J M⁻¹ Jᵀ, f = −A⁻¹ (J q̈₀ + J̇ v), q̈ = q̈₀ + M⁻¹ Jᵀ f
  cdata.MinvJt = cdata.J.transpose();
  choleskySolveColumns(model, data, cdata.MinvJt);
  cdata.A.noalias() = cdata.J * cdata.MinvJt;
  Eigen::LLT<Eigen::Ref<MatX>> llt(cdata.A);
  if (llt.info() != Eigen::Success) {
    throw SingularContactError(singularContactMessage("point contact", model, cdata.frames, q));
  }
  cdata.rhs = -cdata.gamma;
  cdata.rhs.noalias() -= cdata.J * data.qdd;
  llt.solveInPlace(cdata.rhs);
  cdata.force = cdata.rhs;
  data.qdd.noalias() += cdata.MinvJt * cdata.force;
}

}  // namespace colloco
