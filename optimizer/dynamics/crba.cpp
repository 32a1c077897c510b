#include "colloco/dynamics/crba.hpp"

#include "joint.hpp"
#include "sincos.hpp"

namespace colloco {

namespace {

using OriginInertia = Data::OriginInertia;

/// Momentum Y m of the motion m = [ω; v] under the inertia Y about the frame's origin (both in
/// the same frame): [Io ω + h × v; m v − h × ω].
inline Vec6 momentum(const OriginInertia& Y, const Vec6& m) {
  const Vec3 w = m.head<3>();
  const Vec3 v = m.tail<3>();
  Vec6 out;
  out.head<3>().noalias() = Y.Io * w;
  out.head<3>() += Y.h.cross(v);
  out.tail<3>() = Y.mass * v - Y.h.cross(w);
  return out;
}

/// Momentum Y S of body i's joint motion S (body frame): for a revolute joint S = [a; 0], for a
/// prismatic one S = [0; a], with a = model.axis[i].
inline Vec6 jointMomentum(const Model& model, const OriginInertia& Y, int i) {
  const Vec3& a = model.axis[i];
  Vec6 out;
  if (model.jointType[i] == JointType::Revolute) {
    out.head<3>().noalias() = Y.Io * a;
    out.tail<3>() = a.cross(Y.h);
  } else {
    out.head<3>() = Y.h.cross(a);
    out.tail<3>() = Y.mass * a;
  }
  return out;
}

/// Sᵀ F for body i's joint motion S (body frame) and a force F in body i's frame.
inline double jointProjection(const Model& model, const Data::JointCache& jc, int i,
                              const Vec6& F) {
  if (model.jointType[i] == JointType::Revolute) {
    if (jc.axisIndex >= 0) return jc.axisSign * F[jc.axisIndex];
    return model.axis[i].dot(F.head<3>());
  }
  return model.axis[i].dot(F.tail<3>());
}

/// F (a force in body i's frame) expressed in its parent's frame: liMi[i].actForce(F), with the
/// elementary rotation's two-component products for a revolute joint about ±e_k whose placement
/// has no rotation.
inline void forceToParent(const Model& model, const Data& data, int i, Vec6& F) {
  const Data::JointCache& jc = data.joint[i];
  const SE3& X = data.liMi[i];
  Vec3 f, n;
  if (model.jointType[i] == JointType::Revolute && jc.axisIndex >= 0) {
    // R = Rk(±q): R v = v along e_k, (c v_a − s v_b, s v_a + c v_b) in the other two axes
    const int k = jc.axisIndex, a = (k + 1) % 3, b = (k + 2) % 3;
    const double s = jc.axisSign * data.sinq[i], c = data.cosq[i];
    f[k] = F[3 + k];
    f[a] = c * F[3 + a] - s * F[3 + b];
    f[b] = s * F[3 + a] + c * F[3 + b];
    n[k] = F[k];
    n[a] = c * F[a] - s * F[b];
    n[b] = s * F[a] + c * F[b];
  } else if (jc.identityRotation && model.jointType[i] == JointType::Prismatic) {
    f = F.tail<3>();
    n = F.head<3>();
  } else {
    f.noalias() = X.R * F.tail<3>();
    n.noalias() = X.R * F.head<3>();
  }
  F.tail<3>() = f;
  F.head<3>() = n + X.p.cross(f);
}

/// Adds Y (about body b's origin, b's frame) to Ya (about a's origin, a's frame), where aMb is the
/// placement of b in a. With hR = R h: h_a += hR + m p and
/// Io_a += R Io Rᵀ + (2 hR·p + m |p|²) 1 − hR pᵀ − p hRᵀ − m p pᵀ (the parallel-axis shift of
/// the origin, written in the rotated first moment so that nothing cancels at the centre of mass).
inline void addToParent(const SE3& aMb, const OriginInertia& Y, OriginInertia& Ya) {
  const Mat3& R = aMb.R;
  const Vec3& p = aMb.p;
  const Vec3 hR = R * Y.h;
  Mat3 RI;
  RI.noalias() = R * Y.Io;
  const double m = Y.mass;
  const double diag = 2.0 * hR.dot(p) + m * p.squaredNorm();
  const Vec3 mp = m * p;
  // upper triangle of R Io Rᵀ − hR pᵀ − p hRᵀ − m p pᵀ, then the diagonal shift
  double e[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int c = r; c < 3; ++c) {
      e[r][c] = RI.row(r).dot(R.row(c)) - hR[r] * p[c] - p[r] * hR[c] - mp[r] * p[c];
    }
  }
  Ya.Io(0, 0) += e[0][0] + diag;
  Ya.Io(1, 1) += e[1][1] + diag;
  Ya.Io(2, 2) += e[2][2] + diag;
  Ya.Io(0, 1) += e[0][1];
  Ya.Io(1, 0) += e[0][1];
  Ya.Io(0, 2) += e[0][2];
  Ya.Io(2, 0) += e[0][2];
  Ya.Io(1, 2) += e[1][2];
  Ya.Io(2, 1) += e[1][2];
  Ya.h += hR + mp;
  Ya.mass += m;
}

}  // namespace

