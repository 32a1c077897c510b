// Forward kinematics, frames, Jacobians and centre of mass.
//
// Arguments: q, v, a are generalized positions, velocities and accelerations, each of dimension
// model.nv. "World-aligned" quantities at a frame are expressed in the world's axes but refer to
// the frame's origin (Pinocchio's LOCAL_WORLD_ALIGNED).
#pragma once

#include <Eigen/Core>

#include "colloco/dynamics/data.hpp"

namespace colloco {

/// Placements: data.liMi and data.oMi.
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q);
/// Placements and body velocities data.v (body frames).
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v);
/// Placements, velocities and body accelerations data.a (body frames, gravity not included).
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a);

/// data.oMf for every frame, from data.oMi (call forwardKinematics first).
void updateFramePlacements(const Model& model, Data& data);
/// World pose of one frame from data.oMi (call forwardKinematics first).
SE3 framePlacement(const Model& model, const Data& data, int frame);

/// World-aligned spatial velocity [ω; ṗ] of a frame's origin (after forwardKinematics with v).
Vec6 frameVelocity(const Model& model, const Data& data, int frame);
/// World-aligned classical acceleration [ω̇; p̈] of a frame's origin: the second time derivative
/// of its world position (after forwardKinematics with v and a).
Vec6 frameClassicalAcceleration(const Model& model, const Data& data, int frame);

/// World-aligned Jacobian of a frame: J (6 × nv) with [ω; ṗ] = J v, angular rows first.
/// Needs data.oMi (forwardKinematics). J must have 6 rows and nv columns; columns of joints that
/// do not move the frame are set to zero.
void frameJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<MatX> J);
/// Linear rows only: Jp (3 × nv) with ṗ = Jp v for the frame's origin, world axes.
void framePointJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<MatX> Jp);

/// Whole-model centre of mass (world) into data.com and total mass into data.mass.
/// Needs data.oMi (forwardKinematics). The root link counts only for a floating base.
void centerOfMass(const Model& model, Data& data);
/// Jacobian of the centre of mass: Jcom (3 × nv), ċ = Jcom v. Needs data.oMi.
void centerOfMassJacobian(const Model& model, Data& data, Eigen::Ref<MatX> Jcom);

}  // namespace colloco
