#include "colloco/dynamics/derivatives.hpp"

#include <cmath>

#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "joint.hpp"
#include "spatial_cross.hpp"

namespace colloco {

DerivativeData::DerivativeData(const Model& model) {
  const int n = model.nbodies;
  oS.assign(n, Vec6::Zero());
  ov.assign(n, Vec6::Zero());
  oa.assign(n, Vec6::Zero());
  dv.assign(n, Vec6::Zero());
  da.assign(n, Vec6::Zero());
  oI.assign(n, Inertia::Zero());
  oYcrb.assign(n, Mat6::Zero());
  oBcrb.assign(n, Mat6::Zero());
  oa0.assign(n, Vec6::Zero());
  oF0.assign(n, Vec6::Zero());
  oF.assign(n, Vec6::Zero());
  YS.assign(n, Vec6::Zero());
  BtS.assign(n, Vec6::Zero());
  bias = VecX::Zero(n);
  ancestorRows.assign(n, 0);
  ancestorCoefficients = VecX::Zero(n);
  // entries between bodies on different branches are never written: they stay zero
  dtau_dq = MatX::Zero(n, n);
  dtau_dv = MatX::Zero(n, n);
  dqdd_dq = MatX::Zero(n, n);
  dqdd_dv = MatX::Zero(n, n);
  dqdd_dtau = MatX::Zero(n, n);
  rhs = RowMatX::Zero(n, 3 * n);
  momentumSubtree.assign(n, Vec3::Zero());
}

ContactDerivativeData::ContactDerivativeData(const Model& model, const ContactData& cdata) {
  const int n = model.nv;
  const int m = 3 * static_cast<int>(cdata.frames.size());
  dqdd_dq = MatX::Zero(n, n);
  dqdd_dv = MatX::Zero(n, n);
  dqdd_dtau = MatX::Zero(n, n);
  df_dq = MatX::Zero(m, n);
  df_dv = MatX::Zero(m, n);
  df_dtau = MatX::Zero(m, n);
  dacc_dq = MatX::Zero(m, n);
  dacc_dv = MatX::Zero(m, n);
  frameDq = MatX::Zero(6, n);
  frameDv = MatX::Zero(6, n);
  frameDa = MatX::Zero(6, n);
  coupling = MatX::Zero(m, 3 * n);
  fext.assign(model.nbodies, Vec6::Zero());
}

namespace {

// World-frame kinematics of body i: S_i, v_i, a_i (no gravity) and the offsets dv_i, da_i.
inline void kinematicsStep(const Model& model, const Data& data, DerivativeData& dd, int i,
                           double vi, double ai, const Vec6& ag) {
  const Vec6 S = data.oMi[i].actMotion(data.S[i]);
  dd.oS[i] = S;
  const int p = model.parent[i];
  if (p >= 0) {
    const Vec6& vp = dd.ov[p];
    dd.dv[i] = crossMotion(vp, S);
    dd.ov[i] = vp + S * vi;
    dd.oa[i] = dd.oa[p] + S * ai + dd.dv[i] * vi;
    dd.da[i] = crossMotion(dd.oa[p] + ag, S) + crossMotion(vp, dd.dv[i]);
  } else {
    dd.dv[i].setZero();
    dd.ov[i] = S * vi;
    dd.oa[i] = S * ai;
    dd.da[i] = crossMotion(ag, S);
  }
}

using detail::forceCross;
using detail::motionCross;

inline bool massless(const Inertia& I) {
  return I.mass <= 0.0 && I.inertiaCom.isZero(0.0);
}

// For one body's world inertia I (mass m, centre of mass c, Ic about it) and velocity v = [ω; u]:
// its 6×6 matrix Y = [Ic − m [c]x², m [c]x; −m [c]x, m 1], the momentum h = Y v, and
// B = (v×*) Y − Y (v×) + [h]^f. With (v×*) = −(v×)ᵀ the first two terms are −(X + Xᵀ) for
// X = Y (v×), v× = [W 0; U W] (W = [ω]x, U = [u]x), X = [Ya W + Yb U, Yb W; Ybᵀ W + m U, m W];
// [h]^f x = x ×* h = [[h_n]x [h_f]x; [h_f]x 0] x. The blocks simplify with the momentum
// h_f = m (u − c × ω) and [a]x [b]x − [b]x [a]x = [a × b]x:
//   B = [−(X11 + X11ᵀ) − [h_n]x, 0; −2 [h_f]x, 0],  X11 = Ya W + m [c]x [u]x,
// so a body's B (and every subtree sum of them) has zero right-hand column blocks.
inline void bodyInertiaTerms(const Inertia& I, const Vec6& v, Mat6& Y, Vec6& h, Mat6& B) {
  const double m = I.mass;
  const Vec3& c = I.com;
  const Vec3 mc = m * c;
  const auto w = v.head<3>(), u = v.tail<3>();
  Mat3 Ya = I.inertiaCom - mc * c.transpose();
  Ya.diagonal().array() += mc.dot(c);
  const Mat3 mcx = skew(mc);
  Y.topLeftCorner<3, 3>() = Ya;
  Y.topRightCorner<3, 3>() = mcx;
  Y.bottomLeftCorner<3, 3>() = -mcx;
  Y.bottomRightCorner<3, 3>() = Mat3::Identity() * m;
  h.tail<3>() = m * u - mc.cross(w);
  h.head<3>().noalias() = Ya * w;
  h.head<3>() += mc.cross(u);
  // X11 = Ya [ω]x + [mc]x [u]x, [a]x [b]x = b aᵀ − (a · b) 1
  Mat3 X11;
  X11.col(0) = Ya.col(1) * w.z() - Ya.col(2) * w.y();
  X11.col(1) = Ya.col(2) * w.x() - Ya.col(0) * w.z();
  X11.col(2) = Ya.col(0) * w.y() - Ya.col(1) * w.x();
  X11.noalias() += u * mc.transpose();
  X11.diagonal().array() -= mc.dot(u);
  B.topLeftCorner<3, 3>() = -(X11 + X11.transpose()) - skew(h.head<3>());
  B.bottomLeftCorner<3, 3>() = -2.0 * skew(h.tail<3>());
  B.rightCols<3>().setZero();
}

// The RNEA derivatives in two sweeps pairs. The subtree of j turning about S_j is a rigid motion
// that leaves every scalar τ_i (i in the subtree) unchanged except through what the subtree does
// not carry: the parent's velocity and acceleration, which change by dv_j and da_j relative to
// it. Hence, with subtree sums Ycrb (inertia), Bcrb and F (force):
//   ∂τ_i/∂q_j = S_iᵀ (Ycrb_i da_j + Bcrb_i dv_j)                      (j ancestor of i or i)
//   ∂τ_i/∂q_j = S_iᵀ (S_j ×* F_j + Ycrb_j da_j + Bcrb_j dv_j)         (i strict ancestor of j)
// and for the velocities ∂v_k/∂q̇_j = S_j, ∂a_k/∂q̇_j = S_j × v_k + 2 dv_j:
//   ∂τ_i/∂q̇_j = S_iᵀ (2 Ycrb_i dv_j + Bcrb_i S_j), resp. S_iᵀ (2 Ycrb_j dv_j + Bcrb_j S_j).
// Everything but F and da is independent of a: velocityPasses computes it (with M = ∂τ/∂a, ∂τ/∂v
// and the bias τ(a = 0) in dd.bias), accelerationPasses adds what a changes, so that forward
// dynamics can solve for q̈ in between. Bcrb = [B1 0; B2 0] (bodyInertiaTerms): products with
// it use its left column blocks only.
void velocityPasses(const Model& model, Data& data, DerivativeData& dd,
                    const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                    const std::vector<Vec6>* fext, bool updatePlacements) {
  const int n = model.nbodies;
  const Vec6 ag = detail::gravityOffset(model);
  for (int i = 0; i < n; ++i) {
    Vec6& S = dd.oS[i];
    if (updatePlacements) {
      detail::placeBody(model, data, i, q[i], S);
    } else {
      S = data.oMi[i].actMotion(data.S[i]);
    }
    const SE3& oMi = data.oMi[i];
    const int p = model.parent[i];
    Vec6& vi = dd.ov[i];
    if (p >= 0) {
      const Vec6& vp = dd.ov[p];
      dd.dv[i] = motionCross(vp, S);
      vi = vp + S * v[i];
      dd.oa0[i] = dd.oa0[p] + dd.dv[i] * v[i];
    } else {
      dd.dv[i].setZero();
      vi = S * v[i];
      dd.oa0[i].setZero();
    }
    const Inertia& Ib = model.inertia[i];
    Inertia& I = dd.oI[i];
    if (massless(Ib)) {
      I = Inertia::Zero();
      dd.oYcrb[i].setZero();
      dd.oBcrb[i].setZero();
      dd.oF0[i].setZero();
    } else {
      // world inertia: centre of mass R c + p, R Ic Rᵀ about it
      I.mass = Ib.mass;
      I.com.noalias() = oMi.R * Ib.com;
      I.com += oMi.p;
      Mat3 RI;
      RI.noalias() = oMi.R * Ib.inertiaCom;
      I.inertiaCom.noalias() = RI * oMi.R.transpose();
      Vec6 h;
      bodyInertiaTerms(I, vi, dd.oYcrb[i], h, dd.oBcrb[i]);
      Vec6& F0 = dd.oF0[i];
      F0.noalias() = dd.oYcrb[i] * Vec6(dd.oa0[i] + ag);
      F0 += forceCross(vi, h);
    }
    if (fext) dd.oF0[i] -= oMi.actForce((*fext)[i]);
  }
  for (int i = n - 1; i >= 0; --i) {
    const Vec6& S = dd.oS[i];
    const Mat6& Y = dd.oYcrb[i];
    const Mat6& B = dd.oBcrb[i];
    const auto B1 = B.topLeftCorner<3, 3>(), B2 = B.bottomLeftCorner<3, 3>();
    dd.bias[i] = S.dot(dd.oF0[i]);
    Vec6& r1 = dd.YS[i];  // (S_iᵀ Ycrb_i)ᵀ, Ycrb symmetric
    r1.noalias() = Y * S;
    Vec6& r2 = dd.BtS[i];  // (S_iᵀ Bcrb_i)ᵀ
    r2.head<3>().noalias() = B1.transpose() * S.head<3>();
    r2.head<3>().noalias() += B2.transpose() * S.tail<3>();
    r2.tail<3>().setZero();
    dd.dtau_dv(i, i) = 2.0 * r1.dot(dd.dv[i]) + r2.head<3>().dot(S.head<3>());
    data.M(i, i) = r1.dot(S) + model.armature[i];
    const int p = model.parent[i];
    if (p < 0) continue;
    Vec6 Gv;
    Gv.head<3>().noalias() = B1 * S.head<3>();
    Gv.tail<3>().noalias() = B2 * S.head<3>();
    Gv.noalias() += Y * Vec6(2.0 * dd.dv[i]);
    // row i and column i over the strict ancestors j in one walk
    for (int j = p; j >= 0; j = model.parent[j]) {
      const Vec6& Sj = dd.oS[j];
      dd.dtau_dv(i, j) = 2.0 * r1.dot(dd.dv[j]) + r2.head<3>().dot(Sj.head<3>());
      dd.dtau_dv(j, i) = Sj.dot(Gv);
      const double mij = r1.dot(Sj);
      data.M(i, j) = mij;
      data.M(j, i) = mij;
    }
    dd.oYcrb[p] += Y;
    dd.oBcrb[p].leftCols<3>() += B.leftCols<3>();
    dd.oF0[p] += dd.oF0[i];
  }
}

// Accelerations a: dd.oa, da, oF, data.tau and ∂τ/∂q (after velocityPasses at the same q, v).
void accelerationPasses(const Model& model, Data& data, DerivativeData& dd,
                        const Eigen::Ref<const VecX>& a) {
  const int n = model.nbodies;
  const Vec6 ag = detail::gravityOffset(model);
  for (int i = 0; i < n; ++i) {
    const Vec6& S = dd.oS[i];
    const int p = model.parent[i];
    // oF holds the force of the joint accelerations alone: I_i Σ_{j ⪯ i} S_j a_j
    Vec6 acc = S * a[i];
    if (p >= 0) {
      acc += dd.oa[p] - dd.oa0[p];
      dd.da[i] = motionCross(dd.oa[p] + ag, S) + motionCross(dd.ov[p], dd.dv[i]);
    } else {
      dd.da[i] = motionCross(ag, S);
    }
    dd.oa[i] = dd.oa0[i] + acc;
    if (massless(model.inertia[i])) {
      dd.oF[i].setZero();  // the virtual bodies of a floating base
    } else {
      dd.oF[i] = dd.oI[i] * acc;
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    const Vec6& S = dd.oS[i];
    const int p = model.parent[i];
    if (p >= 0) dd.oF[p] += dd.oF[i];
    dd.oF[i] += dd.oF0[i];
    const Vec6& F = dd.oF[i];
    data.tau[i] = S.dot(F) + model.armature[i] * a[i];
    const Vec6& r1 = dd.YS[i];
    const Vec6& r2 = dd.BtS[i];
    dd.dtau_dq(i, i) = r1.dot(dd.da[i]) + r2.head<3>().dot(dd.dv[i].head<3>());
    if (p < 0) continue;
    Vec6 Gq = forceCross(S, F);
    Gq.noalias() += dd.oYcrb[i] * dd.da[i];
    Gq.noalias() += dd.oBcrb[i].leftCols<3>() * dd.dv[i].head<3>();
    for (int j = p; j >= 0; j = model.parent[j]) {
      dd.dtau_dq(i, j) = r1.dot(dd.da[j]) + r2.head<3>().dot(dd.dv[j].head<3>());
      dd.dtau_dq(j, i) = dd.oS[j].dot(Gq);
    }
  }
}

// choleskyFactor (crba.cpp) without the full copy of M: H = M on the entries of related bodies
// (the only non-zero ones), then the same tree-sparse LᵀDL elimination with one reciprocal per
// pivot.
void factorMassMatrix(const Model& model, Data& data) {
  MatX& H = data.Mfac;
  const MatX& M = data.M;
  const int n = model.nbodies;
  for (int i = 0; i < n; ++i) {
    for (int j = i; j >= 0; j = model.parent[j]) {
      H(i, j) = M(i, j);
      H(j, i) = M(j, i);
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    const double dinv = 1.0 / H(k, k);
    for (int i = model.parent[k]; i >= 0; i = model.parent[i]) {
      const double a = H(k, i) * dinv;
      for (int j = i; j >= 0; j = model.parent[j]) H(i, j) -= a * H(k, j);
      H(k, i) = a;
    }
  }
}

// y[0, len) −= h x[0, len) on two different rows.
inline void subtractScaled(double* __restrict y, const double* __restrict x, double h, int len) {
  using Pair = Eigen::Array2d;
  int c = 0;
  for (; c + 2 <= len; c += 2) Eigen::Map<Pair>(y + c) -= h * Eigen::Map<const Pair>(x + c);
  if (c < len) y[c] -= h * x[c];
}

// out[c] = dinv out[c] − Σ_k coefficients[k] rows[k][c] for c in [c0, c0 + W), in registers.
template <int W>
inline void combineRows(double* out, const double* const* rows, const double* coefficients, int m,
                        double dinv, int c0) {
  using Chunk = Eigen::Array<double, W, 1>;
  Chunk acc = dinv * Eigen::Map<const Chunk>(out + c0);
  for (int k = 0; k < m; ++k) acc -= coefficients[k] * Eigen::Map<const Chunk>(rows[k] + c0);
  Eigen::Map<Chunk>(out + c0) = acc;
}

// Solves M X = B in place for the rows of B = [B1 B2 I] (blocks nv wide), with the tree-sparse
// LᵀDL factor H of M (choleskyFactor's packing). Row operations on a row-major B touch contiguous
// memory. In the first sweep row i of B1, B2 is non-zero only in the columns of the ancestors of
// i and of its subtree [i, subtreeEnd[i]) (the right-hand sides have the sparsity of M, and the
// sweep adds descendants' rows to ancestors' rows), which in depth-first order form a few runs of
// consecutive columns; row i of the identity block is non-zero only in [i, subtreeEnd[i]). The
// second sweep fills the rows.
void solveRows(const Model& model, const MatX& H, RowMatX& B, std::vector<int>& ancestors,
               VecX& coefficients, bool interleaved) {
  const int n = model.nbodies;
  const int width = static_cast<int>(B.cols());
  double* const base = B.data();
  const Eigen::Index stride = B.outerStride();
  constexpr int kMaxRuns = 32;
  int runStart[kMaxRuns], runEnd[kMaxRuns];
  for (int i = n - 1; i >= 0; --i) {
    const int end = model.subtreeEnd[i];
    const int p = model.parent[i];
    if (p < 0) continue;
    // column runs of row i: the subtree [i, end) extended by the ancestor chain (descending)
    int runs = 0;
    runStart[0] = i;
    runEnd[0] = end;
    for (int j = p; j >= 0; j = model.parent[j]) {
      if (j == runStart[runs] - 1) {
        runStart[runs] = j;
      } else if (runs + 1 < kMaxRuns) {
        ++runs;
        runStart[runs] = j;
        runEnd[runs] = j + 1;
      } else {  // too many runs: one covering run (the columns in between are zero)
        runStart[runs] = 0;
        break;
      }
    }
    ++runs;
    const double* bi = base + i * stride;
    for (int j = p; j >= 0; j = model.parent[j]) {
      const double h = H(i, j);
      double* bj = base + j * stride;
      for (int r = 0; r < runs; ++r) {
        const int c0 = runStart[r], len = runEnd[r] - runStart[r];
        if (interleaved) {
          subtractScaled(bj + 2 * c0, bi + 2 * c0, h, 2 * len);
        } else {
          subtractScaled(bj + c0, bi + c0, h, len);
          subtractScaled(bj + n + c0, bi + n + c0, h, len);
        }
      }
      subtractScaled(bj + 2 * n + i, bi + 2 * n + i, h, end - i);
    }
  }
  // row i = row i / D_i − Σ_{j ancestor of i} L_ij row j, eight columns at a time in registers
  const double* rows[64];
  for (int i = 0; i < n; ++i) {
    int m = 0;
    double* out = base + i * stride;
    for (int j = model.parent[i]; j >= 0; j = model.parent[j], ++m) {
      ancestors[m] = j;
      coefficients[m] = H(i, j);
    }
    const double dinv = 1.0 / H(i, i);
    if (m <= 64) {
      for (int k = 0; k < m; ++k) rows[k] = base + ancestors[k] * stride;
      int c = 0;
      for (; c + 8 <= width; c += 8) combineRows<8>(out, rows, coefficients.data(), m, dinv, c);
      if (c + 4 <= width) {
        combineRows<4>(out, rows, coefficients.data(), m, dinv, c);
        c += 4;
      }
      if (c + 2 <= width) {
        combineRows<2>(out, rows, coefficients.data(), m, dinv, c);
        c += 2;
      }
      if (c < width) combineRows<1>(out, rows, coefficients.data(), m, dinv, c);
    } else {
      for (int c = 0; c < width; ++c) {
        double acc = dinv * out[c];
        for (int k = 0; k < m; ++k) acc -= coefficients[k] * base[ancestors[k] * stride + c];
        out[c] = acc;
      }
    }
  }
}

// rhs = [−∂τ/∂q, −∂τ/∂v, I], then M⁻¹ rhs in place.
void solveForwardDynamicsRows(const Model& model, const Data& data, DerivativeData& dd) {
  const int n = model.nv;
  dd.rhs.leftCols(n) = -dd.dtau_dq;
  dd.rhs.middleCols(n, n) = -dd.dtau_dv;
  dd.rhs.rightCols(n).setIdentity();
  solveRows(model, data.Mfac, dd.rhs, dd.ancestorRows, dd.ancestorCoefficients, false);
}

// The columns of −∂τ/∂q and −∂τ/∂v interleaved in the left 2 nv columns of rhs (so that the
// first sweep's column runs are twice as long and of even length), I in the right nv columns.
using InterleavedBlock = Eigen::Map<RowMatX, 0, Eigen::Stride<Eigen::Dynamic, 2>>;

InterleavedBlock interleavedColumns(RowMatX& rhs, int n, int offset) {
  return InterleavedBlock(rhs.data() + offset, n, n,
                          Eigen::Stride<Eigen::Dynamic, 2>(rhs.outerStride(), 2));
}

// abaDerivatives: M⁻¹ [−∂τ/∂q, −∂τ/∂v, I] into dqdd_dq, dqdd_dv, dqdd_dtau.
void solveForwardDynamicsInterleaved(const Model& model, const Data& data, DerivativeData& dd) {
  const int n = model.nv;
  interleavedColumns(dd.rhs, n, 0) = -dd.dtau_dq;
  interleavedColumns(dd.rhs, n, 1) = -dd.dtau_dv;
  dd.rhs.rightCols(n).setIdentity();
  solveRows(model, data.Mfac, dd.rhs, dd.ancestorRows, dd.ancestorCoefficients, true);
  dd.dqdd_dq = interleavedColumns(dd.rhs, n, 0);
  dd.dqdd_dv = interleavedColumns(dd.rhs, n, 1);
  dd.dqdd_dtau = dd.rhs.rightCols(n).transpose();  // M⁻¹ is symmetric: contiguous copy
}

}  // namespace

void rneaDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                     const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                     const Eigen::Ref<const VecX>& a, const std::vector<Vec6>* fext) {
  velocityPasses(model, data, ddata, q, v, fext, true);
  accelerationPasses(model, data, ddata, a);
}

void abaDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                    const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                    const Eigen::Ref<const VecX>& tau, const std::vector<Vec6>* fext) {
  // M, ∂τ/∂v and τ(a = 0), then q̈ = M⁻¹ (τ − τ(a = 0)) with the LᵀDL factor, then ∂τ/∂q at q̈
  velocityPasses(model, data, ddata, q, v, fext, true);
  factorMassMatrix(model, data);
  data.qdd = tau - ddata.bias;
  choleskySolve(model, data, data.qdd);
  accelerationPasses(model, data, ddata, data.qdd);
  solveForwardDynamicsInterleaved(model, data, ddata);
}

void kinematicsDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                           const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                           const Eigen::Ref<const VecX>& a) {
  const Vec6 ag = detail::gravityOffset(model);
  for (int i = 0; i < model.nbodies; ++i) {
    detail::updatePlacement(model, data, i, q[i]);
    kinematicsStep(model, data, ddata, i, v[i], a[i], ag);
  }
}

