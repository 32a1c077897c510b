#include "colloco/ocp/contact_phase.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/passive.hpp"

namespace colloco {

// ---------------------------------------------------------------------------------------------
ContactEliminatedDynamics::ContactEliminatedDynamics(std::shared_ptr<const Model> model)
    : model_(std::move(model)),
      actuated_(colloco::actuatedJoints(*model_)),
      data_(*model_),
      ddata_(*model_),
      tau_(VecX::Zero(model_->nv)) {}

void ContactEliminatedDynamics::eval(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                                     VecRef xdot) {
  const int nv = model_->nv;
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);  // unactuated (base) entries have none
  const Accelerations a = accelerations(x.head(nv), x.segment(nv, nv), tau_, false);
  xdot.head(nv) = x.segment(nv, nv);
  xdot.tail(nv) = a.qdd;
}

void ContactEliminatedDynamics::jacobian(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                                         VecRef xdot, MatRef Jx, MatRef Ju, MatRef) {
  const int nv = model_->nv;
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);  // unactuated (base) entries have none
  const Accelerations a = accelerations(x.head(nv), x.segment(nv, nv), tau_, true);
  xdot.head(nv) = x.segment(nv, nv);
  xdot.tail(nv) = a.qdd;
  Jx.setZero();
  Jx.block(0, nv, nv, nv).setIdentity();
  Jx.block(nv, 0, nv, nv) = *a.dqdd_dq;
  Jx.block(nv, nv, nv, nv) = *a.dqdd_dv;
  addPassiveTorqueChainRule(*model_, x.segment(nv, nv), *a.dqdd_dtau, Jx.block(nv, nv, nv, nv));
  Ju.topRows(nv).setZero();
  for (size_t c = 0; c < actuated_.size(); ++c)
    Ju.block(nv, c, nv, 1) = a.dqdd_dtau->col(actuated_[c]);
}

// ---------------------------------------------------------------------------------------------
PointContactHessian::PointContactHessian(const Model& model, const ContactData& cdata,
                                         std::vector<int> actuated)
    : d2_(model),
      c2_(model, cdata),
      tau_(VecX::Zero(model.nv)),
      hz_(MatX::Zero(3 * model.nv, 3 * model.nv)),
      chain_(model, std::move(actuated)) {}

void PointContactHessian::compute(const Model& model, Data& data, DerivativeData& ddata,
                                  ContactData& cdata, ContactDerivativeData& cddata,
                                  const CVecRef& x, const CVecRef& u, const CVecRef& w,
                                  const CVecRef& nu, MatRef H) {
  const int nv = model.nv;
  const auto q = x.head(nv), v = x.segment(nv, nv);
  tau_.setZero();
  for (size_t c = 0; c < chain_.actuated.size(); ++c) tau_[chain_.actuated[c]] = u[c];
  addPassiveTorques(model, v, tau_);
  contactDynamicsWeightedHessian(model, data, ddata, cdata, cddata, d2_, c2_, q, v, tau_, w, nu,
                                 hz_);
  // c2_.lambda is the adjoint ∂(wᵀ q̈ + νᵀ f)/∂τ
  chain_.apply(model, v, hz_, c2_.lambda, H);
}

// ---------------------------------------------------------------------------------------------
PointContactDynamics::PointContactDynamics(std::shared_ptr<const Model> model,
                                           std::vector<int> contactFrames,
                                           std::vector<double> rollingRadii)
    : ContactEliminatedDynamics(std::move(model)),
      cdata_(*model_, std::move(contactFrames), std::move(rollingRadii)),
      cddata_(*model_, cdata_),
      hess_(*model_, cdata_, actuated_),
      wv_(VecX::Zero(model_->nv)),
      nuZero_(VecX::Zero(3 * static_cast<Eigen::Index>(cdata_.frames.size()))) {}

