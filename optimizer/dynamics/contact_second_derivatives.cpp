#include "colloco/dynamics/contact_second_derivatives.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "colloco/dynamics/crba.hpp"

namespace colloco {

ContactSecondDerivativeData::ContactSecondDerivativeData(const Model& model,
                                                         const ContactData& cdata) {
  const int n = model.nv;
  const int m = 3 * static_cast<int>(cdata.frames.size());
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
  axis.assign(n, Vec6::Zero());
  pointDq.assign(n, Vec3::Zero());
  prefixL.assign(n + 1, Vec6::Zero());
  prefixV.assign(n + 1, Vec6::Zero());
  prefixA.assign(n + 1, Vec6::Zero());
}

namespace {

// A hyper-dual number x + x1 ε1 + x2 ε2 + x12 ε1ε2 (ε1² = ε2² = 0): x12 carries the exact mixed
// second derivative of a computation seeded with the first derivatives in x1, x2 and the second
// in x12.
struct HD {
  double x = 0.0, x1 = 0.0, x2 = 0.0, x12 = 0.0;
};

inline HD operator+(const HD& a, const HD& b) {
  return {a.x + b.x, a.x1 + b.x1, a.x2 + b.x2, a.x12 + b.x12};
}
inline HD operator-(const HD& a, const HD& b) {
  return {a.x - b.x, a.x1 - b.x1, a.x2 - b.x2, a.x12 - b.x12};
}
inline HD operator*(const HD& a, const HD& b) {
  return {a.x * b.x, a.x1 * b.x + a.x * b.x1, a.x2 * b.x + a.x * b.x2,
          a.x12 * b.x + a.x1 * b.x2 + a.x2 * b.x1 + a.x * b.x12};
}
inline HD operator*(double s, const HD& a) {
  return {s * a.x, s * a.x1, s * a.x2, s * a.x12};
}

struct HV {  // a 3-vector of hyper-duals
  HD c[3];
};

inline HV operator+(const HV& a, const HV& b) {
  return {{a.c[0] + b.c[0], a.c[1] + b.c[1], a.c[2] + b.c[2]}};
}
inline HV operator*(const HD& s, const HV& a) {
  return {{s * a.c[0], s * a.c[1], s * a.c[2]}};
}
inline HV cross(const HV& a, const HV& b) {
  return {{a.c[1] * b.c[2] - a.c[2] * b.c[1], a.c[2] * b.c[0] - a.c[0] * b.c[2],
           a.c[0] * b.c[1] - a.c[1] * b.c[0]}};
}
inline HD dot(const HV& a, const HV& b) {
  return a.c[0] * b.c[0] + a.c[1] * b.c[1] + a.c[2] * b.c[2];
}
// a vector of constants
inline HD dotConstant(const Vec3& a, const HV& b) {
  return a[0] * b.c[0] + a[1] * b.c[1] + a[2] * b.c[2];
}
// e_z × w
inline HV ezCross(const HV& w) {
  return {{-1.0 * w.c[1], w.c[0], HD{}}};
}

inline HV seed(const Vec3& x, const Vec3& d1, const Vec3& d2, const Vec3& d12) {
  HV out;
  for (int i = 0; i < 3; ++i) out.c[i] = {x[i], d1[i], d2[i], d12[i]};
  return out;
}

// One of the variables the contact terms depend on: a chain joint's q, v or a, or a force
// component.
enum class Kind { Q, V, A, F };
struct Var {
  Kind kind;
  int index;  ///< chain position (Q, V, A) or force component 0..2 (F)
};

// The contact terms of ψ for one contact, −fᵀ J_c λ + μᵀ (J_c a + J̇_c v), and their exact mixed
// second derivative in the variables (x, y). chain positions s = 0..d−1 run root first.
class ContactTerm {
 public:
  ContactTerm(const ContactSecondDerivativeData& c2, int d, const Vec3& p, double r,
              const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a,
              const Eigen::Ref<const VecX>& lambda, const Vec3& f, const Vec3& mu)
      : c2_(c2), d_(d), p_(p), r_(r), v_(v), a_(a), lambda_(lambda), f_(f), mu_(mu) {}