void frameVelocityDerivatives(const Model& model, const Data& data, const DerivativeData& ddata,
                              int frame, Eigen::Ref<MatX> dv_dq, Eigen::Ref<MatX> dv_dv) {
  dv_dq.setZero();
  dv_dv.setZero();
  const Frame& fr = model.frames[frame];
  const int b = fr.body;
  if (b < 0) return;
  const Vec3 p = data.oMi[b].actPoint(fr.placement.p);
  const Vec6& vb = ddata.ov[b];
  const Vec3 wb = vb.head<3>();
  for (int j = b; j >= 0; j = model.parent[j]) {
    const int lam = model.parent[j];
    const Vec6& S = ddata.oS[j];
    const Vec6 dV = crossMotion(S, lam >= 0 ? Vec6(vb - ddata.ov[lam]) : vb);
    const Vec3 dp = S.tail<3>() + S.head<3>().cross(p);  // ∂p/∂q_j
    dv_dq.col(j).head<3>() = dV.head<3>();
    dv_dq.col(j).tail<3>() = dV.tail<3>() + dV.head<3>().cross(p) + wb.cross(dp);
    dv_dv.col(j).head<3>() = S.head<3>();
    dv_dv.col(j).tail<3>() = dp;
  }
}

void frameAccelerationDerivatives(const Model& model, const Data& data, const DerivativeData& ddata,
                                  int frame, Eigen::Ref<MatX> da_dq, Eigen::Ref<MatX> da_dv,
                                  Eigen::Ref<MatX> da_da) {
  da_dq.setZero();
  da_dv.setZero();
  da_da.setZero();
  const Frame& fr = model.frames[frame];
  const int b = fr.body;
  if (b < 0) return;
  // p̈ = a_b0 + α_b × p + ω_b × ṗ with ṗ = v_b0 + ω_b × p (world spatial v_b, a_b)
  const Vec3 p = data.oMi[b].actPoint(fr.placement.p);
  const Vec6& vb = ddata.ov[b];
  const Vec6& ab = ddata.oa[b];
  const Vec3 wb = vb.head<3>(), alpha = ab.head<3>();
  const Vec3 pd = vb.tail<3>() + wb.cross(p);
  for (int j = b; j >= 0; j = model.parent[j]) {
    const int lam = model.parent[j];
    const Vec6& S = ddata.oS[j];
    const Vec6 vRel = lam >= 0 ? Vec6(vb - ddata.ov[lam]) : vb;
    const Vec6 aRel = lam >= 0 ? Vec6(ab - ddata.oa[lam]) : ab;
    const Vec3 w = S.head<3>();
    const Vec3 dp = S.tail<3>() + w.cross(p);
    // with respect to q_j
    const Vec6 dV = crossMotion(S, vRel);
    const Vec6 dA = crossMotion(S, aRel) + crossMotion(ddata.dv[j], vRel);
    const Vec3 dpd = dV.tail<3>() + dV.head<3>().cross(p) + wb.cross(dp);
    da_dq.col(j).head<3>() = dA.head<3>();
    da_dq.col(j).tail<3>() = dA.tail<3>() + dA.head<3>().cross(p) + alpha.cross(dp) +
                             dV.head<3>().cross(pd) + wb.cross(dpd);
    // with respect to q̇_j: ∂v_b = S_j, ∂a_b = S_j × v_b + 2 dv_j, ∂ṗ = ∂p/∂q_j
    const Vec6 dAv = crossMotion(S, vb) + 2.0 * ddata.dv[j];
    da_dv.col(j).head<3>() = dAv.head<3>();
    da_dv.col(j).tail<3>() = dAv.tail<3>() + dAv.head<3>().cross(p) + w.cross(pd) + wb.cross(dp);
    da_da.col(j).head<3>() = w;
    da_da.col(j).tail<3>() = dp;
  }
}

