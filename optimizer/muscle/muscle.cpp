#include "colloco/muscle/muscle.hpp"

#include <cmath>

namespace colloco {

double forceVelocity(double v, double vmax, double c3, double c4, double* dfdv) {
  if (v <= 0.0) {
    if (v <= vmax) {  // faster than the maximum contraction velocity: no force
      if (dfdv) *dfdv = 0.0;
      return 0.0;
    }
    const double r = v / vmax;  // in [0, 1)
    const double num = 1.0 - r, den = 1.0 + r / c3;
    if (dfdv) *dfdv = (-den - num / c3) / (den * den) / vmax;
    return num / den;
  }
  const double w = v / (vmax * c4);  // negative for lengthening, since vmax < 0
  const double num = 1.0 - 1.33 * w, den = 1.0 - w;
  if (dfdv) *dfdv = (-1.33 * den + num) / (den * den) / (vmax * c4);
  return num / den;
}

double tensionLength(double l, double l0, double c1, double c2, double* dfdl) {
  const double peak = 1.1 * l0;
  const double x = l / peak;
  if (x <= 1.0) {
    const double d = 1.0 - x;
    const double f = std::exp(-d * d * d / c1);
    if (dfdl) *dfdl = f * (3.0 * d * d / c1) / peak;
    return f;
  }
  const double d = x - 1.0;
  const double f = std::exp(-d * d * d / c2);
  if (dfdl) *dfdl = -f * (3.0 * d * d / c2) / peak;
  return f;
}

double activationFactor(double gamma, double b1, double* dfdg) {
  if (gamma <= 0.0) {
    if (dfdg) *dfdg = 0.0;
    return 0.0;
  }
  const double x = b1 * gamma;
  const double x3 = x * x * x;
  const double den = 1.0 + x3;
  if (dfdg) *dfdg = 3.0 * x * x * b1 / (den * den);
  return x3 / den;
}

double activationFactorSecondDerivative(double gamma, double b1) {
  if (gamma <= 0.0) return 0.0;
  // d/dγ of 3 b1 x² / (1 + x³)² with x = b1 γ
  const double x = b1 * gamma;
  const double den = 1.0 + x * x * x;
  return 6.0 * b1 * b1 * x * (1.0 - 2.0 * x * x * x) / (den * den * den);
}

double MomentArm::arm(double q, double* dd) const {
  if (rMin == rMax) {
    if (dd) *dd = 0.0;
    return sign * rMax;
  }
  const double s = std::acos(rMin / rMax) / (qAtMin - qAtMax);
  const double phase = s * (q - qAtMax);
  if (dd) *dd = -sign * rMax * s * std::sin(phase);
  return sign * rMax * std::cos(phase);
}

double MomentArm::excursion(double q) const {
  if (rMin == rMax) return sign * rMax * (q - qRef);
  const double s = std::acos(rMin / rMax) / (qAtMin - qAtMax);
  return sign * rMax / s * (std::sin(s * (q - qAtMax)) - std::sin(s * (qRef - qAtMax)));
}

double PassiveTorque::torque(double q, double qd, double* dq, double* dqd) const {
  const double lowTerm = k1 * std::exp(-k2 * (q - qLow));
  const double upTerm = k3 * std::exp(-k4 * (qUp - q));
  if (dq) *dq = -k2 * lowTerm - k4 * upTerm;
  if (dqd) *dqd = -damping;
  return lowTerm - upTerm - damping * qd;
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
  for (int i = 0; i < mm.size(); ++i) {
    const MuscleParameters& p = mm.muscles[i];
    double l = p.optimalLength, vel = 0.0;
    for (const MomentArm& a : p.arms) {
      l -= p.fibreFraction * a.excursion(q[a.joint]);
      vel -= p.fibreFraction * a.arm(q[a.joint]) * v[a.joint];
    }
    double dAD, dTL, dFV;
    const double l0 = p.optimalLength / 1.1;
    md.fAD[i] = activationFactor(gamma[i], mm.b1, &dAD);
    md.fTL[i] = tensionLength(l, l0, mm.c1, mm.c2, &dTL);
    md.fFV[i] = forceVelocity(vel, p.maxVelocity, p.c3, p.c4, &dFV);
    md.length[i] = l;
    md.velocity[i] = vel;
    const double F = p.maxIsometricForce * md.fAD[i] * md.fTL[i] * md.fFV[i];
    md.force[i] = F;
    for (const MomentArm& a : p.arms) md.activeTorque[a.joint] += a.arm(q[a.joint]) * F;
    if (!derivatives) continue;
    const double dF_dl = p.maxIsometricForce * md.fAD[i] * dTL * md.fFV[i];
    const double dF_dv = p.maxIsometricForce * md.fAD[i] * md.fTL[i] * dFV;
    const double dF_dg = p.maxIsometricForce * dAD * md.fTL[i] * md.fFV[i];
    for (const MomentArm& a : p.arms) {
      double dd;
      const double d = a.arm(q[a.joint], &dd);
      // ∂l/∂q_k = −ρ d_k, ∂v/∂q_k = −ρ d'_k q̇_k, ∂v/∂q̇_k = −ρ d_k
      for (const MomentArm& b : p.arms) {
        double ddb;
        const double db = b.arm(q[b.joint], &ddb);
        const double dFdqk =
            dF_dl * (-p.fibreFraction * db) + dF_dv * (-p.fibreFraction * ddb * v[b.joint]);
        const double dFdvk = dF_dv * (-p.fibreFraction * db);
        md.dtau_dq(a.joint, b.joint) += d * dFdqk;
        md.dtau_dv(a.joint, b.joint) += d * dFdvk;
      }
      md.dtau_dq(a.joint, a.joint) += dd * F;
      md.dtau_dgamma(a.joint, i) += d * dF_dg;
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

}  // namespace colloco
