// Flat-foot contact of a humanoid: the sole frame held rigidly on the ground (a 6-D contact).
//
// Point contacts at the sole corners cannot describe a flat foot with contactDynamics(): three or
// four points give 9 or 12 rows on a 6-dof body (J M⁻¹ Jᵀ singular), two points leave the roll
// about the heel–toe line free. So the stance sole frame s is constrained in full:
//   M q̈ + C v + g = τ + J_sᵀ w,   J_s q̈ + J̇_s v = 0   (ω̇_s = 0, p̈_s = 0),
// J_s (6 × nv) the world-aligned frame Jacobian (angular rows first) and w = [n; f] the contact
// wrench at the sole origin, world axes. Its derivatives follow by differentiating the KKT
// system at the solution, as contactDynamicsDerivatives() does for points, with the wrench held
// fixed in world axes. The centre of pressure p_cop = p_s + (−n_y, n_x)/f_z (sole axes) lies in
// the sole rectangle exactly when four non-negative corner forces produce the wrench's normal
// part, so the wrench constraints below are the corners' unilateral condition.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/legged/contact_phase.hpp"
#include "colloco/model/model.hpp"
#include "colloco/ocp/constraints.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco::humanoid {

using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Workspace and results of the sole-contact dynamics for one contact frame (create once).
struct SoleContactData {
  SoleContactData(const Model& model, int soleFrame);

  int frame = -1;  ///< contact frame (sole centre, on the sole surface)
  int body = -1;   ///< body carrying it
  MatX J;          ///< 6 × nv world-aligned frame Jacobian [J_ω; J_p]
  Vec6 gamma;      ///< J̇ v: frame classical acceleration at q̈ = 0
  MatX MinvJt;     ///< nv × 6
  Mat6 A;          ///< J M⁻¹ Jᵀ
  Eigen::LLT<Mat6> llt;
  Vec6 wrench;  ///< w = [n; f] at the sole origin, world axes [N·m; N]
  VecX qdd;     ///< nv, constrained accelerations
  VecX zero;    ///< nv zeros

  // results of soleContactDerivatives, each nv (or 6) × nv
  MatX dqdd_dq, dqdd_dv, dqdd_dtau;
  MatX dw_dq, dw_dv, dw_dtau;
  // scratch
  MatX dacc_dq, dacc_dv, frameDa;  ///< 6 × nv
  MatX Y;                          ///< nv × 3 nv: M⁻¹ [−∂τ/∂q, −∂τ/∂v, I]
  MatX coupling;                   ///< 6 × 3 nv
  std::vector<Vec6> fext;          ///< the wrench as a body-frame spatial force
};

/// q̈ (into sd.qdd and data.qdd) and the wrench sd.wrench under the 6-D sole contact.
/// q, v, tau: dim nv. Throws ContactError when J M⁻¹ Jᵀ is singular.
void soleContactDynamics(const Model& model, Data& data, SoleContactData& sd,
                         const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                         const Eigen::Ref<const VecX>& tau);

/// soleContactDynamics() and the exact derivatives of q̈ and w with respect to q, v, τ.
void soleContactDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                            SoleContactData& sd, const Eigen::Ref<const VecX>& q,
                            const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau);

/// ẋ = [v; q̈(q, v, S u)] with the stance sole held (S: selection of the actuated joints; the
/// state layout and Jacobians of legged::ContactEliminatedDynamics).
class SolePhaseDynamics : public legged::ContactEliminatedDynamics {
 public:
  SolePhaseDynamics(std::shared_ptr<const Model> model, int soleFrame);
  /// Wrench w = [n; f] of the last eval()/jacobian() call at the sole origin, world axes.
  const Vec6& wrench() const { return sd_.wrench; }

 private:
  Accelerations accelerations(const CVecRef& q, const CVecRef& v, const VecX& tau,
                              bool derivatives) override;

  SoleContactData sd_;
};

/// Sole dimensions and friction for the wrench constraint.
struct SoleLimits {
  double length = 0.11;             ///< sole extent along its x axis [m]
  double width = 0.06;              ///< along its y axis [m]
  double copMargin = 0.005;         ///< the CoP stays this far inside the edges [m]
  double friction = 0.5;            ///< μ of the linearized pyramid |f_x|, |f_y| ≤ μ f_z
  double torsionalFriction = 0.01;  ///< |n_z| ≤ this · f_z [m]
  double minNormalForce = 1.0;      ///< f_z ≥ this [N]
};

/// Unilateral, friction and centre-of-pressure conditions on the eliminated wrench, 11 rows ≥ 0:
///   f_z − f_min;  μ f_z ∓ f_x;  μ f_z ∓ f_y;  (W/2 − m) f_z ∓ n'_x;  (L/2 − m) f_z ∓ n'_y;
///   c_t f_z ∓ n_z,   with n' = R_sᵀ n the moment in sole axes (|n'_x| ≤ (W/2) f_z ⇔ |cop_y| ≤
///   W/2).
class SoleWrenchConstraint : public PointConstraint {
 public:
  SoleWrenchConstraint(std::shared_ptr<const Model> model, int soleFrame, SoleLimits limits);
  int size() const override { return 11; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "sole_wrench"; }
  const Vec6& wrench() const { return sd_.wrench; }
  /// Centre of pressure of the last evaluation in sole axes relative to its centre [m].
  Eigen::Vector2d centerOfPressure() const;

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> actuated_;
  SoleLimits lim_;
  Data data_;
  DerivativeData ddata_;
  SoleContactData sd_;
  VecX tau_;
  Eigen::Matrix3d R_;             ///< sole orientation of the last evaluation
  MatX dw_dq_, dw_dv_, dw_dtau_;  ///< 6 × nv: derivatives of [n'; f] (moment in sole axes)
  Eigen::Matrix<double, 3, Eigen::Dynamic> dn_dq_;  ///< 3 × nv scratch
};

/// Sole flat on the ground: g = [z_s; R_s(2,0); R_s(2,1)] (height of the sole origin, and the z
/// components of the sole's x and y axes). Bounds 0 (equality) by default.
class SoleOnGroundConstraint : public PointConstraint {
 public:
  SoleOnGroundConstraint(std::shared_ptr<const Model> model, int soleFrame);
  int size() const override { return 3; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "sole_on_ground"; }

 private:
  std::shared_ptr<const Model> model_;
  int frame_;
  Data data_;
  MatX J_;  ///< 6 × nv
};

/// The sole's world-aligned spatial velocity [ω; ṗ] (6 rows), bounds 0 (at rest).
class SoleVelocityConstraint : public PointConstraint {
 public:
  SoleVelocityConstraint(std::shared_ptr<const Model> model, int soleFrame);
  int size() const override { return 6; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "sole_velocity"; }

 private:
  std::shared_ptr<const Model> model_;
  int frame_;
  Data data_;
  DerivativeData ddata_;
  MatX dvdq_, dvdv_;
  VecX zero_;
};

/// Lateral foot separation g = y_left − y_right (world y of the two sole origins), g ≥ minimum:
/// the feet never cross or collide (with sole width W, a minimum > W leaves a gap).
class FootSeparationConstraint : public PointConstraint {
 public:
  FootSeparationConstraint(std::shared_ptr<const Model> model, int leftSole, int rightSole,
                           double minimum);
  int size() const override { return 1; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "foot_separation"; }

 private:
  std::shared_ptr<const Model> model_;
  int left_, right_;
  Data data_;
  MatX Jl_, Jr_;
};

}  // namespace colloco::humanoid