void centerOfMassVelocityDerivatives(const Model& model, Data& data, DerivativeData& ddata,
                                     Eigen::Ref<MatX> dcv_dq, Eigen::Ref<MatX> dcv_dv) {
  const int n = model.nbodies;
  centerOfMassJacobian(model, data, dcv_dv);  // also the subtree masses and centres of mass
  dcv_dq.setZero();
  if (data.mass <= 0.0) return;
  // linear momentum of every subtree
  for (int i = 0; i < n; ++i) {
    const Inertia& I = model.inertia[i];
    const Vec3 c = data.oMi[i].actPoint(I.com);
    const Vec6& vi = ddata.ov[i];
    ddata.momentumSubtree[i] = I.mass * (vi.tail<3>() + vi.head<3>().cross(c));
  }
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent[i];
    if (p >= 0) ddata.momentumSubtree[p] += ddata.momentumSubtree[i];
  }
  // turning subtree j about S_j rotates the part of each point velocity it carries (relative to
  // the parent's velocity field) and moves its points through the parent's field
  for (int j = 0; j < n; ++j) {
    const int lam = model.parent[j];
    const Vec3 w = ddata.oS[j].head<3>(), u = ddata.oS[j].tail<3>();
    const double mj = data.massSubtree[j];
    const Vec3& cj = data.ocomSubtree[j];  // mass-weighted
    Vec3 col = w.cross(ddata.momentumSubtree[j]);
    if (lam >= 0) {
      const Vec3 wl = ddata.ov[lam].head<3>(), vl = ddata.ov[lam].tail<3>();
      col -= w.cross(mj * vl + wl.cross(cj));
      col += wl.cross(mj * u + w.cross(cj));
    }
    dcv_dq.col(j) = col / data.mass;
  }
}

