// Workspace and results of the dynamics algorithms for one Model.
//
// Data is created from a Model once; every algorithm call afterwards writes into it without any
// heap allocation. All per-body quantities are expressed in the body's own frame unless the name
// starts with `o` (world frame).
#pragma once

#include <vector>

#include "colloco/dynamics/spatial.hpp"
#include "colloco/model/model.hpp"

namespace colloco {

struct Data {
  explicit Data(const Model& model);

  // Kinematics (forwardKinematics, updateFramePlacements).
  std::vector<Vec6> S;    ///< joint motion subspace of body i in its frame (constant)
  std::vector<SE3> liMi;  ///< pose of body i in its parent's frame
  std::vector<SE3> oMi;   ///< pose of body i in the world
  std::vector<SE3> oMf;   ///< pose of each frame in the world
  std::vector<Vec6> v;    ///< spatial velocity of body i, body frame
  std::vector<Vec6> a;    ///< spatial acceleration of body i, body frame, without gravity
  std::vector<Vec6> f;    ///< RNEA: spatial force transmitted by joint i, body frame

  // ABA workspace.
  std::vector<Mat6> IA;      ///< articulated-body inertia (ABA: world frame)
  std::vector<Vec6> pA;      ///< articulated bias force (ABA: world frame)
  std::vector<Vec6> U;       ///< IA S
  std::vector<Vec6> c;       ///< velocity-product acceleration v × S q̇
  std::vector<double> Dinv;  ///< 1 / (Sᵀ IA S)
  std::vector<double> u;     ///< τ − Sᵀ pA
  std::vector<Vec6> ag;      ///< RNEA: acceleration including the gravity offset, body frame
  std::vector<Vec6> oS;      ///< ABA: joint motion subspace in the world frame
  std::vector<Vec6> ov;      ///< ABA: spatial velocity, world frame (at the world origin)
  std::vector<Vec6> oa;      ///< ABA: acceleration with the gravity offset, world frame

  /// Constants of joint i taken from the Model when Data is created (used by aba): with
  /// X = model.jointPlacement[i] and a = model.axis[i], a revolute joint's rotation is
  /// liMi[i].R(q) = X.R + sin(q) Rs + (1 − cos(q)) Rc (Rodrigues), and when X.R is the identity
  /// and a = ±e_k, liMi[i].R(q) is the elementary rotation about e_k by ±q.
  struct JointCache {
    Mat3 Rs = Mat3::Zero();         ///< revolute: X.R [a]x
    Mat3 Rc = Mat3::Zero();         ///< revolute: X.R [a]x²
    Vec3 parentAxis;                ///< X.R a, the joint axis in the parent's frame
    int axisIndex = -1;             ///< k when X.R = I and a = ±e_k, else −1
    double axisSign = 1.0;          ///< the sign of a = ±e_k
    bool identityRotation = false;  ///< X.R is exactly the identity
    bool massless = false;          ///< body i has no mass and no inertia (a virtual joint's)
  };
  std::vector<JointCache> joint;  ///< per body (constant)

  /// A spatial inertia by its ten parameters about the origin of the frame it is given in: mass
  /// m [kg], first moment h = m c [kg·m] (c the centre of mass) and rotational inertia Io about
  /// the origin [kg·m²]. Its 6×6 matrix is [Io, [h]x; −[h]x, m 1]; inertias of bodies in the
  /// same frame add parameter by parameter.
  struct OriginInertia {
    double mass = 0.0;
    Vec3 h = Vec3::Zero();
    Mat3 Io = Mat3::Zero();
  };

  // CRBA workspace.
  /// crba: composite rigid-body inertia of subtree i about body i's origin, body frame (bodies
  /// from rootChain on; the massless root chain's own entries are not written)
  std::vector<OriginInertia> Ycrb;
  /// Length r of the massless root chain (constant): bodies 0 … r−1 have no mass and no
  /// inertia, body 0 hangs from the world, and body k + 1 is the only child of body k (k < r), so
  /// that every body from r on is in the subtree of body r. A floating base's first virtual
  /// joints form such a chain; r = 0 when body 0 has mass or branches.
  int rootChain = 0;
  /// crba: the motion subspace S_k of chain joint k < rootChain expressed in the frame of body
  /// rootChain (6-vector, angular part first), dim nv (entries from rootChain on unused)
  std::vector<Vec6> rootChainAxis;
  /// crba: scratch, per body k the force Ycrb_k S_k [N·m, N] carried up to the ancestor being
  /// processed, in that ancestor's frame
  std::vector<Vec6> crbaForce;
  /// rnea, nonLinearEffects: model.inertia[i] about body i's origin, body frame (constant)
  std::vector<OriginInertia> Yo;

  // Results.
  VecX tau;  ///< rnea: generalized forces, dim nv
  VecX qdd;  ///< aba / contactDynamics: generalized accelerations, dim nv
  VecX nle;  ///< nonLinearEffects: bias forces C(q, v) q̇ + g(q), dim nv
  /// crba: joint-space mass matrix, nv × nv, symmetric (both triangles filled). Entries between
  /// bodies on different branches are structurally zero: set so at construction and never
  /// written (crba and the derivatives write ancestor pairs only).
  MatX M;
  MatX Mfac;  ///< choleskyFactor: tree-sparse LᵀDL factor of M (see crba.hpp)
  VecX tmp;   ///< scratch, dim nv
  VecX sinq;  ///< rnea, nonLinearEffects, crba, aba: sin(q_i), dim nv
  VecX cosq;  ///< rnea, nonLinearEffects, crba, aba: cos(q_i), dim nv

  Vec3 com = Vec3::Zero();        ///< centerOfMass: whole-model centre of mass, world frame
  double mass = 0.0;              ///< centerOfMass: total mass
  std::vector<Vec3> ocomSubtree;  ///< scratch: mass-weighted subtree centre of mass, world
  std::vector<double> massSubtree;
};

}  // namespace colloco
