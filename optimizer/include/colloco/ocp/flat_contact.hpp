// Flat contact: a frame held rigidly on the ground, a 6-D contact (e.g. a flat foot, a hand
// flat on a surface), with the contact wrench eliminated, and the constraints of such a contact.
//
// Point contacts at the corners of a flat contact patch cannot describe it with
// contactDynamics(): three or four points give 9 or 12 rows on a 6-dof body (J M⁻¹ Jᵀ singular),
// two points leave the roll about their line free. So the contact frame s is constrained in full:
//   M q̈ + C v + g = τ + J_sᵀ w,   J_s q̈ + J̇_s v = 0   (ω̇_s = 0, p̈_s = 0),
// J_s (6 × nv) the world-aligned frame Jacobian (angular rows first) and w = [n; f] the contact
// wrench at the frame origin, world axes. Its derivatives follow by differentiating the KKT
// system at the solution, as contactDynamicsDerivatives() does for points, with the wrench held
// fixed in world axes. Several frames can be held at once (e.g. both soles in a double support):
// J_s and J̇_s v stack 6 rows per frame, w stacks the k wrenches (6k), and J M⁻¹ Jᵀ is 6k × 6k,
// regular as long as the frames' Jacobians are independent (12 rows on an 18-dof biped with
// legs that are not stretched). The frame's x-y plane is the contact surface (z its normal,
// pointing away from the ground); the centre of pressure p_cop = p_s + (−n_y, n_x)/f_z (frame axes)
// lies in a rectangular patch exactly when four non-negative corner forces produce the wrench's
// normal part, so the wrench constraints below are the corners' unilateral condition. World z is
// the ground normal.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "colloco/dynamics/contact_second_derivatives.hpp"
#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/kinematic_second_derivatives.hpp"
#include "colloco/dynamics/second_derivatives.hpp"
#include "colloco/dynamics/spatial.hpp"
#include "colloco/model/model.hpp"
#include "colloco/ocp/constraints.hpp"
#include "colloco/ocp/contact_phase.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco {

/// Workspace and results of the flat-contact dynamics for k ≥ 1 contact frames held flat at
/// once (e.g. both soles in a double support; create once, the sizes are fixed here). Per-frame
/// quantities are stacked 6 rows per frame in the order of `frames`. Throws ContactError when a
/// frame is not a frame on a moving body or the list is empty.
struct FlatContactData {
  FlatContactData(const Model& model, std::vector<int> contactFrames);
  /// One contact frame.
  FlatContactData(const Model& model, int contactFrame);

  std::vector<int> frames;  ///< contact frames (centres of the patches, on the contact surface)
  std::vector<int> bodies;  ///< the body carrying each frame
  int k = 0;                ///< number of contacts
  MatX J;                   ///< 6k × nv: each frame's world-aligned Jacobian [J_ω; J_p]
  VecX gamma;               ///< 6k: J̇ v, each frame's classical acceleration at q̈ = 0
  MatX MinvJt;              ///< nv × 6k
  MatX A;                   ///< 6k × 6k: J M⁻¹ Jᵀ
  Eigen::LLT<MatX> llt;
  VecX wrench;  ///< 6k: w_i = [n_i; f_i] at contact frame i's origin, world axes [N·m; N]
  VecX qdd;     ///< nv, constrained accelerations
  VecX zero;    ///< nv zeros

  // results of flatContactDerivatives: dqdd_*: nv × nv; dw_*: 6k × nv (rows as in `wrench`)
  MatX dqdd_dq, dqdd_dv, dqdd_dtau;
  MatX dw_dq, dw_dv, dw_dtau;
  // scratch
  MatX dacc_dq, dacc_dv, frameDa;  ///< 6 × nv (one frame at a time)
  MatX Y;                          ///< nv × 3 nv: M⁻¹ [−∂τ/∂q, −∂τ/∂v, I]
  MatX coupling;                   ///< 6k × 3 nv
  std::vector<Vec6> fext;          ///< the wrenches as body-frame spatial forces

  /// Wrench of contact i (0 ≤ i < k): [n_i; f_i], world axes.
  Eigen::VectorBlock<const VecX, 6> wrenchOf(int i) const { return wrench.segment<6>(6 * i); }
};

