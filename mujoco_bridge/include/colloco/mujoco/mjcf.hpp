// MJCF generated from the native Model, so that MuJoCo integrates the same bodies, inertias, joint
// axes and generalized coordinates as the optimizer (never a hand-written MuJoCo model).
//
// Mapping (native → MuJoCo):
// - Body i becomes a MuJoCo body named model.bodyName[i], nested like the native tree, placed at
//   model.jointPlacement[i] in its parent, with one hinge (revolute) or slide (prismatic) joint
//   named model.jointName[i] at the body origin along model.axis[i] (body frame). So MuJoCo's
//   qpos/qvel, read by joint name, equal our q/v.
// - The root link is a MuJoCo body named model.rootLink. With a fixed base it is static (welded
//   to the world) and the native bodies whose parent is the world are its children. With a
//   floating base the six virtual native bodies (base_x, base_y, base_z slides along world x, y,
//   z; base_yaw, base_pitch, base_roll hinges about z, y, x) collapse into the root body, which
//   carries the six joints in that order: MuJoCo composes several joints of one body in order,
//   which reproduces the massless virtual bodies exactly (identity placements, zero inertia).
// - MuJoCo rejects massless moving bodies, so any massless native body with one child (the
//   floating base's virtual bodies, a URDF's massless intermediate links) is merged into that
//   child: its joint goes into the child's MuJoCo body with anchor and axis expressed there, which
//   is exact. Frames on such a body get no site; at most six joints fit in one MuJoCo body.
// - Inertias: <inertial pos quat mass diaginertia>, principal axes from our own eigen-
//   decomposition of the body's rotational inertia about its centre of mass (MuJoCo's own
//   iterative one is less accurate). No geom contributes mass (inertiafromgeom="false").
// - Every native frame becomes a site of the same name on its body; contact spheres and box
//   soles are geoms named after their frame. A floor plane; the links' URDF <visual> elements
//   (model.visuals) as geoms "LINK/visualK" (K counting a link's visuals from 0) of their colour
//   in group 1 (box, cylinder, sphere, or a <mesh> asset:
//   binary STL and OBJ referenced by their absolute path, other formats converted to STL, see
//   MjcfOptions::meshFolder); a body none of whose links has a visual is drawn as its
//   inertia-equivalent box instead. Small capsules along the links (drawn for massless links,
//   otherwise group 3: colliding with MjcfOptions::linkCollision only). Every drawn geom has
//   contype = conaffinity = 0 and no mass. Visuals of a merged massless body (below) are left out,
//   as its frames are. With MjcfOptions::collisionGeoms, the URDF <collision> elements as geoms
//   "LINK/collisionK" in group 2, translucent. Motors (gear 1) on the actuated joints, named like
//   the joint, ctrlrange = MjcfOptions::ctrlLower/ctrlUpper or ±effort limit when finite; the
//   joints' armature (reflected rotor inertia), damping and frictionloss.
// - For pictures: a sky gradient, a directional key light that casts shadows from the camera's
//   side, a dimmer fill headlight and a camera; drawn tendons (MjcfOptions::tendons) and a ball
//   to strike (MjcfOptions::ball).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "colloco/dynamics/spatial.hpp"
#include "colloco/model/model.hpp"

namespace colloco::mj {

enum class Integrator { Euler, RK4, Implicit };

/// A collision sphere centred at the origin of a native frame, named like the frame.
struct ContactSphere {
  std::string frame;
  double radius = 0.0;  ///< [m]; <= 0 means MjcfOptions::contactRadius
};

/// A collision box (e.g. a foot sole) attached to a native frame, named like the frame (or
/// "<frame>_sole" when the frame also has a sphere).
struct ContactBox {
  std::string frame;
  Vec3 halfSize = Vec3(0.05, 0.03, 0.005);  ///< half extents along the box axes [m]
  SE3 placement;                            ///< pose of the box centre in the frame
};

/// A point of a drawn tendon, fixed in a native frame.
struct TendonPoint {
  std::string frame;          ///< a frame of the model (every URDF link is one)
  Vec3 point = Vec3::Zero();  ///< in that frame [m]
};

/// A drawn line through points on the bodies (e.g. a muscle from origin to insertion): a MuJoCo
/// spatial tendon through sites "tendon:NAME:K". It has no stiffness, damping, limit or actuator,
/// so it does not change the dynamics. Colour it per frame with Renderer::setTendonColor.
struct TendonPath {
  std::string name;  ///< the tendon's name
  std::vector<TendonPoint> points;
  double width = 0.01;  ///< drawn radius [m]
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.2, 0.2, 1.0);
};

/// A free ball: a hollow sphere (inertia 2/3 m r²) body "ball" with a free joint "ball", resting
/// on a thin tee "ball_tee" that stands on the floor (none when the ball is within a millimetre
/// of the floor). The striker frame's body gets copies of that link's shapes (its <collision>
/// elements, else its <visual> ones) as geoms "ball_striker/K" that collide with the ball only
/// (contype = conaffinity = 2, group 4: not drawn, no mass); the ball also collides with the
/// floor, the tee and the robot's contact geoms.
/// The name of the ball's body and free joint (BallOptions) in the exported MJCF.
inline constexpr const char* kBallBody = "ball";

/// The shapes of `striker` (a URDF link) that strike a ball: the link's <collision> elements,
/// else its <visual> ones (empty when it has neither).
std::vector<const LinkShape*> strikerShapes(const Model& model, const std::string& striker);

