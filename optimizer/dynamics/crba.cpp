#include "colloco/dynamics/crba.hpp"

#include "joint.hpp"

namespace colloco {

// World-frame CRBA: with every motion subspace S_j and every composite inertia in the world
// frame, M(i, j) = S_jᵀ (Y_i S_i) for each ancestor j of i needs no transform along the way, and
// a parent's composite inertia is the plain sum of its children's in the additive form of
// Data::crbMass / crbMoment / crbInertia. (Massless bodies, such as the virtual joints of a
// floating base, add nothing.)
const MatX& crba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  const int n = model.nbodies;
  for (int i = 0; i < n; ++i) {
    detail::placeBody(model, data, i, q[i], data.oS[i]);
    const Inertia& I = model.inertia[i];
    const SE3& oMi = data.oMi[i];
    data.crbMass[i] = I.mass;
    if (I.mass == 0.0 && I.inertiaCom.isZero(0.0)) {
      data.crbMoment[i].setZero();
      data.crbInertia[i].setZero();
      continue;
    }
    const Vec3 c = oMi.actPoint(I.com);
    data.crbMoment[i] = I.mass * c;
    Mat3 RI;
    RI.noalias() = oMi.R * I.inertiaCom;
    Mat3& J = data.crbInertia[i];
    J.noalias() = RI * oMi.R.transpose();
    // − m [c]×[c]× = m (|c|² 1 − c cᵀ)
    J.noalias() -= I.mass * (c * c.transpose());
    J.diagonal().array() += I.mass * c.squaredNorm();
  }
  for (int i = n - 1; i >= 0; --i) {
    const Vec6& S = data.oS[i];
    const Vec3 w = S.head<3>(), v = S.tail<3>();
    const Vec3& h = data.crbMoment[i];
    // F = Y_i S_i = [J_o ω + h × v; m v − h × ω]
    Vec6 F;
    F.head<3>().noalias() = data.crbInertia[i] * w;
    F.head<3>() += h.cross(v);
    F.tail<3>() = data.crbMass[i] * v - h.cross(w);
    data.M(i, i) = S.dot(F) + model.armature[i];
    for (int j = model.parent[i]; j >= 0; j = model.parent[j]) {
      const double mij = data.oS[j].dot(F);
      data.M(i, j) = mij;
      data.M(j, i) = mij;
    }
    const int p = model.parent[i];
    if (p >= 0) {
      data.crbMass[p] += data.crbMass[i];
      data.crbMoment[p] += h;
      data.crbInertia[p] += data.crbInertia[i];
    }
  }
  return data.M;
}

void choleskyFactor(const Model& model, Data& data) {
  MatX& H = data.Mfac;
  H = data.M;
  const int n = model.nbodies;
  for (int k = n - 1; k >= 0; --k) {
    for (int i = model.parent[k]; i >= 0; i = model.parent[i]) {
      const double a = H(k, i) / H(k, k);
      for (int j = i; j >= 0; j = model.parent[j]) H(i, j) -= a * H(k, j);
      H(k, i) = a;
    }
  }
}

namespace {
// Solves Lᵀ D L x = b in place for one column b, with L and D packed in H.
template <class Column>
void solveColumn(const Model& model, const MatX& H, Column&& b) {
  const int n = model.nbodies;
  for (int i = n - 1; i >= 0; --i) {
    for (int j = model.parent[i]; j >= 0; j = model.parent[j]) b[j] -= H(i, j) * b[i];
  }
  for (int i = 0; i < n; ++i) b[i] /= H(i, i);
  for (int i = 0; i < n; ++i) {
    for (int j = model.parent[i]; j >= 0; j = model.parent[j]) b[i] -= H(i, j) * b[j];
  }
}
}  // namespace

void choleskySolve(const Model& model, const Data& data, Eigen::Ref<VecX> b) {
  solveColumn(model, data.Mfac, b);
}

void choleskySolveColumns(const Model& model, const Data& data, Eigen::Ref<MatX> B) {
  for (int c = 0; c < B.cols(); ++c) solveColumn(model, data.Mfac, B.col(c));
}

}  // namespace colloco