/// q̈ (into sd.qdd and data.qdd) and the wrenches sd.wrench (6k) under the 6-D contacts of
/// sd.frames: M q̈ + C v + g = τ + Σ_i J_iᵀ w_i, J_i q̈ + J̇_i v = 0 for every contact i.
/// q, v, tau: dim nv. Throws ContactError when J M⁻¹ Jᵀ (6k × 6k) is singular (e.g. a frame
/// listed twice, or contacts that together constrain more than the model can move): a Cholesky
/// factor that fails or has a pivot L_ii² below 1e-12 of the largest.
void flatContactDynamics(const Model& model, Data& data, FlatContactData& sd,
                         const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                         const Eigen::Ref<const VecX>& tau);

/// flatContactDynamics() and the exact derivatives of q̈ and of the wrenches with respect to q,
/// v, τ (into sd.dqdd_dq, sd.dqdd_dv, sd.dqdd_dtau: nv × nv; sd.dw_dq, sd.dw_dv, sd.dw_dtau:
/// 6k × nv), each wrench held fixed in world axes.
void flatContactDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                            FlatContactData& sd, const Eigen::Ref<const VecX>& q,
                            const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau);

/// The workspace of flatContactWeightedHessian for the contact set of sd (six rows per frame,
/// ContactRowMap::flat).
ContactSecondDerivativeData flatContactSecondDerivativeData(const Model& model,
                                                            const FlatContactData& sd);

/// H = Σ_k w_k ∂²q̈_k/∂z² + Σ_j ν_j ∂²w_j/∂z² over z = (q, v, τ) of the flat-contact dynamics
/// (flatContactDynamics; w_j the stacked wrenches, world axes, each held fixed in world axes),
/// exact, into H (3 nv × 3 nv, both triangles; the v–τ and τ–τ blocks are zero). The point-contact
/// Hessian's method (contact_second_derivatives.hpp) with each frame's six rows: its contact
/// terms are the point terms at the frame origin plus the angular ones μ_angᵀ ω̇ − nᵀ ω_λ. With
/// w = 0 it is the Hessian of νᵀ w alone. Calls flatContactDerivatives (sd and data hold q̈, the
/// wrenches and their first derivatives afterwards) and rneaWeightedHessian (d2data);
/// c2data.lambda holds wᵀ ∂q̈/∂τ + νᵀ ∂w/∂τ afterwards (dim nv). w: dim nv, nu: dim 6k;
/// c2data from flatContactSecondDerivativeData(model, sd). Throws std::invalid_argument for
/// wrong dimensions and ContactError like flatContactDynamics. Allocation-free.
void flatContactWeightedHessian(const Model& model, Data& data, DerivativeData& ddata,
                                FlatContactData& sd, SecondDerivativeData& d2data,
                                ContactSecondDerivativeData& c2data,
                                const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                                const Eigen::Ref<const VecX>& tau, const Eigen::Ref<const VecX>& w,
                                const Eigen::Ref<const VecX>& nu, Eigen::Ref<MatX> H);

/// ẋ = [v; q̈(q, v, S u)] with the frames `contactFrames` held flat (S: selection of the actuated
/// joints; the state layout and Jacobians of ContactEliminatedDynamics).
class FlatContactDynamics : public ContactEliminatedDynamics {
 public:
  FlatContactDynamics(std::shared_ptr<const Model> model, std::vector<int> contactFrames);
  /// One contact frame.
  FlatContactDynamics(std::shared_ptr<const Model> model, int contactFrame);
  /// Wrenches w_i = [n_i; f_i] of the last eval()/jacobian() call at the contact frames'
  /// origins, world axes, 6 per frame in the order of `contactFrames` (dim 6k).
  const VecX& wrench() const { return sd_.wrench; }

  /// Exact: flatContactWeightedHessian at τ = S u + τ_p(v), chained through
  /// ∂τ/∂(v, u) = [diag(∂τ_p/∂v), S], plus the passive torques' own curvature
  /// λ_i ∂²τ_p,i/∂v_i² (λ = (∂q̈/∂τ)ᵀ w_v) (ActuatedTorqueChain). The v rows of
  /// ẋ = [v; q̈] are linear.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& w, const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                       const Eigen::Ref<const Eigen::MatrixXd>& Ju, MatRef H) override;

