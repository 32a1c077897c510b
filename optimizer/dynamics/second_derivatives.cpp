#include "colloco/dynamics/second_derivatives.hpp"

#include <stdexcept>

#include "joint.hpp"
#include "sincos.hpp"
#include "spatial_cross.hpp"

namespace colloco {

SecondDerivativeData::SecondDerivativeData(const Model& model) {
  const int n = model.nv;
  // entries between bodies on different branches are never written: they stay zero
  phi_qq = MatX::Zero(n, n);
  phi_qv = MatX::Zero(n, n);
  phi_vv = MatX::Zero(n, n);
  phi_qa = MatX::Zero(n, n);
  phi_vq = MatX::Zero(n, n);
  phi_aq = MatX::Zero(n, n);
  W = RowMatX::Zero(n, 36);
  phi_q = VecX::Zero(n);
  phi_v = VecX::Zero(n);
  phi_a = VecX::Zero(n);
  for (auto* s : {&S,    &v,    &a,  &u,  &vp, &ap, &up, &h,  &f,   &abar,
                  &vbar, &ubar, &fa, &fv, &fu, &sa, &sv, &su, &vxS, &Qv})
    s->assign(n, Vec6::Zero());
  for (auto* s : {&Y, &D, &F}) s->assign(n, Mat6::Zero());
  B.assign(n, Mat63::Zero());
  // coordinates 0 … t−1 prismatic, each the only child of the one before, the first the root of
  // the whole model: together they translate every body rigidly
  for (int k = 0; k < n; ++k) {
    const bool translatesAll = model.jointType[k] == JointType::Prismatic &&
                               model.parent[k] == k - 1 && model.subtreeEnd[k] == n;
    if (!translatesAll) break;
    rootTranslations = k + 1;
  }
  lambda = VecX::Zero(n);
  K = RowMatX::Zero(n, 3 * n);
  relatedRows.assign(n, nullptr);
  relatedCoefficients.assign(n, 0.0);
}

namespace {

using Mat62 = Eigen::Matrix<double, 6, 2>;
using Mat64 = Eigen::Matrix<double, 6, 4>;
using Mat63 = SecondDerivativeData::Mat63;

// X = Y (m×) for a symmetric spatial inertia Y = [Ya Yb; Ybᵀ Yc] and a motion m = [ω; u], with
// m× = [W 0; U W] (W = [ω]x, U = [u]x): X = [Ya W + Yb U, Yb W; Ybᵀ W + Yc U, Yc W]. Column k
// of Z W is Z's columns crossed: (Z W) e_k = Z (ω × e_k).
template <class Out, class In>
__attribute__((always_inline)) inline void timesSkew(const In& Z, const Vec3& w, Out&& out) {
  out.col(0) = Z.col(1) * w.z() - Z.col(2) * w.y();
  out.col(1) = Z.col(2) * w.x() - Z.col(0) * w.z();
  out.col(2) = Z.col(0) * w.y() - Z.col(1) * w.x();
}

template <class Out, class In>
__attribute__((always_inline)) inline void addTimesSkew(const In& Z, const Vec3& w, Out&& out) {
  out.col(0) += Z.col(1) * w.z() - Z.col(2) * w.y();
  out.col(1) += Z.col(2) * w.x() - Z.col(0) * w.z();
  out.col(2) += Z.col(0) * w.y() - Z.col(1) * w.x();
}

inline void inertiaTimesCross(const Mat6& Y, const Vec6& m, Mat6& X) {
  const Vec3 w = m.head<3>(), u = m.tail<3>();
  const auto Ya = Y.topLeftCorner<3, 3>();
  const auto Yb = Y.topRightCorner<3, 3>();
  const auto Ybt = Y.bottomLeftCorner<3, 3>();
  const auto Yc = Y.bottomRightCorner<3, 3>();
  timesSkew(Ya, w, X.topLeftCorner<3, 3>());
  addTimesSkew(Yb, u, X.topLeftCorner<3, 3>());
  timesSkew(Yb, w, X.topRightCorner<3, 3>());
  timesSkew(Ybt, w, X.bottomLeftCorner<3, 3>());
  addTimesSkew(Yc, u, X.bottomLeftCorner<3, 3>());
  timesSkew(Yc, w, X.bottomRightCorner<3, 3>());
}

// The 6×6 matrix [h]^f with [h]^f x = x ×* h for a force h = [n; f]: −[[n]x [f]x; [f]x 0].
inline Mat6 forceCrossMatrix(const Vec6& h) {
  Mat6 X;
  const Mat3 f = skew(h.tail<3>());
  X.topLeftCorner<3, 3>() = -skew(h.head<3>());
  X.topRightCorner<3, 3>() = -f;
  X.bottomLeftCorner<3, 3>() = -f;
  X.bottomRightCorner<3, 3>().setZero();
  return X;
}

// The 6×6 world-frame inertia of body i (about the world origin) from its placement.
inline void worldInertia(const Inertia& Ib, const SE3& oMi, Mat6& Y) {
  const double m = Ib.mass;
  const Vec3 c = oMi.actPoint(Ib.com);
  const Mat3 cx = skew(c);
  Y.topLeftCorner<3, 3>() = oMi.R * Ib.inertiaCom * oMi.R.transpose() - m * cx * cx;
  Y.topRightCorner<3, 3>() = m * cx;
  Y.bottomLeftCorner<3, 3>() = -m * cx;
  Y.bottomRightCorner<3, 3>() = m * Mat3::Identity();
}

// out[c] = Σ_k coefficients[k] rows[k][c] for c in [c0, c0 + W), accumulated in registers.
template <int W>
inline void weightedRowSum(double* out, const double* const* rows, const double* coefficients,
                           int m, int c0) {
  using Chunk = Eigen::Array<double, W, 1>;
  Chunk acc = Chunk::Zero();
  for (int k = 0; k < m; ++k) acc += coefficients[k] * Eigen::Map<const Chunk>(rows[k] + c0);
  Eigen::Map<Chunk>(out + c0) = acc;
}

// Calls f(j) for every coordinate j related to c: c's ancestors, c and the bodies of its subtree.
template <class Fn>
inline void forRelated(const Model& model, int c, Fn&& f) {
  for (int j = model.parent[c]; j >= 0; j = model.parent[j]) f(j);
  for (int j = c; j < model.subtreeEnd[c]; ++j) f(j);
}

// The 6×6 matrix of a world inertia (mass m, centre of mass c, Ic about it, in world axes) about
// the world origin: [Ic − m [c]x², m [c]x; −m [c]x, m 1].
inline void worldInertia(const Inertia& I, Mat6& Y) {
  const double m = I.mass;
  const Mat3 cx = skew(I.com);
  Y.topLeftCorner<3, 3>() = I.inertiaCom - m * cx * cx;
  Y.topRightCorner<3, 3>() = m * cx;
  Y.bottomLeftCorner<3, 3>() = -m * cx;
  Y.bottomRightCorner<3, 3>() = m * Mat3::Identity();
}

// The nominal sweeps, in the world frame (every quantity a world-frame spatial vector about the
// world origin): the Newton–Euler recursion with the λ-velocities u (forward), then the adjoint
// of φ = Σ uᵀ f + Σ armature λ a (reverse),
//   ā_i = Σ_{k in subtree(i)} I_k u_k,  ū_i = Σ_k f_k,
//   v̄_i = Σ_k [I_k (u_k × v_k) − u_k ×* I_k v_k + (S_k q̇_k) ×* ā_k],
//   ∂φ/∂a_i = S_iᵀ ā_i + armature_i λ_i,  ∂φ/∂v_i = S_iᵀ v̄_i + (v_i × S_i)ᵀ ā_i,
//   ∂φ/∂q_i = −[ā_iᵀ (S_i × a_λ(i)) + v̄_iᵀ (S_i × v_i) + ū_iᵀ (S_i × u_i)]
// (q_i turns the subtree of i about S_i; a_λ(i) includes gravity).
//
// Tangents. The derivative in the direction of q_j or v_j, taken in axes that turn with the
// subtree of j (so that nothing of the subtree changes but what it does not carry along), is the
// same for every body k of the subtree: δu, δv, and δa_k = α + δv × v_k with
//   q_j: δu = u_λ × S_j, δv = v_λ × S_j, α = a_λ × S_j + v_λ × δv     (λ = λ(j))
//   v_j: δu = 0,         δv = S_j,       α = 2 v_λ × S_j.
// (v_j: α includes the velocity-product term v_j × S_j of a_j; v̄_j's adds S_j ×* ā_j at k = j,
// which S_j annihilates in the subtree and the ancestors receive.) Summed over the subtree of i
// (i in the subtree of j), with the subtree composites (h_k = I_k v_k, [h]^f x = x ×* h)
//   Y_i = Σ I_k,
//   B_i = Σ [(v_k×*) I_k − I_k (v_k×) + [h_k]^f],
//   D_i = Σ [I_k (u_k×) − (u_k×*) I_k],
//   F_i = Σ [(S_k q̇_k ×*) Y_k − I_k (v_k×) − [h_k]^f],
// the adjoints' tangents are δā_i = Y_i δu, δū_i = Y_i α + B_i δv, δv̄_i = F_i δu + D_i δv, and
// the Hessian entries (i, j), from the tangent of the gradient formulas above,
//   ∂²φ/∂q_i∂q_j = Pq_i·δu + Qq_i·δv + Rq_i·α,  ∂²φ/∂v_i∂q_j = Pv_i·δu + Qv_i·δv,
//   ∂²φ/∂a_i∂q_j = (Y_i S_i)·δu,  ∂²φ/∂v_i∂v_j = Qv_i·S_j
// with the per-body vectors (fa = S_i ×* ā_i, fv, fu likewise, (x×*) = −(x×)ᵀ)
//   Pq = fu − Y (S × a_λ) − Fᵀ (S × v),  Qq = fv + v_λ ×* fa − D (S × v) − Bᵀ (S × u),
//   Rq = fa − Y (S × u),  Pv = Fᵀ S + Y (v × S),  Qv = D S + fa   (D is symmetric).
// For i a strict ancestor of j, the forward tangents vanish and the adjoints' are those leaving
// the subtree of j through the edge j → λ(j), which turns the subtree's adjoints:
//   A = Y_j δu + fa_j, U = Y_j α + B_j δv + fu_j, V = F_j δu + D_j δv + fv_j   (q_j),
// carried up unchanged but for v̄'s velocity-product terms, which add (v_λ(j) − v_λ(i)) ×* A by
// body i; for v_j they are 0, 0 and Qv_j.
//
// kin: nullptr, or the DerivativeData of a first-derivative call (velocityPasses) at the same q
// and qd, whose placements (data.oMi), axes oS, world inertias oI and subtree composites oYcrb
// (= Y_i) and oBcrb (= B_i, left column blocks) are then used as they are.
void weightedHessianSweeps(const Model& model, Data& data, SecondDerivativeData& d,
                           const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                           const Eigen::Ref<const VecX>& qdd, const Eigen::Ref<const VecX>& lambda,
                           const std::vector<Vec6>* fext, const DerivativeData* kin) {
  const int n = model.nbodies;
  const Vec6 a0 = detail::gravityOffset(model);
  if (!kin) detail::sinCosAll(q, data.sinq, data.cosq);
  for (int i = 0; i < n; ++i) {
    Vec6& S = d.S[i];
    if (kin) {
      S = kin->oS[i];
    } else {
      detail::placeBodyTrig(model, data, i, q[i], data.sinq[i], data.cosq[i], S);
    }
    const int p = model.parent[i];
    const Vec6 sqd = S * qd[i];
    if (p >= 0) {
      d.vp[i] = d.v[p];
      d.ap[i] = d.a[p];
      d.up[i] = d.u[p];
    } else {
      d.vp[i].setZero();
      d.ap[i] = a0;
      d.up[i].setZero();
    }
    d.v[i] = d.vp[i] + sqd;
    d.u[i] = d.up[i] + S * lambda[i];
    d.a[i] = d.ap[i] + S * qdd[i] + detail::motionCross(d.vp[i], sqd);
    Mat6& Y = d.Y[i];
    if (data.joint[i].massless) {
      Y.setZero();
      d.h[i].setZero();
      d.f[i].setZero();
      d.abar[i].setZero();
      d.vbar[i].setZero();
      d.B[i].setZero();
      d.D[i].setZero();
      d.F[i].setZero();
    } else {
      if (kin) {
        worldInertia(kin->oI[i], Y);
      } else {
        worldInertia(model.inertia[i], data.oMi[i], Y);
      }
      Mat64 in, out;
      in << d.v[i], d.a[i], d.u[i], detail::motionCross(d.u[i], d.v[i]);
      out.noalias() = Y * in;
      d.h[i] = out.col(0);
      d.f[i] = out.col(1) + detail::forceCross(d.v[i], d.h[i]);
      // body i's own terms of the adjoints (the reverse sweep adds the children's)
      d.abar[i] = out.col(2);
      d.vbar[i] = out.col(3) - detail::forceCross(d.u[i], d.h[i]);
      // B = (v×*) I − I (v×) + [h]^f, D = I (u×) − (u×*) I, −E = −I (v×) − [h]^f (the start of
      // F); (m×*) = −(m×)ᵀ and I = Iᵀ turn (m×*) I into −(I (m×))ᵀ
      const Mat6 hf = forceCrossMatrix(d.h[i]);
      Mat6 X;
      inertiaTimesCross(Y, d.v[i], X);
      // the right column blocks vanish; kin holds the subtree sums already
      if (!kin) d.B[i] = (-X - X.transpose() + hf).leftCols<3>();
      d.F[i] = -X - hf;
      inertiaTimesCross(Y, d.u[i], X);
      d.D[i] = X + X.transpose();
    }
    if (fext) d.f[i] -= data.oMi[i].actForce((*fext)[i]);
    d.ubar[i] = d.f[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    const Vec6& S = d.S[i];
    const Vec6 sqd = S * qd[i];
    if (kin) {
      d.Y[i] = kin->oYcrb[i];
      d.B[i] = kin->oBcrb[i].leftCols<3>();
    }
    const Mat6& Y = d.Y[i];
    Vec6& ab = d.abar[i];
    Vec6& vb = d.vbar[i];
    Vec6& ub = d.ubar[i];
    // the children were added: the adjoints and Y, B, D, F are sums over the subtree of i
    vb += detail::forceCross(sqd, ab);
    Mat6 X;
    inertiaTimesCross(Y, sqd, X);
    d.F[i] -= X.transpose();  // (S q̇ ×*) Y
    const Vec6 vxS = detail::motionCross(d.v[i], S);
    const Vec6 sa = detail::motionCross(S, d.ap[i]), sv = detail::motionCross(S, d.v[i]),
               su = detail::motionCross(S, d.u[i]);
    d.fa[i] = detail::forceCross(S, ab);
    d.fv[i] = detail::forceCross(S, vb);
    d.fu[i] = detail::forceCross(S, ub);
    d.phi_a[i] = S.dot(ab) + model.armature[i] * lambda[i];
    d.phi_v[i] = S.dot(vb) + vxS.dot(ab);
    d.phi_q[i] = -(ab.dot(sa) + vb.dot(sv) + ub.dot(su));
    // the per-body functionals of (δu, δv, α) for the entries (i, j), j an ancestor of i or i
    const Mat63& B = d.B[i];
    const Mat6& D = d.D[i];
    const Mat6& F = d.F[i];
    Mat64 in4, Yin;
    in4 << S, vxS, sa, su;
    Yin.noalias() = Y * in4;
    Mat62 in2, Fin, Din;
    in2 << S, sv;
    Fin.noalias() = F.transpose() * in2;
    Din.noalias() = D * in2;  // D symmetric
    Vec6 Qq = d.fv[i] + detail::forceCross(d.vp[i], d.fa[i]) - Din.col(1);
    Qq.head<3>().noalias() -= B.transpose() * su;
    d.Qv[i] = Din.col(0) + d.fa[i];
    auto W = d.W.row(i);
    W.segment<6>(0) = d.fu[i] - Yin.col(2) - Fin.col(1);  // Pq
    W.segment<6>(6) = Qq;
    W.segment<6>(12) = d.fa[i] - Yin.col(3);     // Rq
    W.segment<6>(18) = Fin.col(0) + Yin.col(1);  // Pv
    W.segment<6>(24) = d.Qv[i];
    W.segment<6>(30) = Yin.col(0);  // Y S
    // for the entries with j below i: S × a_λ and v_λ × (S × v) (v̄'s velocity products)
    d.sa[i] = sa + detail::motionCross(d.vp[i], sv);
    d.sv[i] = sv;
    d.su[i] = su;
    d.vxS[i] = vxS;
    const int p = model.parent[i];
    if (p >= 0) {
      d.abar[p] += ab;
      d.vbar[p] += vb;
      d.ubar[p] += ub;
      if (!kin) {
        d.Y[p] += Y;
        d.B[p] += B;
      }
      d.D[p] += D;
      d.F[p] += F;
    }
  }
  // the columns j: entries (i, j) for i in the subtree of j, then for the ancestors of j. The
  // leading translations t of the whole model (j < t; their ancestors are such too) move nothing
  // φ depends on: of their columns only φ_vv's is computed, φ_qq's, φ_vq's and φ_aq's are zero.
  const int t = d.rootTranslations;
  for (int j = 0; j < t; ++j) {
    const Vec6& Sj = d.S[j];
    for (int i = j; i < n; ++i) d.phi_vv(i, j) = d.Qv[i].dot(Sj);
    for (int i = 0; i < j; ++i) d.phi_vv(i, j) = d.S[i].dot(d.Qv[j]);
    d.phi_qq.col(j).setZero();
    d.phi_vq.col(j).setZero();
    d.phi_aq.col(j).setZero();
  }
  for (int j = t; j < n; ++j) {
    const Vec6& Sj = d.S[j];
    const Vec6& vl = d.vp[j];
    const Vec6 du = detail::motionCross(d.up[j], Sj);
    const Vec6 dv = detail::motionCross(vl, Sj);
    const Vec6 alpha = detail::motionCross(d.ap[j], Sj) + detail::motionCross(vl, dv);
    const int end = model.subtreeEnd[j];
    // the subtree's rows: dot products with the functionals, stored contiguously per body
    Eigen::Matrix<double, 18, 1> x;
    x << du, dv, alpha;
    for (int i = j; i < end; ++i) {
      const double* w = d.W.row(i).data();
      d.phi_qq(i, j) = Eigen::Map<const Eigen::Matrix<double, 18, 1>>(w).dot(x);
      d.phi_vq(i, j) = Eigen::Map<const Eigen::Matrix<double, 12, 1>>(w + 18).dot(x.head<12>());
      d.phi_vv(i, j) = Eigen::Map<const Vec6>(w + 24).dot(Sj);
      d.phi_aq(i, j) = Eigen::Map<const Vec6>(w + 30).dot(du);
    }
    if (model.parent[j] < 0) continue;
    // q_j: the tangents of ā, ū and v̄ leaving the subtree through the edge j → λ(j)
    Mat62 in2, Yin;
    in2 << du, alpha;
    Yin.noalias() = d.Y[j] * in2;
    const Vec6 A = Yin.col(0) + d.fa[j];
    Vec6 U = Yin.col(1) + d.fu[j];
    U.noalias() += d.B[j] * dv.head<3>();
    Vec6 V = d.fv[j];
    V.noalias() += d.F[j] * du;
    V.noalias() += d.D[j] * dv;
    // v_j: ā's tangent vanishes (δu = 0), v̄'s is D_j S_j + S_j ×* ā_j = Qv_j
    const Vec6& Vv = d.Qv[j];
    // by body i, v̄'s tangent is V + (v_λ(j) − v_λ(i)) ×* A; −(v_λ(i) ×* A)·x = A·(v_λ(i) × x)
    // and v_λ(i) × S_i = v_i × S_i
    V += detail::forceCross(vl, A);
    for (int i = model.parent[j]; i >= 0; i = model.parent[i]) {
      const Vec6& Si = d.S[i];
      d.phi_qq(i, j) = i < t ? 0.0 : -(A.dot(d.sa[i]) + V.dot(d.sv[i]) + U.dot(d.su[i]));
      d.phi_vq(i, j) = Si.dot(V) + 2.0 * d.vxS[i].dot(A);
      d.phi_aq(i, j) = Si.dot(A);
      d.phi_vv(i, j) = Si.dot(Vv);
    }
  }
  d.phi_qv = d.phi_vq.transpose();
  d.phi_qa = d.phi_aq.transpose();
}

}  // namespace

void rneaWeightedHessian(const Model& model, Data& data, SecondDerivativeData& d,
                         const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                         const Eigen::Ref<const VecX>& qdd, const Eigen::Ref<const VecX>& lambda,
                         const std::vector<Vec6>* fext) {
  weightedHessianSweeps(model, data, d, q, qd, qdd, lambda, fext, nullptr);
}

void rneaWeightedHessian(const Model& model, Data& data, const DerivativeData& ddata,
                         SecondDerivativeData& d, const Eigen::Ref<const VecX>& q,
                         const Eigen::Ref<const VecX>& qd, const Eigen::Ref<const VecX>& qdd,
                         const Eigen::Ref<const VecX>& lambda, const std::vector<Vec6>* fext) {
  weightedHessianSweeps(model, data, d, q, qd, qdd, lambda, fext, &ddata);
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
  // abaDerivatives left the placements, axes, inertias and composites at (q, v, q̈)
  weightedHessianSweeps(model, data, d2data, q, v, data.qdd, d2data.lambda, fext, &ddata);
  // K = C a_z with C = phi_qa and a_z = M⁻¹ [−∂τ/∂q, −∂τ/∂v, I], row by row: C vanishes between
  // bodies on different branches, so row i of K is the sum of the rows j of a_z over the
  // coordinates related to i (ancestors, itself, its subtree) weighted with C_ij = phi_aq(j, i).
  // abaDerivatives leaves a_z in ddata.rhs, row-major with the q and v columns interleaved, so
  // that every row is one contiguous 3 nv stretch; eight columns at a time stay in registers.
  const RowMatX& Z = ddata.rhs;
  RowMatX& K = d2data.K;
  const int width = 3 * n;
  const double** rows = d2data.relatedRows.data();
  double* coefficients = d2data.relatedCoefficients.data();
  // C's rows of the leading translations vanish (φ does not depend on them), and so do K's
  const int t = d2data.rootTranslations;
  K.topRows(t).setZero();
  for (int i = t; i < n; ++i) {
    int m = 0;
    forRelated(model, i, [&](int j) {
      rows[m] = Z.row(j).data();
      coefficients[m] = d2data.phi_aq(j, i);
      ++m;
    });
    double* out = K.row(i).data();
    int c = 0;
    for (; c + 8 <= width; c += 8) weightedRowSum<8>(out, rows, coefficients, m, c);
    if (c + 4 <= width) {
      weightedRowSum<4>(out, rows, coefficients, m, c);
      c += 4;
    }
    if (c + 2 <= width) {
      weightedRowSum<2>(out, rows, coefficients, m, c);
      c += 2;
    }
    if (c < width) weightedRowSum<1>(out, rows, coefficients, m, c);
  }
  // K's columns 2c, 2c + 1 are C ∂q̈/∂q_c and C ∂q̈/∂v_c, column 2 nv + c is (C M⁻¹) e_c. H's
  // first n columns from K's rows (contiguous), the q–v and q–τ blocks as their transposes.
  for (int c = 0; c < n; ++c) {
    double* h = H.col(c).data();
    const double* kc = K.row(c).data();
    const double* qq = d2data.phi_qq.col(c).data();
    const double* vq = d2data.phi_vq.col(c).data();
    for (int r = 0; r < n; ++r) {
      // the leading translations' q rows and columns vanish (q̈ does not depend on them)
      h[r] = r < t || c < t ? 0.0 : -(qq[r] + K(r, 2 * c) + kc[2 * r]);
      h[n + r] = -(vq[r] + kc[2 * r + 1]);
      h[2 * n + r] = -kc[2 * n + r];
    }
  }
  H.block(0, n, n, n) = H.block(n, 0, n, n).transpose();
  H.block(0, 2 * n, n, n) = H.block(2 * n, 0, n, n).transpose();
  H.block(n, n, n, n) = -d2data.phi_vv;
  H.block(n, 2 * n, n, n).setZero();
  H.block(2 * n, n, n, 2 * n).setZero();
}

}  // namespace colloco
