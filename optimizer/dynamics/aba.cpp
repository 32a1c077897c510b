#include "colloco/dynamics/aba.hpp"

#include "joint.hpp"

namespace colloco {

// The recursion runs in the world frame (as Pinocchio 3 does): articulated inertias of children
// then add to their parent's without a change of frame, which saves the 6×6 congruence per body.
const VecX& aba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                const std::vector<Vec6>* fext) {
  const int n = model.nbodies;
  // pass 1: placements, world-frame joint axes, velocities, inertias and bias forces
  for (int i = 0; i < n; ++i) {
    detail::updatePlacement(model, data, i, q[i]);
    const int p = model.parent[i];
    const SE3& oMi = data.oMi[i];
    Vec6& S = data.oS[i];
    S = oMi.actMotion(data.S[i]);
    const Vec6 vJ = S * v[i];
    if (p >= 0) {
      data.ov[i] = data.ov[p] + vJ;
      data.c[i] = crossMotion(data.ov[i], vJ);
    } else {
      data.ov[i] = vJ;
      data.c[i].setZero();
    }
    const Inertia& I = model.inertia[i];
    if (I.mass > 0.0 || !I.inertiaCom.isZero(0.0)) {
      const Inertia oI = I.transformedBy(oMi);
      data.IA[i] = oI.matrix();
      data.pA[i] = crossForce(data.ov[i], oI * data.ov[i]);
    } else {  // massless (e.g. the virtual floating-base bodies)
      data.IA[i].setZero();
      data.pA[i].setZero();
    }
    if (fext) data.pA[i] -= oMi.actForce((*fext)[i]);
  }
  // pass 2: articulated-body inertias, leaves to root
  for (int i = n - 1; i >= 0; --i) {
    const Vec6& S = data.oS[i];
    data.U[i].noalias() = data.IA[i] * S;
    const double D = S.dot(data.U[i]);
    data.Dinv[i] = 1.0 / D;
    data.u[i] = tau[i] - S.dot(data.pA[i]);
    const int p = model.parent[i];
    if (p >= 0) {
      data.IA[p].noalias() += data.IA[i];
      data.IA[p].noalias() -= data.U[i] * (data.U[i].transpose() * data.Dinv[i]);
      data.pA[p] += data.pA[i] + data.IA[i] * data.c[i] +
                    data.U[i] * ((data.u[i] - data.U[i].dot(data.c[i])) * data.Dinv[i]);
    }
  }
  // pass 3: accelerations, root to leaves
  const Vec6 a0 = detail::gravityOffset(model);
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    Vec6& oa = data.oa[i];
    oa = (p >= 0 ? data.oa[p] : a0) + data.c[i];
    data.qdd[i] = (data.u[i] - data.U[i].dot(oa)) * data.Dinv[i];
    oa += data.oS[i] * data.qdd[i];
  }
  return data.qdd;
}

}  // namespace colloco
