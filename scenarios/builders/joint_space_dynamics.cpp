#include "colloco/scenario/joint_space_dynamics.hpp"

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/passive.hpp"
#include "colloco/dynamics/second_derivatives.hpp"

namespace colloco::scenario {

namespace {

std::vector<int> actuatedOf(const Model& model) {
  std::vector<int> a;
  for (int i = 0; i < model.nv; ++i)
    if (model.actuated[i]) a.push_back(i);
  return a;
}

}  // namespace

JointSpaceDynamics::JointSpaceDynamics(std::shared_ptr<const Model> model)
    : model_(std::move(model)),
      actuated_(actuatedOf(*model_)),
      data_(*model_),
      ddata_(*model_),
      tau_(VecX::Zero(model_->nv)),
      d2_(*model_),
      wv_(VecX::Zero(model_->nv)),
      hz_(MatX::Zero(3 * model_->nv, 3 * model_->nv)),
      chain_(*model_, actuated_) {}

void JointSpaceDynamics::weightedHessian(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                                         const CVecRef& w, const Eigen::Ref<const Eigen::MatrixXd>&,
                                         const Eigen::Ref<const Eigen::MatrixXd>&, MatRef H) {
  const int nv = model_->nv;
  tau_.setZero();
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);
  wv_ = w.segment(nv, nv);
  forwardDynamicsWeightedHessian(*model_, data_, ddata_, d2_, x.head(nv), x.segment(nv, nv), tau_,
                                 wv_, hz_);
  // d2_.lambda = M⁻¹ w_v is the adjoint ∂(w_vᵀ q̈)/∂τ
  chain_.apply(*model_, x.segment(nv, nv), hz_, d2_.lambda, H);
}

void JointSpaceDynamics::eval(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                              VecRef xdot) {
  const int nv = model_->nv;
  tau_.setZero();  // τ_p is added: no entry may keep the previous call's value
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);
  xdot.head(nv) = x.segment(nv, nv);
  xdot.tail(nv) = aba(*model_, data_, x.head(nv), x.segment(nv, nv), tau_);
}

void JointSpaceDynamics::jacobian(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                                  VecRef xdot, MatRef Jx, MatRef Ju, MatRef) {
  const int nv = model_->nv;
  tau_.setZero();  // τ_p is added: no entry may keep the previous call's value
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);
  abaDerivatives(*model_, data_, ddata_, x.head(nv), x.segment(nv, nv), tau_);
  xdot.head(nv) = x.segment(nv, nv);
  xdot.tail(nv) = data_.qdd;
  Jx.setZero();
  Jx.block(0, nv, nv, nv).setIdentity();
  Jx.block(nv, 0, nv, nv) = ddata_.dqdd_dq;
  Jx.block(nv, nv, nv, nv) = ddata_.dqdd_dv;
  addPassiveTorqueChainRule(*model_, x.segment(nv, nv), ddata_.dqdd_dtau, Jx.block(nv, nv, nv, nv));
  Ju.setZero();
  for (size_t c = 0; c < actuated_.size(); ++c)
    Ju.block(nv, c, nv, 1) = ddata_.dqdd_dtau.col(actuated_[c]);
}

std::vector<std::string> JointSpaceDynamics::stateNames() const {
  std::vector<std::string> names = model_->jointName;
  for (const auto& j : model_->jointName) names.push_back(j + "_velocity");
  return names;
}

std::vector<std::string> JointSpaceDynamics::controlNames() const {
  std::vector<std::string> names;
  for (int i : actuated_) names.push_back(model_->jointName[i] + "_effort");
  return names;
}

}  // namespace colloco::scenario