struct BallOptions {
  bool enabled = false;
  Vec3 position = Vec3::Zero();  ///< ball centre at rest, world [m]
  double radius = 0.11;          ///< [m]
  double mass = 0.43;            ///< [kg]
  std::string striker;           ///< frame (link) whose shapes strike the ball
  /// MuJoCo solref of the ball's contacts: time constant [s] and damping ratio (below 1: the
  /// contact rebounds, the ball leaves faster than a plastic impact would give it).
  Eigen::Vector2d solref = Eigen::Vector2d(0.002, 0.3);
};

struct MjcfOptions {
  double timestep = 0.001;  ///< [s]
  Integrator integrator = Integrator::Euler;
  bool useModelGravity = true;           ///< gravity = model.gravity, else `gravity`
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< [m/s²], world frame
  bool floor = true;                     ///< a plane z = 0 that the contact geoms touch
  std::string floorName = "floor";       ///< geom name of the floor
  /// Height of the floor plane [m]; NaN: 0 with a floating base, and with a fixed base just below
  /// the model's lowest point at q = 0, its drawn box, cylinder and sphere visuals included (or 0
  /// if that is higher).
  double floorHeight = std::numeric_limits<double>::quiet_NaN();
  /// > 0: the floor is a height field "terrain" of terrainCells × terrainCells points over
  /// [−terrainHalfSize, terrainHalfSize]² (x, y) instead of a plane, its surface at
  /// floorHeight + terrainMaxHeight (d − 1/2) for the data d ∈ [0, 1] of mjModel::hfield_data.
  /// MuJoCo compiles the data as 0; set them to 1/2 for a flat floor at floorHeight
  /// (replaySolution does), or to seeded noise for uneven terrain.
  int terrainCells = 0;
  double terrainHalfSize = 2.0;   ///< [m]
  double terrainMaxHeight = 0.1;  ///< [m] the elevation range of the data

  Vec3 friction = Vec3(1.0, 0.005, 0.0001);  ///< sliding, torsional, rolling (floor and feet)
  Eigen::Vector2d solref = Eigen::Vector2d(0.02, 1.0);  ///< MuJoCo contact solref
  Eigen::Matrix<double, 5, 1> solimp =
      (Eigen::Matrix<double, 5, 1>() << 0.9, 0.95, 0.001, 0.5, 2.0).finished();
  double contactRadius = 0.02;  ///< default sphere radius [m]
  /// <option noslip_iterations>: > 0 adds MuJoCo's no-slip solver pass, which removes the creep
  /// of loaded contacts under its soft friction (sticking feet of a gait); 0 leaves it off.
  int noslipIterations = 0;
  std::vector<ContactSphere> contactSpheres;
  std::vector<ContactBox> contactBoxes;
  bool linkCollision = false;  ///< visual link geoms also collide with the floor (fall checks)
  bool actuators = true;       ///< motors on the actuated joints
  /// ctrlrange of the motors, dim nv (empty: ±model.effortLimit); an infinite pair leaves the
  /// motor unlimited.
  std::vector<double> ctrlLower, ctrlUpper;
  /// for rendering: each body's URDF visuals, or its inertia-equivalent box when none of its
  /// links has a visual; spheres at the joints and capsules along massless links (the spheres and
  /// capsules of bodies with a box or visuals are group 3: not drawn, and colliding only with
  /// linkCollision)
  bool visualGeoms = true;
  /// Also draw the URDF <collision> elements (model.collisions): group 2, translucent
  /// (collisionRgba), contype = conaffinity = 0, no mass. They take no part in contact.
  bool collisionGeoms = false;
  Eigen::Vector4d collisionRgba = Eigen::Vector4d(0.9, 0.4, 0.1, 0.4);  ///< RGBA in [0, 1]
  /// Folder for the STL files that meshes MuJoCo cannot read (COLLADA, ASCII STL, PLY, ...) are
  /// converted to at export time, through Assimp (created if missing); empty: $TMPDIR/
  /// colloco-meshes. A converted file is named after its source's stem and a hash of its bytes
  /// and reused by later exports; the MJCF names it by its absolute path.
  std::string meshFolder;
  /// drawn tendons (muscles), see TendonPath
  std::vector<TendonPath> tendons;
  BallOptions ball;           ///< a free ball to strike (ball.enabled)
  double visualRadius = 0.0;  ///< capsule radius [m]; <= 0: 1.5 % of the model's extent
  int offscreenWidth = 640;   ///< <visual><global offwidth offheight>, pixels
  int offscreenHeight = 480;
};

/// The MJCF document for `model` as described at the top of this file. Deterministic: the same
/// model, options and mesh files give the same string. Throws std::invalid_argument when an
/// option names an unknown frame, a name collides, a value is not finite or positive where it
/// must be, a floating base does not have the six-virtual-body form of model.hpp, or a mesh
/// cannot be read or converted (the message names the mesh file and its link); OutputError when
/// a converted mesh cannot be written.
std::string exportMjcf(const Model& model, const MjcfOptions& options = {});

/// Writes `content` to `path` atomically: a temporary file in the same folder, then a rename, so
/// a reader (e.g. MuJoCo's viewer) never sees a half-written file. Throws std::runtime_error
/// naming the path on failure (and leaves no temporary file behind).
void writeFileAtomically(const std::string& path, const std::string& content);

/// exportMjcf(model, options) written atomically to `path`.
void writeMjcf(const std::string& path, const Model& model, const MjcfOptions& options = {});

}  // namespace colloco::mj
