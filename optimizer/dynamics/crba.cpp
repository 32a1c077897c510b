#include "colloco/dynamics/crba.hpp"

#include "joint.hpp"
#include "sincos.hpp"

namespace colloco {

namespace {

using OriginInertia = Data::OriginInertia;

/// data.liMi[i] for coordinate qi with s = sin(qi), c = cos(qi): the elementary rotation for a
/// revolute joint about ±e_k whose placement has no rotation, else Rodrigues' formula from the
/// cached constants (see Data::JointCache).
inline void placeInParent(const Model& model, Data& data, int i, double qi, double s, double c) {
  const Data::JointCache& jc = data.joint[i];
  const SE3& X = model.jointPlacement[i];
  SE3& li = data.liMi[i];
  if (model.jointType[i] == JointType::Revolute) {
    li.p = X.p;
    if (jc.axisIndex >= 0) {
      detail::elementaryRotation(jc.axisIndex, jc.axisSign * s, c, li.R);
    } else {
      li.R = X.R + s * jc.Rs + (1.0 - c) * jc.Rc;
    }
  } else {
    li.R = X.R;
    li.p = X.p + jc.parentAxis * qi;
  }
}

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

/// M(k, i) = M(i, k) = S_iᵀ F_k for the forces F_k of bodies k in [i, end), given in body i's
/// frame (S_i = [a; 0] for a revolute joint, [0; a] for a prismatic one, a = ±e_k picks one
/// component).
inline void projectForces(const Model& model, const Data& data, int i, int end, MatX& M) {
  const Data::JointCache& jc = data.joint[i];
  const Vec6* F = data.crbaForce.data();
  const Vec3& a = model.axis[i];
  if (model.jointType[i] == JointType::Revolute && jc.axisIndex >= 0) {
    const int k = jc.axisIndex;
    const double sign = jc.axisSign;
    for (int b = i; b < end; ++b) M(b, i) = sign * F[b][k];
  } else if (model.jointType[i] == JointType::Revolute) {
    for (int b = i; b < end; ++b) M(b, i) = a.dot(F[b].head<3>());
  } else {
    for (int b = i; b < end; ++b) M(b, i) = a.dot(F[b].tail<3>());
  }
  for (int b = i + 1; b < end; ++b) M(i, b) = M(b, i);
}

/// The forces F_k of bodies k in [i, end), given in body i's frame, expressed in its parent's:
/// liMi[i].actForce(F_k). For a revolute joint about ±e_k with an unrotated placement the
/// rotation touches two components.
inline void forcesToParent(const Model& model, Data& data, int i, int end) {
  const Data::JointCache& jc = data.joint[i];
  const SE3& X = data.liMi[i];
  Vec6* F = data.crbaForce.data();
  if (model.jointType[i] == JointType::Revolute && jc.axisIndex >= 0) {
    // R = Rk(±q): R v keeps v_k and maps (v_a, v_b) to (c v_a − s v_b, s v_a + c v_b)
    const int k = jc.axisIndex, a = (k + 1) % 3, b = (k + 2) % 3;
    const double s = jc.axisSign * data.sinq[i], c = data.cosq[i];
    const Vec3& p = X.p;
    for (int j = i; j < end; ++j) {
      Vec6& G = F[j];
      Vec3 f, n;
      f[k] = G[3 + k];
      f[a] = c * G[3 + a] - s * G[3 + b];
      f[b] = s * G[3 + a] + c * G[3 + b];
      n[k] = G[k];
      n[a] = c * G[a] - s * G[b];
      n[b] = s * G[a] + c * G[b];
      G.tail<3>() = f;
      G.head<3>() = n + p.cross(f);
    }
  } else if (model.jointType[i] == JointType::Prismatic && jc.identityRotation) {
    const Vec3& p = X.p;
    for (int j = i; j < end; ++j) F[j].head<3>() += p.cross(F[j].tail<3>());
  } else {
    const Mat3& R = X.R;
    const Vec3& p = X.p;
    for (int j = i; j < end; ++j) {
      Vec6& G = F[j];
      Vec3 f, n;
      f.noalias() = R * G.tail<3>();
      n.noalias() = R * G.head<3>();
      G.tail<3>() = f;
      G.head<3>() = n + p.cross(f);
    }
  }
}

/// Adds Y (about body b's origin, b's frame) to Ya (about a's origin, a's frame), where aMb is the
/// placement of b in a. With hR = R h: h_a += hR + m p and
/// Io_a += R Io Rᵀ + (2 hR·p + m |p|²) 1 − hR pᵀ − p hRᵀ − m p pᵀ (the parallel-axis shift of
/// the origin, written in the rotated first moment).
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

// Body frames, subtree by subtree from the leaves: when body i is reached, its composite inertia
// Ycrb_i (about its origin) is complete and the forces F_k = Ycrb_k S_k of all bodies k in its
// subtree are expressed in its frame, so that M(k, i) = S_iᵀ F_k; then the subtree's forces and
// Ycrb_i move to the parent's frame. Transforming a subtree's forces together keeps the
// transforms of different bodies independent of each other. The massless root chain 0 … r−1 (a
// floating base's virtual joints) adds no inertia, so its joints see the subtree of body r
// through Ycrb_r alone: with φ_l = S_l in body r's frame, M(k, l) = φ_lᵀ F_k once the forces
// reach body r, and M(l, m) = φ_lᵀ Ycrb_r φ_m for l, m < r.
const MatX& crba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  const int n = model.nbodies;
  const int r = data.rootChain;
  detail::sinCosAll(q, data.sinq, data.cosq);
  for (int i = 0; i < n; ++i) {
    placeInParent(model, data, i, q[i], data.sinq[i], data.cosq[i]);
    data.Ycrb[i] = data.Yo[i];
  }
  // φ_l = S_l expressed in body r's frame, from the pose lMr of body r in body l's frame
  {
    SE3 lMr;
    for (int l = r - 1; l >= 0; --l) {
      lMr = data.liMi[l + 1] * lMr;
      data.rootChainAxis[l] = lMr.actInvMotion(data.S[l]);
    }
  }
  for (int i = n - 1; i >= r; --i) {
    const int end = model.subtreeEnd[i];
    data.crbaForce[i] = jointMomentum(model, data.Ycrb[i], i);
    projectForces(model, data, i, end, data.M);
    data.M(i, i) += model.armature[i];
    const int p = model.parent[i];
    if (p >= r) {
      forcesToParent(model, data, i, end);
      addToParent(data.liMi[i], data.Ycrb[i], data.Ycrb[p]);
    }
  }
  if (r > 0) {
    // the forces of bodies r … n−1 are in body r's frame
    for (int k = r; k < n; ++k) {
      for (int l = 0; l < r; ++l) {
        const double mkl = data.rootChainAxis[l].dot(data.crbaForce[k]);
        data.M(k, l) = mkl;
        data.M(l, k) = mkl;
      }
    }
    for (int l = r - 1; l >= 0; --l) {
      const Vec6 F = momentum(data.Ycrb[r], data.rootChainAxis[l]);
      data.M(l, l) = data.rootChainAxis[l].dot(F) + model.armature[l];
      for (int m = 0; m < l; ++m) {
        const double mlm = data.rootChainAxis[m].dot(F);
        data.M(l, m) = mlm;
        data.M(m, l) = mlm;
      }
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
