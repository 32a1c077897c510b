// The dynamics and constraints of one contact phase of a legged gait (whole body, floating base).
//
// State and control of every phase:
//   x = [q (nv); v (nv)],  u = τ on the actuated joints (nu = number of actuated joints),
// with the stance feet as holonomic point contacts (the origins of the named contact frames held
// with zero acceleration, contactDynamics()), so that the contact forces are eliminated:
//   ẋ = [v;  q̈(q, v, S u)],   f_c = f_c(q, v, S u)   (S: nv × nu selection of actuated joints).
// All Jacobians are exact (contactDynamicsDerivatives(), frame derivatives); every class keeps
// its own dynamics workspace (Model/Data split) and does not allocate after construction.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/model/model.hpp"
#include "colloco/ocp/constraints.hpp"
#include "colloco/ocp/dynamics.hpp"

namespace colloco::legged {

/// Index of the joint `name` in `model`; throws ModelError naming the model file and the joint.
int requireJoint(const Model& model, const std::string& name);

/// Index of the frame `name` in `model`; throws ModelError naming the model file and the frame.
int requireFrame(const Model& model, const std::string& name);

/// Frame indices of `names` in `model`; throws ModelError naming an unknown frame.
std::vector<int> frameIndices(const Model& model, const std::vector<std::string>& names);

/// The actuated joints of `model` in model order: column c of the selection S (nv × nu) is the
/// unit vector of joint actuatedJoints(model)[c], so that τ = S u (dim nu).
std::vector<int> actuatedJoints(const Model& model);

/// ẋ = [v; q̈(q, v, S u)] of a whole-body model whose contact forces are eliminated by a
/// constrained forward dynamics that the subclass supplies (point contacts below; the humanoid's
/// 6-D sole contact in colloco::humanoid):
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

/// ẋ = [v; q̈] under holonomic point contacts at `stanceFeet` (may be empty: flight).
class ContactPhaseDynamics : public ContactEliminatedDynamics {
 public:
  ContactPhaseDynamics(std::shared_ptr<const Model> model, std::vector<int> stanceFeet);

  /// Contact forces of the last eval()/jacobian() call, 3 per stance foot, world axes [N].
  const VecX& contactForces() const { return cdata_.force; }

 private:
  Accelerations accelerations(const CVecRef& q, const CVecRef& v, const VecX& tau,
                              bool derivatives) override;

  ContactData cdata_;
  ContactDerivativeData cddata_;
};

/// Unilateral normal force and linearized friction pyramid, per stance foot k (5 rows each):
///   g = [f_z − f_min;  μ f_z − f_x;  μ f_z + f_x;  μ f_z − f_y;  μ f_z + f_y] ≥ 0,
/// with f_c = f_c(q, v, S u) the eliminated contact forces (world axes; z is the ground normal).
class ContactForceConstraint : public PointConstraint {
 public:
  ContactForceConstraint(std::shared_ptr<const Model> model, std::vector<int> stanceFeet,
                         double friction, double minNormalForce);
  int size() const override { return 5 * static_cast<int>(feet_.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "contact_force"; }

  /// Forces of the last evaluation, 3 per stance foot (world axes).
  const VecX& forces() const { return cdata_.force; }

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> feet_, actuated_;
  double mu_, fmin_;
  Data data_;
  DerivativeData ddata_;
  ContactData cdata_;
  ContactDerivativeData cddata_;
  VecX tau_;
};

/// Foot heights above a time profile, one row per foot:
///   g_k = z_k(q) − z0 − h(t),   h(t) = height · sin(π t / T) − margin · (1 − sin(π t / T)),
/// z_k the world height of frame k's origin, z0 its height when standing (the sphere radius).
/// With height = margin = 0 it is the plain foot height above z0 (equality or non-penetration).
/// Bounds are set by the caller (g ≥ 0 for clearance, g = 0 for a stance foot).
class FootHeightConstraint : public PointConstraint {
 public:
  FootHeightConstraint(std::shared_ptr<const Model> model, std::vector<int> feet, double z0,
                       double height = 0.0, double margin = 0.0, double duration = 1.0);
  int size() const override { return static_cast<int>(feet_.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  bool timeDependent() const override { return height_ != 0.0 || margin_ != 0.0; }
  std::string name() const override { return "foot_height"; }
  /// h(t) [m].
  double profile(double t) const;

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> feet_;
  double z0_, height_, margin_, duration_;
  Data data_;
  MatX Jp_;  ///< 3 × nv
};

/// World velocity of foot origins, 3 rows per foot: g = J_p,k(q) v (bounds set by the caller,
/// zero for a stance foot at touchdown).
class FootVelocityConstraint : public PointConstraint {
 public:
  FootVelocityConstraint(std::shared_ptr<const Model> model, std::vector<int> feet);
  int size() const override { return 3 * static_cast<int>(feet_.size()); }
  void eval(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, VecRef g) override;
  void jacobian(double t, const CVecRef& x, const CVecRef& u, const CVecRef& p, MatRef Gx,
                MatRef Gu, MatRef Gp, VecRef Gt) override;
  std::string name() const override { return "foot_velocity"; }

 private:
  std::shared_ptr<const Model> model_;
  std::vector<int> feet_;
  Data data_;
  DerivativeData ddata_;
  MatX dvdq_, dvdv_;  ///< 6 × nv
  VecX zero_;
};

}  // namespace colloco::legged
