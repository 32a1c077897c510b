// The constant description of a kinematic tree, built once from a URDF.
//
// Every movable body carries exactly one one-degree-of-freedom joint (revolute or prismatic), so
// nq = nv = number of bodies, and body i is moved by coordinate i. Bodies are numbered in the
// URDF's depth-first order: a parent always comes before its children. URDF fixed joints are
// merged: the child's inertia is added to its parent body and the child becomes a frame.
// A floating base is six virtual one-dof bodies above the root link: translations along world
// x, y, z, then rotations about z, y, x (yaw, pitch, roll), the last carrying the root link.
// The links' <visual> and <collision> elements are kept for drawing (Model::visuals,
// Model::collisions); they play no part in the dynamics.
#pragma once

#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "colloco/dynamics/spatial.hpp"

namespace colloco {

/// A model file that cannot be used: the message names the file, the element and the reason.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JointType { Revolute, Prismatic };

/// A named frame rigidly attached to a body (body −1 is the world).
struct Frame {
  std::string name;
  int body = -1;       ///< body the frame is attached to, −1 for the world
  SE3 placement;       ///< pose of the frame in the body's frame
  bool isLink = true;  ///< a URDF link (true) or a point added later, e.g. a contact (false)
};

/// The shape of a URDF <visual> or <collision> element in its own frame, with URDF's
/// conventions: a box and a sphere centred at the origin, a cylinder centred at the origin along
/// its z axis, a mesh in its file's coordinates scaled by `meshScale`.
struct Geometry {
  enum class Type { Box, Cylinder, Sphere, Mesh };
  Type type = Type::Box;
  Vec3 boxSize = Vec3::Zero();    ///< Box: full edge lengths along x, y, z [m], each > 0
  double radius = 0.0;            ///< Cylinder and Sphere: radius [m], > 0
  double length = 0.0;            ///< Cylinder: length along its z axis [m], > 0
  std::string meshFile;           ///< Mesh: absolute, normalized path of an existing file
  Vec3 meshScale = Vec3::Ones();  ///< Mesh: factors along the mesh's x, y, z, each > 0
};

/// RGBA colour in [0, 1] of a <visual> without a <material> colour, and of every <collision>.
extern const Eigen::Vector4d kDefaultVisualRgba;

/// A URDF <visual> or <collision> element, attached to the native body that carries its link.
struct LinkShape {
  std::string link;   ///< URDF link the element belongs to
  std::string name;   ///< the element's name attribute (empty when it has none)
  int body = -1;      ///< body it moves with, −1 for the world (the root link of a fixed base)
  SE3 placement;      ///< pose of the geometry's frame in the body's frame: the element's <origin>
                      ///< composed with its link's placement (through merged fixed joints)
  Geometry geometry;  ///< the element's <geometry>
  /// Colour, RGBA in [0, 1]: a <visual>'s <material> <color>, given inline or by the name of a
  /// top-level <material>; kDefaultVisualRgba without one (a texture alone) and for collisions.
  Eigen::Vector4d rgba = kDefaultVisualRgba;
  std::string material;  ///< name of the <visual>'s material (empty when none)
};

struct Model {
  int nbodies = 0;  ///< number of movable bodies = number of coordinates
  int nq = 0;       ///< configuration dimension (= nbodies)
  int nv = 0;       ///< velocity dimension (= nq)

  // Per body i, 0 <= i < nbodies, in depth-first order.
  std::vector<int> parent;           ///< parent body, −1 for the world
  std::vector<JointType> jointType;  ///< kind of the joint that moves body i
  std::vector<Vec3> axis;            ///< unit joint axis in body i's frame
  std::vector<SE3> jointPlacement;   ///< pose of body i's joint frame in its parent's frame (q = 0)
  std::vector<Inertia> inertia;      ///< inertia of body i (with merged fixed links), own frame
  std::vector<std::string> jointName;  ///< joint names, the names files and reports use
  std::vector<std::string> bodyName;   ///< URDF link that body i is (virtual name for the base)
  std::vector<double> lowerLimit;      ///< position limits [rad or m]; −inf/+inf when none
  std::vector<double> upperLimit;
  std::vector<double> velocityLimit;  ///< +inf when none
  std::vector<double> effortLimit;    ///< +inf when none [N·m or N]
  std::vector<bool> actuated;         ///< false for the six floating-base coordinates
  /// Viscous damping d_i >= 0 of the joint, from URDF <dynamics damping>: passive torque −d_i v_i
  /// [N·m·s/rad or N·s/m]. 0 without <dynamics> and for the floating-base coordinates.
  std::vector<double> damping;
  /// Coulomb (dry) friction f_i >= 0 of the joint, from URDF <dynamics friction>: passive torque
  /// −f_i tanh(v_i / frictionSmoothingSpeed) [N·m or N]. 0 without <dynamics> and for the
  /// floating-base coordinates. See colloco/dynamics/passive.hpp.
  std::vector<double> coulombFriction;
  /// Reflected rotor inertia a_i >= 0 of the joint's drive [kg·m² or kg]: a rotor of inertia J_r
  /// behind a gear of ratio G adds a_i = J_r G² to the joint's own inertia, i.e. to M_ii (what
  /// MuJoCo calls the joint's armature). ABA, CRBA, RNEA and their derivatives include it. 0 from
  /// a URDF (which cannot express it) and for the floating-base coordinates; set by a scenario's
  /// model.actuators (colloco/model/actuators.hpp).
  std::vector<double> armature;
  /// Torque–speed line of the joint's drive (colloco/model/actuators.hpp): stall torque τ_s
  /// [N·m or N] and no-load speed ω_0 [rad/s or m/s]; +inf (no limit) unless a drive sets them.
  std::vector<double> stallTorque;
  std::vector<double> noLoadSpeed;
  std::vector<std::vector<int>> children;
  std::vector<int> subtreeEnd;  ///< bodies i..subtreeEnd[i]-1 form the subtree of i

