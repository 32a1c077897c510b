#include "colloco/ocp/flat_contact.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "colloco/dynamics/contact.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/passive.hpp"
#include "colloco/dynamics/rnea.hpp"

namespace colloco {

namespace {

int checkedFrame(const Model& model, int frame) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size()) || model.frames[frame].body < 0)
    throw ContactError("flat contact: frame " + std::to_string(frame) +
                       " is not a frame on a moving body");
  return frame;
}

}  // namespace

FlatContactData::FlatContactData(const Model& model, std::vector<int> contactFrames)
    : frames(std::move(contactFrames)), k(static_cast<int>(frames.size())) {
  if (frames.empty()) throw ContactError("flat contact: no contact frame given");
  for (int f : frames) bodies.push_back(model.frames[checkedFrame(model, f)].body);
  const int n = model.nv, m = 6 * k;
  J = MatX::Zero(m, n);
  gamma = VecX::Zero(m);
  MinvJt = MatX::Zero(n, m);
  A = MatX::Zero(m, m);
  // sized by a first factorization (of the identity), which also sets its status: a bare
  // LLT(m) leaves the status unset, and assigning that copy reads an uninitialized enum
  llt.compute(MatX::Identity(m, m));
  wrench = VecX::Zero(m);
  qdd = VecX::Zero(n);
  zero = VecX::Zero(n);
  dqdd_dq = dqdd_dv = dqdd_dtau = MatX::Zero(n, n);
  dw_dq = dw_dv = dw_dtau = MatX::Zero(m, n);
  dacc_dq = dacc_dv = frameDa = MatX::Zero(6, n);
  Y = MatX::Zero(n, 3 * n);
  coupling = MatX::Zero(m, 3 * n);
  fext.assign(model.nbodies, Vec6::Zero());
}

FlatContactData::FlatContactData(const Model& model, int contactFrame)
    : FlatContactData(model, std::vector<int>{contactFrame}) {}

void flatContactDynamics(const Model& model, Data& data, FlatContactData& sd,
                         const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                         const Eigen::Ref<const VecX>& tau) {
  // unconstrained q̈₀ = M⁻¹ (τ − nle)
  crba(model, data, q);
  choleskyFactor(model, data);
  forwardKinematics(model, data, q, v, sd.zero);
  nonLinearEffects(model, data, q, v);
  sd.qdd = tau - data.nle;
  choleskySolve(model, data, sd.qdd);
  // J, J̇ v (stacked per frame); A = J M⁻¹ Jᵀ; w = −A⁻¹ (J q̈₀ + J̇ v); q̈ = q̈₀ + M⁻¹ Jᵀ w
  for (int c = 0; c < sd.k; ++c) {
    frameJacobian(model, data, sd.frames[c], sd.J.middleRows(6 * c, 6));
    sd.gamma.segment<6>(6 * c) = frameClassicalAcceleration(model, data, sd.frames[c]);
  }
  sd.MinvJt = sd.J.transpose();
  choleskySolveColumns(model, data, sd.MinvJt);
  sd.A.noalias() = sd.J * sd.MinvJt;
  sd.llt.compute(sd.A);
  // a rank-deficient A (e.g. a frame listed twice) can leave a pivot of rounding size instead of
  // one ≤ 0: pivots L_ii² below 1e-12 of the largest count as singular
  const auto pivots = sd.llt.matrixLLT().diagonal();
  if (sd.llt.info() != Eigen::Success || !(pivots.minCoeff() > 1e-6 * pivots.maxCoeff()))
    throw SingularContactError(singularContactMessage("flat contact", model, sd.frames, q));
  sd.wrench = -sd.gamma;
  sd.wrench.noalias() -= sd.J * sd.qdd;
  if (sd.k == 1) {  // a fixed-size right-hand side: Eigen's unrolled triangular solves
    Eigen::Map<Vec6> w(sd.wrench.data());
    sd.llt.solveInPlace(w);
  } else {
    sd.llt.solveInPlace(sd.wrench);
  }
  sd.qdd.noalias() += sd.MinvJt * sd.wrench;
  data.qdd = sd.qdd;
}

void flatContactDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                            FlatContactData& sd, const Eigen::Ref<const VecX>& q,
                            const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau) {
  const int n = model.nv;
  flatContactDynamics(model, data, sd, q, v, tau);
  // inverse dynamics at the solution with the wrenches as body-frame external forces
  for (auto& f : sd.fext) f.setZero();
  for (int c = 0; c < sd.k; ++c) {
    const int b = sd.bodies[c];
    sd.fext[b] += pointForceOnBody(model, data, sd.frames[c], sd.wrench.segment<3>(6 * c + 3));
    sd.fext[b].head<3>() += data.oMi[b].R.transpose() * sd.wrench.segment<3>(6 * c);
  }
  rneaDerivatives(model, data, ddata, q, v, sd.qdd, &sd.fext);
  // each wrench keeps its world axes: −J_iᵀ w_i changes by J_iᵀ [ω_j × n_i; ω_j × f_i] more than
  // rneaDerivatives (body-fixed forces) assumes, for every revolute joint j above contact frame i
  for (int c = 0; c < sd.k; ++c) {
    const Vec3 n_w = sd.wrench.segment<3>(6 * c), f_w = sd.wrench.segment<3>(6 * c + 3);
    for (int j = sd.bodies[c]; j >= 0; j = model.parent[j]) {
      if (model.jointType[j] != JointType::Revolute) continue;
      const Vec3 wj = ddata.oS[j].head<3>();
      Vec6 dw;
      dw.head<3>() = wj.cross(n_w);
      dw.tail<3>() = wj.cross(f_w);
      for (int i = sd.bodies[c]; i >= 0; i = model.parent[i])
        ddata.dtau_dq(i, j) += sd.J.col(i).segment(6 * c, 6).dot(dw);
    }
  }
  // Y = M⁻¹ [−∂τ/∂q, −∂τ/∂v, I]  (data.Mfac is the factor of M(q) from flatContactDynamics)
  sd.Y.leftCols(n) = -ddata.dtau_dq;
  sd.Y.middleCols(n, n) = -ddata.dtau_dv;
  sd.Y.rightCols(n).setIdentity();
  choleskySolveColumns(model, data, sd.Y);
  // dw = A⁻¹ ([−∂acc/∂q, −∂acc/∂v, 0] − J Y), dq̈ = Y + M⁻¹ Jᵀ dw
  for (int c = 0; c < sd.k; ++c) {
    frameAccelerationDerivatives(model, data, ddata, sd.frames[c], sd.dacc_dq, sd.dacc_dv,
                                 sd.frameDa);
    sd.coupling.block(6 * c, 0, 6, n) = -sd.dacc_dq;
    sd.coupling.block(6 * c, n, 6, n) = -sd.dacc_dv;
  }
  sd.coupling.rightCols(n).setZero();
  sd.coupling.noalias() -= sd.J * sd.Y;
  sd.llt.solveInPlace(sd.coupling);
  sd.dw_dq = sd.coupling.leftCols(n);
  sd.dw_dv = sd.coupling.middleCols(n, n);
  sd.dw_dtau = sd.coupling.rightCols(n);
  sd.dqdd_dq = sd.Y.leftCols(n);
  sd.dqdd_dq.noalias() += sd.MinvJt * sd.dw_dq;
  sd.dqdd_dv = sd.Y.middleCols(n, n);
  sd.dqdd_dv.noalias() += sd.MinvJt * sd.dw_dv;
  sd.dqdd_dtau = sd.Y.rightCols(n);
  sd.dqdd_dtau.noalias() += sd.MinvJt * sd.dw_dtau;
  data.qdd = sd.qdd;
}

ContactSecondDerivativeData flatContactSecondDerivativeData(const Model& model,
                                                            const FlatContactData& sd) {
  return ContactSecondDerivativeData(model, sd.frames,
                                     std::vector<ContactRowMap>(sd.k, ContactRowMap::flat()));
}