 private:
  Accelerations accelerations(const CVecRef& q, const CVecRef& v, const VecX& tau,
                              bool derivatives) override;

  FlatContactData sd_;
  // weightedHessian workspace
  SecondDerivativeData d2_;
  ContactSecondDerivativeData c2_;
  VecX tauH_, wv_, nuZero_;    ///< nv, nv, 6k
  MatX hz_;                    ///< 3 nv × 3 nv, Hessian over (q, v, τ)
  ActuatedTorqueChain chain_;  ///< from (q, v, τ) to (x, u)
};

/// Patch dimensions and friction for the wrench constraint. The member defaults are only
/// defaults (the numbers of a small humanoid's sole); set every field for the contact at hand.
struct FlatContactLimits {
  double length = 0.11;             ///< patch extent along the frame's x axis [m]
  double width = 0.06;              ///< along the frame's y axis [m]
  double copMargin = 0.005;         ///< the CoP stays this far inside the edges [m]
  double friction = 0.5;            ///< μ of the linearized pyramid |f_x|, |f_y| ≤ μ f_z
  double torsionalFriction = 0.01;  ///< |n_z| ≤ this · f_z [m]
  double minNormalForce = 1.0;      ///< f_z ≥ this [N]
};

/// Unilateral, friction and centre-of-pressure conditions on the eliminated wrench of one contact
/// (contact `index` of the flat-contact dynamics of `contactFrames`), 11 rows ≥ 0:
///   f_z − f_min;  μ f_z ∓ f_x;  μ f_z ∓ f_y;  (W/2 − m) f_z ∓ n'_x;  (L/2 − m) f_z ∓ n'_y;
///   c_t f_z ∓ n_z,   with n' = R_sᵀ n the moment in contact-frame axes (|n'_x| ≤ (W/2) f_z ⇔
///   |cop_y| ≤ W/2), L, W, m, μ, c_t, f_min from FlatContactLimits.
class FlatContactWrenchConstraint : public PointConstraint {
 public:
  /// The wrench of contact `index` (0 ≤ index < k) under the dynamics of all `contactFrames`
  /// held flat. Throws ContactError for a bad frame or an index out of range.
  FlatContactWrenchConstraint(std::shared_ptr<const Model> model, std::vector<int> contactFrames,
                              int index, FlatContactLimits limits);
  /// A single contact frame.
  FlatContactWrenchConstraint(std::shared_ptr<const Model> model, int contactFrame,
                              FlatContactLimits limits);
  int size() const override { return 11; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "flat_contact_wrench"; }
  /// The wrench is linear in the torques: q and v only.
  std::vector<int> hessianDifferenceCoordinates(int nx, int) const override {
    return coordinateRange(0, nx);
  }
  /// Exact. λᵀ g = cᵀ [n'_x; n'_y; n_z; f] + const with c = Cᵀ λ (C the rows' fixed
  /// coefficients) and n'_x,y = R_s e_x,y · n, so λᵀ g = bᵀ n + c_fᵀ f with b = c_x R_s e_x +
  /// c_y R_s e_y + c_z e_z turning with the frame: the flat-contact Hessian with weights [b; c_f]
  /// on this contact's wrench (none on q̈ or the other wrenches), plus the rotation's terms
  /// ∂bᵀ/∂q ∂n/∂z + (its transpose) + nᵀ ∂²b/∂q² (∂b/∂q_t = ω_t × b', ∂²b/∂q_u∂q_t =
  /// ω_u × (ω_t × b') for joint u at or above t, b' = b − c_z e_z, ω_t the world axis of joint t),
  /// chained to (x, u) like FlatContactDynamics::weightedHessian.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& lambda, MatRef H) override;
  /// Wrench w = [n; f] of the constrained contact at the last evaluation, at its frame origin,
  /// world axes.
  Vec6 wrench() const { return sd_.wrenchOf(index_); }
  /// Centre of pressure of the last evaluation in contact-frame axes relative to its origin [m].
  Eigen::Vector2d centerOfPressure() const;

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> actuated_;
  FlatContactLimits lim_;
  Data data_;
  DerivativeData ddata_;
  FlatContactData sd_;
  int index_;  ///< the constrained contact
  int frame_;  ///< its frame
  VecX tau_;
  Eigen::Matrix3d R_;             ///< contact frame orientation of the last evaluation
  MatX dw_dq_, dw_dv_, dw_dtau_;  ///< 6 × nv: derivatives of [n'; f] (moment in frame axes)
  Eigen::Matrix<double, 3, Eigen::Dynamic> dn_dq_;  ///< 3 × nv scratch
  // weightedHessian workspace
  SecondDerivativeData d2_;
  ContactSecondDerivativeData c2_;
  VecX nu_, zero_;                                  ///< 6k, nv
  MatX hz_;                                         ///< 3 nv × 3 nv, Hessian over (q, v, τ)
  MatX cross_;                                      ///< nv × 3 nv: (∂b/∂q)ᵀ ∂n/∂z
  Eigen::Matrix<double, 3, Eigen::Dynamic> db_dq_;  ///< 3 × nv: ∂b/∂q
  ActuatedTorqueChain chain_;                       ///< from (q, v, τ) to (x, u)
};

