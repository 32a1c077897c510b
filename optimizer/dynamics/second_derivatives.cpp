#include "colloco/dynamics/second_derivatives.hpp"

#include <stdexcept>

#include "joint.hpp"
#include "sincos.hpp"

namespace colloco {

SecondDerivativeData::SecondDerivativeData(const Model& model) {
  const int n = model.nv;
  // entries between bodies on different branches are never written: they stay zero
  phi_qq = MatX::Zero(n, n);
  phi_qv = MatX::Zero(n, n);
  phi_vv = MatX::Zero(n, n);
  phi_qa = MatX::Zero(n, n);
  phi_q = VecX::Zero(n);
  phi_v = VecX::Zero(n);
  phi_a = VecX::Zero(n);
  for (auto* s : {&v, &a, &ap, &u, &f, &h, &abar, &vbar, &ubar, &dv, &da, &dap, &du, &df, &dabar,
                  &dvbar, &dubar})
    s->assign(n, Vec6::Zero());
  lambda = VecX::Zero(n);
  K = MatX::Zero(n, 3 * n);
}

namespace {

// I m for a body inertia about the body's origin (mass, first moment h, rotational inertia Io).
inline Vec6 inertiaTimes(const Data::OriginInertia& Y, const Vec6& m) {
  Vec6 out;
  const auto w = m.head<3>();
  const auto l = m.tail<3>();
  out.head<3>().noalias() = Y.Io * w;
  out.head<3>() += Y.h.cross(l);
  out.tail<3>() = Y.mass * l - Y.h.cross(w);
  return out;
}

// The joint axis S of body i (body frame) times s: [a s; 0] (revolute) or [0; a s] (prismatic).
inline Vec6 axisTimes(const Model& model, int i, double s) {
  Vec6 out;
  if (model.jointType[i] == JointType::Revolute) {
    out.head<3>() = model.axis[i] * s;
    out.tail<3>().setZero();
  } else {
    out.head<3>().setZero();
    out.tail<3>() = model.axis[i] * s;
  }
  return out;
}

// Sᵀ x for a motion or force x.
inline double axisDot(const Model& model, int i, const Vec6& x) {
  return model.jointType[i] == JointType::Revolute ? model.axis[i].dot(x.head<3>())
                                                   : model.axis[i].dot(x.tail<3>());
}

// S × m (motion cross product with the joint axis).
inline Vec6 axisCross(const Model& model, int i, const Vec6& m) {
  const Vec3& s = model.axis[i];
  Vec6 out;
  if (model.jointType[i] == JointType::Revolute) {
    out.head<3>() = s.cross(m.head<3>());
    out.tail<3>() = s.cross(m.tail<3>());
  } else {
    out.head<3>().setZero();
    out.tail<3>() = s.cross(m.head<3>());
  }
  return out;
}

// S ×* x (force cross product with the joint axis).
inline Vec6 axisCrossForce(const Model& model, int i, const Vec6& x) {
  const Vec3& s = model.axis[i];
  Vec6 out;
  if (model.jointType[i] == JointType::Revolute) {
    out.head<3>() = s.cross(x.head<3>());
    out.tail<3>() = s.cross(x.tail<3>());
  } else {
    out.head<3>() = s.cross(x.tail<3>());
    out.tail<3>().setZero();
  }
  return out;
}

// The nominal sweeps: the Newton–Euler recursion with the λ-velocities u (forward), then the
// adjoint of φ = Σ uᵀ f + Σ armature λ a (reverse). With ⁱX_λ(q_i) the motion transform from the
// parent and ∂(ⁱX_λ m)/∂q_i = −S_i × (ⁱX_λ m):
//   ā_i = I_i u_i + Σ_c ᶜX_iᵀ ā_c
//   v̄_i = I_i (u_i × v_i) − u_i ×* I_i v_i + (S_i q̇_i) ×* ā_i + Σ_c ᶜX_iᵀ v̄_c
//   ū_i = f_i + Σ_c ᶜX_iᵀ ū_c
//   ∂φ/∂a_i = S_iᵀ ā_i + armature_i λ_i,  ∂φ/∂v_i = S_iᵀ v̄_i + (v_i × S_i)ᵀ ā_i,
//   ∂φ/∂q_i = −[ā_iᵀ (S_i × ap_i) + v̄_iᵀ (S_i × v_i) + ū_iᵀ (S_i × u_i)],
// ap_i = ⁱX_λ a_λ (S_i × S_i = 0 removes the joint's own terms from v_i and u_i).
void nominalSweeps(const Model& model, Data& data, SecondDerivativeData& d,
                   const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                   const Eigen::Ref<const VecX>& qdd, const Eigen::Ref<const VecX>& lambda,
                   const std::vector<Vec6>* fext) {
  const int n = model.nbodies;
  const Vec6 a0 = detail::gravityOffset(model);
  detail::sinCosAll(q, data.sinq, data.cosq);
  Vec6 unusedAxis;
  for (int i = 0; i < n; ++i) {
    detail::placeBodyTrig<false>(model, data, i, q[i], data.sinq[i], data.cosq[i], unusedAxis);
    const SE3& X = data.liMi[i];
    const int p = model.parent[i];
    const Vec6 sqd = axisTimes(model, i, qd[i]);
    if (p >= 0) {
      d.v[i] = X.actInvMotion(d.v[p]) + sqd;
      d.ap[i] = X.actInvMotion(d.a[p]);
      d.u[i] = X.actInvMotion(d.u[p]) + axisTimes(model, i, lambda[i]);
    } else {
      d.v[i] = sqd;
      d.ap[i] = X.actInvMotion(a0);
      d.u[i] = axisTimes(model, i, lambda[i]);
    }
    d.a[i] = d.ap[i] + axisTimes(model, i, qdd[i]) + crossMotion(d.v[i], sqd);
    const Data::OriginInertia& Y = data.Yo[i];
    d.h[i] = inertiaTimes(Y, d.v[i]);
    d.f[i] = inertiaTimes(Y, d.a[i]) + crossForce(d.v[i], d.h[i]);
    if (fext) d.f[i] -= (*fext)[i];
    d.abar[i].setZero();
    d.vbar[i].setZero();
    d.ubar[i].setZero();
  }
  for (int i = n - 1; i >= 0; --i) {
    const Data::OriginInertia& Y = data.Yo[i];
    Vec6& ab = d.abar[i];
    Vec6& vb = d.vbar[i];
    Vec6& ub = d.ubar[i];
    ab += inertiaTimes(Y, d.u[i]);
    vb += inertiaTimes(Y, crossMotion(d.u[i], d.v[i])) - crossForce(d.u[i], d.h[i]) +
          axisCrossForce(model, i, ab) * qd[i];
    ub += d.f[i];
    d.phi_a[i] = axisDot(model, i, ab) + model.armature[i] * lambda[i];
    d.phi_v[i] = axisDot(model, i, vb) + crossMotion(d.v[i], axisTimes(model, i, 1.0)).dot(ab);
    d.phi_q[i] = -(ab.dot(axisCross(model, i, d.ap[i])) + vb.dot(axisCross(model, i, d.v[i])) +
                   ub.dot(axisCross(model, i, d.u[i])));
    const int p = model.parent[i];
    if (p >= 0) {
      const SE3& X = data.liMi[i];
      d.abar[p] += X.actForce(ab);
      d.vbar[p] += X.actForce(vb);
      d.ubar[p] += X.actForce(ub);
    }
  }
}

// One tangent sweep of nominalSweeps in the direction e_j of q (kPosition) or of v: the forward
// tangents are non-zero on the subtree of j only (bodies j..subtreeEnd[j]−1, depth-first order),
// the adjoints' on the subtree and the ancestors of j. Writes the non-zero entries of column j of
// phi_qq and row j of phi_qv, phi_qa (kPosition), or column j of phi_vv.
template <bool kPosition>
void tangentSweep(const Model& model, const Data& data, SecondDerivativeData& d,
                  const Eigen::Ref<const VecX>& qd, int j) {
  const int end = model.subtreeEnd[j];
  for (int k = j; k < end; ++k) {
    const SE3& X = data.liMi[k];
    Vec6& dv = d.dv[k];
    Vec6& du = d.du[k];
    Vec6& dap = d.dap[k];
    if (k == j) {
      if constexpr (kPosition) {
        dv = -axisCross(model, k, d.v[k]);
        du = -axisCross(model, k, d.u[k]);
        dap = -axisCross(model, k, d.ap[k]);
      } else {
        dv = axisTimes(model, k, 1.0);
        du.setZero();
        dap.setZero();
      }
    } else {
      const int p = model.parent[k];
      dv = X.actInvMotion(d.dv[p]);
      du = X.actInvMotion(d.du[p]);
      dap = X.actInvMotion(d.da[p]);
    }
    const Vec6 sqd = axisTimes(model, k, qd[k]);
    d.da[k] = dap + crossMotion(dv, sqd);
    if (!kPosition && k == j) d.da[k] += crossMotion(d.v[k], axisTimes(model, k, 1.0));
    const Data::OriginInertia& Y = data.Yo[k];
    d.df[k] =
        inertiaTimes(Y, d.da[k]) + crossForce(dv, d.h[k]) + crossForce(d.v[k], inertiaTimes(Y, dv));
    d.dabar[k].setZero();
    d.dvbar[k].setZero();
    d.dubar[k].setZero();
  }
  for (int i = model.parent[j]; i >= 0; i = model.parent[i]) {
    d.dabar[i].setZero();
    d.dvbar[i].setZero();
    d.dubar[i].setZero();
  }
  for (int k = end - 1; k >= j; --k) {
    const Data::OriginInertia& Y = data.Yo[k];
    Vec6& dab = d.dabar[k];
    Vec6& dvb = d.dvbar[k];
    Vec6& dub = d.dubar[k];
    const Vec6& dv = d.dv[k];
    const Vec6& du = d.du[k];
    dab += inertiaTimes(Y, du);
    dvb += inertiaTimes(Y, crossMotion(du, d.v[k]) + crossMotion(d.u[k], dv)) -
           crossForce(du, d.h[k]) - crossForce(d.u[k], inertiaTimes(Y, dv)) +
           axisCrossForce(model, k, dab) * qd[k];
    if (!kPosition && k == j) dvb += axisCrossForce(model, k, d.abar[k]);
    dub += d.df[k];
    const Vec6 S = axisTimes(model, k, 1.0);
    const double dgv = axisDot(model, k, dvb) + crossMotion(dv, S).dot(d.abar[k]) +
                       crossMotion(d.v[k], S).dot(dab);
    if constexpr (kPosition) {
      d.phi_qv(j, k) = dgv;
      d.phi_qa(j, k) = axisDot(model, k, dab);
      d.phi_qq(k, j) =
          -(dab.dot(axisCross(model, k, d.ap[k])) + d.abar[k].dot(axisCross(model, k, d.dap[k])) +
            dvb.dot(axisCross(model, k, d.v[k])) + d.vbar[k].dot(axisCross(model, k, dv)) +
            dub.dot(axisCross(model, k, d.u[k])) + d.ubar[k].dot(axisCross(model, k, du)));
    } else {
      d.phi_vv(k, j) = dgv;
    }
    const int p = model.parent[k];
    if (p < 0) continue;
    // the transposed transform's own tangent at k = j: ∂(ᵏX_pᵀ x)/∂q_k = ᵏX_pᵀ (S_k ×* x)
    const SE3& X = data.liMi[k];
    if (kPosition && k == j) {
      d.dabar[p] += X.actForce(dab + axisCrossForce(model, k, d.abar[k]));
      d.dvbar[p] += X.actForce(dvb + axisCrossForce(model, k, d.vbar[k]));
      d.dubar[p] += X.actForce(dub + axisCrossForce(model, k, d.ubar[k]));
    } else {
      d.dabar[p] += X.actForce(dab);
      d.dvbar[p] += X.actForce(dvb);
      d.dubar[p] += X.actForce(dub);
    }
  }
  // the ancestors of j: only their adjoints move
  for (int i = model.parent[j]; i >= 0; i = model.parent[i]) {
    const Vec6& dab = d.dabar[i];
    Vec6& dvb = d.dvbar[i];
    const Vec6& dub = d.dubar[i];
    dvb += axisCrossForce(model, i, dab) * qd[i];
    const double dgv =
        axisDot(model, i, dvb) + crossMotion(d.v[i], axisTimes(model, i, 1.0)).dot(dab);
    if constexpr (kPosition) {
      d.phi_qv(j, i) = dgv;
      d.phi_qa(j, i) = axisDot(model, i, dab);
      d.phi_qq(i, j) =
          -(dab.dot(axisCross(model, i, d.ap[i])) + dvb.dot(axisCross(model, i, d.v[i])) +
            dub.dot(axisCross(model, i, d.u[i])));
    } else {
      d.phi_vv(i, j) = dgv;
    }
    const int p = model.parent[i];
    if (p < 0) continue;
    const SE3& X = data.liMi[i];
    d.dabar[p] += X.actForce(dab);
    d.dvbar[p] += X.actForce(dvb);
    d.dubar[p] += X.actForce(dub);
  }
}

}  // namespace

void rneaWeightedHessian(const Model& model, Data& data, SecondDerivativeData& d2data,
                         const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                         const Eigen::Ref<const VecX>& a, const Eigen::Ref<const VecX>& lambda,
                         const std::vector<Vec6>* fext) {
  nominalSweeps(model, data, d2data, q, v, a, lambda, fext);
  for (int j = 0; j < model.nv; ++j) {
    tangentSweep<true>(model, data, d2data, v, j);
    tangentSweep<false>(model, data, d2data, v, j);
  }
}

void forwardDynamicsWeightedHessian(const Model& model, Data& data, DerivativeData& ddata,
                                    SecondDerivativeData& d2data, const Eigen::Ref<const VecX>& q,
                                    const Eigen::Ref<const VecX>& v,
                                    const Eigen::Ref<const VecX>& tau,
                                    const Eigen::Ref<const VecX>& w, Eigen::Ref<MatX> H,
                                    const std::vector<Vec6>* fext) {
  const int n = model.nv;
  if (H.rows() != 3 * n || H.cols() != 3 * n)
    throw std::invalid_argument("forwardDynamicsWeightedHessian: H must be 3 nv x 3 nv");
  abaDerivatives(model, data, ddata, q, v, tau, fext);
  d2data.lambda.noalias() = ddata.dqdd_dtau * w;  // M⁻¹ w (M⁻¹ symmetric)
  rneaWeightedHessian(model, data, d2data, q, v, data.qdd, d2data.lambda, fext);
  // K = C a_z with C = phi_qa; H = −(∇²φ + Ĉ a_z + a_zᵀ Ĉᵀ), Ĉ = [C; 0; 0]
  const MatX& C = d2data.phi_qa;
  MatX& K = d2data.K;
  K.leftCols(n).noalias() = C * ddata.dqdd_dq;
  K.middleCols(n, n).noalias() = C * ddata.dqdd_dv;
  K.rightCols(n).noalias() = C * ddata.dqdd_dtau;
  H.topLeftCorner(n, n) = -(d2data.phi_qq + K.leftCols(n) + K.leftCols(n).transpose());
  H.block(0, n, n, n) = -(d2data.phi_qv + K.middleCols(n, n));
  H.block(n, 0, n, n) = H.block(0, n, n, n).transpose();
  H.block(0, 2 * n, n, n) = -K.rightCols(n);
  H.block(2 * n, 0, n, n) = -K.rightCols(n).transpose();
  H.block(n, n, n, n) = -d2data.phi_vv;
  H.block(n, 2 * n, n, n).setZero();
  H.block(2 * n, n, n, 2 * n).setZero();
}

}  // namespace colloco