  double mixed(Var x, Var y) const {
    // Σ S λ, velocity V and acceleration A of the chain (world): up to the first joint whose
    // terms depend on x or y (q_t: the joints beyond t; v_s, a_s: joint s on) they are the
    // constants in c2.prefix*
    const int start = std::min(first(x), first(y));
    HV Lw = constant(c2_.prefixL[start].head<3>()), Ll = constant(c2_.prefixL[start].tail<3>());
    HV Vw = constant(c2_.prefixV[start].head<3>()), Vl = constant(c2_.prefixV[start].tail<3>());
    HV Aw = constant(c2_.prefixA[start].head<3>()), Al = constant(c2_.prefixA[start].tail<3>());
    for (int s = start; s < d_; ++s) {
      const Vec6 S = axis(s);
      Vec6 d1 = Vec6::Zero(), d2 = Vec6::Zero(), d12 = Vec6::Zero();
      if (x.kind == Kind::Q) d1 = axisDq(s, x.index);
      if (y.kind == Kind::Q) d2 = axisDq(s, y.index);
      if (x.kind == Kind::Q && y.kind == Kind::Q) d12 = axisDqDq(s, x.index, y.index);
      const HV Sw = seed(S.head<3>(), d1.head<3>(), d2.head<3>(), d12.head<3>());
      const HV Sl = seed(S.tail<3>(), d1.tail<3>(), d2.tail<3>(), d12.tail<3>());
      const int body = c2_.chain[s];
      const HD vs{v_[body], x.kind == Kind::V && x.index == s ? 1.0 : 0.0,
                  y.kind == Kind::V && y.index == s ? 1.0 : 0.0, 0.0};
      const HD as{a_[body], x.kind == Kind::A && x.index == s ? 1.0 : 0.0,
                  y.kind == Kind::A && y.index == s ? 1.0 : 0.0, 0.0};
      const HD ls{lambda_[body], 0.0, 0.0, 0.0};
      Lw = Lw + ls * Sw;
      Ll = Ll + ls * Sl;
      // A_s = A_λ(s) + S_s a_s + (V_λ(s) × S_s) v_s, V_s = V_λ(s) + S_s v_s
      const HV cw = cross(Vw, Sw);
      const HV cl = cross(Vw, Sl) + cross(Vl, Sw);
      Aw = Aw + as * Sw + vs * cw;
      Al = Al + as * Sl + vs * cl;
      Vw = Vw + vs * Sw;
      Vl = Vl + vs * Sl;
    }
    Vec3 p1 = Vec3::Zero(), p2 = Vec3::Zero(), p12 = Vec3::Zero();
    if (x.kind == Kind::Q) p1 = c2_.pointDq[x.index];
    if (y.kind == Kind::Q) p2 = c2_.pointDq[y.index];
    if (x.kind == Kind::Q && y.kind == Kind::Q) p12 = pointDqDq(x.index, y.index);
    const HV p = seed(p_, p1, p2, p12);
    Vec3 f1 = Vec3::Zero(), f2 = Vec3::Zero();
    if (x.kind == Kind::F) f1[x.index] = 1.0;
    if (y.kind == Kind::F) f2[y.index] = 1.0;
    const HV f = seed(f_, f1, f2, Vec3::Zero());
    // contact-row velocity of the rates λ: point velocity + r e_z × angular velocity
    HV vel = Ll + cross(Lw, p);
    if (r_ != 0.0) vel = vel + HD{r_, 0, 0, 0} * ezCross(Lw);
    // classical acceleration p̈ = A_lin + A_ang × p + ω × ṗ, ṗ = V_lin + ω × p
    const HV pd = Vl + cross(Vw, p);
    HV acc = Al + cross(Aw, p) + cross(Vw, pd);
    if (r_ != 0.0) acc = acc + HD{r_, 0, 0, 0} * ezCross(Aw);
    const HD psi = dotConstant(mu_, acc) - dot(f, vel);
    return psi.x12;
  }

 private:
  int first(Var x) const {
    switch (x.kind) {
      case Kind::Q:
        return x.index + 1;
      case Kind::V:
      case Kind::A:
        return x.index;
      case Kind::F:
        break;
    }
    return d_;
  }
  static HV constant(const Vec3& x) { return seed(x, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()); }
  const Vec6& axis(int s) const { return c2_.axis[s]; }
  // ∂S_s/∂q_t
  Vec6 axisDq(int s, int t) const {
    return t < s ? crossMotion(axis(t), axis(s)) : Vec6::Zero().eval();
  }
  // ∂²S_s/∂q_t∂q_u = ∂/∂q_u (S_t × S_s) for t < s
  Vec6 axisDqDq(int s, int t, int u) const {
    if (t >= s) return Vec6::Zero();
    Vec6 out = Vec6::Zero();
    if (u < t) out += crossMotion(crossMotion(axis(u), axis(t)), axis(s));
    if (u < s) out += crossMotion(axis(t), crossMotion(axis(u), axis(s)));
    return out;
  }
  // ∂²p/∂q_t∂q_u: ∂/∂q_u (S_t,lin + S_t,ang × p) = ω_min × (∂p/∂q_max) (min: the ancestor)
  Vec3 pointDqDq(int t, int u) const {
    return t < u ? Vec3(axis(t).head<3>().cross(c2_.pointDq[u]))
                 : Vec3(axis(u).head<3>().cross(c2_.pointDq[t]));
  }

