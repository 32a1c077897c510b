#include "colloco/dynamics/kinematic_second_derivatives.hpp"

#include <algorithm>

namespace colloco {

KinematicSecondDerivativeData::KinematicSecondDerivativeData(const Model& model)
    : chain(model.nv, -1),
      omega(model.nv, Vec3::Zero()),
      jp(model.nv, Vec3::Zero()),
      jr(model.nv, Vec3::Zero()),
      Omega(model.nv, Vec3::Zero()),
      Pdot(model.nv, Vec3::Zero()) {}

namespace {

// The chain of `body` (root first) with each joint's world angular axis and the motion of the
// world point p: kd.chain[0..d), kd.omega, kd.jp. Returns d.
int loadChain(const Model& model, const Data& data, KinematicSecondDerivativeData& kd, int body,
              const Vec3& p) {
  int d = 0;
  for (int j = body; j >= 0; j = model.parent[j]) ++d;
  int i = d;
  for (int j = body; j >= 0; j = model.parent[j]) {
    --i;
    kd.chain[i] = j;
    const Vec3 axis = data.oMi[j].R * model.axis[j];
    if (model.jointType[j] == JointType::Revolute) {
      kd.omega[i] = axis;
      kd.jp[i] = axis.cross(p - data.oMi[j].p);
    } else {
      kd.omega[i].setZero();
      kd.jp[i] = axis;
    }
  }
  return d;
}

}  // namespace

void addFramePoseHessian(const Model& model, const Data& data, KinematicSecondDerivativeData& kd,
                         int frame, const Vec3& wPos, const Mat3& wAxes, Eigen::Ref<MatX> Hqq) {
  const Frame& f = model.frames[frame];
  if (f.body < 0) return;
  const SE3 pose = data.oMi[f.body] * f.placement;
  const int d = loadChain(model, data, kd, f.body, pose.p);
  // position: ∂²p/∂q_a∂q_b = ω_a × j_b (a ≤ b)
  for (int b = 0; b < d; ++b)
    for (int a = 0; a <= b; ++a) {
      const double val = wPos.dot(kd.omega[a].cross(kd.jp[b]));
      Hqq(kd.chain[a], kd.chain[b]) += val;
      if (a != b) Hqq(kd.chain[b], kd.chain[a]) += val;
    }
  // axes: ∂²r/∂q_a∂q_b = ω_a × (ω_b × r) (a ≤ b)
  for (int c = 0; c < 3; ++c) {
    const Vec3 wc = wAxes.col(c);
    if (wc.isZero(0.0)) continue;
    const Vec3 r = pose.R.col(c);
    for (int b = 0; b < d; ++b) kd.jr[b] = kd.omega[b].cross(r);
    for (int b = 0; b < d; ++b)
      for (int a = 0; a <= b; ++a) {
        const double val = wc.dot(kd.omega[a].cross(kd.jr[b]));
        Hqq(kd.chain[a], kd.chain[b]) += val;
        if (a != b) Hqq(kd.chain[b], kd.chain[a]) += val;
      }
  }
}

void addFrameVelocityHessian(const Model& model, const Data& data,
                             KinematicSecondDerivativeData& kd, int frame,
                             const Eigen::Ref<const VecX>& v, const Vec3& wAng, const Vec3& wLin,
                             Eigen::Ref<MatX> H) {
  const Frame& f = model.frames[frame];
  if (f.body < 0) return;
  const int nv = model.nv;
  const Vec3 p = data.oMi[f.body].actPoint(f.placement.p);
  const int d = loadChain(model, data, kd, f.body, p);
  Vec3 omegaSum = Vec3::Zero(), pdotSum = Vec3::Zero();
  for (int i = 0; i < d; ++i) {
    omegaSum += kd.omega[i] * v[kd.chain[i]];
    pdotSum += kd.jp[i] * v[kd.chain[i]];
    kd.Omega[i] = omegaSum;
    kd.Pdot[i] = pdotSum;
  }
  // q–v: ∂²ṗ/∂q_t∂v_s = ∂j_s/∂q_t = ω_a × j_b; ∂²ω/∂q_t∂v_s = ω_t × ω_s for t < s
  for (int t = 0; t < d; ++t)
    for (int s = 0; s < d; ++s) {
      const int a = std::min(s, t), b = std::max(s, t);
      double val = wLin.dot(kd.omega[a].cross(kd.jp[b]));
      if (t < s) val += wAng.dot(kd.omega[t].cross(kd.omega[s]));
      H(kd.chain[t], nv + kd.chain[s]) += val;
      H(nv + kd.chain[s], kd.chain[t]) += val;
    }
  // q–q (t ≤ r): Σ_s v_s ∂³p/∂q_s∂q_t∂q_r split by where s falls (s ≤ t, t < s ≤ r, s > r), and
  // ∂²ω/∂q_t∂q_r = ω_t × (ω_r × Σ_{s>r} ω_s v_s)
  for (int r = 0; r < d; ++r)
    for (int t = 0; t <= r; ++t) {
      const Vec3& wt = kd.omega[t];
      const Vec3 lin = kd.Omega[t].cross(wt.cross(kd.jp[r])) +
                       wt.cross((kd.Omega[r] - kd.Omega[t]).cross(kd.jp[r])) +
                       wt.cross(kd.omega[r].cross(pdotSum - kd.Pdot[r]));
      const Vec3 ang = wt.cross(kd.omega[r].cross(omegaSum - kd.Omega[r]));
      const double val = wLin.dot(lin) + wAng.dot(ang);
      H(kd.chain[t], kd.chain[r]) += val;
      if (t != r) H(kd.chain[r], kd.chain[t]) += val;
    }
}

}  // namespace colloco