void flatContactWeightedHessian(const Model& model, Data& data, DerivativeData& ddata,
                                FlatContactData& sd, SecondDerivativeData& d2data,
                                ContactSecondDerivativeData& c2, const Eigen::Ref<const VecX>& q,
                                const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                                const Eigen::Ref<const VecX>& w, const Eigen::Ref<const VecX>& nu,
                                Eigen::Ref<MatX> H) {
  const int n = model.nv, m = 6 * sd.k;
  if (H.rows() != 3 * n || H.cols() != 3 * n || w.size() != n || nu.size() != m || c2.m != m ||
      c2.frames != sd.frames || c2.lambda.size() != n)
    throw std::invalid_argument("flatContactWeightedHessian: needs w of dim nv = " +
                                std::to_string(n) + ", nu of dim 6k = " + std::to_string(m) +
                                ", H of 3 nv × 3 nv and a workspace of this model and contact set");
  flatContactDerivatives(model, data, ddata, sd, q, v, tau);
  c2.qdd = sd.qdd;
  // adjoint: μ = A⁻¹ (ν + J M⁻¹ w), λ = M⁻¹ w − M⁻¹ Jᵀ μ (data.Mfac: the factor of M(q))
  c2.lambda = w;
  choleskySolve(model, data, c2.lambda);
  c2.mu = nu;
  c2.mu.noalias() += sd.J * c2.lambda;
  sd.llt.solveInPlace(c2.mu);
  c2.lambda.noalias() -= sd.MinvJt * c2.mu;
  contactEliminatedWeightedHessian(model, data, ddata, d2data, c2, q, v, sd.wrench, sd.dqdd_dq,
                                   sd.dqdd_dv, sd.dqdd_dtau, sd.dw_dq, sd.dw_dv, sd.dw_dtau, H);
}

// ---------------------------------------------------------------------------------------------
FlatContactDynamics::FlatContactDynamics(std::shared_ptr<const Model> model,
                                         std::vector<int> contactFrames)
    : ContactEliminatedDynamics(std::move(model)),
      sd_(*model_, std::move(contactFrames)),
      d2_(*model_),
      c2_(flatContactSecondDerivativeData(*model_, sd_)),
      tauH_(VecX::Zero(model_->nv)),
      wv_(VecX::Zero(model_->nv)),
      nuZero_(VecX::Zero(6 * sd_.k)),
      hz_(MatX::Zero(3 * model_->nv, 3 * model_->nv)),
      chain_(*model_, actuated_) {}

void FlatContactDynamics::weightedHessian(double, const CVecRef& x, const CVecRef& u,
                                          const CVecRef&, const CVecRef& w,
                                          const Eigen::Ref<const Eigen::MatrixXd>&,
                                          const Eigen::Ref<const Eigen::MatrixXd>&, MatRef H) {
  const int nv = model_->nv;
  const auto q = x.head(nv), v = x.segment(nv, nv);
  tauH_.setZero();
  for (size_t c = 0; c < actuated_.size(); ++c) tauH_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, v, tauH_);
  wv_ = w.segment(nv, nv);
  flatContactWeightedHessian(*model_, data_, ddata_, sd_, d2_, c2_, q, v, tauH_, wv_, nuZero_, hz_);
  chain_.apply(*model_, v, hz_, c2_.lambda, H);
}

FlatContactDynamics::FlatContactDynamics(std::shared_ptr<const Model> model, int contactFrame)
    : FlatContactDynamics(std::move(model), std::vector<int>{contactFrame}) {}

ContactEliminatedDynamics::Accelerations FlatContactDynamics::accelerations(const CVecRef& q,
                                                                            const CVecRef& v,
                                                                            const VecX& tau,
                                                                            bool derivatives) {
  if (!derivatives) {
    flatContactDynamics(*model_, data_, sd_, q, v, tau);
    return {sd_.qdd};
  }
  flatContactDerivatives(*model_, data_, ddata_, sd_, q, v, tau);
  return {sd_.qdd, &sd_.dqdd_dq, &sd_.dqdd_dv, &sd_.dqdd_dtau};
}

