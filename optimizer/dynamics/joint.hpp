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
