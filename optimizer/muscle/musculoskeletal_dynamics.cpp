#include "colloco/muscle/musculoskeletal_dynamics.hpp"

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/passive.hpp"

namespace colloco {

MusculoskeletalDynamics::MusculoskeletalDynamics(std::shared_ptr<const Model> model,
                                                 std::shared_ptr<const MuscleModel> muscles)
    : model_(std::move(model)),
      muscles_(std::move(muscles)),
      nv_(model_->nv),
      nm_(muscles_->size()),
      data_(*model_),
      ddata_(*model_),
      md_(*muscles_),
      tau_(VecX::Zero(nv_)),
      d2_(*model_),
      wv_(VecX::Zero(nv_)),
      passive_(VecX::Zero(nv_)),
      hfd_(MatX::Zero(3 * nv_, 3 * nv_)),
      T_(MatX::Zero(nv_, 2 * nv_ + nm_)),
      hT_(MatX::Zero(nv_, 2 * nv_ + nm_)),
      hm_(MatX::Zero(2 * nv_ + nm_, 2 * nv_ + nm_)) {}

void MusculoskeletalDynamics::eval(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                                   VecRef xdot) {
  const auto q = x.head(nv_), v = x.segment(nv_, nv_), gamma = x.tail(nm_);
  muscleTorques(*muscles_, md_, q, v, gamma, false);
  tau_ = md_.torque;
  addPassiveTorques(*model_, v, tau_);
  xdot.head(nv_) = v;
  xdot.segment(nv_, nv_) = aba(*model_, data_, q, v, tau_);
  activationDynamics(*muscles_, u, gamma, xdot.tail(nm_));
}

void MusculoskeletalDynamics::jacobian(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                                       VecRef xdot, MatRef Jx, MatRef Ju, MatRef) {
  const auto q = x.head(nv_), v = x.segment(nv_, nv_), gamma = x.tail(nm_);
  muscleTorques(*muscles_, md_, q, v, gamma, true);
  tau_ = md_.torque;
  addPassiveTorques(*model_, v, tau_);
  abaDerivatives(*model_, data_, ddata_, q, v, tau_);
  xdot.head(nv_) = v;
  xdot.segment(nv_, nv_) = data_.qdd;
  activationDynamics(*muscles_, u, gamma, xdot.tail(nm_));
  Jx.setZero();
  Ju.setZero();
  Jx.block(0, nv_, nv_, nv_).setIdentity();
  // [∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂γ] = [∂ABA/∂q, ∂ABA/∂v, 0] + M⁻¹ [∂τ/∂q, ∂τ/∂v, ∂τ/∂γ]: matrices
  // nv (a few) rows tall, so coefficient loops (Eigen's dynamic-size products go through GEMM)
  const MatX& Minv = ddata_.dqdd_dtau;
  for (int c = 0; c < nv_; ++c) {
    for (int r = 0; r < nv_; ++r) {
      double dq = ddata_.dqdd_dq(r, c), dv = ddata_.dqdd_dv(r, c);
      for (int k = 0; k < nv_; ++k) {
        const double m = Minv(r, k);
        dq += m * md_.dtau_dq(k, c);
        dv += m * md_.dtau_dv(k, c);
      }
      Jx(nv_ + r, c) = dq;
      Jx(nv_ + r, nv_ + c) = dv;
    }
  }
  addPassiveTorqueChainRule(*model_, v, Minv, Jx.block(nv_, nv_, nv_, nv_));
  for (int c = 0; c < nm_; ++c) {
    for (int r = 0; r < nv_; ++r) {
      double dg = 0.0;
      for (int k = 0; k < nv_; ++k) dg += Minv(r, k) * md_.dtau_dgamma(k, c);
      Jx(nv_ + r, 2 * nv_ + c) = dg;
    }
  }
  for (int i = 0; i < nm_; ++i) {
    Jx(2 * nv_ + i, 2 * nv_ + i) = -muscles_->b2;
    Ju(2 * nv_ + i, i) = muscles_->b2 * muscles_->b3;
  }
}

std::vector<int> MusculoskeletalDynamics::hessianDifferenceCoordinates() const {
  std::vector<int> qv(2 * nv_);
  for (int i = 0; i < 2 * nv_; ++i) qv[i] = i;
  return qv;
}

void MusculoskeletalDynamics::addWeightedHessianRest(double, const CVecRef& x, const CVecRef&,
                                                     const CVecRef&, const CVecRef& w,
                                                     const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                                                     const Eigen::Ref<const Eigen::MatrixXd>&,
                                                     MatRef H) {
  // F_i ∝ f_AD(γ_i), q̈ linear in the torques: ∂²q̈/∂γ_i² = ∂q̈/∂γ_i · f_AD''/f_AD'
  for (int i = 0; i < nm_; ++i) {
    const int c = 2 * nv_ + i;
    double d1 = 0.0;
    activationFactor(x[c], muscles_->b1, &d1);
    if (d1 == 0.0) continue;  // γ_i <= 0: f_AD and its derivatives vanish
    const double ratio = activationFactorSecondDerivative(x[c], muscles_->b1) / d1;
    H(c, c) += ratio * w.segment(nv_, nv_).dot(Jx.block(nv_, c, nv_, 1).col(0));
  }
}

void MusculoskeletalDynamics::weightedHessian(double, const CVecRef& x, const CVecRef&,
                                              const CVecRef&, const CVecRef& w,
                                              const Eigen::Ref<const Eigen::MatrixXd>&,
                                              const Eigen::Ref<const Eigen::MatrixXd>&, MatRef H) {
  const int nx = 2 * nv_ + nm_;
  const auto q = x.head(nv_), v = x.segment(nv_, nv_), gamma = x.tail(nm_);
  muscleTorques(*muscles_, md_, q, v, gamma, true);
  tau_ = md_.torque;
  addPassiveTorques(*model_, v, tau_);
  wv_ = w.segment(nv_, nv_);
  forwardDynamicsWeightedHessian(*model_, data_, ddata_, d2_, q, v, tau_, wv_, hfd_);
  // T = ∂(q, v, τ)/∂(q, v, γ) = [I 0 0; 0 I 0; T_τ] with T_τ = [∂τ/∂q, ∂τ/∂v, ∂τ/∂γ] (the
  // torque rows, stored in T_). H_FD's v–τ and τ–τ blocks vanish (q̈ is affine in τ, with a
  // matrix of q alone), so Tᵀ H_FD T needs only the products of H_qτ with T_τ:
  //   H_qq = H_FD,qq + P_q + P_qᵀ, H_qv = H_FD,qv + P_v, H_vv = H_FD,vv, H_qγ = P_γ,
  // P = H_FD,qτ T_τ (nv × nx); the v–γ and γ–γ blocks vanish.
  const int n = nv_;
  T_.block(0, 0, n, n) = md_.dtau_dq;
  T_.block(0, n, n, n) = md_.dtau_dv;
  T_.block(0, 2 * n, n, nm_) = md_.dtau_dgamma;
  passiveTorqueDerivative(*model_, v, passive_);
  for (int i = 0; i < n; ++i) T_(i, n + i) += passive_[i];
  hT_.noalias() = hfd_.block(0, 2 * n, n, n) * T_;
  H.setZero();
  H.topLeftCorner(n, n) = hfd_.topLeftCorner(n, n) + hT_.leftCols(n) + hT_.leftCols(n).transpose();
  H.block(0, n, n, n) = hfd_.block(0, n, n, n) + hT_.middleCols(n, n);
  H.block(n, 0, n, n) = H.block(0, n, n, n).transpose();
  H.block(n, n, n, n) = hfd_.block(n, n, n, n);
  H.block(0, 2 * n, n, nm_) = hT_.rightCols(nm_);
  H.block(2 * n, 0, nm_, n) = hT_.rightCols(nm_).transpose();
  // the torque's own curvature, weighted by λ = M⁻¹ w_v (= wᵀ ∂q̈/∂τ)
  muscleTorqueWeightedHessian(*muscles_, md_, q, v, gamma, d2_.lambda, hm_);
  H.topLeftCorner(nx, nx) += hm_;
  addPassiveTorqueCurvature(*model_, v, d2_.lambda, H.block(nv_, nv_, nv_, nv_));
}

std::vector<std::string> MusculoskeletalDynamics::stateNames() const {
  std::vector<std::string> names = model_->jointName;
  for (const auto& j : model_->jointName) names.push_back(j + "_velocity");
  for (const auto& m : muscles_->muscles) names.push_back(m.name + "_calcium");
  return names;
}

std::vector<std::string> MusculoskeletalDynamics::controlNames() const {
  std::vector<std::string> names;
  for (const auto& m : muscles_->muscles) names.push_back(m.name + "_excitation");
  return names;
}

}  // namespace colloco
