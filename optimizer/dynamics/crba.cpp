#include "colloco/dynamics/crba.hpp"

#include "joint.hpp"
#include "sincos.hpp"

namespace colloco {

// The recursion runs in the world frame (as aba does): composite inertias of children add to
// their parent's without a change of frame, and the force F_i = Ycrb_i S_i that accelerates
// subtree i along its joint is projected on every ancestor's world-frame axis without being
// carried up joint by joint. The inertias are kept by their ten parameters (Data::OriginInertia,
// world frame). Massless bodies (the floating base's virtual ones) contribute nothing: their
// composite inertia is their only child's, so the base block of M comes straight from the root's
// composite.
const MatX& crba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  const int n = model.nbodies;
  detail::sinCosAll(q, data.sinq, data.cosq);
  for (int i = 0; i < n; ++i) {
    detail::placeBodyTrig(model, data, i, q[i], data.sinq[i], data.cosq[i], data.oS[i]);
    Data::OriginInertia& Y = data.oYcrb[i];
    if (data.joint[i].massless) {
      Y.mass = 0.0;
      Y.h.setZero();
      Y.Io.setZero();
      continue;
    }
    // the body's inertia about the world origin: Io = R Ic Rᵀ + m (|c|² 1 − c cᵀ), c = R com + p
    const SE3& o = data.oMi[i];
    const Inertia& I = model.inertia[i];
    Vec3 c;
    c.noalias() = o.R * I.com;
    c += o.p;
    Mat3 RI;
    RI.noalias() = o.R * I.inertiaCom;
    Y.Io.noalias() = RI * o.R.transpose();
    Y.mass = I.mass;
    Y.h = I.mass * c;
    Y.Io.noalias() -= Y.h * c.transpose();
    Y.Io.diagonal().array() += Y.h.dot(c);
  }
  for (int i = n - 1; i >= 0; --i) {
    const Vec6& S = data.oS[i];
    const Data::OriginInertia& Y = data.oYcrb[i];
    const auto w = S.head<3>();
    const auto v = S.tail<3>();
    Vec6 F;
    F.head<3>().noalias() = Y.Io * w;
    F.head<3>() += Y.h.cross(v);
    F.tail<3>() = Y.mass * v - Y.h.cross(w);
    data.M(i, i) = S.dot(F) + model.armature[i];
    for (int j = model.parent[i]; j >= 0; j = model.parent[j]) {
      const double mij = data.oS[j].dot(F);
      data.M(i, j) = mij;
      data.M(j, i) = mij;
    }
    const int p = model.parent[i];
    if (p >= 0) {
      Data::OriginInertia& Yp = data.oYcrb[p];
      Yp.mass += Y.mass;
      Yp.h += Y.h;
      Yp.Io += Y.Io;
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
