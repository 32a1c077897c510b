#include "colloco/muscle/muscle.hpp"

#include <algorithm>
#include <cmath>

namespace colloco {

// The three factors with one or two divisions each (their quotients share a denominator).
double forceVelocity(double v, double vmax, double c3, double c4, double* dfdv) {
  if (v <= 0.0) {
    if (v <= vmax) {  // faster than the maximum contraction velocity: no force
      if (dfdv) *dfdv = 0.0;
      return 0.0;
    }
    // (1 − r) / (1 + r/c3) = c3 (1 − r) / (c3 + r), r = v/vmax in [0, 1); the derivative's
    // numerator −(1 + r/c3) − (1 − r)/c3 is −(1 + 1/c3)
    const double ivmax = 1.0 / vmax;
    const double r = v * ivmax;
    const double g = 1.0 / (c3 + r);
    if (dfdv) *dfdv = -(c3 + 1.0) * c3 * g * g * ivmax;
    return c3 * (1.0 - r) * g;
  }
  // (1 − 1.33 w) / (1 − w), w = v / (vmax c4) negative for lengthening, since vmax < 0
  const double k = 1.0 / (vmax * c4);
  const double w = v * k;
  const double num = 1.0 - 1.33 * w, den = 1.0 - w;
  const double g = 1.0 / den;
  if (dfdv) *dfdv = (num - 1.33 * den) * g * g * k;
  return num * g;
}

double tensionLength(double l, double l0, double c1, double c2, double* dfdl) {
  const double peak = 1.1 * l0;
  const double ipeak = 1.0 / peak;
  const double x = l * ipeak;
  if (x <= 1.0) {
    const double d = 1.0 - x;
    const double t = d * d / c1;
    const double f = std::exp(-d * t);
    if (dfdl) *dfdl = f * 3.0 * t * ipeak;
    return f;
  }
  const double d = x - 1.0;
  const double t = d * d / c2;
  const double f = std::exp(-d * t);
  if (dfdl) *dfdl = -f * 3.0 * t * ipeak;
  return f;
}

double activationFactor(double gamma, double b1, double* dfdg) {
  if (gamma <= 0.0) {
    if (dfdg) *dfdg = 0.0;
    return 0.0;
  }
  const double x = b1 * gamma;
  const double x3 = x * x * x;
  const double g = 1.0 / (1.0 + x3);
  if (dfdg) *dfdg = 3.0 * x * x * b1 * g * g;
  return x3 * g;
}

double activationFactorSecondDerivative(double gamma, double b1) {
  if (gamma <= 0.0) return 0.0;
  // d/dγ of 3 b1 x² / (1 + x³)² with x = b1 γ
  const double x = b1 * gamma;
  const double den = 1.0 + x * x * x;
  return 6.0 * b1 * b1 * x * (1.0 - 2.0 * x * x * x) / (den * den * den);
}

double forceVelocitySecondDerivative(double v, double vmax, double c3, double c4) {
  if (v <= 0.0) {
    if (v <= vmax) return 0.0;
    // c3 (1 − r) / (c3 + r): first derivative −(c3 + 1) c3 / (c3 + r)² / vmax
    const double ivmax = 1.0 / vmax;
    const double g = 1.0 / (c3 + v * ivmax);
    return 2.0 * (c3 + 1.0) * c3 * g * g * g * ivmax * ivmax;
  }
  // (1 − 1.33 w) / (1 − w): first derivative −0.33 k / (1 − w)²
  const double k = 1.0 / (vmax * c4);
  const double g = 1.0 / (1.0 - v * k);
  return -0.66 * k * k * g * g * g;
}

double tensionLengthSecondDerivative(double l, double l0, double c1, double c2) {
  // f = exp(−d³/c) with d = |l/peak − 1|: f' = ∓ f 3 d² / (c peak), f'' = f (3 d²/(c peak))²
  // − f 6 d / (c peak²) on both branches
  const double peak = 1.1 * l0;
  const double x = l / peak;
  const double c = x <= 1.0 ? c1 : c2;
  const double d = x <= 1.0 ? 1.0 - x : x - 1.0;
  const double f = std::exp(-d * d * d / c);
  const double slope = 3.0 * d * d / (c * peak);
  return f * (slope * slope - 6.0 * d / (c * peak * peak));
}

namespace {

// s and sin(s (qRef − qAtMax)) of a variable arm: from the cache while it matches the fields.
struct ArmConstants {
  double rate, sineAtRef;
};

inline bool cacheMatches(const MomentArm& a) {
  const MomentArm::Constants& c = a.cached;
  return c.rMin == a.rMin && c.rMax == a.rMax && c.qAtMin == a.qAtMin && c.qAtMax == a.qAtMax &&
         c.qRef == a.qRef;
}

inline double phaseRate(const MomentArm& a) {
  return cacheMatches(a) ? a.cached.rate : std::acos(a.rMin / a.rMax) / (a.qAtMin - a.qAtMax);
}

inline ArmConstants armConstants(const MomentArm& a) {
  if (cacheMatches(a)) return {a.cached.rate, a.cached.sineAtRef};
  const double s = std::acos(a.rMin / a.rMax) / (a.qAtMin - a.qAtMax);
  return {s, std::sin(s * (a.qRef - a.qAtMax))};
}

}  // namespace

void MomentArm::cacheConstants() {
  cached.rMin = rMin;
  cached.rMax = rMax;
  cached.qAtMin = qAtMin;
  cached.qAtMax = qAtMax;
  cached.qRef = qRef;
  if (rMin == rMax) {
    cached.rate = cached.sineAtRef = 0.0;
    return;
  }
  cached.rate = std::acos(rMin / rMax) / (qAtMin - qAtMax);
  cached.sineAtRef = std::sin(cached.rate * (qRef - qAtMax));
}

double MomentArm::arm(double q, double* dd) const {
  if (rMin == rMax) {
    if (dd) *dd = 0.0;
    return sign * rMax;
  }
  const double s = phaseRate(*this);
  const double phase = s * (q - qAtMax);
  if (dd) *dd = -sign * rMax * s * std::sin(phase);
  return sign * rMax * std::cos(phase);
}

double MomentArm::curvature(double q) const {
  if (rMin == rMax) return 0.0;
  const double s = phaseRate(*this);
  return -sign * rMax * s * s * std::cos(s * (q - qAtMax));
}

double MomentArm::excursion(double q) const {
  if (rMin == rMax) return sign * rMax * (q - qRef);
  const ArmConstants k = armConstants(*this);
  return sign * rMax / k.rate * (std::sin(k.rate * (q - qAtMax)) - k.sineAtRef);
}

double MomentArm::evaluate(double q, double* dd, double* excursionOut) const {
  if (rMin == rMax) {
    *dd = 0.0;
    *excursionOut = sign * rMax * (q - qRef);
    return sign * rMax;
  }
  const ArmConstants k = armConstants(*this);
  const double phase = k.rate * (q - qAtMax);
  const double sn = std::sin(phase), cs = std::cos(phase);
  *dd = -sign * rMax * k.rate * sn;
  *excursionOut = sign * rMax / k.rate * (sn - k.sineAtRef);
  return sign * rMax * cs;
}

double PassiveTorque::torque(double q, double qd, double* dq, double* dqd) const {
  const double lowTerm = k1 * std::exp(-k2 * (q - qLow));
  const double upTerm = k3 * std::exp(-k4 * (qUp - q));
  if (dq) *dq = -k2 * lowTerm - k4 * upTerm;
  if (dqd) *dqd = -damping;
  return lowTerm - upTerm - damping * qd;
}

double PassiveTorque::curvature(double q) const {
  return k2 * k2 * k1 * std::exp(-k2 * (q - qLow)) - k4 * k4 * k3 * std::exp(-k4 * (qUp - q));
}

int MuscleModel::index(const std::string& name) const {
  for (int i = 0; i < size(); ++i) {
    if (muscles[i].name == name) return i;
  }
  return -1;
}

MuscleData::MuscleData(const MuscleModel& mm) {
  const int n = mm.size(), nv = mm.nv;
  length = velocity = force = fAD = fTL = fFV = VecX::Zero(n);
  dF_dl = dF_dv = dF_dgamma = VecX::Zero(n);
  activeTorque = passiveTorque = torque = VecX::Zero(nv);
  dtau_dq = dtau_dv = MatX::Zero(nv, nv);
  dtau_dgamma = MatX::Zero(nv, n);
  Eigen::Index arms = 0;
  for (const MuscleParameters& p : mm.muscles) {
    arms = std::max<Eigen::Index>(arms, static_cast<Eigen::Index>(p.arms.size()));
  }
  armValue = armSlope = VecX::Zero(arms);
  const Eigen::Index local = 2 * arms + 1;
  localHessian = MatX::Zero(local, local);
  localJacobian = MatX::Zero(local, 3);
  localGradient = localArmsGradient = VecX::Zero(local);
}

void muscleTorques(const MuscleModel& mm, MuscleData& md, const Eigen::Ref<const VecX>& q,
                   const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& gamma,
                   bool derivatives) {
  md.activeTorque.setZero();
  if (derivatives) {
    md.dtau_dq.setZero();
    md.dtau_dv.setZero();
    md.dtau_dgamma.setZero();
  }
  double* d = md.armValue.data();
  double* dd = md.armSlope.data();
  for (int i = 0; i < mm.size(); ++i) {
    const MuscleParameters& p = mm.muscles[i];
    const int na = static_cast<int>(p.arms.size());
    // every arm once: d, ∂d/∂q and the fibre length and velocity
    double l = p.optimalLength, vel = 0.0;
    for (int k = 0; k < na; ++k) {
      const MomentArm& a = p.arms[k];
      double e;
      d[k] = a.evaluate(q[a.joint], &dd[k], &e);
      l -= p.fibreFraction * e;
      vel -= p.fibreFraction * d[k] * v[a.joint];
    }
    double dAD, dTL, dFV;
    const double l0 = p.optimalLength / 1.1;
    const double fAD = md.fAD[i] = activationFactor(gamma[i], mm.b1, &dAD);
    const double fTL = md.fTL[i] = tensionLength(l, l0, mm.c1, mm.c2, &dTL);
    const double fFV = md.fFV[i] = forceVelocity(vel, p.maxVelocity, p.c3, p.c4, &dFV);
    md.length[i] = l;
    md.velocity[i] = vel;
    const double F = p.maxIsometricForce * fAD * fTL * fFV;
    md.force[i] = F;
    for (int k = 0; k < na; ++k) md.activeTorque[p.arms[k].joint] += d[k] * F;
    if (!derivatives) continue;
    const double dF_dl = p.maxIsometricForce * fAD * dTL * fFV;
    const double dF_dv = p.maxIsometricForce * fAD * fTL * dFV;
    const double dF_dg = p.maxIsometricForce * dAD * fTL * fFV;
    for (int ka = 0; ka < na; ++ka) {
      const int ja = p.arms[ka].joint;
      // ∂l/∂q_k = −ρ d_k, ∂v/∂q_k = −ρ d'_k q̇_k, ∂v/∂q̇_k = −ρ d_k
      for (int kb = 0; kb < na; ++kb) {
        const int jb = p.arms[kb].joint;
        const double dFdqk =
            dF_dl * (-p.fibreFraction * d[kb]) + dF_dv * (-p.fibreFraction * dd[kb] * v[jb]);
        const double dFdvk = dF_dv * (-p.fibreFraction * d[kb]);
        md.dtau_dq(ja, jb) += d[ka] * dFdqk;
        md.dtau_dv(ja, jb) += d[ka] * dFdvk;
      }
      md.dtau_dq(ja, ja) += dd[ka] * F;
      md.dtau_dgamma(ja, i) += d[ka] * dF_dg;
    }
  }
  md.passiveTorque.setZero();
  for (const PassiveTorque& pt : mm.passive) {
    double dq, dqd;
    md.passiveTorque[pt.joint] += pt.torque(q[pt.joint], v[pt.joint], &dq, &dqd);
    if (derivatives) {
      md.dtau_dq(pt.joint, pt.joint) += dq;
      md.dtau_dv(pt.joint, pt.joint) += dqd;
    }
  }
  md.torque = md.activeTorque + md.passiveTorque;
}

void muscleTorqueWeightedHessian(const MuscleModel& mm, MuscleData& md,
                                 const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                                 const Eigen::Ref<const VecX>& gamma,
                                 const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> H) {
  const int nv = mm.nv;
  H.setZero();
  double* d = md.armValue.data();
  double* dd = md.armSlope.data();
  for (int i = 0; i < mm.size(); ++i) {
    const MuscleParameters& p = mm.muscles[i];
    const int na = static_cast<int>(p.arms.size());
    const double rho = p.fibreFraction;
    double l = p.optimalLength, vel = 0.0;
    for (int k = 0; k < na; ++k) {
      const MomentArm& a = p.arms[k];
      double e;
      d[k] = a.evaluate(q[a.joint], &dd[k], &e);
      l -= rho * e;
      vel -= rho * d[k] * v[a.joint];
    }
    // the muscle's variables y = [q_k (one per arm), q̇_k, γ_i]; F = F_iso f_AD f_TL f_FV of
    // (l, v, γ), and s = Σ_k λ_j(k) d_k, so that this muscle's share of φ is F s
    const int m = 2 * na + 1;
    const double l0 = p.optimalLength / 1.1;
    double A1, T1, V1;
    const double A = activationFactor(gamma[i], mm.b1, &A1);
    const double T = tensionLength(l, l0, mm.c1, mm.c2, &T1);
    const double V = forceVelocity(vel, p.maxVelocity, p.c3, p.c4, &V1);
    const double A2 = activationFactorSecondDerivative(gamma[i], mm.b1);
    const double T2 = tensionLengthSecondDerivative(l, l0, mm.c1, mm.c2);
    const double V2 = forceVelocitySecondDerivative(vel, p.maxVelocity, p.c3, p.c4);
    const double Fi = p.maxIsometricForce;
    const double F = Fi * A * T * V;
    const double Fl = Fi * A * T1 * V, Fv = Fi * A * T * V1, Fg = Fi * A1 * T * V;
    double s = 0.0;
    for (int k = 0; k < na; ++k) s += lambda[p.arms[k].joint] * d[k];
    // G = [∂l/∂y, ∂v/∂y, ∂γ/∂y] and the muscle's second-derivative matrix of F in (l, v, γ)
    auto G = md.localJacobian.topRows(m);
    G.setZero();
    auto sy = md.localArmsGradient.head(m);
    sy.setZero();
    for (int k = 0; k < na; ++k) {
      const double qd = v[p.arms[k].joint];
      G(k, 0) = -rho * d[k];
      G(k, 1) = -rho * dd[k] * qd;
      G(na + k, 1) = -rho * d[k];
      sy[k] = lambda[p.arms[k].joint] * dd[k];
    }
    G(2 * na, 2) = 1.0;
    auto Fy = md.localGradient.head(m);
    Fy.noalias() = G * Eigen::Vector3d(Fl, Fv, Fg);
    Eigen::Matrix3d Fs;
    Fs << Fi * A * T2 * V, Fi * A * T1 * V1, Fi * A1 * T1 * V,  //
        Fi * A * T1 * V1, Fi * A * T * V2, Fi * A1 * T * V1,    //
        Fi * A1 * T1 * V, Fi * A1 * T * V1, Fi * A2 * T * V;
    auto Hl = md.localHessian.topLeftCorner(m, m);
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a) {
        double sum = 0.0;
        for (int r = 0; r < 3; ++r) {
          if (G(a, r) == 0.0) continue;
          for (int c = 0; c < 3; ++c) sum += G(a, r) * Fs(r, c) * G(b, c);
        }
        Hl(a, b) = s * sum + Fy[a] * sy[b] + sy[a] * Fy[b];
      }
    // the second derivatives of l, v (in q_k; q_k q̇_k) and of s (in q_k)
    for (int k = 0; k < na; ++k) {
      const MomentArm& a = p.arms[k];
      const double ddd = a.curvature(q[a.joint]);
      const double qd = v[a.joint];
      Hl(k, k) += s * (Fl * (-rho * dd[k]) + Fv * (-rho * ddd * qd)) + F * lambda[a.joint] * ddd;
      Hl(k, na + k) += s * Fv * (-rho * dd[k]);
      Hl(na + k, k) += s * Fv * (-rho * dd[k]);
    }
    // scatter: local q_k, q̇_k to the arm's joint, γ to muscle i
    auto global = [&](int a) {
      if (a < na) return p.arms[a].joint;
      if (a < 2 * na) return nv + p.arms[a - na].joint;
      return 2 * nv + i;
    };
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a) H(global(a), global(b)) += Hl(a, b);
  }
  for (const PassiveTorque& pt : mm.passive)
    H(pt.joint, pt.joint) += lambda[pt.joint] * pt.curvature(q[pt.joint]);
}

}  // namespace colloco
