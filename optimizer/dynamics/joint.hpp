// Internal helpers shared by the algorithms (not installed).
#pragma once

#include <cmath>

#include "colloco/dynamics/data.hpp"

namespace colloco::detail {

/// Pose of body i in its parent's frame for coordinate qi.
inline SE3 jointTransform(const Model& model, int i, double qi) {
  const SE3& X = model.jointPlacement[i];
  const Vec3& a = model.axis[i];
  if (model.jointType[i] == JointType::Prismatic) {
    return SE3(X.R, X.p + X.R * (a * qi));
  }
  // Rodrigues: R = I + sin(q) [a]x + (1 − cos(q)) [a]x²
  const double s = std::sin(qi), c = std::cos(qi), t = 1.0 - c;
  Mat3 Rj;
  Rj << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
  return SE3(X.R * Rj, X.p);
}

/// Updates liMi[i] and oMi[i] from q.
inline void updatePlacement(const Model& model, Data& data, int i, double qi) {
  data.liMi[i] = jointTransform(model, i, qi);
  const int p = model.parent[i];
  data.oMi[i] = p >= 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
}

/// oR = pR · Rk(angle): the elementary rotation about axis e_k touches two columns only.
inline void rotateAboutAxis(const Mat3& pR, int k, double s, double c, Mat3& oR) {
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  oR.col(k) = pR.col(k);
  oR.col(a) = c * pR.col(a) + s * pR.col(b);
  oR.col(b) = c * pR.col(b) - s * pR.col(a);
}

/// R = Rk(angle), the elementary rotation about axis e_k.
inline void elementaryRotation(int k, double s, double c, Mat3& R) {
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  R.setZero();
  R(k, k) = 1.0;
  R(a, a) = c;
  R(b, b) = c;
  R(b, a) = s;
  R(a, b) = -s;
}

/// data.liMi[i], data.oMi[i] and the world-frame joint axis S (motion subspace, 6-vector) for
/// coordinate qi, from the joint constants cached in Data: updatePlacement and
/// oMi.actMotion(data.S[i]) up to rounding, without the general Rodrigues formula and the 3×3
/// products for axis-aligned joints. The parent's placement must be current. With kAxis false,
/// S is not written (the placements alone).
/// placeBodyTrig takes s = sin(qi) and c = cos(qi) (used by revolute joints) from the caller.
template <bool kAxis = true>
inline void placeBodyTrig(const Model& model, Data& data, int i, double qi, double s, double c,
                          Vec6& S) {
  const Data::JointCache& jc = data.joint[i];
  const SE3& X = model.jointPlacement[i];
  const int p = model.parent[i];
  SE3& li = data.liMi[i];
  SE3& o = data.oMi[i];
  if (model.jointType[i] == JointType::Revolute) {
    li.p = X.p;
    if (jc.axisIndex >= 0) {
      const int k = jc.axisIndex;
      const double sk = jc.axisSign * s;
      elementaryRotation(k, sk, c, li.R);
      if (p >= 0) {
        rotateAboutAxis(data.oMi[p].R, k, sk, c, o.R);
      } else {
        o.R = li.R;
      }
      if (kAxis) S.head<3>() = jc.axisSign * o.R.col(k);
    } else {
      li.R = X.R + s * jc.Rs + (1.0 - c) * jc.Rc;
      if (p >= 0) {
        o.R.noalias() = data.oMi[p].R * li.R;
      } else {
        o.R = li.R;
      }
      if (kAxis) S.head<3>().noalias() = o.R * model.axis[i];
    }
    if (p >= 0) {
      o.p.noalias() = data.oMi[p].R * li.p;
      o.p += data.oMi[p].p;
    } else {
      o.p = li.p;
    }
    if (kAxis) S.tail<3>() = o.p.cross(S.head<3>());
  } else {
    li.R = X.R;
    li.p = X.p + jc.parentAxis * qi;
    if (p >= 0) {
      const SE3& op = data.oMi[p];
      if (jc.identityRotation) {
        o.R = op.R;
      } else {
        o.R.noalias() = op.R * X.R;
      }
      o.p.noalias() = op.R * li.p;
      o.p += op.p;
      if (kAxis) S.tail<3>().noalias() = op.R * jc.parentAxis;
    } else {
      o.R = li.R;
      o.p = li.p;
      if (kAxis) S.tail<3>() = jc.parentAxis;
    }
    if (kAxis) S.head<3>().setZero();
  }
}

template <bool kAxis = true>
inline void placeBody(const Model& model, Data& data, int i, double qi, Vec6& S) {
  double s = 0.0, c = 1.0;
  if (model.jointType[i] == JointType::Revolute) {
    s = std::sin(qi);
    c = std::cos(qi);
  }
  placeBodyTrig<kAxis>(model, data, i, qi, s, c, S);
}

/// World gravity as a spatial acceleration offset [0; −g] (world frame).
inline Vec6 gravityOffset(const Model& model) {
  Vec6 a0 = Vec6::Zero();
  a0.tail<3>() = -model.gravity;
  return a0;
}

/// Adds the 6×6 inertia Ib (given in frame b) to Ia, expressed in frame a, for placement aMb:
/// Ia += bXaᵀ Ib bXa, computed blockwise (rotation, then the shift by p).
inline void addInertiaToParent(const SE3& aMb, const Mat6& Ib, Mat6& Ia) {
  const Mat3& R = aMb.R;
  const Mat3 A = R * Ib.topLeftCorner<3, 3>() * R.transpose();
  const Mat3 B = R * Ib.topRightCorner<3, 3>() * R.transpose();
  const Mat3 C = R * Ib.bottomRightCorner<3, 3>() * R.transpose();
  const Mat3 px = skew(aMb.p);
  const Mat3 B2 = B + px * C;
  const Mat3 A2 = A + px * B.transpose() - B2 * px;
  Ia.topLeftCorner<3, 3>() += A2;
  Ia.topRightCorner<3, 3>() += B2;
  Ia.bottomLeftCorner<3, 3>() += B2.transpose();
  Ia.bottomRightCorner<3, 3>() += C;
}

}  // namespace colloco::detail
