// Torque-driven joint-space dynamics of a rigid multibody model.
//
//   x = [q (nv); v (nv)],  u = τ on the actuated joints (nu = number of actuated joints)
//   ẋ = [v;  aba(q, v, S u + τ_p(v))]     S: nv × nu selection of the actuated joints,
//   τ_p(v) the joints' passive damping and friction torques (colloco/dynamics/passive.hpp)
//
// Exact Jacobian from the analytic ABA derivatives:
//   ∂ẋ/∂x = [0 I; ∂q̈/∂q  ∂q̈/∂v + M⁻¹ diag(∂τ_p/∂v)],   ∂ẋ/∂u = [0; M⁻¹ S].
// Exact second derivatives from forwardDynamicsWeightedHessian, chained through τ = S u + τ_p(v)
// (ActuatedTorqueChain).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/passive.hpp"
#include "colloco/dynamics/second_derivatives.hpp"
#include "colloco/model/model.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco::scenario {

class JointSpaceDynamics : public Dynamics {
 public:
  explicit JointSpaceDynamics(std::shared_ptr<const Model> model);

  int nx() const override { return 2 * model_->nv; }
  int nu() const override { return static_cast<int>(actuated_.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot,
                MatRef Jx, MatRef Ju, MatRef Jp) override;
  /// Exact: Σ_k w_k ∂²ẋ_k/∂z² from forwardDynamicsWeightedHessian over (q, v, τ) at
  /// τ = S u + τ_p(v), chained to z = [x; u] with the passive torques' curvature weighted by
  /// λ = M⁻¹ w_v. The q rows of ẋ = [v; q̈] are linear.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& w, const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                       const Eigen::Ref<const Eigen::MatrixXd>& Ju, MatRef H) override;

  /// Joint names, then "<joint>_velocity".
  std::vector<std::string> stateNames() const;
  /// Names of the actuated joints, in model order ("<joint>_effort").
  std::vector<std::string> controlNames() const;
  /// Model joint index of control i.
  const std::vector<int>& actuatedJoints() const { return actuated_; }
  const Model& model() const { return *model_; }

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> actuated_;
  Data data_;
  DerivativeData ddata_;
  VecX tau_;  ///< nv, S u + τ_p(v)
  // weightedHessian workspace
  SecondDerivativeData d2_;
  VecX wv_;                    ///< nv, the weights of q̈
  MatX hz_;                    ///< 3 nv × 3 nv, Hessian over (q, v, τ)
  ActuatedTorqueChain chain_;  ///< from (q, v, τ) to (x, u)
};

}  // namespace colloco::scenario
