#include "colloco/dynamics/passive.hpp"

#include <cmath>
#include <utility>

namespace colloco {

namespace {

bool passive(const Model& model, int i) {
  return model.damping[i] != 0.0 || model.coulombFriction[i] != 0.0;
}

double derivative(const Model& model, int i, double v) {
  const double th = std::tanh(v / model.frictionSmoothingSpeed);
  return -model.damping[i] -
         model.coulombFriction[i] / model.frictionSmoothingSpeed * (1.0 - th * th);
}

}  // namespace

void addPassiveTorques(const Model& model, const Eigen::Ref<const VecX>& v, Eigen::Ref<VecX> tau) {
  for (int i = 0; i < model.nv; ++i) {
    if (!passive(model, i)) continue;
    tau[i] += -model.damping[i] * v[i] -
              model.coulombFriction[i] * std::tanh(v[i] / model.frictionSmoothingSpeed);
  }
}

void passiveTorqueDerivative(const Model& model, const Eigen::Ref<const VecX>& v,
                             Eigen::Ref<VecX> dtau_dv) {
  for (int i = 0; i < model.nv; ++i)
    dtau_dv[i] = passive(model, i) ? derivative(model, i, v[i]) : 0.0;
}

void addPassiveTorqueCurvature(const Model& model, const Eigen::Ref<const VecX>& v,
                               const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> Hvv) {
  for (int i = 0; i < model.nv; ++i) {
    if (!passive(model, i)) continue;
    const double vs = model.frictionSmoothingSpeed;
    const double th = std::tanh(v[i] / vs);
    Hvv(i, i) += lambda[i] * 2.0 * model.coulombFriction[i] / (vs * vs) * th * (1.0 - th * th);
  }
}

void addPassiveTorqueChainRule(const Model& model, const Eigen::Ref<const VecX>& v,
                               const Eigen::Ref<const MatX>& dy_dtau, Eigen::Ref<MatX> dy_dv) {
  for (int i = 0; i < model.nv; ++i) {
    if (!passive(model, i)) continue;
    dy_dv.col(i) += derivative(model, i, v[i]) * dy_dtau.col(i);
  }
}

ActuatedTorqueChain::ActuatedTorqueChain(const Model& model, std::vector<int> actuatedJoints)
    : actuated(std::move(actuatedJoints)), passive(VecX::Zero(model.nv)) {}

void ActuatedTorqueChain::apply(const Model& model, const Eigen::Ref<const VecX>& v,
                                const Eigen::Ref<const MatX>& Hz,
                                const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> H) {
  const int nv = model.nv, nu = static_cast<int>(actuated.size());
  passiveTorqueDerivative(model, v, passive);
  auto out = H.topLeftCorner(2 * nv + nu, 2 * nv + nu);
  out.setZero();
  // T = [I 0 0; 0 I 0; 0 D S] (D = diag(∂τ_p/∂v)) and Hz's v–τ and τ–τ blocks zero:
  //   H_qq = Hz_qq, H_qv = Hz_qv + Hz_qτ D, H_vv = Hz_vv, H_qu = Hz_qτ S, H_vu = H_uu = 0
  out.topLeftCorner(nv, nv) = Hz.topLeftCorner(nv, nv);
  out.block(0, nv, nv, nv) = Hz.block(0, nv, nv, nv);
  for (int i = 0; i < nv; ++i)
    if (passive[i] != 0.0)
      out.block(0, nv + i, nv, 1) += passive[i] * Hz.block(0, 2 * nv + i, nv, 1);
  out.block(nv, 0, nv, nv) = out.block(0, nv, nv, nv).transpose();
  out.block(nv, nv, nv, nv) = Hz.block(nv, nv, nv, nv);
  for (int c = 0; c < nu; ++c) {
    out.block(0, 2 * nv + c, nv, 1) = Hz.block(0, 2 * nv + actuated[c], nv, 1);
    out.block(2 * nv + c, 0, 1, nv) = out.block(0, 2 * nv + c, nv, 1).transpose();
  }
  // the passive torques' own curvature, weighted by λ = ∂φ/∂τ
  addPassiveTorqueCurvature(model, v, lambda, out.block(nv, nv, nv, nv));
}

}  // namespace colloco
