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
    : actuated(std::move(actuatedJoints)),
      T(MatX::Zero(3 * model.nv, 2 * model.nv + static_cast<Eigen::Index>(actuated.size()))),
      HzT(MatX::Zero(3 * model.nv, T.cols())),
      passive(VecX::Zero(model.nv)) {
  for (int i = 0; i < 2 * model.nv; ++i) T(i, i) = 1.0;
  for (size_t c = 0; c < actuated.size(); ++c)
    T(2 * model.nv + actuated[c], 2 * model.nv + static_cast<Eigen::Index>(c)) = 1.0;
}

void ActuatedTorqueChain::apply(const Model& model, const Eigen::Ref<const VecX>& v,
                                const Eigen::Ref<const MatX>& Hz,
                                const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> H) {
  const int nv = model.nv;
  const Eigen::Index nz = T.cols();
  passiveTorqueDerivative(model, v, passive);
  for (int i = 0; i < nv; ++i) T(2 * nv + i, nv + i) = passive[i];
  HzT.noalias() = Hz * T;
  H.topLeftCorner(nz, nz).noalias() = T.transpose() * HzT;
  addPassiveTorqueCurvature(model, v, lambda, H.block(nv, nv, nv, nv));
}

}  // namespace colloco
