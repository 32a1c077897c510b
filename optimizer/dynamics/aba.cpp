#include "colloco/dynamics/aba.hpp"

#include <cmath>

#include "joint.hpp"
#include "sincos.hpp"

namespace colloco {

// The recursion runs in the world frame (as Pinocchio 3 does): articulated inertias of children
// then add to their parent's without a change of frame, which saves the 6×6 congruence per body.
const VecX& aba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                const std::vector<Vec6>* fext) {
  const int n = model.nbodies;
  // pass 1: placements, world-frame joint axes, velocities, inertias and bias forces
  detail::sinCosAll(q, data.sinq, data.cosq);
  for (int i = 0; i < n; ++i) {
    detail::placeBodyTrig(model, data, i, q[i], data.sinq[i], data.cosq[i], data.oS[i]);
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
    const double Dinv = 1.0 / (S.dot(U) + model.armature[i]);  // the rotor's own inertia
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
