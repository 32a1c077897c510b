// URDF → Model through urdfdom.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>

#include "colloco/model/model.hpp"

namespace colloco {

const char* const kFloatingBaseJointNames[6] = {"base_x",   "base_y",     "base_z",
                                                "base_yaw", "base_pitch", "base_roll"};

namespace {

// Collects urdfdom's console messages so that they can be put into our error message.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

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

struct Builder {
  const urdf::ModelInterface& urdfModel;
  const std::string& source;
  const UrdfOptions& options;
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

  // Adds `link` (and its subtree) as part of body `body` at placement bodyMlink.
  void addLink(const urdf::Link& link, int body, const SE3& bodyMlink) {
    Frame frame;
    frame.name = link.name;
    frame.body = body;
    frame.placement = bodyMlink;
    frame.isLink = true;
    model.frames.push_back(frame);
    if (link.inertial) {
      const Inertia I = linkInertia(link).transformedBy(bodyMlink);
      if (body >= 0) {
        model.inertia[body] = model.inertia[body] + I;
      } else {
        model.rootInertia = model.rootInertia + I;
      }
    }
    for (const auto& joint : link.child_joints) {
      const auto child = urdfModel.getLink(joint->child_link_name);
      if (!child)
        fail("joint '" + joint->name + "'",
             "child link '" + joint->child_link_name + "' does not exist");
      addJoint(*joint, *child, body, bodyMlink);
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

  void addJoint(const urdf::Joint& joint, const urdf::Link& child, int body, const SE3& bodyMlink) {
    const std::string where = "joint '" + joint.name + "'";
    const auto locked = options.lockedJoints.find(joint.name);
    const SE3 placement = bodyMlink * toSE3(joint.parent_to_joint_origin_transform);
    if (locked != options.lockedJoints.end()) {
      addLink(child, body, placement * lockedMotion(joint, locked->second));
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
        addLink(child, body, placement);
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
    addLink(child, index, SE3::Identity());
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

}  // namespace

Model loadUrdfString(const std::string& xml, const UrdfOptions& options,
                     const std::string& sourceName) {
  urdf::ModelInterfaceSharedPtr urdfModel;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(parserMutex());
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      urdfModel = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.messages += e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    messages = handler.messages;
  }
  if (!urdfModel) {
    throw ModelError(sourceName + ": not a valid URDF: " +
                     (messages.empty() ? std::string("parser rejected the document") : messages));
  }
  // a link that is the child of two joints closes a kinematic loop
  std::map<std::string, std::string> parentJointOf;
  for (const auto& [jointName, joint] : urdfModel->joints_) {
    auto [it, inserted] = parentJointOf.emplace(joint->child_link_name, jointName);
    if (!inserted) {
      throw ModelError(sourceName + ": link '" + joint->child_link_name + "': child of joints '" +
                       it->second + "' and '" + jointName +
                       "': closed kinematic loops are not supported");
    }
  }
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
  Builder builder{*urdfModel, sourceName, options, model};
  int rootBody = -1;
  if (options.floatingBase) {
    builder.addFloatingBase();
    rootBody = 5;
  }
  builder.addLink(*root, rootBody, SE3::Identity());
  if (model.nbodies == 0) {
    throw ModelError(sourceName + ": the URDF has no movable joint (and no floating base)");
  }
  finalize(model);
  checkMovesMass(model, sourceName);
  return model;
}

Model loadUrdf(const std::string& path, const UrdfOptions& options) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return loadUrdfString(buffer.str(), options, path);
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
