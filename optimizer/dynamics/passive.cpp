#include "colloco/dynamics/passive.hpp"

#include <cmath>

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

}  // namespace colloco