void PointContactDynamics::weightedHessian(double t, const CVecRef& x, const CVecRef& u,
                                           const CVecRef& p, const CVecRef& w,
                                           const Eigen::Ref<const Eigen::MatrixXd>& Jx,
                                           const Eigen::Ref<const Eigen::MatrixXd>& Ju, MatRef H) {
  weightedHessianWithOutputs(t, x, u, p, w, nuZero_, Jx, Ju, H);  // no weights on the forces
}

void PointContactDynamics::weightedHessianWithOutputs(
    double, const CVecRef& x, const CVecRef& u, const CVecRef&, const CVecRef& w, const CVecRef& nu,
    const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::MatrixXd>&, MatRef H) {
  wv_ = w.segment(model_->nv, model_->nv);  // the q rows of ẋ = [v; q̈] are linear
  hess_.compute(*model_, data_, ddata_, cdata_, cddata_, x, u, wv_, nu, H);
}

ContactEliminatedDynamics::Accelerations PointContactDynamics::accelerations(const CVecRef& q,
                                                                             const CVecRef& v,
                                                                             const VecX& tau,
                                                                             bool derivatives) {
  if (!derivatives) {
    contactDynamics(*model_, data_, cdata_, q, v, tau);
    return {data_.qdd};
  }
  contactDynamicsDerivatives(*model_, data_, cdata_, ddata_, cddata_, q, v, tau);
  return {data_.qdd, &cddata_.dqdd_dq, &cddata_.dqdd_dv, &cddata_.dqdd_dtau};
}

// ---------------------------------------------------------------------------------------------
PointContactForceConstraint::PointContactForceConstraint(std::shared_ptr<const Model> model,
                                                         std::vector<int> contactFrames,
                                                         double friction, double minNormalForce,
                                                         std::vector<double> rollingRadii)
    : model_(std::move(model)),
      frames_(contactFrames),
      actuated_(actuatedJoints(*model_)),
      mu_(friction),
      fmin_(minNormalForce),
      data_(*model_),
      ddata_(*model_),
      cdata_(*model_, std::move(contactFrames), std::move(rollingRadii)),
      cddata_(*model_, cdata_),
      tau_(VecX::Zero(model_->nv)),
      hess_(*model_, cdata_, actuated_),
      wZero_(VecX::Zero(model_->nv)),
      nu_(VecX::Zero(3 * static_cast<Eigen::Index>(frames_.size()))) {
  lower = Eigen::VectorXd::Zero(size());
  upper = Eigen::VectorXd::Constant(size(), std::numeric_limits<double>::infinity());
}

void PointContactForceConstraint::eval(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                                       VecRef g) {
  const int nv = model_->nv;
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);  // the forces of the same dynamics
  contactDynamics(*model_, data_, cdata_, x.head(nv), x.segment(nv, nv), tau_);
  const VecX& f = cdata_.force;
  for (size_t k = 0; k < frames_.size(); ++k) {
    const double fx = f[3 * k], fy = f[3 * k + 1], fz = f[3 * k + 2];
    g[5 * k] = fz - fmin_;
    g[5 * k + 1] = mu_ * fz - fx;
    g[5 * k + 2] = mu_ * fz + fx;
    g[5 * k + 3] = mu_ * fz - fy;
    g[5 * k + 4] = mu_ * fz + fy;
  }
}

