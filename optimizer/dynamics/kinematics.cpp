#include "colloco/dynamics/kinematics.hpp"

#include "joint.hpp"

namespace colloco {

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  for (int i = 0; i < model.nbodies; ++i) detail::updatePlacement(model, data, i, q[i]);
}

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v) {
  for (int i = 0; i < model.nbodies; ++i) {
    detail::updatePlacement(model, data, i, q[i]);
    const int p = model.parent[i];
    data.v[i] = data.S[i] * v[i];
    if (p >= 0) data.v[i] += data.liMi[i].actInvMotion(data.v[p]);
  }
}

void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a) {
  for (int i = 0; i < model.nbodies; ++i) {
    detail::updatePlacement(model, data, i, q[i]);
    const int p = model.parent[i];
    const Vec6 vJ = data.S[i] * v[i];
    data.v[i] = vJ;
    data.a[i] = data.S[i] * a[i];
    if (p >= 0) {
      data.v[i] += data.liMi[i].actInvMotion(data.v[p]);
      data.a[i] += data.liMi[i].actInvMotion(data.a[p]) + crossMotion(data.v[i], vJ);
    }
  }
}

SE3 framePlacement(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames[frame];
  return f.body >= 0 ? data.oMi[f.body] * f.placement : f.placement;
}

void updateFramePlacements(const Model& model, Data& data) {
  for (size_t k = 0; k < model.frames.size(); ++k) {
    data.oMf[k] = framePlacement(model, data, static_cast<int>(k));
  }
}

Vec6 frameVelocity(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames[frame];
  if (f.body < 0) return Vec6::Zero();
  const Vec6& vb = data.v[f.body];
  const Vec3 r = f.placement.p;
  const Mat3& R = data.oMi[f.body].R;
  Vec6 out;
  out.head<3>() = R * vb.head<3>();
  out.tail<3>() = R * (vb.tail<3>() + vb.head<3>().cross(r));
  return out;
}

Vec6 frameClassicalAcceleration(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames[frame];
  if (f.body < 0) return Vec6::Zero();
  const Vec6& vb = data.v[f.body];
  const Vec6& ab = data.a[f.body];
  const Vec3 r = f.placement.p;
  const Vec3 w = vb.head<3>();
  const Vec3 vPoint = vb.tail<3>() + w.cross(r);
  const Vec3 aSpatial = ab.tail<3>() + ab.head<3>().cross(r);
  const Mat3& R = data.oMi[f.body].R;
  Vec6 out;
  out.head<3>() = R * ab.head<3>();
  out.tail<3>() = R * (aSpatial + w.cross(vPoint));
  return out;
}

void frameJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<MatX> J) {
  J.setZero();
  const Frame& f = model.frames[frame];
  if (f.body < 0) return;
  const Vec3 pFrame = data.oMi[f.body].actPoint(f.placement.p);
  for (int j = f.body; j >= 0; j = model.parent[j]) {
    const Vec3 axis = data.oMi[j].R * model.axis[j];
    if (model.jointType[j] == JointType::Revolute) {
      J.col(j).head<3>() = axis;
      J.col(j).tail<3>() = axis.cross(pFrame - data.oMi[j].p);
    } else {
      J.col(j).tail<3>() = axis;
    }
  }
}

void framePointJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<MatX> Jp) {
  Jp.setZero();
  const Frame& f = model.frames[frame];
  if (f.body < 0) return;
  const Vec3 pFrame = data.oMi[f.body].actPoint(f.placement.p);
  for (int j = f.body; j >= 0; j = model.parent[j]) {
    const Vec3 axis = data.oMi[j].R * model.axis[j];
    if (model.jointType[j] == JointType::Revolute) {
      Jp.col(j) = axis.cross(pFrame - data.oMi[j].p);
    } else {
      Jp.col(j) = axis;
    }
  }
}

namespace {
// Mass-weighted world centre of mass and mass of every subtree.
void subtreeCom(const Model& model, Data& data) {
  for (int i = 0; i < model.nbodies; ++i) {
    const Inertia& I = model.inertia[i];
    data.massSubtree[i] = I.mass;
    data.ocomSubtree[i] = I.mass * data.oMi[i].actPoint(I.com);
  }
  for (int i = model.nbodies - 1; i >= 0; --i) {
    const int p = model.parent[i];
    if (p >= 0) {
      data.massSubtree[p] += data.massSubtree[i];
      data.ocomSubtree[p] += data.ocomSubtree[i];
    }
  }
}
}  // namespace

void centerOfMass(const Model& model, Data& data) {
  subtreeCom(model, data);
  data.mass = 0.0;
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < model.nbodies; ++i) {
    if (model.parent[i] < 0) {
      data.mass += data.massSubtree[i];
      sum += data.ocomSubtree[i];
    }
  }
  data.com = data.mass > 0.0 ? Vec3(sum / data.mass) : Vec3::Zero();
}

void centerOfMassJacobian(const Model& model, Data& data, Eigen::Ref<MatX> Jcom) {
  centerOfMass(model, data);
  for (int j = 0; j < model.nbodies; ++j) {
    const Vec3 axis = data.oMi[j].R * model.axis[j];
    if (model.jointType[j] == JointType::Revolute) {
      Jcom.col(j) =
          axis.cross(data.ocomSubtree[j] - data.massSubtree[j] * data.oMi[j].p) / data.mass;
    } else {
      Jcom.col(j) = axis * (data.massSubtree[j] / data.mass);
    }
  }
}

}  // namespace colloco
