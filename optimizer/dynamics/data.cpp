#include "colloco/dynamics/data.hpp"

#include <cmath>

namespace colloco {

Data::Data(const Model& model) {
  const int n = model.nbodies;
  S.resize(n);
  for (int i = 0; i < n; ++i) {
    S[i].setZero();
    if (model.jointType[i] == JointType::Revolute) {
      S[i].head<3>() = model.axis[i];
    } else {
      S[i].tail<3>() = model.axis[i];
    }
  }
  joint.resize(n);
  for (int i = 0; i < n; ++i) {
    JointCache& jc = joint[i];
    const Mat3& R = model.jointPlacement[i].R;
    const Vec3& a = model.axis[i];
    const Mat3 ax = skew(a);
    jc.Rs = R * ax;
    jc.Rc = R * ax * ax;
    jc.parentAxis = R * a;
    jc.identityRotation = R == Mat3::Identity();
    const Inertia& I = model.inertia[i];
    jc.massless = I.mass == 0.0 && I.inertiaCom.isZero(0.0);
    for (int k = 0; k < 3 && jc.identityRotation; ++k) {
      if (std::abs(a[k]) == 1.0 && a[(k + 1) % 3] == 0.0 && a[(k + 2) % 3] == 0.0) {
        jc.axisIndex = k;
        jc.axisSign = a[k];
      }
    }
  }
  liMi.resize(n);
  oMi.resize(n);
  oMf.resize(model.frames.size());
  v.assign(n, Vec6::Zero());
  a.assign(n, Vec6::Zero());
  f.assign(n, Vec6::Zero());
  IA.assign(n, Mat6::Zero());
  pA.assign(n, Vec6::Zero());
  U.assign(n, Vec6::Zero());
  c.assign(n, Vec6::Zero());
  Dinv.assign(n, 0.0);
  u.assign(n, 0.0);
  ag.assign(n, Vec6::Zero());
  oS.assign(n, Vec6::Zero());
  ov.assign(n, Vec6::Zero());
  oa.assign(n, Vec6::Zero());
  Ycrb.assign(n, OriginInertia());
  rootChainAxis.assign(n, Vec6::Zero());
  crbaForce.assign(n, Vec6::Zero());
  std::vector<int> childCount(n, 0);
  for (int i = 0; i < n; ++i) {
    if (model.parent[i] >= 0) ++childCount[model.parent[i]];
  }
  rootChain = 0;
  for (int k = 0; k + 1 < n; ++k) {
    const bool chained = model.parent[k] == k - 1 && model.parent[k + 1] == k && childCount[k] == 1;
    if (!chained || !joint[k].massless) break;
    rootChain = k + 1;
  }
  Yo.assign(n, OriginInertia());
  for (int i = 0; i < n; ++i) {
    const Inertia& I = model.inertia[i];
    Yo[i].mass = I.mass;
    Yo[i].h = I.mass * I.com;
    Yo[i].Io = I.inertiaCom +
               I.mass * (I.com.squaredNorm() * Mat3::Identity() - I.com * I.com.transpose());
  }
  tau = VecX::Zero(n);
  qdd = VecX::Zero(n);
  nle = VecX::Zero(n);
  M = MatX::Zero(n, n);
  Mfac = MatX::Zero(n, n);
  tmp = VecX::Zero(n);
  sinq = VecX::Zero(n);
  cosq = VecX::Ones(n);
  ocomSubtree.assign(n, Vec3::Zero());
  massSubtree.assign(n, 0.0);
}

}  // namespace colloco