void PointContactForceConstraint::jacobian(double, const CVecRef& x, const CVecRef& u,
                                           const CVecRef&, MatRef Gx, MatRef Gu, MatRef Gp,
                                           VecRef) {
  const int nv = model_->nv;
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);
  contactDynamicsDerivatives(*model_, data_, cdata_, ddata_, cddata_, x.head(nv), x.segment(nv, nv),
                             tau_);
  addPassiveTorqueChainRule(*model_, x.segment(nv, nv), cddata_.df_dtau, cddata_.df_dv);
  Gp.setZero();
  // rows of g as combinations of the force rows: d g = C d f with C fixed
  for (size_t k = 0; k < frames_.size(); ++k) {
    const int r = 5 * static_cast<int>(k), fr = 3 * static_cast<int>(k);
    const double coef[5][3] = {{0, 0, 1}, {-1, 0, mu_}, {1, 0, mu_}, {0, -1, mu_}, {0, 1, mu_}};
    for (int i = 0; i < 5; ++i) {
      auto gq = Gx.row(r + i).head(nv);
      auto gv = Gx.row(r + i).tail(nv);
      gq.setZero();
      gv.setZero();
      Gu.row(r + i).setZero();
      for (int a = 0; a < 3; ++a) {
        if (coef[i][a] == 0.0) continue;
        gq += coef[i][a] * cddata_.df_dq.row(fr + a);
        gv += coef[i][a] * cddata_.df_dv.row(fr + a);
        for (size_t c = 0; c < actuated_.size(); ++c)
          Gu(r + i, c) += coef[i][a] * cddata_.df_dtau(fr + a, actuated_[c]);
      }
    }
  }
}

void PointContactForceConstraint::addOutputWeights(const CVecRef& lambda, VecRef nu) const {
  // ν += Cᵀ λ for the rows of eval(): g = [f_z; μ f_z − f_x; μ f_z + f_x; μ f_z − f_y; μ f_z + f_y]
  for (size_t k = 0; k < frames_.size(); ++k) {
    const auto l = lambda.segment<5>(5 * static_cast<Eigen::Index>(k));
    nu[3 * k] += l[2] - l[1];
    nu[3 * k + 1] += l[4] - l[3];
    nu[3 * k + 2] += l[0] + mu_ * (l[1] + l[2] + l[3] + l[4]);
  }
}

bool PointContactForceConstraint::linearInOutputsOf(const Dynamics& dynamics) const {
  const auto* d = dynamic_cast<const PointContactDynamics*>(&dynamics);
  return d && &d->model() == model_.get() && d->contactFrames() == cdata_.frames &&
         d->rollingRadii() == cdata_.rolling;
}

void PointContactForceConstraint::weightedHessian(double, const CVecRef& x, const CVecRef& u,
                                                  const CVecRef&, const CVecRef& lambda, MatRef H) {
  nu_.setZero();
  addOutputWeights(lambda, nu_);
  hess_.compute(*model_, data_, ddata_, cdata_, cddata_, x, u, wZero_, nu_, H);
}

// ---------------------------------------------------------------------------------------------
FrameHeightConstraint::FrameHeightConstraint(std::shared_ptr<const Model> model,
                                             std::vector<int> frames, double z0, double height,
                                             double margin, double duration)
    : model_(std::move(model)),
      frames_(std::move(frames)),
      z0_(z0),
      height_(height),
      margin_(margin),
      duration_(duration),
      data_(*model_),
      Jp_(MatX::Zero(3, model_->nv)),
      kd_(*model_) {
  lower = Eigen::VectorXd::Zero(size());
  upper = Eigen::VectorXd::Constant(size(), std::numeric_limits<double>::infinity());
}

double FrameHeightConstraint::profile(double t) const {
  if (height_ == 0.0 && margin_ == 0.0) return 0.0;
  const double s = std::sin(M_PI * t / duration_);
  return height_ * s - margin_ * (1.0 - s);
}

void FrameHeightConstraint::eval(double t, const CVecRef& x, const CVecRef&, const CVecRef&,
                                 VecRef g) {
  forwardKinematics(*model_, data_, x.head(model_->nv));
  const double h = profile(t);
  for (size_t k = 0; k < frames_.size(); ++k)
    g[k] = framePlacement(*model_, data_, frames_[k]).p[2] - z0_ - h;
}

void FrameHeightConstraint::jacobian(double t, const CVecRef& x, const CVecRef&, const CVecRef&,
                                     MatRef Gx, MatRef Gu, MatRef Gp, VecRef Gt) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv));
  Gx.setZero();
  Gu.setZero();
  Gp.setZero();
  // dh/dt = (height + margin) cos(π t / T) π / T
  const double dh = (height_ + margin_) * std::cos(M_PI * t / duration_) * M_PI / duration_;
  for (size_t k = 0; k < frames_.size(); ++k) {
    framePointJacobian(*model_, data_, frames_[k], Jp_);
    Gx.row(k).head(nv) = Jp_.row(2);
    Gt[k] = timeDependent() ? -dh : 0.0;
  }
}