  const ContactSecondDerivativeData& c2_;
  int d_;
  Vec3 p_;
  double r_;
  Eigen::Ref<const VecX> v_, a_, lambda_;
  Vec3 f_, mu_;
};

}  // namespace

void contactDynamicsWeightedHessian(const Model& model, Data& data, DerivativeData& ddata,
                                    ContactData& cdata, ContactDerivativeData& cddata,
                                    SecondDerivativeData& d2data, ContactSecondDerivativeData& c2,
                                    const Eigen::Ref<const VecX>& q,
                                    const Eigen::Ref<const VecX>& v,
                                    const Eigen::Ref<const VecX>& tau,
                                    const Eigen::Ref<const VecX>& w,
                                    const Eigen::Ref<const VecX>& nu, Eigen::Ref<MatX> H) {
  const int n = model.nv;
  const int k = static_cast<int>(cdata.frames.size());
  const int m = 3 * k;
  if (H.rows() != 3 * n || H.cols() != 3 * n || w.size() != n || nu.size() != m ||
      c2.mu.size() != m || c2.lambda.size() != n)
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
  // the contact terms, chain by chain (world kinematics at q from contactDynamicsDerivatives)
  c2.psi_qq.setZero();
  c2.psi_qv.setZero();
  c2.psi_vv.setZero();
  c2.psi_qa.setZero();
  c2.psi_qf.setZero();
  for (int c = 0; c < k; ++c) {
    const Frame& fr = model.frames[cdata.frames[c]];
    const int body = fr.body;
    int d = 0;
    for (int j = body; j >= 0; j = model.parent[j]) ++d;
    int s = d;
    for (int j = body; j >= 0; j = model.parent[j]) c2.chain[--s] = j;
    const Vec3 p = data.oMi[body].actPoint(fr.placement.p);
    c2.prefixL[0].setZero();
    c2.prefixV[0].setZero();
    c2.prefixA[0].setZero();
    for (s = 0; s < d; ++s) {
      const int b = c2.chain[s];
      const Vec6& S = ddata.oS[b];
      c2.axis[s] = S;
      c2.pointDq[s] = S.tail<3>() + S.head<3>().cross(p);
      c2.prefixL[s + 1] = c2.prefixL[s] + S * c2.lambda[b];
      c2.prefixA[s + 1] = c2.prefixA[s] + S * c2.qdd[b] + crossMotion(c2.prefixV[s], S) * v[b];
      c2.prefixV[s + 1] = c2.prefixV[s] + S * v[b];
    }
    const ContactTerm term(c2, d, p, cdata.rolling[c], v, c2.qdd, c2.lambda,
                           cdata.force.segment<3>(3 * c), c2.mu.segment<3>(3 * c));
    for (int t = 0; t < d; ++t) {
      const int bt = c2.chain[t];
      for (int u = t; u < d; ++u) {
        const int bu = c2.chain[u];
        const double hqq = term.mixed({Kind::Q, t}, {Kind::Q, u});
        c2.psi_qq(bt, bu) += hqq;
        if (u != t) c2.psi_qq(bu, bt) += hqq;
        const double hvv = term.mixed({Kind::V, t}, {Kind::V, u});
        c2.psi_vv(bt, bu) += hvv;
        if (u != t) c2.psi_vv(bu, bt) += hvv;
      }
      for (int u = 0; u < d; ++u) {
        const int bu = c2.chain[u];
        c2.psi_qv(bt, bu) += term.mixed({Kind::Q, t}, {Kind::V, u});
        c2.psi_qa(bt, bu) += term.mixed({Kind::Q, t}, {Kind::A, u});
      }
      for (int i = 0; i < 3; ++i) c2.psi_qf(bt, 3 * c + i) = term.mixed({Kind::Q, t}, {Kind::F, i});
    }
  }
  // λᵀ ID (no external forces: the contact forces are in the terms above)
  rneaWeightedHessian(model, data, d2data, q, v, c2.qdd, c2.lambda, nullptr);
  c2.psi_qq += d2data.phi_qq;
  c2.psi_qv += d2data.phi_qv;
  c2.psi_vv += d2data.phi_vv;
  c2.psi_qa += d2data.phi_qa;
  // H = −Zᵀ ∇²ψ Z: −[ψ_xx on (q, v)] − K − Kᵀ with the q rows of K = ψ_qa ∂q̈/∂z + ψ_qf ∂f/∂z
  c2.K.leftCols(n).noalias() = c2.psi_qa * cddata.dqdd_dq;
  c2.K.middleCols(n, n).noalias() = c2.psi_qa * cddata.dqdd_dv;
  c2.K.rightCols(n).noalias() = c2.psi_qa * cddata.dqdd_dtau;
  if (m > 0) {
    c2.K.leftCols(n).noalias() += c2.psi_qf * cddata.df_dq;
    c2.K.middleCols(n, n).noalias() += c2.psi_qf * cddata.df_dv;
    c2.K.rightCols(n).noalias() += c2.psi_qf * cddata.df_dtau;
  }
  H.setZero();
  H.topLeftCorner(n, n) = -c2.psi_qq;
  H.block(0, n, n, n) = -c2.psi_qv;
  H.block(n, 0, n, n) = -c2.psi_qv.transpose();
  H.block(n, n, n, n) = -c2.psi_vv;
  H.topRows(n) -= c2.K;
  H.leftCols(n) -= c2.K.transpose();
}

}  // namespace colloco
