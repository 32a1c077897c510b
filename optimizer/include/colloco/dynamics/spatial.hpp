// Spatial algebra for rigid-body dynamics (Featherstone's notation, Pinocchio's conventions).
//
// A spatial motion is a 6-vector [ω; v]: angular velocity ω, then the linear velocity v of the
// point at the frame's origin, both in the frame's axes. A spatial force is a 6-vector [n; f]:
// the moment n about the frame's origin, then the force f. Angular part first, always.
//
// A placement aMb (type SE3) is the pose of frame b in frame a: rotation R (columns are b's axes
// in a) and translation p (b's origin in a). It maps motions and forces given in b to a with
// act(), and from a to b with actInv().
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace colloco {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

/// Skew-symmetric matrix [w]x with [w]x u = w × u.
inline Mat3 skew(const Vec3& w) {
  Mat3 s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

/// Rigid placement aMb: rotation R and translation p of frame b in frame a.
struct SE3 {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();

  SE3() = default;
  SE3(const Mat3& rotation, const Vec3& translation) : R(rotation), p(translation) {}
  static SE3 Identity() { return SE3(); }

  /// aMb * bMc = aMc.
  SE3 operator*(const SE3& other) const { return SE3(R * other.R, R * other.p + p); }
  /// bMa from aMb.
  SE3 inverse() const { return SE3(R.transpose(), -(R.transpose() * p)); }
  /// A point given in b, expressed in a.
  Vec3 actPoint(const Vec3& x) const { return R * x + p; }
  /// A point given in a, expressed in b.
  Vec3 actInvPoint(const Vec3& x) const { return R.transpose() * (x - p); }

  /// Motion given in b, expressed in a: ω_a = R ω_b, v_a = R v_b + p × ω_a.
  Vec6 actMotion(const Vec6& m) const {
    Vec6 out;
    out.head<3>().noalias() = R * m.head<3>();
    out.tail<3>().noalias() = R * m.tail<3>();
    out.tail<3>() += p.cross(out.head<3>());
    return out;
  }
  /// Motion given in a, expressed in b.
  Vec6 actInvMotion(const Vec6& m) const {
    Vec6 out;
    out.head<3>().noalias() = R.transpose() * m.head<3>();
    out.tail<3>().noalias() = R.transpose() * (m.tail<3>() - p.cross(m.head<3>()));
    return out;
  }
  /// Force given in b, expressed in a: f_a = R f_b, n_a = R n_b + p × f_a.
  Vec6 actForce(const Vec6& f) const {
    Vec6 out;
    out.tail<3>().noalias() = R * f.tail<3>();
    out.head<3>().noalias() = R * f.head<3>();
    out.head<3>() += p.cross(out.tail<3>());
    return out;
  }
  /// Force given in a, expressed in b.
  Vec6 actInvForce(const Vec6& f) const {
    Vec6 out;
    out.tail<3>().noalias() = R.transpose() * f.tail<3>();
    out.head<3>().noalias() = R.transpose() * (f.head<3>() - p.cross(f.tail<3>()));
    return out;
  }
  /// 6×6 matrix of actMotion (Featherstone's aXb).
  Mat6 motionMatrix() const {
    Mat6 X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>().setZero();
    X.bottomLeftCorner<3, 3>().noalias() = skew(p) * R;
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }
};

/// Spatial cross product for motions: m1 × m2 (both in the same frame).
inline Vec6 crossMotion(const Vec6& m1, const Vec6& m2) {
  Vec6 out;
  const auto w = m1.head<3>();
  const auto v = m1.tail<3>();
  out.head<3>() = w.cross(m2.head<3>());
  out.tail<3>() = w.cross(m2.tail<3>()) + v.cross(m2.head<3>());
  return out;
}

/// Spatial cross product of a motion with a force: m ×* f (both in the same frame).
inline Vec6 crossForce(const Vec6& m, const Vec6& f) {
  Vec6 out;
  const auto w = m.head<3>();
  const auto v = m.tail<3>();
  out.head<3>() = w.cross(f.head<3>()) + v.cross(f.tail<3>());
  out.tail<3>() = w.cross(f.tail<3>());
  return out;
}

/// Spatial inertia of a rigid body in some frame: mass m, centre of mass c and rotational inertia
/// Ic about the centre of mass, both in that frame's axes.
struct Inertia {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertiaCom = Mat3::Zero();

  static Inertia Zero() { return Inertia(); }

  /// Momentum h = I m of a motion m given in the same frame.
  Vec6 operator*(const Vec6& m) const {
    const Vec3 w = m.head<3>();
    const Vec3 vCom = m.tail<3>() - com.cross(w);  // velocity of the centre of mass
    Vec6 h;
    h.tail<3>() = mass * vCom;
    h.head<3>() = inertiaCom * w + com.cross(h.tail<3>());
    return h;
  }
  /// The 6×6 matrix of this inertia.
  Mat6 matrix() const {
    Mat6 I;
    const Mat3 cx = skew(com);
    I.topLeftCorner<3, 3>() = inertiaCom - mass * cx * cx;
    I.topRightCorner<3, 3>() = mass * cx;
    I.bottomLeftCorner<3, 3>() = -mass * cx;
    I.bottomRightCorner<3, 3>() = mass * Mat3::Identity();
    return I;
  }
  /// This inertia (given in frame b) expressed in frame a, for placement aMb.
  Inertia transformedBy(const SE3& aMb) const {
    Inertia out;
    out.mass = mass;
    out.com = aMb.actPoint(com);
    out.inertiaCom = aMb.R * inertiaCom * aMb.R.transpose();
    return out;
  }
  /// Sum of two inertias given in the same frame.
  Inertia operator+(const Inertia& other) const {
    Inertia out;
    out.mass = mass + other.mass;
    if (out.mass <= 0.0) {
      out.inertiaCom = inertiaCom + other.inertiaCom;
      return out;
    }
    out.com = (mass * com + other.mass * other.com) / out.mass;
    const Vec3 d1 = com - out.com;
    const Vec3 d2 = other.com - out.com;
    const Mat3 s1 = skew(d1);
    const Mat3 s2 = skew(d2);
    out.inertiaCom = inertiaCom - mass * s1 * s1 + other.inertiaCom - other.mass * s2 * s2;
    return out;
  }
};

/// Congruence bXa^T Ib bXa: a 6×6 spatial inertia given in frame b, expressed in frame a, where
/// aMb is the placement of b in a (so the result is aX*b Ib bXa).
inline Mat6 transformInertiaToParent(const SE3& aMb, const Mat6& Ib) {
  const Mat6 X = aMb.inverse().motionMatrix();  // bXa
  return X.transpose() * Ib * X;
}

}  // namespace colloco
