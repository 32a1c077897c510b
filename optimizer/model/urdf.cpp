// URDF → Model through urdfdom.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "colloco/model/model.hpp"
#include "colloco/util/file_io.hpp"
#include "urdf_check.hpp"

namespace colloco {

const char* const kFloatingBaseJointNames[6] = {"base_x",   "base_y",     "base_z",
                                                "base_yaw", "base_pitch", "base_roll"};

const Eigen::Vector4d kDefaultVisualRgba(0.7, 0.7, 0.7, 1.0);

namespace {

std::mutex& parserMutex() {
  static std::mutex m;
  return m;
}

SE3 toSE3(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  const Eigen::Quaterniond quat(w, x, y, z);
  return SE3(quat.normalized().toRotationMatrix(),
             Vec3(pose.position.x, pose.position.y, pose.position.z));
}

Inertia toInertia(const urdf::Inertial& in) {
  Inertia I;
  I.mass = in.mass;
  const SE3 frame = toSE3(in.origin);
  Mat3 Ilocal;
  Ilocal << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  I.com = frame.p;
  I.inertiaCom = frame.R * Ilocal * frame.R.transpose();
  return I;
}

bool movable(const urdf::Joint& joint) {
  return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
         joint.type == urdf::Joint::PRISMATIC;
}

// Extensions of the mesh formats a visual may name: STL and OBJ MuJoCo reads itself, the others
// the MJCF export converts through Assimp.
const char* const kMeshExtensions[] = {"stl", "obj", "dae",  "ply", "off",
                                       "3ds", "fbx", "gltf", "glb"};

struct Builder {
  const urdf::ModelInterface& urdfModel;
  const std::string& source;
  const UrdfOptions& options;
  const std::set<std::string>& coloredMaterials;
  Model& model;

  [[noreturn]] void fail(const std::string& element, const std::string& reason) const {
    throw ModelError(source + ": " + element + ": " + reason);
  }

