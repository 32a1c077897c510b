// Point-contact dynamics and the constraints of a contact phase of a whole-body model (floating
// base or not), with the contact forces eliminated.
//
// State and control:
//   x = [q (nv); v (nv)],  u = τ on the actuated joints (nu = number of actuated joints),
// with the named contact frames' origins as holonomic point contacts (held with zero
// acceleration, contactDynamics()), so that the contact forces are eliminated:
//   ẋ = [v;  q̈(q, v, S u)],   f_c = f_c(q, v, S u)   (S: nv × nu selection of actuated joints).
// World z is the ground normal. All Jacobians are exact (contactDynamicsDerivatives(), frame
// derivatives); every class keeps its own dynamics workspace (Model/Data split) and does not
// allocate after construction.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/contact_second_derivatives.hpp"
#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/kinematic_second_derivatives.hpp"
#include "colloco/dynamics/passive.hpp"
#include "colloco/dynamics/second_derivatives.hpp"
#include "colloco/model/model.hpp"
#include "colloco/model/names.hpp"
#include "colloco/ocp/constraints.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco {

/// ẋ = [v; q̈(q, v, S u)] of a whole-body model whose contact forces are eliminated by a
/// constrained forward dynamics that the subclass supplies (point contacts:
/// PointContactDynamics below; a 6-D flat contact: FlatContactDynamics in flat_contact.hpp):
///   ∂ẋ/∂x = [0 I; ∂q̈/∂q ∂q̈/∂v],   ∂ẋ/∂u = [0; ∂q̈/∂τ S],
/// x = [q; v] (dim 2 nv), u = τ on the actuated joints (dim nu).
class ContactEliminatedDynamics : public Dynamics {
 public:
  int nx() const override { return 2 * model_->nv; }
  int nu() const override { return static_cast<int>(actuated_.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot) final;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef xdot,
                MatRef Jx, MatRef Ju, MatRef Jp) final;
  const std::vector<int>& actuatedJoints() const { return actuated_; }
  const Model& model() const { return *model_; }
  /// q̈ is linear in the torques (the contact forces too): the q and v columns give every
  /// entry, the u–u block vanishes.
  std::vector<int> hessianDifferenceCoordinates() const override {
    std::vector<int> qv(2 * model_->nv);
    for (int i = 0; i < 2 * model_->nv; ++i) qv[i] = i;
    return qv;
  }

 protected:
  explicit ContactEliminatedDynamics(std::shared_ptr<const Model> model);

  /// The constrained accelerations q̈ and their derivatives (each nv × nv), owned by the subclass.
  struct Accelerations {
    const VecX& qdd;
    const MatX* dqdd_dq = nullptr;
    const MatX* dqdd_dv = nullptr;
    const MatX* dqdd_dtau = nullptr;
  };
  /// q̈(q, v, τ) (q, v, tau: dim nv); with `derivatives` also ∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ.
  virtual Accelerations accelerations(const CVecRef& q, const CVecRef& v, const VecX& tau,
                                      bool derivatives) = 0;

  std::shared_ptr<const Model> model_;
  std::vector<int> actuated_;
  Data data_;
  DerivativeData ddata_;

 private:
  VecX tau_;  ///< nv, S u
};

/// Exact Hessian over z = [x; u] = [q; v; u] of the scalar wᵀ q̈ + νᵀ f of the point-contact
/// dynamics (contactDynamics) at τ = S u + τ_p(v): contactDynamicsWeightedHessian over (q, v, τ)
/// chained through ∂τ/∂(v, u) = [diag(∂τ_p/∂v), S], plus the passive torques' own curvature
/// λ_i ∂²τ_p,i/∂v_i² with λ = ∂(wᵀ q̈ + νᵀ f)/∂τ (the adjoint). Shared by the dynamics (weights on
/// q̈) and the contact-force constraint (weights on f). Workspace for one model and contact set.
class PointContactHessian {
 public:
  PointContactHessian(const Model& model, const ContactData& cdata, std::vector<int> actuated);
  /// H: (2 nv + nu) square, both triangles written. x: dim 2 nv, u: dim nu (the torques of the
  /// joints `actuated` given at construction, in that order), w: dim nv (weights of q̈), nu: dim 3k
  /// (weights of the contact forces, world axes, in the order of cdata.frames). data, ddata, cdata,
  /// cddata: the caller's dynamics workspace (overwritten: they hold q̈, f and their derivatives at
  /// this state afterwards). Does not allocate.
  void compute(const Model& model, Data& data, DerivativeData& ddata, ContactData& cdata,
               ContactDerivativeData& cddata, const CVecRef& x, const CVecRef& u, const CVecRef& w,
               const CVecRef& nu, MatRef H);

