// Bullet's inverse dynamics and mass matrix on a colloco Model, for `colloco bench dynamics` and
// its tests only (Bullet is a benchmark dependency; the colloco libraries do not use it).
//
// Each native body becomes one Bullet body with the same one-dof joint (revolute or prismatic),
// joint placement, axis and inertia, in the same order, so Bullet's coordinates are colloco's
// q, v, a one for one. A floating base is colloco's six massless virtual bodies (translations
// along world x, y, z, rotations about z, y, x), mapped the same way, not to Bullet's FLOATING
// joint (whose coordinates are Euler angles with body-frame angular velocities). When the model
// has more than one body attached to the world, a massless fixed body at the world origin is
// Bullet's root, which adds no coordinate.
#pragma once

#include <memory>

#include "colloco/model/model.hpp"

namespace colloco::bullet {

class BulletDynamics {
 public:
  /// Builds Bullet's tree from `model` (gravity included). Throws std::runtime_error when Bullet
  /// refuses a body, naming it.
  explicit BulletDynamics(const Model& model);
  ~BulletDynamics();
  BulletDynamics(const BulletDynamics&) = delete;
  BulletDynamics& operator=(const BulletDynamics&) = delete;

  int nv() const { return nv_; }
  /// Sets the coordinates q [rad or m], speeds v and accelerations a (each dim nv).
  void setState(const VecX& q, const VecX& v, const VecX& a);
  /// Bullet's inverse dynamics τ = M a + C v + g for the state set, into the internal vector.
  void inverseDynamics();
  /// Bullet's mass matrix at the q set, into the internal matrix.
  void massMatrix();
  /// The last inverseDynamics result (dim nv) [N·m or N].
  VecX tau() const;
  /// The last massMatrix result (nv × nv) [kg·m², kg·m or kg].
  MatX M() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int nv_ = 0;
};

}  // namespace colloco::bullet