// ---------------------------------------------------------------------------------------------
namespace {

int checkedIndex(const std::vector<int>& frames, int index) {
  if (index < 0 || index >= static_cast<int>(frames.size()))
    throw ContactError("flat contact wrench: contact index " + std::to_string(index) +
                       " is not in 0.." + std::to_string(static_cast<int>(frames.size()) - 1));
  return index;
}

}  // namespace

FlatContactWrenchConstraint::FlatContactWrenchConstraint(std::shared_ptr<const Model> model,
                                                         std::vector<int> contactFrames, int index,
                                                         FlatContactLimits limits)
    : model_(std::move(model)),
      actuated_(colloco::actuatedJoints(*model_)),
      lim_(limits),
      data_(*model_),
      ddata_(*model_),
      sd_(*model_, std::move(contactFrames)),
      index_(checkedIndex(sd_.frames, index)),
      frame_(sd_.frames[index_]),
      tau_(VecX::Zero(model_->nv)),
      R_(Eigen::Matrix3d::Identity()),
      dw_dq_(MatX::Zero(6, model_->nv)),
      dw_dv_(MatX::Zero(6, model_->nv)),
      dw_dtau_(MatX::Zero(6, model_->nv)),
      dn_dq_(3, model_->nv),
      d2_(*model_),
      c2_(flatContactSecondDerivativeData(*model_, sd_)),
      nu_(VecX::Zero(6 * sd_.k)),
      zero_(VecX::Zero(model_->nv)),
      hz_(MatX::Zero(3 * model_->nv, 3 * model_->nv)),
      cross_(MatX::Zero(model_->nv, 3 * model_->nv)),
      db_dq_(3, model_->nv),
      chain_(*model_, actuated_) {
  lower = Eigen::VectorXd::Zero(size());
  upper = Eigen::VectorXd::Constant(size(), std::numeric_limits<double>::infinity());
}

FlatContactWrenchConstraint::FlatContactWrenchConstraint(std::shared_ptr<const Model> model,
                                                         int contactFrame, FlatContactLimits limits)
    : FlatContactWrenchConstraint(std::move(model), std::vector<int>{contactFrame}, 0, limits) {}

namespace {

/// Coefficients C (11 × 6) of g = C [n'; f] (n' = moment in contact-frame axes, f world) and g0
/// (11).
void wrenchRows(const FlatContactLimits& l, Eigen::Matrix<double, 11, 6>& C,
                Eigen::Matrix<double, 11, 1>& g0) {
  C.setZero();
  g0.setZero();
  const double hw = 0.5 * l.width - l.copMargin, hl = 0.5 * l.length - l.copMargin;
  g0[0] = -l.minNormalForce;
  C(0, 5) = 1;
  C(1, 5) = l.friction, C(1, 3) = -1;
  C(2, 5) = l.friction, C(2, 3) = 1;
  C(3, 5) = l.friction, C(3, 4) = -1;
  C(4, 5) = l.friction, C(4, 4) = 1;
  C(5, 5) = hw, C(5, 0) = -1;
  C(6, 5) = hw, C(6, 0) = 1;
  C(7, 5) = hl, C(7, 1) = -1;
  C(8, 5) = hl, C(8, 1) = 1;
  C(9, 5) = l.torsionalFriction, C(9, 2) = -1;
  C(10, 5) = l.torsionalFriction, C(10, 2) = 1;
}

}  // namespace

void FlatContactWrenchConstraint::eval(double, const CVecRef& x, const CVecRef& u, const CVecRef&,
                                       VecRef g) {
  const int nv = model_->nv;
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);  // the wrench of the same dynamics
  flatContactDynamics(*model_, data_, sd_, x.head(nv), x.segment(nv, nv), tau_);
  R_ = framePlacement(*model_, data_, frame_).R;
  const auto wi = sd_.wrenchOf(index_);
  Vec6 w;
  w.head<3>() = R_.transpose() * wi.head<3>();
  w[2] = wi[2];  // torsion about the world normal
  w.tail<3>() = wi.tail<3>();
  Eigen::Matrix<double, 11, 6> C;
  Eigen::Matrix<double, 11, 1> g0;
  wrenchRows(lim_, C, g0);
  g = C * w + g0;
}