// Body frames: the composite inertia of subtree i (about body i's origin) and the force
// F_i = Ycrb_i S_i are carried up joint by joint. The placements come from the joint constants
// cached in Data, with the sines and cosines of all coordinates computed in one pass. The
// massless root chain 0 … r−1 (a floating base's virtual joints) adds no inertia, so its joints
// see the subtree of body r through Ycrb_r alone: with φ_k = S_k in body r's frame,
// M(i, k) = φ_kᵀ F_i once F_i reaches body r, and M(k, l) = φ_kᵀ Ycrb_r φ_l for k, l < r.
const MatX& crba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  const int n = model.nbodies;
  const int r = data.rootChain;
  detail::sinCosAll(q, data.sinq, data.cosq);
  Vec6 unusedAxis;
  for (int i = 0; i < n; ++i) {
    detail::placeBodyTrig<false>(model, data, i, q[i], data.sinq[i], data.cosq[i], unusedAxis);
    data.Ycrb[i] = data.Yo[i];
  }
  // φ_k, carried from body k's frame down the chain to body r's
  for (int k = 0; k < r; ++k) {
    Vec6 phi = data.S[k];
    for (int m = k + 1; m <= r; ++m) phi = data.liMi[m].actInvMotion(phi);
    data.rootChainAxis[k] = phi;
  }
  for (int i = n - 1; i >= r; --i) {
    Vec6 F = jointMomentum(model, data.Ycrb[i], i);
    data.M(i, i) = jointProjection(model, data.joint[i], i, F) + model.armature[i];
    int j = i;
    while (model.parent[j] >= r) {
      forceToParent(model, data, j, F);
      j = model.parent[j];
      const double mij = jointProjection(model, data.joint[j], j, F);
      data.M(i, j) = mij;
      data.M(j, i) = mij;
    }
    // here j = r when r > 0: F is in body r's frame
    for (int k = 0; k < r; ++k) {
      const double mik = data.rootChainAxis[k].dot(F);
      data.M(i, k) = mik;
      data.M(k, i) = mik;
    }
    const int p = model.parent[i];
    if (p >= r) addToParent(data.liMi[i], data.Ycrb[i], data.Ycrb[p]);
  }
  for (int k = r - 1; k >= 0; --k) {
    const Vec6 F = momentum(data.Ycrb[r], data.rootChainAxis[k]);
    data.M(k, k) = data.rootChainAxis[k].dot(F) + model.armature[k];
    for (int l = 0; l < k; ++l) {
      const double mkl = data.rootChainAxis[l].dot(F);
      data.M(k, l) = mkl;
      data.M(l, k) = mkl;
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