  // The link's inertia in its own frame after the checks; with UrdfOptions::balanceInertia, the
  // rotational inertia is repaired as MuJoCo's balanceinertia does (model.hpp).
  Inertia linkInertia(const urdf::Link& link) const {
    const auto& in = *link.inertial;
    const std::string where = "link '" + link.name + "' <inertial>";
    if (!std::isfinite(in.mass) || in.mass < 0.0) fail(where, "mass must be finite and >= 0");
    const double vals[6] = {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
    for (double v : vals) {
      if (!std::isfinite(v)) fail(where, "inertia entries must be finite");
    }
    Inertia I = toInertia(in);
    Mat3 Ilocal;
    Ilocal << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(Ilocal);
    const Vec3 ev = eig.eigenvalues();  // ascending
    const double tol = 1e-12 * std::max(1.0, ev.cwiseAbs().maxCoeff());
    std::ostringstream moments;
    moments << "principal moments (" << ev(0) << ", " << ev(1) << ", " << ev(2) << ") kg·m²";
    if (ev.minCoeff() < -tol) {
      fail(where, "inertia matrix is not positive semi-definite: " + moments.str() +
                      " (a negative moment is not repaired by balance_inertia)");
    }
    if (ev(0) + ev(1) < ev(2) - tol) {
      if (!options.balanceInertia) {
        fail(where, moments.str() +
                        " violate the triangle inequality A + B >= C; fix the URDF, or set "
                        "model.balance_inertia: true in the scenario file (UrdfOptions::"
                        "balanceInertia in C++, --balance-inertia for colloco model) to replace "
                        "them by their mean, as MuJoCo's balanceinertia does");
      }
      // MuJoCo's balanceinertia: A = B = C = (A + B + C) / 3, so the tensor is mean · identity in
      // any frame (the inertial origin's rotation no longer matters).
      I.inertiaCom = Mat3::Identity() * (ev.sum() / 3.0);
    }
    return I;
  }

  // The absolute path of a mesh's `filename` (model.hpp: relative to the URDF's folder, file://,
  // package://NAME/ against the ancestor folder named NAME); it must be an existing file of a
  // known mesh format.
  std::string meshPath(const std::string& filename, const std::string& where) const {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path folder = fs::absolute(fs::path(source).parent_path(), ec);
    if (ec) fail(where, "cannot resolve the URDF's folder: " + ec.message());
    fs::path path;
    const std::string packagePrefix = "package://", filePrefix = "file://";
    if (filename.rfind(packagePrefix, 0) == 0) {
      const std::string rest = filename.substr(packagePrefix.size());
      const size_t slash = rest.find('/');
      if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size())
        fail(where, "mesh '" + filename + "': expected package://NAME/PATH");
      const std::string package = rest.substr(0, slash);
      fs::path root;
      for (fs::path p = folder.lexically_normal(); !p.empty(); p = p.parent_path()) {
        if (p.filename() == package) {
          root = p;
          break;
        }
        if (p == p.parent_path()) break;
      }
      if (root.empty())
        fail(where, "mesh '" + filename + "': no folder named '" + package +
                        "' contains the URDF (package:// paths are resolved against the URDF's "
                        "ancestor folder of the package's name)");
      path = root / rest.substr(slash + 1);
    } else if (filename.rfind(filePrefix, 0) == 0) {
      path = filename.substr(filePrefix.size());
    } else {
      path = fs::path(filename);
    }
    if (path.is_relative()) path = folder / path;
    path = path.lexically_normal();
    std::string ext = path.extension().string();
    if (!ext.empty()) ext = ext.substr(1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (std::find(std::begin(kMeshExtensions), std::end(kMeshExtensions), ext) ==
        std::end(kMeshExtensions)) {
      std::string known;
      for (const char* e : kMeshExtensions) known += (known.empty() ? "" : ", ") + std::string(e);
      fail(where,
           "mesh '" + filename + "': unknown mesh format '" + ext + "' (expected " + known + ")");
    }
    if (!fs::is_regular_file(path, ec))
      fail(where, "mesh file '" + path.string() + "' does not exist (from '" + filename + "')");
    return path.string();
  }

  // The checked shape of a <visual> or <collision> geometry.
  Geometry geometry(const urdf::Geometry* g, const std::string& where) const {
    if (!g) fail(where, "has no <geometry>");
    Geometry out;
    const auto positive = [&](double v, const char* what) {
      if (!std::isfinite(v) || !(v > 0.0))
        fail(where, std::string(what) + " must be a finite number > 0");
      return v;
    };
    switch (g->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*g);
        out.type = Geometry::Type::Box;
        out.boxSize = Vec3(positive(box.dim.x, "<box> size"), positive(box.dim.y, "<box> size"),
                           positive(box.dim.z, "<box> size"));
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*g);
        out.type = Geometry::Type::Cylinder;
        out.radius = positive(cylinder.radius, "<cylinder> radius");
        out.length = positive(cylinder.length, "<cylinder> length");
        break;
      }
      case urdf::Geometry::SPHERE:
        out.type = Geometry::Type::Sphere;
        out.radius = positive(static_cast<const urdf::Sphere&>(*g).radius, "<sphere> radius");
        break;
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*g);
        out.type = Geometry::Type::Mesh;
        out.meshScale =
            Vec3(positive(mesh.scale.x, "<mesh> scale"), positive(mesh.scale.y, "<mesh> scale"),
                 positive(mesh.scale.z, "<mesh> scale"));
        out.meshFile = meshPath(mesh.filename, where);
        break;
      }
      default:
        fail(where, "unknown <geometry>");
    }
    return out;
  }

  // The link's <visual> and <collision> elements, placed on body `body` at bodyMlink.
  void addShapes(const urdf::Link& link, int body, const SE3& bodyMlink) {
    const std::string where = "link '" + link.name + "'";
    // what a <visual> and a <collision> have in common: name, pose and geometry
    const auto placed = [&](const auto& element, const char* kind) {
      LinkShape shape;
      shape.link = link.name;
      shape.name = element.name;
      shape.body = body;
      shape.placement = bodyMlink * toSE3(element.origin);
      shape.geometry = geometry(element.geometry.get(), where + " " + kind);
      return shape;
    };
    for (const auto& visual : link.visual_array) {
      if (!visual) continue;
      LinkShape shape = placed(*visual, "<visual>");
      shape.material = visual->material_name;
      if (visual->material && coloredMaterials.count(visual->material_name)) {
        const urdf::Color& c = visual->material->color;
        shape.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        if (!shape.rgba.allFinite() || shape.rgba.minCoeff() < 0.0 || shape.rgba.maxCoeff() > 1.0)
          fail(where + " <visual> <material>", "<color> rgba must be numbers in [0, 1]");
      }
      model.visuals.push_back(shape);
    }
    for (const auto& collision : link.collision_array)
      if (collision) model.collisions.push_back(placed(*collision, "<collision>"));
  }

  // One step of the depth-first walk over the URDF tree: a link to add as part of body `body`
  // at placement bodyMlink, or a joint whose child link hangs there. The walk keeps its own
  // stack, so a chain of any length loads; children are visited in urdfdom's order, and bodies
  // and frames are numbered in pre-order.
  struct Step {
    const urdf::Link* link;
    const urdf::Joint* joint;  // null: add `link` itself; else add `joint` with child `link`
    int body;
    SE3 bodyMlink;
  };

  void addTree(const urdf::Link& root, int rootBody) {
    std::vector<Step> stack{{&root, nullptr, rootBody, SE3::Identity()}};
    while (!stack.empty()) {
      const Step step = stack.back();
      stack.pop_back();
      if (step.joint) {
        addJoint(*step.joint, *step.link, step.body, step.bodyMlink, stack);
      } else {
        addLink(*step.link, step.body, step.bodyMlink, stack);
      }
    }
  }

  // Adds `link` as part of body `body` at placement bodyMlink; its child joints go on `stack`.
  void addLink(const urdf::Link& link, int body, const SE3& bodyMlink, std::vector<Step>& stack) {
    Frame frame;
    frame.name = link.name;
    frame.body = body;
    frame.placement = bodyMlink;
    frame.isLink = true;
    model.frames.push_back(frame);
    addShapes(link, body, bodyMlink);
    if (link.inertial) {
      const Inertia I = linkInertia(link).transformedBy(bodyMlink);
      if (body >= 0) {
        model.inertia[body] = model.inertia[body] + I;
      } else {
        model.rootInertia = model.rootInertia + I;
      }
    }
    // reversed, so that the first child joint is taken off the stack first
    for (auto it = link.child_joints.rbegin(); it != link.child_joints.rend(); ++it) {
      const auto& joint = *it;
      const auto child = urdfModel.getLink(joint->child_link_name);
      if (!child)
        fail("joint '" + joint->name + "'",
             "child link '" + joint->child_link_name + "' does not exist");
      stack.push_back({child.get(), joint.get(), body, bodyMlink});
    }
  }

  Vec3 jointAxis(const urdf::Joint& joint) const {
    Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9)
      fail("joint '" + joint.name + "'", "<axis> must be a non-zero vector");
    return axis.normalized();
  }

  // Motion of a locked joint at `value`: the pose of its child link in the joint frame.
  SE3 lockedMotion(const urdf::Joint& joint, double value) const {
    const std::string where = "joint '" + joint.name + "'";
    if (!movable(joint))
      fail(where, "only revolute, continuous and prismatic joints can be locked");
    if (!std::isfinite(value)) fail(where, "the locked position must be a finite number");
    if (joint.limits && joint.type != urdf::Joint::CONTINUOUS &&
        (value < joint.limits->lower || value > joint.limits->upper)) {
      std::ostringstream text;
      text << "locked position " << value << " is outside the joint's <limit> ["
           << joint.limits->lower << ", " << joint.limits->upper << "]";
      fail(where, text.str());
    }
    const Vec3 axis = jointAxis(joint);
    if (joint.type == urdf::Joint::PRISMATIC) return SE3(Mat3::Identity(), value * axis);
    return SE3(Eigen::AngleAxisd(value, axis).toRotationMatrix(), Vec3::Zero());
  }

  // Adds `joint` (a body, or nothing if fixed or locked); its child link goes on `stack`.
  void addJoint(const urdf::Joint& joint, const urdf::Link& child, int body, const SE3& bodyMlink,
                std::vector<Step>& stack) {
    const std::string where = "joint '" + joint.name + "'";
    const auto locked = options.lockedJoints.find(joint.name);
    const SE3 placement = bodyMlink * toSE3(joint.parent_to_joint_origin_transform);
    if (locked != options.lockedJoints.end()) {
      stack.push_back({&child, nullptr, body, placement * lockedMotion(joint, locked->second)});
      model.lockedJoints[joint.name] = locked->second;
      return;
    }
    if (joint.mimic) {
      fail(where, "mimic joints are not supported (it follows joint '" + joint.mimic->joint_name +
                      "'); to load the model, lock it at a position: model.locked_joints: {" +
                      joint.name +
                      ": <value>} in a scenario file, UrdfOptions::lockedJoints in "
                      "C++, --lock " +
                      joint.name + "=VALUE for colloco model");
    }
    switch (joint.type) {
      case urdf::Joint::FIXED:
        stack.push_back({&child, nullptr, body, placement});
        return;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC:
        break;
      case urdf::Joint::PLANAR:
        fail(where,
             "planar joints are not supported (use revolute, continuous, prismatic or fixed)");
      case urdf::Joint::FLOATING:
        fail(where,
             "floating joints inside the tree are not supported (use the floating-base option for "
             "the root)");
      default:
        fail(where, "unknown joint type");
    }
    const Vec3 axis = jointAxis(joint);
    const int index = model.nbodies++;
    model.parent.push_back(body);
    model.jointType.push_back(joint.type == urdf::Joint::PRISMATIC ? JointType::Prismatic
                                                                   : JointType::Revolute);
    model.axis.push_back(axis);
    model.jointPlacement.push_back(placement);
    model.inertia.push_back(Inertia::Zero());
    model.jointName.push_back(joint.name);
    model.bodyName.push_back(child.name);
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
    double velocity = std::numeric_limits<double>::infinity();
    double effort = std::numeric_limits<double>::infinity();
    if (joint.limits) {
      if (joint.type != urdf::Joint::CONTINUOUS) {
        lower = joint.limits->lower;
        upper = joint.limits->upper;
        if (!(lower <= upper)) fail(where, "<limit> lower must not exceed upper");
      }
      if (joint.limits->velocity > 0.0) velocity = joint.limits->velocity;
      if (joint.limits->effort > 0.0) effort = joint.limits->effort;
    }
    model.lowerLimit.push_back(lower);
    model.upperLimit.push_back(upper);
    model.velocityLimit.push_back(velocity);
    model.effortLimit.push_back(effort);
    model.actuated.push_back(true);
    double damping = 0.0, friction = 0.0;
    if (joint.dynamics) {
      damping = joint.dynamics->damping;
      friction = joint.dynamics->friction;
      if (!std::isfinite(damping) || damping < 0.0)
        fail(where, "<dynamics> damping must be finite and >= 0");
      if (!std::isfinite(friction) || friction < 0.0)
        fail(where, "<dynamics> friction must be finite and >= 0");
    }
    model.damping.push_back(damping);
    model.coulombFriction.push_back(friction);
    stack.push_back({&child, nullptr, index, SE3::Identity()});
  }

  void addFloatingBase() {
    const Vec3 axes[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    for (int k = 0; k < 6; ++k) {
      const int index = model.nbodies++;
      model.parent.push_back(index - 1);
      model.jointType.push_back(k < 3 ? JointType::Prismatic : JointType::Revolute);
      // translations x, y, z; then rotations about z, y, x
      model.axis.push_back(k < 3 ? axes[k] : axes[5 - k]);
      model.jointPlacement.push_back(SE3::Identity());
      model.inertia.push_back(Inertia::Zero());
      model.jointName.push_back(kFloatingBaseJointNames[k]);
      model.bodyName.push_back(k < 5 ? std::string("base_virtual_") + kFloatingBaseJointNames[k]
                                     : model.rootLink);
      model.lowerLimit.push_back(-std::numeric_limits<double>::infinity());
      model.upperLimit.push_back(std::numeric_limits<double>::infinity());
      model.velocityLimit.push_back(std::numeric_limits<double>::infinity());
      model.effortLimit.push_back(std::numeric_limits<double>::infinity());
      model.actuated.push_back(false);
      model.damping.push_back(0.0);
      model.coulombFriction.push_back(0.0);
    }
  }
};