/// A frame flat on the ground plane z = 0: g = [z_s; R_s(2,0); R_s(2,1)] (world height of the
/// frame origin [m], and the world z components of the frame's x and y axes). Bounds 0
/// (equality) by default. Throws ContactError when `frame` is not a frame on a moving body.
class FlatOnGroundConstraint : public PointConstraint {
 public:
  FlatOnGroundConstraint(std::shared_ptr<const Model> model, int frame);
  int size() const override { return 3; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "flat_on_ground"; }
  /// A pose: q only.
  std::vector<int> hessianDifferenceCoordinates(int nx, int) const override {
    return coordinateRange(0, nx / 2);
  }
  /// Exact: addFramePoseHessian with the weights λ_0 on the origin's z and λ_1, λ_2 on the z
  /// components of the frame's x and y axes.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& lambda, MatRef H) override;

 private:
  std::shared_ptr<const Model> model_;
  int frame_;
  Data data_;
  MatX J_;  ///< 6 × nv
  KinematicSecondDerivativeData kd_;
};

/// A frame's world-aligned spatial velocity g = [ω; ṗ] (6 rows: angular [rad/s], then the
/// origin's linear velocity [m/s]), bounds 0 (at rest) by default. Throws ContactError when
/// `frame` is not a frame on a moving body.
class FrameSpatialVelocityConstraint : public PointConstraint {
 public:
  FrameSpatialVelocityConstraint(std::shared_ptr<const Model> model, int frame);
  int size() const override { return 6; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "frame_spatial_velocity"; }
  /// J(q) v: the v–v block vanishes, so the q columns give every entry.
  std::vector<int> hessianDifferenceCoordinates(int nx, int) const override {
    return coordinateRange(0, nx / 2);
  }
  /// Exact: addFrameVelocityHessian with the weights λ_0..2 on ω and λ_3..5 on ṗ.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& lambda, MatRef H) override;

 private:
  std::shared_ptr<const Model> model_;
  int frame_;
  Data data_;
  DerivativeData ddata_;
  MatX dvdq_, dvdv_;
  VecX zero_;
  KinematicSecondDerivativeData kd_;
};

/// Lateral separation of two frames g = y_left − y_right (world y of the two frame origins [m]),
/// g ≥ minimum: e.g. two feet never cross or collide (with contact patches of width W, a
/// minimum > W leaves a gap). Throws ContactError when a frame is not on a moving body.
class LateralSeparationConstraint : public PointConstraint {
 public:
  LateralSeparationConstraint(std::shared_ptr<const Model> model, int leftFrame, int rightFrame,
                              double minimum);
  int size() const override { return 1; }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "lateral_separation"; }
  /// A pose: q only.
  std::vector<int> hessianDifferenceCoordinates(int nx, int) const override {
    return coordinateRange(0, nx / 2);
  }
  /// Exact: addFramePoseHessian of the two origins' y, weighted ±λ.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& lambda, MatRef H) override;

 private:
  std::shared_ptr<const Model> model_;
  int left_, right_;
  Data data_;
  MatX Jl_, Jr_;
  KinematicSecondDerivativeData kd_;
};

}  // namespace colloco