 private:
  SecondDerivativeData d2_;
  ContactSecondDerivativeData c2_;
  VecX tau_;                   ///< nv
  MatX hz_;                    ///< 3 nv × 3 nv, Hessian over (q, v, τ)
  ActuatedTorqueChain chain_;  ///< from (q, v, τ) to (x, u)
};

/// ẋ = [v; q̈] under holonomic point contacts at the origins of the frames `contactFrames` (may
/// be empty: no contact, the free-floating dynamics), or, where rollingRadii[k] > 0, spheres of
/// that radius centred at the origins rolling on the ground (colloco/dynamics/contact.hpp).
class PointContactDynamics : public ContactEliminatedDynamics {
 public:
  PointContactDynamics(std::shared_ptr<const Model> model, std::vector<int> contactFrames,
                       std::vector<double> rollingRadii = {});

  /// Contact forces of the last eval()/jacobian() call, 3 per contact frame (in the order of
  /// `contactFrames`), world axes [N].
  const VecX& contactForces() const { return cdata_.force; }

  /// Exact: contactDynamicsWeightedHessian (contact_second_derivatives.hpp) at τ = S u + τ_p(v),
  /// chained through ∂τ/∂(v, u) = [diag(∂τ_p/∂v), S], plus the passive torques' own curvature
  /// λ_i ∂²τ_p,i/∂v_i² (λ = (∂q̈/∂τ)ᵀ w_v). The v rows of ẋ = [v; q̈] are linear.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& w, const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                       const Eigen::Ref<const Eigen::MatrixXd>& Ju, MatRef H) override;
  /// The contact forces (3 per contact frame, world axes) are secondary outputs: their weighted
  /// second derivatives come from the same contactDynamicsWeightedHessian evaluation.
  int hessianOutputs() const override { return 3 * static_cast<int>(cdata_.frames.size()); }
  void weightedHessianWithOutputs(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                                  const CVecRef& w, const CVecRef& nu,
                                  const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                                  const Eigen::Ref<const Eigen::MatrixXd>& Ju, MatRef H) override;
  /// The contact frames and rolling radii (0: a fixed point) of the contact model.
  const std::vector<int>& contactFrames() const { return cdata_.frames; }
  const std::vector<double>& rollingRadii() const { return cdata_.rolling; }

 private:
  Accelerations accelerations(const CVecRef& q, const CVecRef& v, const VecX& tau,
                              bool derivatives) override;

  ContactData cdata_;
  ContactDerivativeData cddata_;
  // weightedHessian workspace
  PointContactHessian hess_;
  VecX wv_, nuZero_;  ///< nv, 3k
};

/// Unilateral normal force and linearized friction pyramid, per contact frame k (5 rows each):
///   g = [f_z − f_min;  μ f_z − f_x;  μ f_z + f_x;  μ f_z − f_y;  μ f_z + f_y] ≥ 0,
/// with f_c = f_c(q, v, S u) the eliminated contact forces (world axes; z is the ground normal).
class PointContactForceConstraint : public PointConstraint {
 public:
  /// rollingRadii as for PointContactDynamics (the same contact model as the phase's dynamics).
  PointContactForceConstraint(std::shared_ptr<const Model> model, std::vector<int> contactFrames,
                              double friction, double minNormalForce,
                              std::vector<double> rollingRadii = {});
  int size() const override { return 5 * static_cast<int>(frames_.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "contact_force"; }
  /// The forces are linear in the torques: q and v only.
  std::vector<int> hessianDifferenceCoordinates(int nx, int) const override {
    return coordinateRange(0, nx);
  }
  /// Exact: g = C f with C constant, so Σ λ_r ∂²g_r/∂z² is the Hessian of νᵀ f, ν = Cᵀ λ
  /// (PointContactHessian with zero weights on q̈).
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& lambda, MatRef H) override;
  /// True for a PointContactDynamics of the same model, contact frames and rolling radii: the
  /// rows are C f of its contact forces.
  bool linearInOutputsOf(const Dynamics& dynamics) const override;
  /// nu (dim 3k) += Cᵀ lambda.
  void addOutputWeights(const CVecRef& lambda, VecRef nu) const override;

