// Declarations of the part of Bullet's inverse-dynamics library (libBulletInverseDynamics-float64,
// Debian's libbullet-extras-dev) that the benchmark calls. Debian ships that library without its
// headers (MultiBodyTree.hpp and IDMath are missing from the package), so the classes are declared
// here from the library's exported interface: double precision (BT_USE_DOUBLE_PRECISION), the
// LinearMath-based vector types, namespace btInverseDynamicsBullet3. The results are checked
// against colloco's own in tests/bullet, which is what shows that these declarations match.
#pragma once

#ifndef BT_USE_DOUBLE_PRECISION
#error "Bullet's inverse dynamics is used in double precision: compile with BT_USE_DOUBLE_PRECISION"
#endif

#include <LinearMath/btMatrix3x3.h>
#include <LinearMath/btMatrixX.h>
#include <LinearMath/btVector3.h>

namespace btInverseDynamicsBullet3 {

/// A 3-vector (the library's vec3 is a btVector3 with no members of its own).
class vec3 : public btVector3 {
 public:
  vec3() = default;
  vec3(double x, double y, double z) : btVector3(x, y, z) {}
};

/// A 3×3 matrix (a btMatrix3x3 with no members of its own).
class mat33 : public btMatrix3x3 {
 public:
  mat33() = default;
  mat33(double xx, double xy, double xz, double yx, double yy, double yz, double zx, double zy,
        double zz)
      : btMatrix3x3(xx, xy, xz, yx, yy, yz, zx, zy, zz) {}
};

/// A vector of any size (a btVectorX<double> with no members of its own).
class vecx : public btVectorX<double> {
 public:
  explicit vecx(int size) : btVectorX<double>(size) {}
};

using matxx = btMatrixX<double>;

/// Joint of a body to its parent: FIXED (no coordinate), REVOLUTE, PRISMATIC (one), FLOATING (six).
enum JointType { FIXED = 0, REVOLUTE, PRISMATIC, FLOATING };

/// A kinematic tree; the functions return 0 on success, −1 on error.
class MultiBodyTree {
 public:
  MultiBodyTree();
  ~MultiBodyTree();
  MultiBodyTree(const MultiBodyTree&) = delete;
  MultiBodyTree& operator=(const MultiBodyTree&) = delete;

  /// Adds body `body_index` (bodies are added in order, body 0 is the root, parent −1 the world).
  /// Its reference frame (q = 0) sits at parent_r_parent_body_ref in the parent's frame, and
  /// body_T_parent_ref maps parent-frame components to body-frame ones. body_axis_of_motion is
  /// the unit joint axis in the body frame; mass, centre of mass body_r_body_com and inertia
  /// body_I_body about the body frame's origin, in the body frame.
  int addBody(int body_index, int parent_index, JointType joint_type,
              const vec3& parent_r_parent_body_ref, const mat33& body_T_parent_ref,
              const vec3& body_axis_of_motion, double mass, const vec3& body_r_body_com,
              const mat33& body_I_body, int user_int, void* user_ptr);
  /// Accepts mass properties the library calls invalid (e.g. a massless body).
  void setAcceptInvalidMassParameters(bool flag);
  /// Builds the tree after the last addBody.
  int finalize();
  /// Joint forces for coordinates q, speeds u and accelerations dot_u (gravity included).
  int calculateInverseDynamics(const vecx& q, const vecx& u, const vecx& dot_u, vecx* joint_forces);
  /// Joint-space mass matrix at q (kinematics updated, both triangles filled).
  int calculateMassMatrix(const vecx& q, matxx* mass_matrix);
  /// Gravitational acceleration in the world frame [m/s²].
  int setGravityInWorldFrame(const vec3& gravity);
  /// Number of coordinates.
  int numDoFs() const;

 private:
  // The library's object holds three flags and two pointers; the storage is larger on purpose.
  alignas(16) unsigned char storage_[128];
};

}  // namespace btInverseDynamicsBullet3
