#include "colloco/dynamics/aba.hpp"

#include "joint.hpp"

namespace colloco {

const VecX& aba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& tau,
                const std::vector<Vec6>* fext) {
  const int n = model.nbodies;
  // pass 1: kinematics, velocity-product terms, rigid-body inertias and bias forces
  for (int i = 0; i < n; ++i) {
    detail::updatePlacement(model, data, i, q[i]);
    const int p = model.parent[i];
    const Vec6 vJ = data.S[i] * v[i];
    if (p >= 0) {
      data.v[i] = data.liMi[i].actInvMotion(data.v[p]) + vJ;
      data.c[i] = crossMotion(data.v[i], vJ);
    } else {
      data.v[i] = vJ;
      data.c[i].setZero();
    }
    const Inertia& I = model.inertia[i];
    data.IA[i] = I.matrix();
    data.pA[i] = crossForce(data.v[i], I * data.v[i]);
    if (fext) data.pA[i] -= (*fext)[i];
  }
  // pass 2: articulated-body inertias, leaves to root
  for (int i = n - 1; i >= 0; --i) {
    data.U[i].noalias() = data.IA[i] * data.S[i];
    const double D = data.S[i].dot(data.U[i]);
    data.Dinv[i] = 1.0 / D;
    data.u[i] = tau[i] - data.S[i].dot(data.pA[i]);
    const int p = model.parent[i];
    if (p >= 0) {
      const Mat6 Ia = data.IA[i] - data.U[i] * (data.U[i].transpose() * data.Dinv[i]);
      const Vec6 pa = data.pA[i] + Ia * data.c[i] + data.U[i] * (data.u[i] * data.Dinv[i]);
      detail::addInertiaToParent(data.liMi[i], Ia, data.IA[p]);
      data.pA[p] += data.liMi[i].actForce(pa);
    }
  }
  // pass 3: accelerations, root to leaves
  const Vec6 a0 = detail::gravityOffset(model);
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    data.ag[i] = data.liMi[i].actInvMotion(p >= 0 ? data.ag[p] : a0) + data.c[i];
    data.qdd[i] = (data.u[i] - data.U[i].dot(data.ag[i])) * data.Dinv[i];
    data.ag[i] += data.S[i] * data.qdd[i];
  }
  return data.qdd;
}

}  // namespace colloco