void FlatContactWrenchConstraint::jacobian(double, const CVecRef& x, const CVecRef& u,
                                           const CVecRef&, MatRef Gx, MatRef Gu, MatRef Gp,
                                           VecRef) {
  const int nv = model_->nv;
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, x.segment(nv, nv), tau_);
  flatContactDerivatives(*model_, data_, ddata_, sd_, x.head(nv), x.segment(nv, nv), tau_);
  addPassiveTorqueChainRule(*model_, x.segment(nv, nv), sd_.dw_dtau, sd_.dw_dv);
  R_ = framePlacement(*model_, data_, frame_).R;
  const int r0 = 6 * index_;  // the rows of the constrained contact in sd_.wrench, sd_.dw_*
  const Vec3 n = sd_.wrench.segment<3>(r0);
  // d(Rᵀ n) = Rᵀ dn + Rᵀ [n]× J_ω dq   (dR = [J_ω dq]× R); row 2 keeps the world n_z
  dw_dq_ = sd_.dw_dq.middleRows(r0, 6);
  dw_dv_ = sd_.dw_dv.middleRows(r0, 6);
  dw_dtau_ = sd_.dw_dtau.middleRows(r0, 6);
  dn_dq_.noalias() = skew(n) * sd_.J.middleRows(r0, 3);
  dn_dq_ += sd_.dw_dq.middleRows(r0, 3);
  dw_dq_.topRows(2).noalias() = R_.transpose().topRows(2) * dn_dq_;
  dw_dv_.topRows(2).noalias() = R_.transpose().topRows(2) * sd_.dw_dv.middleRows(r0, 3);
  dw_dtau_.topRows(2).noalias() = R_.transpose().topRows(2) * sd_.dw_dtau.middleRows(r0, 3);
  Eigen::Matrix<double, 11, 6> C;
  Eigen::Matrix<double, 11, 1> g0;
  wrenchRows(lim_, C, g0);
  Gx.leftCols(nv).noalias() = C * dw_dq_;
  Gx.rightCols(nv).noalias() = C * dw_dv_;
  for (size_t c = 0; c < actuated_.size(); ++c)
    Gu.col(c).noalias() = C * dw_dtau_.col(actuated_[c]);
  Gp.setZero();
}

void FlatContactWrenchConstraint::weightedHessian(double, const CVecRef& x, const CVecRef& u,
                                                  const CVecRef&, const CVecRef& lambda, MatRef H) {
  const int nv = model_->nv;
  const auto q = x.head(nv), v = x.segment(nv, nv);
  for (size_t c = 0; c < actuated_.size(); ++c) tau_[actuated_[c]] = u[c];
  addPassiveTorques(*model_, v, tau_);
  // weights of the wrench: λᵀ g = bᵀ n + c_fᵀ f + const, b = c_x R e_x + c_y R e_y + c_z e_z
  forwardKinematics(*model_, data_, q);
  R_ = framePlacement(*model_, data_, frame_).R;
  Eigen::Matrix<double, 11, 6> C;
  Eigen::Matrix<double, 11, 1> g0;
  wrenchRows(lim_, C, g0);
  const Vec6 c = C.transpose() * lambda;
  const Vec3 bTurning = c[0] * R_.col(0) + c[1] * R_.col(1);  // b', turns with the frame
  const int r0 = 6 * index_;
  nu_.setZero();
  nu_.segment<3>(r0) = bTurning + c[2] * Vec3::UnitZ();
  nu_.segment<3>(r0 + 3) = c.tail<3>();
  flatContactWeightedHessian(*model_, data_, ddata_, sd_, d2_, c2_, q, v, tau_, zero_, nu_, hz_);
  // the rotation of b: ∂b/∂q_t = ω_t × b' = −[b']× J_ω, and its products with ∂n/∂z
  db_dq_.noalias() = -skew(bTurning) * sd_.J.middleRows(r0, 3);
  cross_.leftCols(nv).noalias() = db_dq_.transpose() * sd_.dw_dq.middleRows(r0, 3);
  cross_.middleCols(nv, nv).noalias() = db_dq_.transpose() * sd_.dw_dv.middleRows(r0, 3);
  cross_.rightCols(nv).noalias() = db_dq_.transpose() * sd_.dw_dtau.middleRows(r0, 3);
  hz_.topRows(nv) += cross_;
  hz_.leftCols(nv) += cross_.transpose();
  // nᵀ ∂²b/∂q_u∂q_t = n · (ω_u × (ω_t × b')) for u at or above t on the frame's chain
  const Vec3 n = sd_.wrench.segment<3>(r0);
  for (int t = model_->frames[frame_].body; t >= 0; t = model_->parent[t]) {
    const Vec3 wtb = ddata_.oS[t].head<3>().cross(bTurning);
    for (int s = t; s >= 0; s = model_->parent[s]) {
      const double h = n.dot(ddata_.oS[s].head<3>().cross(wtb));
      hz_(s, t) += h;
      if (s != t) hz_(t, s) += h;
    }
  }
  chain_.apply(*model_, v, hz_, c2_.lambda, H);
}