void finalize(Model& model) {
  const int n = model.nbodies;
  model.nq = model.nv = n;
  model.armature.assign(n, 0.0);
  model.stallTorque.assign(n, std::numeric_limits<double>::infinity());
  model.noLoadSpeed.assign(n, std::numeric_limits<double>::infinity());
  model.children.assign(n, {});
  model.subtreeEnd.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    if (model.parent[i] >= 0) model.children[model.parent[i]].push_back(i);
  }
  for (int i = n - 1; i >= 0; --i) {
    int end = i + 1;
    for (int c : model.children[i]) end = std::max(end, model.subtreeEnd[c]);
    model.subtreeEnd[i] = end;
  }
}

// Every joint must move some mass (or rotational inertia), otherwise the mass matrix is singular.
void checkMovesMass(const Model& model, const std::string& source) {
  const int n = model.nbodies;
  std::vector<Inertia> composite(model.inertia);
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent[i];
    if (p >= 0) composite[p] = composite[p] + composite[i].transformedBy(model.jointPlacement[i]);
  }
  for (int i = 0; i < n; ++i) {
    Vec6 S = Vec6::Zero();
    if (model.jointType[i] == JointType::Revolute) {
      S.head<3>() = model.axis[i];
    } else {
      S.tail<3>() = model.axis[i];
    }
    const double d = S.dot(composite[i] * S);
    const double scale = std::max(1.0, composite[i].mass);
    if (!(d > 1e-12 * scale)) {
      throw ModelError(source + ": joint '" + model.jointName[i] + "': moves no mass (link '" +
                       model.bodyName[i] +
                       "' and its descendants need an <inertial> with mass and inertia about the "
                       "joint axis)");
    }
  }
}

