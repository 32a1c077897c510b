// Reading a muscle file (YAML).
#include <cmath>

#include "colloco/muscle/muscle.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace colloco {

namespace {

int jointOf(const Model& model, const YamlNode& node, const std::string& name) {
  const int j = model.jointIndex(name);
  if (j < 0) node.fail("unknown joint '" + name + "' in model " + model.name);
  return j;
}

MomentArm readArm(const Model& model, const YamlNode& node, const std::string& jointName) {
  node.expectKeys({"arm", "arm_max", "arm_min", "at_max", "at_min", "sign", "reference"});
  MomentArm a;
  a.joint = jointOf(model, node, jointName);
  a.sign = node.number("sign", 1.0);
  if (a.sign != 1.0 && a.sign != -1.0) node.at("sign").fail("expected 1 or -1");
  a.qRef = node.number("reference", 0.0);
  if (node.has("arm")) {
    a.rMax = a.rMin = node.number("arm");
    if (!(a.rMax > 0)) node.at("arm").fail("expected a positive moment arm [m]");
  } else {
    a.rMax = node.number("arm_max");
    a.rMin = node.number("arm_min");
    a.qAtMax = node.number("at_max");
    a.qAtMin = node.number("at_min");
    if (!(a.rMax > 0 && a.rMin > 0 && a.rMin <= a.rMax)) {
      node.fail("expected 0 < arm_min <= arm_max [m]");
    }
    if (a.qAtMin == a.qAtMax) node.fail("at_min and at_max must differ");
  }
  a.cacheConstants();
  return a;
}

// A drawn path: a sequence of at least two {frame, point: [x, y, z]}.
std::vector<MusclePathPoint> readPath(const Model& model, const YamlNode& node) {
  if (!node.isSequence())
    node.fail("expected a list of points {frame: <link or frame>, point: [x, y, z]}");
  std::vector<MusclePathPoint> path;
  for (const YamlNode& e : node.elements()) {
    if (!e.isMap()) e.fail("expected {frame: <link or frame>, point: [x, y, z]}");
    e.expectKeys({"frame", "point"});
    MusclePathPoint pp;
    pp.frame = e.string("frame");
    if (model.frameIndex(pp.frame) < 0)
      e.at("frame").fail("unknown frame '" + pp.frame + "' in model " + model.name);
    const std::vector<double> x = e.at("point").asNumbers();
    if (x.size() != 3 || !std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      e.at("point").fail("expected three finite coordinates [m]");
    pp.point = Vec3(x[0], x[1], x[2]);
    path.push_back(pp);
  }
  if (path.size() < 2) node.fail("a path needs at least two points (origin and insertion)");
  return path;
}

MuscleModel musclesOf(const YamlNode& root, const std::string& path, const Model& model) {
  root.expectKeys({"activation", "tension_length", "muscles", "passive_torques"});
  MuscleModel mm;
  mm.nv = model.nv;
  mm.sourceFile = path;
  if (root.has("activation")) {
    const YamlNode a = root.at("activation");
    a.expectKeys({"b1", "b2", "b3"});
    mm.b1 = a.number("b1", mm.b1);
    mm.b2 = a.number("b2", mm.b2);
    mm.b3 = a.number("b3", mm.b3);
  }
  if (root.has("tension_length")) {
    const YamlNode t = root.at("tension_length");
    t.expectKeys({"c1", "c2"});
    mm.c1 = t.number("c1", mm.c1);
    mm.c2 = t.number("c2", mm.c2);
  }
  const YamlNode muscles = root.at("muscles");
  for (const std::string& name : muscles.keys()) {
    const YamlNode m = muscles.at(name);
    m.expectKeys({"max_isometric_force", "optimal_fibre_length", "max_contraction_velocity",
                  "force_velocity", "fibre_fraction", "moment_arms", "path"});
    MuscleParameters p;
    p.name = name;
    p.maxIsometricForce = m.number("max_isometric_force");
    p.optimalLength = m.number("optimal_fibre_length");
    p.maxVelocity = m.number("max_contraction_velocity");
    p.fibreFraction = m.number("fibre_fraction", 1.0);
    if (!(p.maxIsometricForce > 0))
      m.at("max_isometric_force").fail("expected a positive force [N]");
    if (!(p.optimalLength > 0)) m.at("optimal_fibre_length").fail("expected a positive length [m]");
    if (!(p.maxVelocity < 0)) {
      m.at("max_contraction_velocity").fail("expected a negative velocity [m/s] (contraction)");
    }
    if (!(p.fibreFraction > 0 && p.fibreFraction <= 1)) {
      m.at("fibre_fraction").fail("expected a fraction in (0, 1]");
    }
    if (m.has("force_velocity")) {
      const YamlNode fv = m.at("force_velocity");
      fv.expectKeys({"c3", "c4"});
      p.c3 = fv.number("c3", p.c3);
      p.c4 = fv.number("c4", p.c4);
      if (!(p.c3 > 0 && p.c4 > 0)) fv.fail("expected positive c3 and c4");
    }
    const YamlNode arms = m.at("moment_arms");
    for (const std::string& joint : arms.keys())
      p.arms.push_back(readArm(model, arms.at(joint), joint));
    if (p.arms.empty()) arms.fail("a muscle needs at least one moment arm");
    if (m.has("path")) p.path = readPath(model, m.at("path"));
    mm.muscles.push_back(p);
  }
  if (mm.muscles.empty()) muscles.fail("expected at least one muscle");
  if (root.has("passive_torques")) {
    const YamlNode passive = root.at("passive_torques");
    for (const std::string& joint : passive.keys()) {
      const YamlNode n = passive.at(joint);
      n.expectKeys({"k1", "k2", "lower", "k3", "k4", "upper", "damping"});
      PassiveTorque pt;
      pt.joint = jointOf(model, n, joint);
      pt.k1 = n.number("k1", 0.0);
      pt.k2 = n.number("k2", 0.0);
      pt.qLow = n.number("lower", 0.0);
      pt.k3 = n.number("k3", 0.0);
      pt.k4 = n.number("k4", 0.0);
      pt.qUp = n.number("upper", 0.0);
      pt.damping = n.number("damping", 0.0);
      mm.passive.push_back(pt);
    }
  }
  return mm;
}

}  // namespace

MuscleModel loadMuscles(const std::string& path, const Model& model) {
  return musclesOf(YamlNode::load(path), path, model);
}

MuscleModel parseMuscles(const std::string& text, const std::string& file, const Model& model) {
  return musclesOf(YamlNode::parse(text, file), file, model);
}

}  // namespace colloco
