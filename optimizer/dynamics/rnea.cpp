#include "colloco/dynamics/rnea.hpp"

#include "joint.hpp"

namespace colloco {

const VecX& rnea(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                 const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a,
                 const std::vector<Vec6>* fext) {
  const Vec6 a0 = detail::gravityOffset(model);
  for (int i = 0; i < model.nbodies; ++i) {
    detail::placeBody(model, data, i, q[i]);
    const int p = model.parent[i];
    const Vec6 vJ = data.S[i] * v[i];
    if (p >= 0) {
      data.v[i] = data.liMi[i].actInvMotion(data.v[p]) + vJ;
      data.ag[i] =
          data.liMi[i].actInvMotion(data.ag[p]) + data.S[i] * a[i] + crossMotion(data.v[i], vJ);
    } else {
      data.v[i] = vJ;
      data.ag[i] = data.liMi[i].actInvMotion(a0) + data.S[i] * a[i];
    }
    const Inertia& I = model.inertia[i];
    if (data.joint[i].massless) {
      data.f[i].setZero();
    } else {
      data.f[i] = I * data.ag[i] + crossForce(data.v[i], I * data.v[i]);
    }
    if (fext) data.f[i] -= (*fext)[i];
  }
  for (int i = model.nbodies - 1; i >= 0; --i) {
    data.tau[i] = data.S[i].dot(data.f[i]) + model.armature[i] * a[i];
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.liMi[i].actForce(data.f[i]);
  }
  return data.tau;
}

const VecX& nonLinearEffects(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                             const Eigen::Ref<const VecX>& v) {
  const Vec6 a0 = detail::gravityOffset(model);
  for (int i = 0; i < model.nbodies; ++i) {
    detail::placeBody(model, data, i, q[i]);
    const int p = model.parent[i];
    const Vec6 vJ = data.S[i] * v[i];
    if (p >= 0) {
      data.v[i] = data.liMi[i].actInvMotion(data.v[p]) + vJ;
      data.ag[i] = data.liMi[i].actInvMotion(data.ag[p]) + crossMotion(data.v[i], vJ);
    } else {
      data.v[i] = vJ;
      data.ag[i] = data.liMi[i].actInvMotion(a0);
    }
    const Inertia& I = model.inertia[i];
    if (data.joint[i].massless) {
      data.f[i].setZero();
    } else {
      data.f[i] = I * data.ag[i] + crossForce(data.v[i], I * data.v[i]);
    }
  }
  for (int i = model.nbodies - 1; i >= 0; --i) {
    data.nle[i] = data.S[i].dot(data.f[i]);
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.liMi[i].actForce(data.f[i]);
  }
  return data.nle;
}

const VecX& gravityForces(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  const Vec6 a0 = detail::gravityOffset(model);
  for (int i = 0; i < model.nbodies; ++i) {
    detail::placeBody(model, data, i, q[i]);
    data.ag[i] = data.oMi[i].actInvMotion(a0);
    data.f[i] = model.inertia[i] * data.ag[i];
  }
  for (int i = model.nbodies - 1; i >= 0; --i) {
    data.nle[i] = data.S[i].dot(data.f[i]);
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.liMi[i].actForce(data.f[i]);
  }
  return data.nle;
}

Vec6 pointForceOnBody(const Model& model, const Data& data, int frame, const Vec3& f) {
  const Frame& fr = model.frames[frame];
  Vec6 out;
  const Vec3 fBody = data.oMi[fr.body].R.transpose() * f;
  out.tail<3>() = fBody;
  out.head<3>() = fr.placement.p.cross(fBody);
  return out;
}

}  // namespace colloco