  /// Forces of the last evaluation, 3 per contact frame (world axes).
  const VecX& forces() const { return cdata_.force; }

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> frames_, actuated_;
  double mu_, fmin_;
  Data data_;
  DerivativeData ddata_;
  ContactData cdata_;
  ContactDerivativeData cddata_;
  VecX tau_;
  // weightedHessian workspace
  PointContactHessian hess_;
  VecX wZero_, nu_;  ///< nv zeros, 3k force weights
};

/// Heights of frame origins above a time profile, one row per frame k of `frames`:
///   g_k = z_k(q) − z0 − h(t),   h(t) = height · sin(π t / T) − margin · (1 − sin(π t / T)),
/// z_k the world height of frame k's origin [m], z0 its height when in contact (e.g. the radius
/// of a contact sphere), T = `duration` [s]. With height = margin = 0 it is the plain height
/// above z0 (equality or non-penetration). Bounds default to g ≥ 0 (clearance); the caller sets
/// g = 0 for a frame in contact.
class FrameHeightConstraint : public PointConstraint {
 public:
  FrameHeightConstraint(std::shared_ptr<const Model> model, std::vector<int> frames, double z0,
                        double height = 0.0, double margin = 0.0, double duration = 1.0);
  int size() const override { return static_cast<int>(frames_.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  bool timeDependent() const override { return height_ != 0.0 || margin_ != 0.0; }
  std::string name() const override { return "frame_height"; }
  /// Heights depend on q only.
  std::vector<int> hessianDifferenceCoordinates(int nx, int) const override {
    return coordinateRange(0, nx / 2);
  }
  /// Exact: Σ_k λ_k ∂²z_k/∂q² (addFramePoseHessian); h(t) does not depend on x.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& lambda, MatRef H) override;
  /// h(t) [m].
  double profile(double t) const;

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> frames_;
  double z0_, height_, margin_, duration_;
  Data data_;
  MatX Jp_;  ///< 3 × nv
  KinematicSecondDerivativeData kd_;
};

/// World linear velocity of frame origins, 3 rows per frame k of `frames`: g = J_p,k(q) v [m/s]
/// (J_p,k: 3 × nv point Jacobian, world axes); where rollingRadii[k] > 0 the velocity of the
/// bottom point of a sphere of that radius centred at the origin, ṗ + r e_z × ω. Bounds default
/// to 0 (a frame at rest, e.g. a contact at touchdown).
class FrameVelocityConstraint : public PointConstraint {
 public:
  FrameVelocityConstraint(std::shared_ptr<const Model> model, std::vector<int> frames,
                          std::vector<double> rollingRadii = {});
  int size() const override { return 3 * static_cast<int>(frames_.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "frame_velocity"; }
  /// J(q) v: the v–v block vanishes, so the q columns give every entry.
  std::vector<int> hessianDifferenceCoordinates(int nx, int) const override {
    return coordinateRange(0, nx / 2);
  }
  /// Exact: addFrameVelocityHessian per frame, with the angular weights r (λ_k × e_z) of the
  /// rolling term.
  bool hasWeightedHessian() const override { return true; }
  void weightedHessian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p,
                       const CVecRef& lambda, MatRef H) override;

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> frames_;
  std::vector<double> rolling_;
  Data data_;
  DerivativeData ddata_;
  MatX dvdq_, dvdv_;  ///< 6 × nv
  VecX zero_;
  KinematicSecondDerivativeData kd_;
};

}  // namespace colloco
