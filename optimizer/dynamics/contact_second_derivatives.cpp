#include "colloco/dynamics/contact_second_derivatives.hpp"

#include <stdexcept>
#include <string>

#include "colloco/dynamics/crba.hpp"
#include "spatial_cross.hpp"

namespace colloco {

ContactRowMap ContactRowMap::point(double rollingRadius) {
  // rows: p̈ + r e_z × ω̇, i.e. [−r ω̇_y + p̈_x, r ω̇_x + p̈_y, p̈_z] (rollingRows)
  ContactRowMap r;
  r.rows = 3;
  r.map.setZero();
  r.map(0, 3) = r.map(1, 4) = r.map(2, 5) = 1.0;
  r.map(0, 1) = -rollingRadius;
  r.map(1, 0) = rollingRadius;
  return r;
}

ContactRowMap ContactRowMap::flat() {
  ContactRowMap r;
  r.rows = 6;
  r.map.setIdentity();
  return r;
}

namespace {

std::vector<ContactRowMap> pointRows(const ContactData& cdata) {
  std::vector<ContactRowMap> rows;
  for (double r : cdata.rolling) rows.push_back(ContactRowMap::point(r));
  return rows;
}

}  // namespace

ContactSecondDerivativeData::ContactSecondDerivativeData(const Model& model,
                                                         const ContactData& cdata)
    : ContactSecondDerivativeData(model, cdata.frames, pointRows(cdata)) {}

ContactSecondDerivativeData::ContactSecondDerivativeData(const Model& model,
                                                         std::vector<int> contactFrames,
                                                         std::vector<ContactRowMap> rowMaps)
    : frames(std::move(contactFrames)), rows(std::move(rowMaps)) {
  if (rows.size() != frames.size())
    throw std::invalid_argument("contact Hessian: " + std::to_string(rows.size()) +
                                " row maps for " + std::to_string(frames.size()) +
                                " contact frames");
  rowOffset.assign(frames.size() + 1, 0);
  for (size_t c = 0; c < frames.size(); ++c) {
    const int f = frames[c];
    if (f < 0 || f >= static_cast<int>(model.frames.size()) || model.frames[f].body < 0)
      throw std::invalid_argument("contact Hessian: frame " + std::to_string(f) +
                                  " is not a frame on a moving body");
    if (rows[c].rows < 1 || rows[c].rows > 6)
      throw std::invalid_argument("contact Hessian: a contact has 1 to 6 rows");
    rowOffset[c + 1] = rowOffset[c] + rows[c].rows;
  }
  m = rowOffset.back();
  const int n = model.nv;
  lambda = VecX::Zero(n);
  mu = VecX::Zero(m);
  qdd = VecX::Zero(n);
  psi_qq = MatX::Zero(n, n);
  psi_qv = MatX::Zero(n, n);
  psi_vv = MatX::Zero(n, n);
  psi_qa = MatX::Zero(n, n);
  psi_qf = MatX::Zero(n, m);
  K = MatX::Zero(n, 3 * n);
  chain.assign(n, 0);
  for (auto* x : {&axis, &Vle, &Vgt, &Lgt, &Xa, &dV, &dL, &dA, &dPd}) x->assign(n, Vec6::Zero());
  pointDq.assign(n, Vec3::Zero());
}

namespace {

using detail::motionCross;

inline Vec3 ang(const Vec6& x) {
  return x.head<3>();
}
inline Vec3 lin(const Vec6& x) {
  return x.tail<3>();
}

// Adds the contact terms of ψ of contact c (see the header comment) to c2's ψ blocks.
void addContactTerms(const Model& model, const Data& data, const DerivativeData& ddata,
                     ContactSecondDerivativeData& c2, int c, const Eigen::Ref<const VecX>& v,
                     const Eigen::Ref<const VecX>& force) {
  const Frame& fr = model.frames[c2.frames[c]];
  const int body = fr.body;
  const int off = c2.rowOffset[c], rows = c2.rows[c].rows;
  const auto L = c2.rows[c].map.topRows(rows);
  // 6-D weights of the classical acceleration and of the λ-velocity of the frame origin
  const Vec6 mu6 = L.transpose() * c2.mu.segment(off, rows);
  const Vec6 f6 = L.transpose() * force.segment(off, rows);
  const Vec3 mua = ang(mu6), mul = lin(mu6), fa = ang(f6), fl = lin(f6);

  int d = 0;
  for (int j = body; j >= 0; j = model.parent[j]) ++d;
  {
    int s = d;
    for (int j = body; j >= 0; j = model.parent[j]) c2.chain[--s] = j;
  }
  const Vec3 p = data.oMi[body].actPoint(fr.placement.p);
  const VecX& a = c2.qdd;
  const VecX& lam = c2.lambda;
  auto& S = c2.axis;
  auto& jp = c2.pointDq;
  for (int s = 0; s < d; ++s) {
    S[s] = ddata.oS[c2.chain[s]];
    jp[s] = lin(S[s]) + ang(S[s]).cross(p);
    const Vec6 sv = S[s] * v[c2.chain[s]];
    c2.Vle[s] = s == 0 ? sv : Vec6(c2.Vle[s - 1] + sv);
  }
  // suffix sums V_{>s}, Λ_{>s}, 𝒜_{>s}, then the totals V, Λ, 𝒜
  c2.Vgt[d - 1].setZero();
  c2.Lgt[d - 1].setZero();
  Vec6 Agt = Vec6::Zero();
  c2.Xa[d - 1].setZero();
  for (int s = d - 1; s > 0; --s) {
    const int b = c2.chain[s];
    c2.Vgt[s - 1] = c2.Vgt[s] + S[s] * v[b];
    c2.Lgt[s - 1] = c2.Lgt[s] + S[s] * lam[b];
    Agt += S[s] * a[c2.chain[s]] + v[b] * motionCross(S[s], c2.Vgt[s]);
    c2.Xa[s - 1] = motionCross(S[s - 1], Agt);  // S_{s−1} × 𝒜_{>s−1}
  }
  const int b0 = c2.chain[0];
  const Vec6 V = c2.Vle[d - 1];
  const Vec6 Lam = c2.Lgt[0] + S[0] * lam[b0];
  const Vec6 Acc = Agt + S[0] * a[b0] + v[b0] * motionCross(S[0], c2.Vgt[0]);
  const Vec3 w = ang(V), pd = lin(V) + w.cross(p);
  // ψ_c = φ1 + φ2 − φ3: φ1 = 𝒜 · W, φ2 = μ̃_lin · (ω × ṗ), φ3 = Λ · F, with the weights as forces
  // about the world origin W = [μ̃_ang + p × μ̃_lin; μ̃_lin], F = [f̃_ang + p × f̃_lin; f̃_lin]
  // (∂W/∂q_t = [j_t × μ̃_lin; 0], ∂²W/∂q_u∂q_t = [(S_u,ang × j_t) × μ̃_lin; 0], F likewise)
  Vec6 W, F;
  W << mua + p.cross(mul), mul;
  F << fa + p.cross(fl), fl;
  // first derivatives in q_t: ∂V, ∂Λ, ∂𝒜 and [∂ω; ∂ṗ]
  for (int t = 0; t < d; ++t) {
    c2.dV[t] = motionCross(S[t], c2.Vgt[t]);
    c2.dL[t] = motionCross(S[t], c2.Lgt[t]);
    c2.dA[t] = c2.Xa[t] + motionCross(c2.Vle[t], c2.dV[t]);
    c2.dPd[t] << ang(c2.dV[t]), lin(c2.dV[t]) + ang(c2.dV[t]).cross(p) + w.cross(jp[t]);
  }
  const Vec3 Aang = ang(Acc), Lang = ang(Lam);

  // q–q (u ≤ t)
  for (int t = 0; t < d; ++t) {
    const int bt = c2.chain[t];
    const Vec3 jmt = jp[t].cross(mul), jft = jp[t].cross(fl);
    const Vec3 dwt = ang(c2.dPd[t]), dpt = lin(c2.dPd[t]);
    for (int u = 0; u <= t; ++u) {
      const int bu = c2.chain[u];
      const Vec6 SudV = motionCross(S[u], c2.dV[t]);  // ∂²V/∂q_u∂q_t
      const Vec6 d2A = motionCross(S[u], c2.Xa[t]) +
                       motionCross(motionCross(S[u], c2.Vle[t] - c2.Vle[u]), c2.dV[t]) +
                       motionCross(c2.Vle[t], SudV);
      const Vec6 d2L = motionCross(S[u], c2.dL[t]);
      const Vec3 d2p = ang(S[u]).cross(jp[t]);
      const Vec3 jmu = jp[u].cross(mul), jfu = jp[u].cross(fl);
      const double phi1 =
          W.dot(d2A) + ang(c2.dA[u]).dot(jmt) + ang(c2.dA[t]).dot(jmu) + Aang.dot(d2p.cross(mul));
      const double phi3 =
          F.dot(d2L) + ang(c2.dL[u]).dot(jft) + ang(c2.dL[t]).dot(jfu) + Lang.dot(d2p.cross(fl));
      const Vec3 dwu = ang(c2.dPd[u]), dpu = lin(c2.dPd[u]);
      const Vec3 d2w = ang(SudV);
      const Vec3 d2pd =
          lin(SudV) + d2w.cross(p) + dwt.cross(jp[u]) + dwu.cross(jp[t]) + w.cross(d2p);
      const double phi2 = mul.dot(d2w.cross(pd) + w.cross(d2pd) + dwu.cross(dpt) + dwt.cross(dpu));
      const double h = phi1 + phi2 - phi3;
      c2.psi_qq(bu, bt) += h;
      if (u != t) c2.psi_qq(bt, bu) += h;
    }
  }
  // q–v, q–a (all t, s), v–v (r ≤ s)
  for (int s = 0; s < d; ++s) {
    const int bs = c2.chain[s];
    const Vec6 Vlt = c2.Vle[s] - S[s] * v[bs];  // V_{<s}
    const Vec6 VltMinusVgt = Vlt - c2.Vgt[s];
    const Vec6 G = motionCross(VltMinusVgt, S[s]);  // ∂𝒜/∂v_s
    const Vec3 ws = ang(S[s]);
    for (int t = 0; t < d; ++t) {
      const int bt = c2.chain[t];
      const Vec3 jmt = jp[t].cross(mul);
      const Vec3 dwt = ang(c2.dPd[t]), dpt = lin(c2.dPd[t]);
      double phi1, phi2, qa;
      if (t < s) {
        const Vec6 StSs = motionCross(S[t], S[s]);
        // ∂²𝒜/∂q_t∂v_s = (S_t × (V_{(t,s)} − V_{>s})) × S_s + (V_{<s} − V_{>s}) × (S_t × S_s)
        const Vec6 d2Av = motionCross(motionCross(S[t], Vlt - c2.Vle[t] - c2.Vgt[s]), S[s]) +
                          motionCross(VltMinusVgt, StSs);
        const Vec3 d2w = ang(StSs), d2pd = ang(S[t]).cross(jp[s]);
        phi1 = W.dot(d2Av) + ang(G).dot(jmt);
        phi2 = mul.dot(d2w.cross(pd) + dwt.cross(jp[s]) + ws.cross(dpt) + w.cross(d2pd));
        qa = W.dot(StSs) + ws.dot(jmt);
      } else {
        const Vec6 d2Av = -motionCross(c2.dV[t], S[s]);  // only V_{>t} turns
        const Vec3 d2pd = ws.cross(jp[t]);
        phi1 = W.dot(d2Av) + ang(G).dot(jmt);
        phi2 = mul.dot(dwt.cross(jp[s]) + ws.cross(dpt) + w.cross(d2pd));
        qa = ws.dot(jmt);
      }
      c2.psi_qv(bt, bs) += phi1 + phi2;
      c2.psi_qa(bt, bs) += qa;
    }
    for (int r = 0; r <= s; ++r) {
      const int br = c2.chain[r];
      double h = mul.dot(ang(S[r]).cross(jp[s]) + ws.cross(jp[r]));
      if (r < s) h += W.dot(motionCross(S[r], S[s]));
      c2.psi_vv(br, bs) += h;
      if (r != s) c2.psi_vv(bs, br) += h;
    }
  }
  // q–f: −L ∂[ω_λ; ṗ_λ]/∂q_t
  for (int t = 0; t < d; ++t) {
    Vec6 dvel;
    dvel << ang(c2.dL[t]), lin(c2.dL[t]) + ang(c2.dL[t]).cross(p) + Lang.cross(jp[t]);
    c2.psi_qf.row(c2.chain[t]).segment(off, rows) = -(L * dvel).transpose();
  }
}

}  // namespace

void contactEliminatedWeightedHessian(const Model& model, Data& data, const DerivativeData& ddata,
                                      SecondDerivativeData& d2data, ContactSecondDerivativeData& c2,
                                      const Eigen::Ref<const VecX>& q,
                                      const Eigen::Ref<const VecX>& v,
                                      const Eigen::Ref<const VecX>& force, const MatX& dqdd_dq,
                                      const MatX& dqdd_dv, const MatX& dqdd_dtau, const MatX& df_dq,
                                      const MatX& df_dv, const MatX& df_dtau, Eigen::Ref<MatX> H) {
  const int n = model.nv;
  const int k = static_cast<int>(c2.frames.size());
  const int m = c2.m;
  c2.psi_qq.setZero();
  c2.psi_qv.setZero();
  c2.psi_vv.setZero();
  c2.psi_qa.setZero();
  c2.psi_qf.setZero();
  // the contact terms, contact by contact (world kinematics at q from the first derivatives)
  for (int c = 0; c < k; ++c) addContactTerms(model, data, ddata, c2, c, v, force);
  // λᵀ ID (no external forces: the contact forces are in the terms above)
  rneaWeightedHessian(model, data, ddata, d2data, q, v, c2.qdd, c2.lambda, nullptr);
  c2.psi_qq += d2data.phi_qq;
  c2.psi_qv += d2data.phi_qv;
  c2.psi_vv += d2data.phi_vv;
  c2.psi_qa += d2data.phi_qa;
  // H = −Zᵀ ∇²ψ Z: −[ψ_xx on (q, v)] − K − Kᵀ with the q rows of K = ψ_qa ∂q̈/∂z + ψ_qf ∂f/∂z
  c2.K.leftCols(n).noalias() = c2.psi_qa * dqdd_dq;
  c2.K.middleCols(n, n).noalias() = c2.psi_qa * dqdd_dv;
  c2.K.rightCols(n).noalias() = c2.psi_qa * dqdd_dtau;
  if (m > 0) {
    c2.K.leftCols(n).noalias() += c2.psi_qf * df_dq;
    c2.K.middleCols(n, n).noalias() += c2.psi_qf * df_dv;
    c2.K.rightCols(n).noalias() += c2.psi_qf * df_dtau;
  }
  H.setZero();
  H.topLeftCorner(n, n) = -c2.psi_qq;
  H.block(0, n, n, n) = -c2.psi_qv;
  H.block(n, 0, n, n) = -c2.psi_qv.transpose();
  H.block(n, n, n, n) = -c2.psi_vv;
  H.topRows(n) -= c2.K;
  H.leftCols(n) -= c2.K.transpose();
}

void contactDynamicsWeightedHessian(const Model& model, Data& data, DerivativeData& ddata,
                                    ContactData& cdata, ContactDerivativeData& cddata,
                                    SecondDerivativeData& d2data, ContactSecondDerivativeData& c2,
                                    const Eigen::Ref<const VecX>& q,
                                    const Eigen::Ref<const VecX>& v,
                                    const Eigen::Ref<const VecX>& tau,
                                    const Eigen::Ref<const VecX>& w,
                                    const Eigen::Ref<const VecX>& nu, Eigen::Ref<MatX> H) {
  const int n = model.nv;
  const int m = 3 * static_cast<int>(cdata.frames.size());
  if (H.rows() != 3 * n || H.cols() != 3 * n || w.size() != n || nu.size() != m || c2.m != m ||
      c2.frames != cdata.frames || c2.lambda.size() != n)
    throw std::invalid_argument("contactDynamicsWeightedHessian: needs w of dim nv = " +
                                std::to_string(n) + ", nu of dim 3k = " + std::to_string(m) +
                                ", H of 3 nv × 3 nv and a workspace of this "
                                "model and contact set");
  contactDynamicsDerivatives(model, data, cdata, ddata, cddata, q, v, tau);
  c2.qdd = data.qdd;
  // adjoint: μ = A⁻¹ (ν + J M⁻¹ w), λ = M⁻¹ w − M⁻¹ Jᵀ μ (A holds its Cholesky factor)
  c2.lambda = w;
  choleskySolve(model, data, c2.lambda);
  if (m > 0) {
    c2.mu = nu;
    c2.mu.noalias() += cdata.J * c2.lambda;
    cdata.A.triangularView<Eigen::Lower>().solveInPlace(c2.mu);
    cdata.A.transpose().triangularView<Eigen::Upper>().solveInPlace(c2.mu);
    c2.lambda.noalias() -= cdata.MinvJt * c2.mu;
  }
  contactEliminatedWeightedHessian(model, data, ddata, d2data, c2, q, v, cdata.force,
                                   cddata.dqdd_dq, cddata.dqdd_dv, cddata.dqdd_dtau, cddata.df_dq,
                                   cddata.df_dv, cddata.df_dtau, H);
}

}  // namespace colloco
