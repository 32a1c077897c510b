#include "colloco/mujoco/mjcf.hpp"
#include "colloco/util/file_io.hpp"

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "mesh_files.hpp"

namespace colloco::mj {

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("MJCF export: " + what);
}

// Shortest decimal text that reads back as exactly x (MuJoCo parses with strtod).
std::string num(double x) {
  if (!std::isfinite(x)) fail("non-finite number");
  if (x == 0.0) return "0";
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string vec(const Vec3& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

std::string quat(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one canonical sign, for readable output
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

bool isIdentity(const Mat3& R) {
  return R == Mat3::Identity();
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// pos="..." quat="..." attributes of a placement, omitting identity parts.
std::string poseAttributes(const SE3& M) {
  std::string out;
  if (!M.p.isZero(0.0)) out += " pos=\"" + vec(M.p) + "\"";
  if (!isIdentity(M.R)) out += " quat=\"" + quat(M.R) + "\"";
  return out;
}

// <inertial> from our own eigen-decomposition: Ic = V diag(λ) Vᵀ, V a rotation (det +1), the
// principal frame's quaternion and the moments λ given to MuJoCo exactly.
// Measured on the random trees of mjcf_test: this agrees with the native M to 4e-15 relative;
// fullinertia (MuJoCo's own iterative eig3) only to 1e-8 (M) and 6e-7 (qacc).
std::string inertial(const Inertia& I, const std::string& body) {
  const bool noInertia = I.inertiaCom.isZero(0.0);
  if (I.mass == 0.0 && noInertia) return "";
  if (!(I.mass >= 0.0) || !I.com.allFinite() || !I.inertiaCom.allFinite())
    fail("body '" + body + "': invalid inertia");
  std::string out = "<inertial pos=\"" + vec(I.com) + "\"";
  Vec3 moments = Vec3::Zero();
  if (!noInertia) {
    const Mat3 sym = 0.5 * (I.inertiaCom + I.inertiaCom.transpose());
    Eigen::SelfAdjointEigenSolver<Mat3> eig(sym);
    if (eig.info() != Eigen::Success) fail("body '" + body + "': inertia eigen-decomposition");
    Mat3 V = eig.eigenvectors();
    if (V.determinant() < 0.0) V.col(2) = -V.col(2);
    moments = eig.eigenvalues().cwiseMax(0.0);  // ascending
    // MuJoCo demands A + B >= C; the native model checked it to 1e-12, so a deficit is round-off.
    if (moments(0) + moments(1) < moments(2)) moments(2) = moments(0) + moments(1);
    if (!isIdentity(V)) out += " quat=\"" + quat(V) + "\"";
  }
  out += " mass=\"" + num(I.mass) + "\" diaginertia=\"" + vec(moments) + "\"/>";
  return out;
}

// The box of uniform density with the body's mass and principal moments, as "pos=... quat=...
// size=..." attributes (half extents along the principal axes), or "" for a body without mass or
// inertia. For half extents (a, b, c) the moments are m/3 (b² + c²), m/3 (a² + c²),
// m/3 (a² + b²), so a² = 3/(2m) (I_2 + I_3 − I_1) and so on; an extent that round-off or a
// degenerate inertia leaves at zero gets 2 % of the largest, so that the box stays visible.
std::string inertiaBoxAttributes(const Inertia& I) {
  if (!(I.mass > 0.0) || I.inertiaCom.isZero(0.0)) return "";
  const Mat3 sym = 0.5 * (I.inertiaCom + I.inertiaCom.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> eig(sym);
  if (eig.info() != Eigen::Success) return "";
  Mat3 V = eig.eigenvectors();
  if (V.determinant() < 0.0) V.col(2) = -V.col(2);
  const Vec3 m = eig.eigenvalues().cwiseMax(0.0);
  Vec3 half;
  for (int k = 0; k < 3; ++k)
    half[k] = std::sqrt(std::max(0.0, 1.5 / I.mass * (m.sum() - 2.0 * m[k])));
  if (!(half.maxCoeff() > 0.0) || !half.allFinite()) return "";
  half = half.cwiseMax(0.02 * half.maxCoeff());
  std::string out = "pos=\"" + vec(I.com) + "\"";
  if (!isIdentity(V)) out += " quat=\"" + quat(V) + "\"";
  return out + " size=\"" + vec(half) + "\"";
}

const char* integratorName(Integrator integrator) {
  switch (integrator) {
    case Integrator::Euler:
      return "Euler";
    case Integrator::RK4:
      return "RK4";
    case Integrator::Implicit:
      return "implicit";
  }
  return "Euler";
}

const char* const kPalette[] = {"0.85 0.33 0.10 1", "0.00 0.45 0.74 1", "0.47 0.67 0.19 1",
                                "0.93 0.69 0.13 1", "0.49 0.18 0.56 1", "0.30 0.75 0.93 1",
                                "0.64 0.08 0.18 1"};

class Writer {
 public:
  Writer(const Model& model, const MjcfOptions& options) : model_(model), opt_(options) {}

  std::string run() {
    check();
    computeExtent();
    collectMeshes();
    std::ostringstream& o = out_;
    o << "<!-- Generated by colloco from the native model '" << escape(model_.name)
      << "'; do not edit: regenerate from the URDF. -->\n";
    o << "<mujoco model=\"" << escape(model_.name) << "\">\n";
    o << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
    const Vec3 g = opt_.useModelGravity ? model_.gravity : opt_.gravity;
    o << "  <option timestep=\"" << num(opt_.timestep) << "\" integrator=\""
      << integratorName(opt_.integrator) << "\" gravity=\"" << vec(g) << "\"";
    if (opt_.noslipIterations > 0) o << " noslip_iterations=\"" << opt_.noslipIterations << "\"";
    o << "/>\n";
    o << "  <visual>\n    <global offwidth=\"" << opt_.offscreenWidth << "\" offheight=\""
      << opt_.offscreenHeight << "\"/>\n"
      << "    <headlight ambient=\"0.25 0.25 0.25\" diffuse=\"0.35 0.35 0.35\" "
         "specular=\"0.05 0.05 0.05\"/>\n"
      << "    <quality shadowsize=\"2048\"/>\n  </visual>\n";
    o << "  <asset>\n"
      << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.2 0.3 0.4\" "
         "rgb2=\"0.1 0.15 0.2\" width=\"512\" height=\"512\"/>\n"
      << "    <material name=\"grid\" texture=\"grid\" texrepeat=\"8 8\" texuniform=\"true\" "
         "reflectance=\"0.1\"/>\n"
      << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.62 0.76 0.92\" "
         "rgb2=\"0.16 0.2 0.28\" width=\"256\" height=\"256\"/>\n";
    if (opt_.ball.enabled)
      o << "    <texture name=\"ball\" type=\"cube\" builtin=\"checker\" rgb1=\"0.95 0.95 0.95\" "
           "rgb2=\"0.12 0.12 0.14\" width=\"64\" height=\"64\"/>\n"
        << "    <material name=\"ball\" texture=\"ball\" specular=\"0.3\"/>\n";
    if (opt_.floor && opt_.terrainCells > 0)
      o << "    <hfield name=\"terrain\" nrow=\"" << opt_.terrainCells << "\" ncol=\""
        << opt_.terrainCells << "\" size=\"" << num(opt_.terrainHalfSize) << " "
        << num(opt_.terrainHalfSize) << " " << num(opt_.terrainMaxHeight) << " "
        << num(opt_.terrainMaxHeight) << "\"/>\n";
    o << meshAssets_;
    o << "  </asset>\n";
    o << "  <worldbody>\n";
    // the key light from above the camera's side (−y), a little ahead: shadows fall behind and
    // to the right of the robot
    const Vec3 keyDir = Vec3(-0.3, 0.6, -1.0).normalized();
    o << "    <light name=\"sun\" directional=\"true\" castshadow=\"true\" pos=\""
      << vec(center_ - 4 * extent_ * keyDir) << "\" dir=\"" << vec(keyDir)
      << "\" diffuse=\"0.75 0.75 0.72\" specular=\"0.2 0.2 0.2\"/>\n";
    if (opt_.floor && opt_.terrainCells > 0) {
      // data 1/2 everywhere is the flat floor: the surface is at pos_z + d · elevation
      o << "    <geom name=\"" << escape(opt_.floorName) << "\" type=\"hfield\" hfield=\"terrain\""
        << " pos=\"0 0 " << num(floorHeight_ - 0.5 * opt_.terrainMaxHeight) << "\""
        << " material=\"grid\" contype=\"1\" conaffinity=\"0\" condim=\"3\"" << contactAttributes()
        << "/>\n";
    } else if (opt_.floor) {
      o << "    <geom name=\"" << escape(opt_.floorName) << "\" type=\"plane\"";
      if (floorHeight_ != 0.0) o << " pos=\"0 0 " << num(floorHeight_) << "\"";
      o << " size=\"0 0 0.05\" material=\"grid\" contype=\"1\" "
           "conaffinity=\"0\" condim=\"3\""
        << contactAttributes() << "/>\n";
    }
    if (!model_.floatingBase) writeCamera("    ", "fixed");
    writeRootBody();
    if (opt_.ball.enabled) writeBall();
    o << "  </worldbody>\n";
    writeTendons();
    if (opt_.actuators) writeActuators();
    o << "</mujoco>\n";
    return o.str();
  }

 private:
  // The body index whose MuJoCo body carries native body i (−1: the root body).
  int firstBody() const { return model_.floatingBase ? 6 : 0; }
  // A massless body with one child: MuJoCo rejects massless moving bodies, so its joint moves
  // into the child's MuJoCo body (several joints in one body compose in order).
  bool merged(int i) const {
    return model_.inertia[i].mass == 0.0 && model_.inertia[i].inertiaCom.isZero(0.0) &&
           model_.children[i].size() == 1;
  }

  void check() {
    if (!(opt_.timestep > 0.0) || !std::isfinite(opt_.timestep)) fail("timestep must be > 0");
    if (opt_.offscreenWidth <= 0 || opt_.offscreenHeight <= 0) fail("offscreen size must be > 0");
    if (model_.floatingBase) {
      // The six virtual bodies of model.hpp: a chain from the world, identity placements,
      // zero inertia, the root link on the last one.
      if (model_.nbodies < 6) fail("floating base with fewer than six bodies");
      for (int k = 0; k < 6; ++k) {
        if (model_.parent[k] != k - 1 || model_.jointPlacement[k].p != Vec3::Zero() ||
            !isIdentity(model_.jointPlacement[k].R))
          fail("floating-base body '" + model_.bodyName[k] + "' is not a virtual chain body");
        if (k < 5 && (model_.inertia[k].mass != 0.0 || !model_.inertia[k].inertiaCom.isZero(0.0)))
          fail("virtual floating-base body '" + model_.bodyName[k] + "' has mass");
        if (k < 5 && model_.children[k].size() != 1)
          fail("virtual floating-base body '" + model_.bodyName[k] + "' has other children");
      }
    }
    const auto onMergedBody = [&](const std::string& frame) {
      const int b = model_.frames[model_.frameIndex(frame)].body;
      return b >= 0 && merged(b);
    };
    std::set<std::string> sphereFrames;
    for (const ContactSphere& s : opt_.contactSpheres) {
      if (model_.frameIndex(s.frame) < 0) fail("contact sphere on unknown frame '" + s.frame + "'");
      if (onMergedBody(s.frame))
        fail("contact sphere on frame '" + s.frame + "' of a massless body");
      if (!sphereFrames.insert(s.frame).second)
        fail("two contact spheres on frame '" + s.frame + "'");
      const double r = s.radius > 0.0 ? s.radius : opt_.contactRadius;
      if (!(r > 0.0) || !std::isfinite(r))
        fail("contact sphere radius on '" + s.frame + "' must be > 0");
    }
    std::set<std::string> boxFrames;
    for (const ContactBox& b : opt_.contactBoxes) {
      if (model_.frameIndex(b.frame) < 0) fail("contact box on unknown frame '" + b.frame + "'");
      if (onMergedBody(b.frame)) fail("contact box on frame '" + b.frame + "' of a massless body");
      if (!boxFrames.insert(b.frame).second) fail("two contact boxes on frame '" + b.frame + "'");
      if (!(b.halfSize.minCoeff() > 0.0) || !b.halfSize.allFinite())
        fail("contact box on '" + b.frame + "' needs positive half sizes");
    }
    std::set<std::string> geomNames;
    for (const auto& f : sphereFrames) geomNames.insert(f);
    for (const auto& f : boxFrames) geomNames.insert(sphereFrames.count(f) ? f + "_sole" : f);
    // the URDF shapes' geoms: "LINK/visualK" and "LINK/collisionK", K counting within the link
    const auto shapeNames = [&](const std::vector<LinkShape>& shapes, const char* kind) {
      std::vector<std::string> names;
      std::map<std::string, int> count;
      for (const LinkShape& shape : shapes) {
        names.push_back(shape.link + "/" + kind + std::to_string(count[shape.link]++));
        if (geomNames.count(names.back()))
          fail("geom name '" + names.back() + "' of a URDF shape collides with a contact geom");
      }
      return names;
    };
    visualNames_ = shapeNames(model_.visuals, "visual");
    collisionNames_ = shapeNames(model_.collisions, "collision");
    if (opt_.floor && geomNames.count(opt_.floorName))
      fail("floor name '" + opt_.floorName + "' collides with a contact geom");
    std::set<std::string> tendonNames;
    for (const TendonPath& t : opt_.tendons) {
      if (t.name.empty()) fail("a drawn tendon has no name");
      if (!tendonNames.insert(t.name).second) fail("two drawn tendons named '" + t.name + "'");
      if (t.points.size() < 2) fail("tendon '" + t.name + "' needs at least two points");
      if (!(t.width > 0.0) || !std::isfinite(t.width))
        fail("tendon '" + t.name + "': width must be > 0");
      if (!t.rgba.allFinite() || t.rgba.minCoeff() < 0.0 || t.rgba.maxCoeff() > 1.0)
        fail("tendon '" + t.name + "': colour outside [0, 1]");
      for (const TendonPoint& p : t.points) {
        if (model_.frameIndex(p.frame) < 0)
          fail("tendon '" + t.name + "' on unknown frame '" + p.frame + "'");
        if (onMergedBody(p.frame))
          fail("tendon '" + t.name + "' on frame '" + p.frame + "' of a massless body");
        if (!p.point.allFinite()) fail("tendon '" + t.name + "': point not finite");
      }
    }
    if (opt_.ball.enabled) {
      const BallOptions& b = opt_.ball;
      if (!(b.radius > 0.0) || !std::isfinite(b.radius)) fail("ball radius must be > 0");
      if (!(b.mass > 0.0) || !std::isfinite(b.mass)) fail("ball mass must be > 0");
      if (!b.position.allFinite()) fail("ball position not finite");
      if (!(b.solref[0] > 0.0) || !(b.solref[1] > 0.0) || !b.solref.allFinite())
        fail("ball solref must be two positive numbers");
      const int f = model_.frameIndex(b.striker);
      if (f < 0) fail("ball striker: unknown frame '" + b.striker + "'");
      if (onMergedBody(b.striker)) fail("ball striker '" + b.striker + "' is on a massless body");
      if (strikerShapes(model_, b.striker).empty())
        fail("ball striker '" + b.striker +
             "' has no <collision> or <visual> shape to strike with");
      for (const LinkShape* shape : strikerShapes(model_, b.striker))
        if (shape->geometry.type == Geometry::Type::Mesh)
          fail("ball striker '" + b.striker +
               "': a mesh cannot strike the ball; give the link a box, cylinder or sphere "
               "<collision>");
    }
  }

  // Whether the shapes of native body b are drawn: not on a merged massless body, whose frame
  // moves relative to every MuJoCo body (as for its frames' sites).
  bool drawnOn(int b) const { return b < 0 || !merged(b); }

  // Mesh assets of the drawn visuals and collisions, one per file and scale, named mesh0, mesh1,
  // ... in the order of first use; files MuJoCo cannot read are converted (mesh_files.hpp).
  void collectMeshes() {
    const std::string folder =
        opt_.meshFolder.empty() ? detail::defaultMeshFolder() : opt_.meshFolder;
    std::map<std::string, std::string> converted;  // source → the file MuJoCo reads
    const auto add = [&](const LinkShape& shape) {
      if (shape.geometry.type != Geometry::Type::Mesh || !drawnOn(shape.body)) return;
      const std::string key = shape.geometry.meshFile + "|" + vec(shape.geometry.meshScale);
      if (meshNames_.count(key)) return;
      auto file = converted.find(shape.geometry.meshFile);
      if (file == converted.end()) {
        try {
          file = converted
                     .emplace(shape.geometry.meshFile,
                              detail::mujocoMeshFile(shape.geometry.meshFile, folder))
                     .first;
        } catch (const std::invalid_argument& e) {
          fail("link '" + shape.link + "': " + e.what());
        }
      }
      const std::string name = "mesh" + std::to_string(meshNames_.size());
      meshNames_[key] = name;
      meshAssets_ += "    <mesh name=\"" + name + "\" file=\"" + escape(file->second) + "\"";
      if (shape.geometry.meshScale != Vec3::Ones())
        meshAssets_ += " scale=\"" + vec(shape.geometry.meshScale) + "\"";
      meshAssets_ += "/>\n";
    };
    if (opt_.visualGeoms)
      for (const LinkShape& shape : model_.visuals) add(shape);
    if (opt_.collisionGeoms)
      for (const LinkShape& shape : model_.collisions) add(shape);
  }

  // A non-colliding, massless geom of a URDF <visual> or <collision> on its body.
  std::string shapeGeom(const LinkShape& shape, const std::string& name,
                        const Eigen::Vector4d& rgba, int group,
                        const std::string& contact = " contype=\"0\" conaffinity=\"0\"") const {
    const Geometry& g = shape.geometry;
    std::string out = "<geom name=\"" + escape(name) + "\" type=\"";
    switch (g.type) {
      case Geometry::Type::Box:
        out += "box\" size=\"" + vec(0.5 * g.boxSize) + "\"";
        break;
      case Geometry::Type::Cylinder:
        out += "cylinder\" size=\"" + num(g.radius) + " " + num(0.5 * g.length) + "\"";
        break;
      case Geometry::Type::Sphere:
        out += "sphere\" size=\"" + num(g.radius) + "\"";
        break;
      case Geometry::Type::Mesh:
        out += "mesh\" mesh=\"" + meshNames_.at(g.meshFile + "|" + vec(g.meshScale)) + "\"";
        break;
    }
    if (!rgba.allFinite() || rgba.minCoeff() < 0.0 || rgba.maxCoeff() > 1.0)
      fail("link '" + shape.link + "': colour outside [0, 1]");
    return out + poseAttributes(shape.placement) + " rgba=\"" + num(rgba[0]) + " " + num(rgba[1]) +
           " " + num(rgba[2]) + " " + num(rgba[3]) + "\" group=\"" + std::to_string(group) + "\"" +
           contact + "/>";
  }

  bool hasVisual(int b) const {
    return std::any_of(model_.visuals.begin(), model_.visuals.end(),
                       [&](const LinkShape& s) { return s.body == b; });
  }

  // Bounding sphere of the body origins and frames at q = 0, for camera, light and geom sizes.
  void computeExtent() {
    Data data(model_);
    forwardKinematics(model_, data, VecX::Zero(model_.nq));
    updateFramePlacements(model_, data);
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    auto grow = [&](const Vec3& p) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    };
    for (const SE3& M : data.oMi) grow(M.p);
    for (const SE3& M : data.oMf) grow(M.p);
    center_ = 0.5 * (lo + hi);
    extent_ = std::max(0.1, 0.5 * (hi - lo).norm());
    radius_ = opt_.visualRadius > 0.0 ? opt_.visualRadius : 0.015 * extent_;
    // a fixed-base model may hang below z = 0 (e.g. a leg from its pelvis): floor beneath it,
    // and beneath the drawn primitive visuals (their bounding spheres; meshes are not read here)
    double lowest = lo.z();
    if (opt_.visualGeoms) {
      for (const LinkShape& v : model_.visuals) {
        const Geometry& g = v.geometry;
        const double r = g.type == Geometry::Type::Box        ? 0.5 * g.boxSize.norm()
                         : g.type == Geometry::Type::Cylinder ? std::hypot(g.radius, 0.5 * g.length)
                         : g.type == Geometry::Type::Sphere   ? g.radius
                                                              : 0.0;
        const SE3 M = v.body < 0 ? v.placement : data.oMi[v.body] * v.placement;
        lowest = std::min(lowest, M.p.z() - r);
      }
    }
    floorHeight_ = std::isfinite(opt_.floorHeight) ? opt_.floorHeight
                   : model_.floatingBase           ? 0.0
                                                   : std::min(0.0, lowest - 0.05 * extent_);
  }

  std::string contactAttributes() const {
    return " friction=\"" + vec(opt_.friction) + "\" solref=\"" + num(opt_.solref[0]) + " " +
           num(opt_.solref[1]) + "\" solimp=\"" + num(opt_.solimp[0]) + " " + num(opt_.solimp[1]) +
           " " + num(opt_.solimp[2]) + " " + num(opt_.solimp[3]) + " " + num(opt_.solimp[4]) + "\"";
  }

  void writeCamera(const std::string& indent, const char* mode) {
    // From −y (the robot's left), slightly above, looking at the model's centre.
    const Vec3 pos = center_ + Vec3(0.0, -3.0 * extent_, extent_);
    out_ << indent << "<camera name=\"track\" mode=\"" << mode << "\" pos=\"" << vec(pos)
         << "\" xyaxes=\"1 0 0 0 1 3\"/>\n";
  }

  // Joint of native body i; bodyMjoint: pose of body i's frame in the MuJoCo body's frame (q = 0).
  void writeJoint(const std::string& indent, int i, const SE3& bodyMjoint = SE3()) {
    const bool hinge = model_.jointType[i] == JointType::Revolute;
    out_ << indent << "<joint name=\"" << escape(model_.jointName[i]) << "\" type=\""
         << (hinge ? "hinge" : "slide") << "\"";
    if (!bodyMjoint.p.isZero(0.0)) out_ << " pos=\"" << vec(bodyMjoint.p) << "\"";
    out_ << " axis=\"" << vec(bodyMjoint.R * model_.axis[i]) << "\"";
    const double lo = model_.lowerLimit[i], hi = model_.upperLimit[i];
    if (std::isfinite(lo) || std::isfinite(hi)) {
      // MuJoCo needs both sides; an open side gets a bound the joint can never reach.
      constexpr double kOpen = 1e10;
      out_ << " limited=\"true\" range=\"" << num(std::isfinite(lo) ? lo : -kOpen) << " "
           << num(std::isfinite(hi) ? hi : kOpen) << "\"";
    } else {
      out_ << " limited=\"false\"";
    }
    // MuJoCo's damping is the same viscous −d v; its frictionloss is dry friction of at most f
    // solved as a constraint, where the native model has the smooth −f tanh(v / v_s).
    if (model_.damping[i] != 0.0) out_ << " damping=\"" << num(model_.damping[i]) << "\"";
    if (model_.coulombFriction[i] != 0.0)
      out_ << " frictionloss=\"" << num(model_.coulombFriction[i]) << "\"";
    // the drive's reflected rotor inertia J_r G², added to M_ii by both engines
    if (model_.armature[i] != 0.0) out_ << " armature=\"" << num(model_.armature[i]) << "\"";
    out_ << "/>\n";
  }

  // Frames (sites), contact geoms and visual geoms of the MuJoCo body for native body b
  // (−1: the root body).
  void writeAttachments(const std::string& indent, int b) {
    const std::string visualClass =
        opt_.linkCollision ? " contype=\"0\" conaffinity=\"1\" condim=\"3\"" + contactAttributes()
                           : std::string(" contype=\"0\" conaffinity=\"0\"");
    const int colorIndex = b < 0 ? 0 : b - firstBody() + 1;
    const char* color = kPalette[colorIndex % (sizeof(kPalette) / sizeof(kPalette[0]))];
    if (opt_.visualGeoms) {
      std::vector<Vec3> ends;
      for (int c = 0; c < model_.nbodies; ++c) {
        if (model_.parent[c] == b) ends.push_back(model_.jointPlacement[c].p);
      }
      for (const Frame& f : model_.frames) {
        if (attachedTo(f) == b && f.isLink) ends.push_back(f.placement.p);
      }
      // a body with URDF visuals is drawn as them, else a body with mass as its inertia box; the
      // joint sphere and the capsules to its children and frames then only collide (group 3, not
      // drawn), and they are drawn for massless links without visuals
      const bool visuals = hasVisual(b);
      const std::string box =
          b >= 0 && !visuals ? inertiaBoxAttributes(model_.inertia[b]) : std::string();
      const char* capsuleGroup = box.empty() && !visuals ? "1" : "3";
      out_ << indent << "<geom type=\"sphere\" size=\"" << num(1.6 * radius_) << "\" rgba=\""
           << color << "\" group=\"" << (visuals ? "3" : "1") << "\"" << visualClass << "/>\n";
      for (size_t k = 0; k < model_.visuals.size(); ++k) {
        const LinkShape& shape = model_.visuals[k];
        if (shape.body == b)
          out_ << indent << shapeGeom(shape, visualNames_[k], shape.rgba, 1) << "\n";
      }
      if (!box.empty())
        out_ << indent << "<geom type=\"box\" " << box << " rgba=\"" << color
             << "\" group=\"1\" contype=\"0\" conaffinity=\"0\"/>\n";
      std::vector<Vec3> drawn;
      for (const Vec3& e : ends) {
        if (e.norm() < 1e-6) continue;
        if (std::any_of(drawn.begin(), drawn.end(), [&](const Vec3& d) { return d == e; }))
          continue;
        drawn.push_back(e);
        out_ << indent << "<geom type=\"capsule\" fromto=\"0 0 0 " << vec(e) << "\" size=\""
             << num(radius_) << "\" rgba=\"" << color << "\" group=\"" << capsuleGroup << "\""
             << visualClass << "/>\n";
      }
    }
    if (opt_.collisionGeoms) {
      for (size_t k = 0; k < model_.collisions.size(); ++k) {
        const LinkShape& shape = model_.collisions[k];
        if (shape.body == b)
          out_ << indent << shapeGeom(shape, collisionNames_[k], opt_.collisionRgba, 2) << "\n";
      }
    }
    for (const TendonPath& t : opt_.tendons) {
      for (size_t k = 0; k < t.points.size(); ++k) {
        const Frame& f = model_.frames[model_.frameIndex(t.points[k].frame)];
        if (attachedTo(f) != b) continue;
        out_ << indent << "<site name=\"" << escape(tendonSite(t, k)) << "\" pos=\""
             << vec(f.placement.actPoint(t.points[k].point)) << "\" size=\"" << num(t.width)
             << "\" group=\"3\"/>\n";
      }
    }
    if (opt_.ball.enabled) {
      const Frame& f = model_.frames[model_.frameIndex(opt_.ball.striker)];
      if (attachedTo(f) == b) {
        int k = 0;
        for (const LinkShape* shape : strikerShapes(model_, opt_.ball.striker))
          out_ << indent
               << shapeGeom(*shape, "ball_striker/" + std::to_string(k++), shape->rgba, 4,
                            " contype=\"2\" conaffinity=\"2\" condim=\"3\"" + ballContact())
               << "\n";
      }
    }
    for (size_t k = 0; k < model_.frames.size(); ++k) {
      const Frame& f = model_.frames[k];
      if (attachedTo(f) != b) continue;
      out_ << indent << "<site name=\"" << escape(f.name) << "\"" << poseAttributes(f.placement)
           << " size=\"" << num(0.5 * radius_) << "\" group=\"3\"/>\n";
      for (const ContactSphere& s : opt_.contactSpheres) {
        if (s.frame != f.name) continue;
        const double r = s.radius > 0.0 ? s.radius : opt_.contactRadius;
        out_ << indent << "<geom name=\"" << escape(f.name) << "\" type=\"sphere\" size=\""
             << num(r) << "\"";
        if (!f.placement.p.isZero(0.0)) out_ << " pos=\"" << vec(f.placement.p) << "\"";
        out_ << " contype=\"0\" conaffinity=\"1\" condim=\"3\"" << contactAttributes()
             << " rgba=\"0.9 0.9 0.9 1\"/>\n";
      }
      for (const ContactBox& box : opt_.contactBoxes) {
        if (box.frame != f.name) continue;
        const bool hasSphere =
            std::any_of(opt_.contactSpheres.begin(), opt_.contactSpheres.end(),
                        [&](const ContactSphere& s) { return s.frame == f.name; });
        out_ << indent << "<geom name=\"" << escape(hasSphere ? f.name + "_sole" : f.name)
             << "\" type=\"box\" size=\"" << vec(box.halfSize) << "\""
             << poseAttributes(f.placement * box.placement)
             << " contype=\"0\" conaffinity=\"1\" condim=\"3\"" << contactAttributes()
             << " rgba=\"0.9 0.9 0.9 1\"/>\n";
      }
    }
  }

  // The MuJoCo body a frame lives on, in writeAttachments' numbering.
  // (−2: a merged massless body, whose frames move relative to any MuJoCo body: no site.)
  int attachedTo(const Frame& f) const {
    if (f.body >= 0 && merged(f.body)) return -2;
    return f.body;
  }

  static std::string tendonSite(const TendonPath& t, size_t k) {
    return "tendon:" + t.name + ":" + std::to_string(k);
  }

  std::string ballContact() const {
    return " friction=\"" + vec(opt_.friction) + "\" solref=\"" + num(opt_.ball.solref[0]) + " " +
           num(opt_.ball.solref[1]) + "\"";
  }

  // The ball on its tee (BallOptions).
  void writeBall() {
    const BallOptions& b = opt_.ball;
    const double bottom = b.position.z() - b.radius;
    if (opt_.floor && bottom < floorHeight_ - 1e-9)
      fail("the ball (centre z = " + num(b.position.z()) + ", radius " + num(b.radius) +
           ") reaches below the floor (z = " + num(floorHeight_) + ")");
    if (opt_.floor && bottom > floorHeight_ + 1e-3) {
      const double r = std::min(0.015, 0.2 * b.radius);
      out_ << "    <geom name=\"ball_tee\" type=\"cylinder\" fromto=\"" << num(b.position.x())
           << " " << num(b.position.y()) << " " << num(floorHeight_) << " " << num(b.position.x())
           << " " << num(b.position.y()) << " " << num(bottom) << "\" size=\"" << num(r)
           << "\" rgba=\"0.85 0.55 0.2 1\" contype=\"1\" conaffinity=\"0\" condim=\"3\""
           << contactAttributes() << "/>\n";
    }
    const double I = 2.0 / 3.0 * b.mass * b.radius * b.radius;
    out_ << "    <body name=\"" << kBallBody << "\" pos=\"" << vec(b.position) << "\">\n"
         << "      <freejoint name=\"" << kBallBody << "\"/>\n"
         << "      <inertial pos=\"0 0 0\" mass=\"" << num(b.mass) << "\" diaginertia=\"" << num(I)
         << " " << num(I) << " " << num(I) << "\"/>\n"
         << "      <geom name=\"ball\" type=\"sphere\" size=\"" << num(b.radius)
         << "\" material=\"ball\" contype=\"2\" conaffinity=\"3\" condim=\"3\"" << ballContact()
         << "/>\n"
         << "    </body>\n";
  }

  void writeTendons() {
    if (opt_.tendons.empty()) return;
    out_ << "  <tendon>\n";
    for (const TendonPath& t : opt_.tendons) {
      out_ << "    <spatial name=\"" << escape(t.name) << "\" width=\"" << num(t.width)
           << "\" rgba=\"" << num(t.rgba[0]) << " " << num(t.rgba[1]) << " " << num(t.rgba[2])
           << " " << num(t.rgba[3]) << "\">\n";
      for (size_t k = 0; k < t.points.size(); ++k)
        out_ << "      <site site=\"" << escape(tendonSite(t, k)) << "\"/>\n";
      out_ << "    </spatial>\n";
    }
    out_ << "  </tendon>\n";
  }

  void writeRootBody() {
    const std::string indent = "    ";
    if (model_.floatingBase) {
      // the virtual bodies are massless with one child: they merge into the root link's body
      writeBody(indent, 0);
      return;
    }
    out_ << indent << "<body name=\"" << escape(model_.rootLink) << "\">\n";
    const std::string inner = indent + "  ";
    const std::string in = inertial(model_.rootInertia, model_.rootLink);
    if (!in.empty()) out_ << inner << in << "\n";
    writeAttachments(inner, -1);
    for (int c = 0; c < model_.nbodies; ++c) {
      if (model_.parent[c] < 0) writeBody(inner, c);
    }
    out_ << indent << "</body>\n";
  }

  void writeBody(const std::string& indent, int head) {
    // the chain of merged massless bodies from `head` down to the body i that carries them
    std::vector<int> chain{head};
    SE3 placement = model_.jointPlacement[head];
    while (merged(chain.back())) {
      if (chain.size() == 6)  // MuJoCo allows at most six dofs per body
        fail("massless body '" + model_.bodyName[chain.back()] +
             "' cannot merge into its child: more than six joints in one MuJoCo body (give it "
             "mass)");
      chain.push_back(model_.children[chain.back()][0]);
      placement = placement * model_.jointPlacement[chain.back()];
    }
    const int i = chain.back();
    out_ << indent << "<body name=\"" << escape(model_.bodyName[i]) << "\""
         << poseAttributes(placement) << ">\n";
    const std::string inner = indent + "  ";
    const std::string in = inertial(model_.inertia[i], model_.bodyName[i]);
    if (!in.empty()) out_ << inner << in << "\n";
    SE3 iMk;  // pose of chain body k's frame in body i's frame at q = 0
    std::vector<SE3> poses(chain.size());
    for (size_t k = chain.size(); k-- > 0;) {
      poses[k] = iMk;
      iMk = iMk * model_.jointPlacement[chain[k]].inverse();
    }
    for (size_t k = 0; k < chain.size(); ++k) writeJoint(inner, chain[k], poses[k]);
    if (model_.floatingBase && head == 0) writeCamera(inner, "trackcom");
    writeAttachments(inner, i);
    for (int c : model_.children[i]) writeBody(inner, c);
    out_ << indent << "</body>\n";
  }

  void writeActuators() {
    std::ostringstream body;
    for (int i = 0; i < model_.nbodies; ++i) {
      if (!model_.actuated[i]) continue;
      body << "    <motor name=\"" << escape(model_.jointName[i]) << "\" joint=\""
           << escape(model_.jointName[i]) << "\" gear=\"1\"";
      const bool given = !opt_.ctrlLower.empty();
      const double lo = given ? opt_.ctrlLower[i] : -model_.effortLimit[i];
      const double hi = given ? opt_.ctrlUpper[i] : model_.effortLimit[i];
      if (std::isfinite(lo) || std::isfinite(hi)) {
        // MuJoCo needs both sides: an open side gets a bound no controller reaches
        constexpr double kOpen = 1e10;
        body << " ctrllimited=\"true\" ctrlrange=\"" << num(std::isfinite(lo) ? lo : -kOpen) << " "
             << num(std::isfinite(hi) ? hi : kOpen) << "\"";
      } else {
        body << " ctrllimited=\"false\"";
      }
      body << "/>\n";
    }
    if (!body.str().empty()) out_ << "  <actuator>\n" << body.str() << "  </actuator>\n";
  }

  const Model& model_;
  const MjcfOptions& opt_;
  std::ostringstream out_;
  Vec3 center_ = Vec3::Zero();
  double extent_ = 1.0;
  double radius_ = 0.01;
  double floorHeight_ = 0.0;
  std::map<std::string, std::string> meshNames_;           // "file|scale" → mesh asset name
  std::string meshAssets_;                                 // their <mesh> elements
  std::vector<std::string> visualNames_, collisionNames_;  // geom names of model_.visuals, ...
};

}  // namespace

std::vector<const LinkShape*> strikerShapes(const Model& model, const std::string& striker) {
  std::vector<const LinkShape*> out;
  for (const auto* shapes : {&model.collisions, &model.visuals}) {
    for (const LinkShape& s : *shapes)
      if (s.link == striker) out.push_back(&s);
    if (!out.empty()) break;
  }
  return out;
}

std::string exportMjcf(const Model& model, const MjcfOptions& options) {
  const auto nv = static_cast<size_t>(model.nv);
  if ((!options.ctrlLower.empty() || !options.ctrlUpper.empty()) &&
      (options.ctrlLower.size() != nv || options.ctrlUpper.size() != nv))
    throw std::invalid_argument("MJCF export: ctrlLower and ctrlUpper must have dim nv");
  return Writer(model, options).run();
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  colloco::writeFileAtomically(path, content);
}

void writeMjcf(const std::string& path, const Model& model, const MjcfOptions& options) {
  writeFileAtomically(path, exportMjcf(model, options));
}

}  // namespace colloco::mj