  std::vector<Frame> frames;  ///< every URDF link, then added frames
  /// Every link's <visual> elements, in the URDF's order of links (the depth-first walk) and of
  /// the elements within a link. For drawing only: they change no mass or inertia.
  std::vector<LinkShape> visuals;
  /// Every link's <collision> elements, in the same order. Kept for drawing (MjcfOptions::
  /// collisionGeoms); contact with the floor is the scenario's contact geoms.
  std::vector<LinkShape> collisions;
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  /// v_s of the smoothed Coulomb friction −f tanh(v / v_s) [rad/s or m/s]: the friction torque
  /// reaches 76 % of f at |v| = v_s and 99.5 % at 3 v_s. Smaller is closer to dry friction and
  /// stiffer for the optimizer.
  double frictionSmoothingSpeed = 0.01;
  bool floatingBase = false;
  std::string name;        ///< the URDF robot name
  std::string sourceFile;  ///< path the model was read from (empty if from a string)
  std::string rootLink;    ///< the URDF's root link
  Inertia rootInertia;     ///< inertia of the root link when it is fixed to the world
  /// Joints loaded as fixed (UrdfOptions::lockedJoints): name → the position they are held at.
  std::map<std::string, double> lockedJoints;

  /// Index of the joint named `name`, or −1.
  int jointIndex(const std::string& name) const;
  /// Index of the frame named `name`, or −1.
  int frameIndex(const std::string& name) const;
  /// Adds a frame attached to the body that carries frame `attachedTo`, at `placement` relative
  /// to that frame; returns its index. Throws ModelError on an unknown or duplicate name.
  int addFrame(const std::string& name, const std::string& attachedTo, const SE3& placement);
  /// True when some coordinate has damping or Coulomb friction.
  bool hasPassiveTorques() const;
  /// Total mass of the movable bodies (plus the root link when floating).
  double totalMass() const;
  /// True when body `ancestor` is body `i` or one of its ancestors.
  bool isAncestor(int ancestor, int i) const { return ancestor <= i && i < subtreeEnd[ancestor]; }
};

struct UrdfOptions {
  UrdfOptions() = default;
  /// The floating-base choice alone (`loadUrdf(path, {true})`), the other options at defaults.
  UrdfOptions(bool floating) : floatingBase(floating) {}  // NOLINT: implicit on purpose

  bool floatingBase = false;
  /// Joints to hold fixed, name → position [rad or m] (a scenario file's model.locked_joints).
  /// A locked revolute, continuous or prismatic joint is loaded as a fixed joint at that
  /// position: its child link (with its fixed descendants) merges into the parent body at the
  /// placement the joint has there and becomes a frame; its movable descendants stay
  /// coordinates. The result is the full model restricted to the other coordinates with the
  /// locked ones held at their values (Pinocchio's buildReducedModel). A mimic joint may be
  /// locked. Unknown names, other joint types, non-finite values or values outside the joint's
  /// <limit> are a ModelError.
  std::map<std::string, double> lockedJoints;
  /// Repair principal moments that violate the triangle inequality (a scenario file's
  /// model.balance_inertia), as MuJoCo's compiler option balanceinertia does: when the principal
  /// moments A <= B <= C of a link's inertia about its centre of mass have A + B < C, all three
  /// are replaced by their mean (A + B + C) / 3 (the trace and the mass are kept; the link's
  /// inertia becomes isotropic). A good inertia is left exactly as it is. A negative moment is
  /// refused with or without the option. Off: such a link is a ModelError.
  bool balanceInertia = false;
};

/// Reads a URDF file into a Model. Throws ModelError naming the file, element and reason.
///
/// Mesh file names of <visual> and <collision> are resolved to absolute paths: a relative name
/// against the URDF's folder, "file://PATH" as PATH, and "package://NAME/REST" against the
/// nearest ancestor folder of the URDF (the URDF's own folder included) whose name is NAME, the
/// package's root in a ROS layout. A mesh file that does not exist, an extension that is not a
/// mesh format (stl, obj, dae, ply, off, 3ds, fbx, gltf, glb), a package that is no ancestor, and a
/// size, radius, length or scale that is not > 0 are ModelErrors naming the file and the link.
Model loadUrdf(const std::string& path, const UrdfOptions& options = {});
/// Same from a URDF document in memory; `sourceName` is used in messages, and relative mesh names
/// are resolved against its folder (the current directory when it names none).
Model loadUrdfString(const std::string& xml, const UrdfOptions& options = {},
                     const std::string& sourceName = "<string>");

/// Names of the six floating-base coordinates, in order.
extern const char* const kFloatingBaseJointNames[6];

}  // namespace colloco
