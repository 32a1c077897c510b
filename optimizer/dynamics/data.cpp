#include "colloco/dynamics/data.hpp"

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
  Ycrb.assign(n, Inertia::Zero());
  tau = VecX::Zero(n);
  qdd = VecX::Zero(n);
  nle = VecX::Zero(n);
  M = MatX::Zero(n, n);
  Mfac = MatX::Zero(n, n);
  tmp = VecX::Zero(n);
  ocomSubtree.assign(n, Vec3::Zero());
  massSubtree.assign(n, 0.0);
}

}  // namespace colloco