Eigen::Vector2d FlatContactWrenchConstraint::centerOfPressure() const {
  const Vec3 nl = R_.transpose() * sd_.wrench.segment<3>(6 * index_);
  const double fz = sd_.wrench[6 * index_ + 5];
  return Eigen::Vector2d(-nl[1] / fz, nl[0] / fz);
}

// ---------------------------------------------------------------------------------------------
FlatOnGroundConstraint::FlatOnGroundConstraint(std::shared_ptr<const Model> model, int contactFrame)
    : model_(std::move(model)),
      frame_(checkedFrame(*model_, contactFrame)),
      data_(*model_),
      J_(MatX::Zero(6, model_->nv)),
      kd_(*model_) {
  lower = upper = Eigen::VectorXd::Zero(3);
}

void FlatOnGroundConstraint::eval(double, const CVecRef& x, const CVecRef&, const CVecRef&,
                                  VecRef g) {
  forwardKinematics(*model_, data_, x.head(model_->nv));
  const SE3 s = framePlacement(*model_, data_, frame_);
  g << s.p[2], s.R(2, 0), s.R(2, 1);
}

void FlatOnGroundConstraint::jacobian(double, const CVecRef& x, const CVecRef&, const CVecRef&,
                                      MatRef Gx, MatRef Gu, MatRef Gp, VecRef) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv));
  const SE3 s = framePlacement(*model_, data_, frame_);
  frameJacobian(*model_, data_, frame_, J_);
  Gx.setZero();
  Gu.setZero();
  Gp.setZero();
  Gx.row(0).head(nv) = J_.row(5);
  // column c of R turns with ω: d R_c = (J_ω dq) × R_c, whose z component is
  // R_c,y (J_ω dq)_x − R_c,x (J_ω dq)_y
  for (int c = 0; c < 2; ++c)
    Gx.row(1 + c).head(nv) = s.R(1, c) * J_.row(0) - s.R(0, c) * J_.row(1);
}

void FlatOnGroundConstraint::weightedHessian(double, const CVecRef& x, const CVecRef&,
                                             const CVecRef&, const CVecRef& lambda, MatRef H) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv));
  H.setZero();
  Mat3 wAxes = Mat3::Zero();
  wAxes(2, 0) = lambda[1];
  wAxes(2, 1) = lambda[2];
  addFramePoseHessian(*model_, data_, kd_, frame_, lambda[0] * Vec3::UnitZ(), wAxes,
                      H.topLeftCorner(nv, nv));
}

