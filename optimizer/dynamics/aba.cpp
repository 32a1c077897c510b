#include "colloco/dynamics/aba.hpp"

#include <cmath>

#include "joint.hpp"

namespace colloco {

namespace {

/// oR = pR · Rk(angle): the elementary rotation about axis e_k touches two columns only.
inline void rotateAboutAxis(const Mat3& pR, int k, double s, double c, Mat3& oR) {
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  oR.col(k) = pR.col(k);
  oR.col(a) = c * pR.col(a) + s * pR.col(b);
  oR.col(b) = c * pR.col(b) - s * pR.col(a);
}

/// R = Rk(angle), the elementary rotation about axis e_k.
inline void elementaryRotation(int k, double s, double c, Mat3& R) {
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  R.setZero();
  R(k, k) = 1.0;
  R(a, a) = c;
  R(b, b) = c;
  R(b, a) = s;
  R(a, b) = -s;
}

/// Placement of body i (liMi, oMi) and its joint axis in the world (oS) for coordinate qi.
inline void placeBody(const Model& model, Data& data, int i, double qi) {
  const Data::JointCache& jc = data.joint[i];
  const SE3& X = model.jointPlacement[i];
  const int p = model.parent[i];
  SE3& li = data.liMi[i];
  SE3& o = data.oMi[i];
  Vec6& S = data.oS[i];
  if (model.jointType[i] == JointType::Revolute) {
    const double s = std::sin(qi), c = std::cos(qi);
    li.p = X.p;
    if (jc.axisIndex >= 0) {
      const int k = jc.axisIndex;
      const double sk = jc.axisSign * s;
      elementaryRotation(k, sk, c, li.R);
      if (p >= 0) {
        rotateAboutAxis(data.oMi[p].R, k, sk, c, o.R);
      } else {
        o.R = li.R;
      }
      S.head<3>() = jc.axisSign * o.R.col(k);
    } else {
      li.R = X.R + s * jc.Rs + (1.0 - c) * jc.Rc;
      if (p >= 0) {
        o.R.noalias() = data.oMi[p].R * li.R;
      } else {
        o.R = li.R;
      }
      S.head<3>().noalias() = o.R * model.axis[i];
    }
    if (p >= 0) {
      o.p.noalias() = data.oMi[p].R * li.p;
      o.p += data.oMi[p].p;
    } else {
      o.p = li.p;
    }
    S.tail<3>() = o.p.cross(S.head<3>());
  } else {
    li.R = X.R;
    li.p = X.p + jc.parentAxis * qi;
    if (p >= 0) {
      const SE3& op = data.oMi[p];
      if (jc.identityRotation) {
        o.R = op.R;
      } else {
        o.R.noalias() = op.R * X.R;
      }
      o.p.noalias() = op.R * li.p;
      o.p += op.p;
      S.tail<3>().noalias() = op.R * jc.parentAxis;
    } else {
      o.R = li.R;
      o.p = li.p;
      S.tail<3>() = jc.parentAxis;
    }
    S.head<3>().setZero();
  }
}

}  // namespace

// The recursion runs in the world frame (as Pinocchio 3 does): articulated inertias of children
// then add to their parent's without a change of frame, which saves the 6×6 congruence per body.
const VecX& aba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                const std::vector<Vec6>* fext) {
  const int n = model.nbodies;
  // pass 1: placements, world-frame joint axes, velocities, inertias and bias forces
  for (int i = 0; i < n; ++i) {
    placeBody(model, data, i, q[i]);
    const int p = model.parent[i];
    const SE3& oMi = data.oMi[i];
    const Vec6& S = data.oS[i];
    Vec6& ov = data.ov[i];
    if (p >= 0) {
      ov = data.ov[p] + S * v[i];
      data.c[i] = crossMotion(data.ov[p], S) * v[i];
    } else {
      ov = S * v[i];
      data.c[i].setZero();
    }
    const Inertia& I = model.inertia[i];
    Mat6& IA = data.IA[i];
    Vec6& pA = data.pA[i];
    if (I.mass > 0.0 || !I.inertiaCom.isZero(0.0)) {
      // the body's inertia in the world frame: mass m, centre of mass cw, Icw about it
      const double m = I.mass;
      Vec3 cw;
      cw.noalias() = oMi.R * I.com;
      cw += oMi.p;
      Mat3 RI;
      RI.noalias() = oMi.R * I.inertiaCom;
      Mat3 Icw;
      Icw.noalias() = RI * oMi.R.transpose();
      // its 6×6 matrix [Icw − m [cw]x², m [cw]x; −m [cw]x, m 1], with −[c]x² = |c|² 1 − c cᵀ
      const Vec3 mc = m * cw;
      IA.topLeftCorner<3, 3>().noalias() = Icw - mc * cw.transpose();
      IA.topLeftCorner<3, 3>().diagonal().array() += mc.dot(cw);
      IA.topRightCorner<3, 3>() << 0.0, -mc.z(), mc.y(), mc.z(), 0.0, -mc.x(), -mc.y(), mc.x(), 0.0;
      IA.bottomLeftCorner<3, 3>() = -IA.topRightCorner<3, 3>();
      IA.bottomRightCorner<3, 3>() = Mat3::Identity() * m;
      // bias force ov ×* (I ov), with the momentum I ov = [Icw w + cw × h; m (v − cw × w)]
      const auto w = ov.head<3>();
      Vec6 h;
      h.tail<3>() = m * ov.tail<3>() - mc.cross(w);
      h.head<3>().noalias() = Icw * w;
      h.head<3>() += cw.cross(h.tail<3>());
      pA = crossForce(ov, h);
    } else {  // massless (e.g. the virtual floating-base bodies)
      IA.setZero();
      pA.setZero();
    }
    if (fext) pA -= oMi.actForce((*fext)[i]);
  }
  // pass 2: articulated-body inertias, leaves to root
  for (int i = n - 1; i >= 0; --i) {
    const Vec6& S = data.oS[i];
    const Mat6& IA = data.IA[i];
    Vec6& U = data.U[i];
    U.noalias() = IA * S;
    const double Dinv = 1.0 / S.dot(U);
    data.Dinv[i] = Dinv;
    const double ui = tau[i] - S.dot(data.pA[i]);
    data.u[i] = ui;
    const int p = model.parent[i];
    if (p >= 0) {
      const Vec6& c = data.c[i];
      Vec6& pAp = data.pA[p];
      pAp += data.pA[i];
      pAp.noalias() += IA * c;
      pAp += U * ((ui - U.dot(c)) * Dinv);
      Mat6& IAp = data.IA[p];
      const Vec6 DU = Dinv * U;
      for (int j = 0; j < 6; ++j) IAp.col(j) += IA.col(j) - U * DU[j];
    }
  }
  // pass 3: accelerations, root to leaves
  const Vec6 a0 = detail::gravityOffset(model);
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    Vec6& oa = data.oa[i];
    oa = (p >= 0 ? data.oa[p] : a0) + data.c[i];
    const double qdd = (data.u[i] - data.U[i].dot(oa)) * data.Dinv[i];
    data.qdd[i] = qdd;
    oa += data.oS[i] * qdd;
  }
  return data.qdd;
}

}  // namespace colloco