// Releases a urdfdom model without recursion: each link owns its children through
// shared pointers, so dropping the root of a long chain would destroy it one nested call per
// link.
struct FlatRelease {
  urdf::ModelInterfaceSharedPtr& model;
  ~FlatRelease() {
    if (!model) return;
    for (auto& [name, link] : model->links_) {
      (void)name;
      link->child_links.clear();
      link->child_joints.clear();
    }
  }
};

}  // namespace

Model loadUrdfString(const std::string& xml, const UrdfOptions& options,
                     const std::string& sourceName) {
  // every reason comes from this check: urdfdom's own messages are never formatted (below)
  const detail::UrdfCounts declared = detail::checkUrdfText(xml, sourceName);
  urdf::ModelInterfaceSharedPtr urdfModel;
  const FlatRelease release{urdfModel};
  std::string failure;
  {
    std::lock_guard<std::mutex> lock(parserMutex());
    // urdfdom passes text from the file as the format string of console_bridge's log call
    // (e.g. a "%n" in an <origin>): with no output handler and level NONE, console_bridge
    // returns before formatting anything
    const console_bridge::LogLevel level = console_bridge::getLogLevel();
    console_bridge::noOutputHandler();
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
    try {
      urdfModel = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    console_bridge::setLogLevel(level);
    console_bridge::restorePreviousOutputHandler();
  }
  if (!urdfModel) {
    throw ModelError(sourceName + ": not a valid URDF: urdfdom rejected the document" +
                     (failure.empty() ? std::string() : " (" + failure + ")"));
  }
  // urdfdom drops elements it cannot read; after the check above nothing may be missing
  if (urdfModel->links_.size() != declared.links || urdfModel->joints_.size() != declared.joints) {
    throw ModelError(sourceName + ": urdfdom read " + std::to_string(urdfModel->links_.size()) +
                     " links and " + std::to_string(urdfModel->joints_.size()) +
                     " joints of the file's " + std::to_string(declared.links) + " and " +
                     std::to_string(declared.joints));
  }
  // the check above made sure the links form a tree (one root, no loops)
  const auto root = urdfModel->getRoot();
  if (!root) throw ModelError(sourceName + ": URDF has no root link");
  for (const auto& [name, value] : options.lockedJoints) {
    (void)value;
    if (urdfModel->getJoint(name)) continue;
    std::string names;
    for (const auto& [jointName, joint] : urdfModel->joints_) {
      if (!movable(*joint)) continue;
      names += (names.empty() ? "" : ", ") + jointName;
    }
    throw ModelError(
        sourceName +
        ": locked joints (UrdfOptions::lockedJoints, model.locked_joints): no joint named '" +
        name + "' (the URDF's movable joints: " + (names.empty() ? std::string("none") : names) +
        ")");
  }

  Model model;
  model.name = urdfModel->getName();
  model.sourceFile = sourceName;
  model.rootLink = root->name;
  model.floatingBase = options.floatingBase;
  Builder builder{*urdfModel, sourceName, options, declared.coloredMaterials, model};
  int rootBody = -1;
  if (options.floatingBase) {
    builder.addFloatingBase();
    rootBody = 5;
  }
  builder.addTree(*root, rootBody);
  if (model.nbodies == 0) {
    throw ModelError(sourceName + ": the URDF has no movable joint (and no floating base)");
  }
  finalize(model);
  checkMovesMass(model, sourceName);
  return model;
}

Model loadUrdf(const std::string& path, const UrdfOptions& options) {
  std::string text;
  const std::string error = readWholeFile(path, text);
  if (!error.empty()) throw ModelError(path + ": cannot read the URDF: " + error);
  return loadUrdfString(text, options, path);
}

int Model::jointIndex(const std::string& n) const {
  for (int i = 0; i < nbodies; ++i) {
    if (jointName[i] == n) return i;
  }
  return -1;
}

int Model::frameIndex(const std::string& n) const {
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

int Model::addFrame(const std::string& n, const std::string& attachedTo, const SE3& placement) {
  if (frameIndex(n) >= 0) throw ModelError("frame '" + n + "' already exists");
  const int base = frameIndex(attachedTo);
  if (base < 0) throw ModelError("frame '" + n + "': unknown link or frame '" + attachedTo + "'");
  Frame f;
  f.name = n;
  f.body = frames[base].body;
  f.placement = frames[base].placement * placement;
  f.isLink = false;
  frames.push_back(f);
  return static_cast<int>(frames.size()) - 1;
}

bool Model::hasPassiveTorques() const {
  for (int i = 0; i < nv; ++i) {
    if (damping[i] != 0.0 || coulombFriction[i] != 0.0) return true;
  }
  return false;
}

double Model::totalMass() const {
  double m = 0.0;
  for (const auto& I : inertia) m += I.mass;
  return m;
}

}  // namespace colloco
