// First-order dynamics of a muscle-driven skeleton (the paper's kick: 9 states, 5 controls).
//
//   x = [q (nv); v (nv); γ (nm)],  u = muscle excitations (nm), in [0, 1]
//   ẋ = [v;  aba(q, v, τ_muscle(q, v, γ) + τ_p(v));  b2 (b3 u − γ)]
// with τ_p the URDF joints' damping and friction torques (colloco/dynamics/passive.hpp), on top of
// the muscle model's own passive joint torques.
//
// The Jacobian is exact: ∂q̈/∂q = ∂ABA/∂q + M⁻¹ ∂τ/∂q, ∂q̈/∂v = ∂ABA/∂v + M⁻¹ (∂τ/∂v +
// diag(∂τ_p/∂v)), ∂q̈/∂γ = M⁻¹ ∂τ/∂γ, from the analytic ABA derivatives and the muscle model's
// derivatives. The weighted Hessian (weightedHessian) is exact too: the forward dynamics' second
// derivatives in (q, v, τ) (second_derivatives.hpp) chained through τ(q, v, γ), plus the Hessian
// of λᵀτ (λ = M⁻¹ w_v) from the muscle model and the URDF friction.
#pragma once

#include <memory>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/second_derivatives.hpp"
#include "colloco/muscle/muscle.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco {

class MusculoskeletalDynamics : public Dynamics {
 public:
  MusculoskeletalDynamics(std::shared_ptr<const Model> model,
                          std::shared_ptr<const MuscleModel> muscles);

  int nx() const override { return 2 * nv_ + nm_; }
  int nu() const override { return nm_; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot,
                MatRef Jx, MatRef Ju, MatRef Jp) override;
  /// f is linear in u and γ̇ in γ; q̈ = M⁻¹(q)(τ(q, v, γ) − b(q, v)) is differenced along q and v
  /// only: its γγ block is diagonal (each muscle's force depends on its own γ_i through f_AD)
  /// and has the closed form ∂²q̈/∂γ_i² = ∂q̈/∂γ_i · f_AD''(γ_i) / f_AD'(γ_i), from the Jacobian.
  std::vector<int> hessianDifferenceCoordinates() const override;
  void addWeightedHessianRest(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                              const CVecRef& w, const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                              const Eigen::Ref<const Eigen::MatrixXd>& Ju, MatRef H) override;
  bool hasWeightedHessian() const override { return true; }
  /// Exact: with w_v the weights of q̈ and λ = M⁻¹ w_v, T = ∂(q, v, τ)/∂(q, v, γ),
  ///   H_xx = Tᵀ H_FD T + ∇²(λᵀ τ)(q, v, γ),  H_xu = H_uu = 0
  /// (H_FD = Σ w_v,k ∂²q̈_k/∂(q, v, τ)²; γ̇ and the v rows of f are linear).
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& w, const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                       const Eigen::Ref<const Eigen::MatrixXd>& Ju, MatRef H) override;

  /// State names: joint names, then "<joint>_velocity", then "<muscle>_calcium".
  std::vector<std::string> stateNames() const;
  /// Control names: "<muscle>_excitation".
  std::vector<std::string> controlNames() const;

  const Model& model() const { return *model_; }
  const MuscleModel& muscles() const { return *muscles_; }
  /// Muscle quantities of the last eval/jacobian call (forces, lengths, torques).
  const MuscleData& muscleData() const { return md_; }

 private:
  std::shared_ptr<const Model> model_;
  std::shared_ptr<const MuscleModel> muscles_;
  int nv_, nm_;
  Data data_;
  DerivativeData ddata_;
  MuscleData md_;
  VecX tau_;  ///< nv: τ_muscle + τ_p, the torque given to ABA
  // weightedHessian workspace
  SecondDerivativeData d2_;
  VecX wv_, passive_;  ///< nv
  MatX hfd_;           ///< 3 nv square: H_FD
  MatX T_;             ///< nv × nx: the torque rows of ∂(q, v, τ)/∂(q, v, γ)
  MatX hT_;            ///< nv × nx: H_FD,qτ T_
  MatX hm_;            ///< nx square: ∇²(λᵀ τ_muscle)
};

}  // namespace colloco