void contactDynamicsDerivatives(const Model& model, Data& data, ContactData& cdata,
                                DerivativeData& ddata, ContactDerivativeData& cd,
                                const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                                const Eigen::Ref<const VecX>& tau) {
  const int n = model.nv;
  const int k = static_cast<int>(cdata.frames.size());
  contactDynamics(model, data, cdata, q, v, tau);  // q̈, f, M and its factor, J, M⁻¹Jᵀ, A
  // inverse dynamics at the solution with the contact forces as body-frame external forces
  for (auto& f : cd.fext) f.setZero();
  for (int c = 0; c < k; ++c) {
    const int frame = cdata.frames[c];
    const int body = model.frames[frame].body;
    const Vec3 f = cdata.force.segment<3>(3 * c);
    cd.fext[body] += pointForceOnBody(model, data, frame, f);
    // a rolling sphere's force acts at its bottom point, r below the frame: the same force at
    // the frame plus the moment (−r e_z) × f (world axes)
    const double r = cdata.rolling[c];
    if (r != 0.0)
      cd.fext[body].head<3>() += data.oMi[body].R.transpose() * (-r * Vec3::UnitZ()).cross(f);
  }
  velocityPasses(model, data, ddata, q, v, &cd.fext, false);
  accelerationPasses(model, data, ddata, data.qdd);
  // the contact forces keep their world direction, not their body-frame one: −J_cᵀ f_c changes
  // by J_cᵀ (ω_j × f_c) more than rneaDerivatives assumes, for every joint j above the contact
  // (and a rolling contact's moment m = (−r e_z) × f keeps its world direction likewise)
  for (int c = 0; c < k; ++c) {
    const int body = model.frames[cdata.frames[c]].body;
    const Vec3 f = cdata.force.segment<3>(3 * c);
    const double r = cdata.rolling[c];
    const Vec3 m = (-r * Vec3::UnitZ()).cross(f);
    frameAccelerationDerivatives(model, data, ddata, cdata.frames[c], cd.frameDq, cd.frameDv,
                                 cd.frameDa);  // frameDa: the frame's Jacobian [J_ω; J_p]
    for (int j = body; j >= 0; j = model.parent[j]) {
      if (model.jointType[j] != JointType::Revolute) continue;
      const Vec3 wj = ddata.oS[j].head<3>();
      const Vec3 wf = wj.cross(f), wm = wj.cross(m);
      for (int i = body; i >= 0; i = model.parent[i]) {
        ddata.dtau_dq(i, j) += cd.frameDa.block<3, 1>(3, i).dot(wf);
        if (r != 0.0) ddata.dtau_dq(i, j) += cd.frameDa.block<3, 1>(0, i).dot(wm);
      }
    }
    if (r == 0.0) {
      cd.dacc_dq.middleRows<3>(3 * c) = cd.frameDq.bottomRows<3>();
      cd.dacc_dv.middleRows<3>(3 * c) = cd.frameDv.bottomRows<3>();
    } else {
      rollingRows(cd.frameDq, r, cd.dacc_dq.middleRows<3>(3 * c));
      rollingRows(cd.frameDv, r, cd.dacc_dv.middleRows<3>(3 * c));
    }
  }
  // Y = M⁻¹ [−∂τ/∂q, −∂τ/∂v, I]
  solveForwardDynamicsRows(model, data, ddata);
  if (k == 0) {
    cd.dqdd_dq = ddata.rhs.leftCols(n);
    cd.dqdd_dv = ddata.rhs.middleCols(n, n);
    cd.dqdd_dtau = ddata.rhs.rightCols(n);
    return;
  }
  // df = A⁻¹ ([−∂acc/∂q, −∂acc/∂v, 0] − J Y), dq̈ = Y + M⁻¹ Jᵀ df
  cd.coupling.leftCols(n) = -cd.dacc_dq;
  cd.coupling.middleCols(n, n) = -cd.dacc_dv;
  cd.coupling.rightCols(n).setZero();
  cd.coupling.noalias() -= cdata.J * ddata.rhs;
  cdata.A.triangularView<Eigen::Lower>().solveInPlace(cd.coupling);
  cdata.A.transpose().triangularView<Eigen::Upper>().solveInPlace(cd.coupling);
  cd.df_dq = cd.coupling.leftCols(n);
  cd.df_dv = cd.coupling.middleCols(n, n);
  cd.df_dtau = cd.coupling.rightCols(n);
  cd.dqdd_dq = ddata.rhs.leftCols(n);
  cd.dqdd_dq.noalias() += cdata.MinvJt * cd.df_dq;
  cd.dqdd_dv = ddata.rhs.middleCols(n, n);
  cd.dqdd_dv.noalias() += cdata.MinvJt * cd.df_dv;
  cd.dqdd_dtau = ddata.rhs.rightCols(n);
  cd.dqdd_dtau.noalias() += cdata.MinvJt * cd.df_dtau;
}

}  // namespace colloco