void FrameHeightConstraint::weightedHessian(double, const CVecRef& x, const CVecRef&,
                                            const CVecRef&, const CVecRef& lambda, MatRef H) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv));
  H.setZero();
  for (size_t k = 0; k < frames_.size(); ++k)
    addFramePoseHessian(*model_, data_, kd_, frames_[k], lambda[k] * Vec3::UnitZ(), Mat3::Zero(),
                        H.topLeftCorner(nv, nv));
}

// ---------------------------------------------------------------------------------------------
FrameVelocityConstraint::FrameVelocityConstraint(std::shared_ptr<const Model> model,
                                                 std::vector<int> frames,
                                                 std::vector<double> rollingRadii)
    : model_(std::move(model)),
      frames_(std::move(frames)),
      rolling_(std::move(rollingRadii)),
      data_(*model_),
      ddata_(*model_),
      dvdq_(MatX::Zero(6, model_->nv)),
      dvdv_(MatX::Zero(6, model_->nv)),
      zero_(VecX::Zero(model_->nv)),
      kd_(*model_) {
  if (rolling_.empty()) rolling_.assign(frames_.size(), 0.0);
  if (rolling_.size() != frames_.size())
    throw std::invalid_argument("frame velocity: one rolling radius per frame expected");
  lower = Eigen::VectorXd::Zero(size());
  upper = Eigen::VectorXd::Zero(size());
}

void FrameVelocityConstraint::eval(double, const CVecRef& x, const CVecRef&, const CVecRef&,
                                   VecRef g) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv), x.segment(nv, nv));
  for (size_t k = 0; k < frames_.size(); ++k) {
    const Vec6 w = frameVelocity(*model_, data_, frames_[k]);
    g.segment<3>(3 * k) = w.tail<3>() + rolling_[k] * Vec3::UnitZ().cross(w.head<3>());
  }
}

void FrameVelocityConstraint::jacobian(double, const CVecRef& x, const CVecRef&, const CVecRef&,
                                       MatRef Gx, MatRef Gu, MatRef Gp, VecRef) {
  const int nv = model_->nv;
  kinematicsDerivatives(*model_, data_, ddata_, x.head(nv), x.segment(nv, nv), zero_);
  Gu.setZero();
  Gp.setZero();
  for (size_t k = 0; k < frames_.size(); ++k) {
    frameVelocityDerivatives(*model_, data_, ddata_, frames_[k], dvdq_, dvdv_);
    if (rolling_[k] == 0.0) {
      Gx.block(3 * k, 0, 3, nv) = dvdq_.bottomRows(3);
      Gx.block(3 * k, nv, 3, nv) = dvdv_.bottomRows(3);
    } else {
      rollingRows(dvdq_, rolling_[k], Gx.block(3 * k, 0, 3, nv));
      rollingRows(dvdv_, rolling_[k], Gx.block(3 * k, nv, 3, nv));
    }
  }
}

void FrameVelocityConstraint::weightedHessian(double, const CVecRef& x, const CVecRef&,
                                              const CVecRef&, const CVecRef& lambda, MatRef H) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv));
  H.setZero();
  for (size_t k = 0; k < frames_.size(); ++k) {
    const Vec3 wLin = lambda.segment<3>(3 * static_cast<Eigen::Index>(k));
    // λ · (r e_z × ω) = ω · (r λ × e_z)
    const Vec3 wAng = rolling_[k] * wLin.cross(Vec3::UnitZ());
    addFrameVelocityHessian(*model_, data_, kd_, frames_[k], x.segment(nv, nv), wAng, wLin,
                            H.topLeftCorner(2 * nv, 2 * nv));
  }
}

}  // namespace colloco