// ---------------------------------------------------------------------------------------------
FrameSpatialVelocityConstraint::FrameSpatialVelocityConstraint(std::shared_ptr<const Model> model,
                                                               int contactFrame)
    : model_(std::move(model)),
      frame_(checkedFrame(*model_, contactFrame)),
      data_(*model_),
      ddata_(*model_),
      dvdq_(MatX::Zero(6, model_->nv)),
      dvdv_(MatX::Zero(6, model_->nv)),
      zero_(VecX::Zero(model_->nv)),
      kd_(*model_) {
  lower = upper = Eigen::VectorXd::Zero(6);
}

void FrameSpatialVelocityConstraint::eval(double, const CVecRef& x, const CVecRef&, const CVecRef&,
                                          VecRef g) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv), x.segment(nv, nv));
  g = frameVelocity(*model_, data_, frame_);
}

void FrameSpatialVelocityConstraint::jacobian(double, const CVecRef& x, const CVecRef&,
                                              const CVecRef&, MatRef Gx, MatRef Gu, MatRef Gp,
                                              VecRef) {
  const int nv = model_->nv;
  kinematicsDerivatives(*model_, data_, ddata_, x.head(nv), x.segment(nv, nv), zero_);
  frameVelocityDerivatives(*model_, data_, ddata_, frame_, dvdq_, dvdv_);
  Gx.leftCols(nv) = dvdq_;
  Gx.rightCols(nv) = dvdv_;
  Gu.setZero();
  Gp.setZero();
}

void FrameSpatialVelocityConstraint::weightedHessian(double, const CVecRef& x, const CVecRef&,
                                                     const CVecRef&, const CVecRef& lambda,
                                                     MatRef H) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv));
  H.setZero();
  addFrameVelocityHessian(*model_, data_, kd_, frame_, x.segment(nv, nv), lambda.head<3>(),
                          lambda.tail<3>(), H.topLeftCorner(2 * nv, 2 * nv));
}

// ---------------------------------------------------------------------------------------------
LateralSeparationConstraint::LateralSeparationConstraint(std::shared_ptr<const Model> model,
                                                         int leftFrame, int rightFrame,
                                                         double minimum)
    : model_(std::move(model)),
      left_(checkedFrame(*model_, leftFrame)),
      right_(checkedFrame(*model_, rightFrame)),
      data_(*model_),
      Jl_(MatX::Zero(3, model_->nv)),
      Jr_(MatX::Zero(3, model_->nv)),
      kd_(*model_) {
  lower = Eigen::VectorXd::Constant(1, minimum);
  upper = Eigen::VectorXd::Constant(1, std::numeric_limits<double>::infinity());
}

void LateralSeparationConstraint::eval(double, const CVecRef& x, const CVecRef&, const CVecRef&,
                                       VecRef g) {
  forwardKinematics(*model_, data_, x.head(model_->nv));
  g[0] = framePlacement(*model_, data_, left_).p[1] - framePlacement(*model_, data_, right_).p[1];
}

void LateralSeparationConstraint::jacobian(double, const CVecRef& x, const CVecRef&, const CVecRef&,
                                           MatRef Gx, MatRef Gu, MatRef Gp, VecRef) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv));
  framePointJacobian(*model_, data_, left_, Jl_);
  framePointJacobian(*model_, data_, right_, Jr_);
  Gx.setZero();
  Gu.setZero();
  Gp.setZero();
  Gx.row(0).head(nv) = Jl_.row(1) - Jr_.row(1);
}

void LateralSeparationConstraint::weightedHessian(double, const CVecRef& x, const CVecRef&,
                                                  const CVecRef&, const CVecRef& lambda, MatRef H) {
  const int nv = model_->nv;
  forwardKinematics(*model_, data_, x.head(nv));
  H.setZero();
  addFramePoseHessian(*model_, data_, kd_, left_, lambda[0] * Vec3::UnitY(), Mat3::Zero(),
                      H.topLeftCorner(nv, nv));
  addFramePoseHessian(*model_, data_, kd_, right_, -lambda[0] * Vec3::UnitY(), Mat3::Zero(),
                      H.topLeftCorner(nv, nv));
}

}  // namespace colloco
