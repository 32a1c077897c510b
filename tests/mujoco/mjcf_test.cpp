// The exported MJCF against the native model: same dynamics to round-off, and a usable scene.
#include "colloco/mujoco/mjcf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <filesystem>
#include <random>

#include <unistd.h>

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/mujoco/handle.hpp"
#include "support/mujoco_reference.hpp"
#include "support/random_tree.hpp"

namespace colloco {
namespace {

// 1e-9 relative (max-norm, relative to max(1, |reference|)), the bar: both engines are
// exact in exact arithmetic and read the same numbers, so only round-off separates them.
constexpr double kTolerance = 1e-9;

struct Worst {
  double M = 0, bias = 0, acc = 0, cond = 0;
  void add(const Worst& w) {
    cond = std::max(cond, w.cond);
    M = std::max(M, w.M);
    bias = std::max(bias, w.bias);
    acc = std::max(acc, w.acc);
  }
};

Worst compareWithExport(const Model& model, std::mt19937& rng, int states) {
  test::MujocoReference ref(model, mj::loadXmlString(mj::exportMjcf(model), "export.xml"));
  Data data(model);
  Worst w;
  for (int s = 0; s < states; ++s) {
    VecX q = test::randomVector(rng, model.nv, -2.5, 2.5);
    // Away from the Euler-angle singularity (pitch = ±π/2, where yaw and roll align and M is
    // singular): near it qacc is ill-conditioned and two correct solvers differ by cond(M)·ε.
    if (model.floatingBase) q[4] = test::randomVector(rng, 1, -1.2, 1.2)[0];
    const VecX v = test::randomVector(rng, model.nv, -3, 3);
    const VecX tau = test::randomVector(rng, model.nv, -10, 10);
    ref.evaluate(q, v, tau);
    crba(model, data, q);
    w.cond = std::max(w.cond, 1.0 / data.M.ldlt().rcond());
    w.M = std::max(w.M, test::relativeError(data.M, ref.massMatrix()));
    w.bias = std::max(w.bias, test::relativeError(nonLinearEffects(model, data, q, v), ref.bias()));
    w.acc = std::max(w.acc, test::relativeError(aba(model, data, q, v, tau), ref.qacc()));
  }
  EXPECT_LT(w.M, kTolerance) << model.name << (model.floatingBase ? " floating" : " fixed");
  EXPECT_LT(w.bias, kTolerance) << model.name << (model.floatingBase ? " floating" : " fixed");
  EXPECT_LT(w.acc, kTolerance) << model.name << (model.floatingBase ? " floating" : " fixed");
  return w;
}

void record(const char* key, const Worst& w) {
  ::testing::Test::RecordProperty(std::string(key) + "_M", std::to_string(w.M));
  ::testing::Test::RecordProperty(std::string(key) + "_bias", std::to_string(w.bias));
  ::testing::Test::RecordProperty(std::string(key) + "_acc", std::to_string(w.acc));
  std::printf("%s worst relative error: M %.3g, bias %.3g, qacc %.3g (max cond(M) %.3g)\n", key,
              w.M, w.bias, w.acc, w.cond);
}

TEST(MjcfExport, RandomTreesMatchNativeDynamics) {
  std::mt19937 rng(7);
  Worst worst;
  for (int t = 0; t < 24; ++t) {
    test::RandomTreeOptions opt;
    opt.links = 2 + t % 28;
    const std::string urdf = test::randomTreeUrdf(rng, opt, "tree" + std::to_string(t));
    for (bool floating : {false, true}) {
      UrdfOptions uo;
      uo.floatingBase = floating;
      const Model model = loadUrdfString(urdf, uo);
      SCOPED_TRACE("tree " + std::to_string(t) + (floating ? " floating" : " fixed"));
      worst.add(compareWithExport(model, rng, 100));
    }
  }
  record("random_trees", worst);
}

// Drives on: armature (reflected rotor inertia) and viscous damping on every actuated joint. The
// native M includes the armature, MuJoCo's qM its dof_armature; q̈ = M⁻¹ (τ + τ_damping − b) in
// both. Coulomb friction is left out here: MuJoCo solves frictionloss as a constraint, the plan
// smooths it (tests/mujoco/passive_mujoco_test.cpp checks its export and sign).
TEST(MjcfExport, DrivesWithArmatureAndDampingMatch) {
  std::mt19937 rng(11);
  Worst worst;
  for (int t = 0; t < 16; ++t) {
    test::RandomTreeOptions opt;
    opt.links = 2 + (t * 5) % 28;
    UrdfOptions uo;
    uo.floatingBase = t % 2 == 1;
    Model model = loadUrdfString(test::randomTreeUrdf(rng, opt, "driven"), uo);
    for (int i = 0; i < model.nv; ++i) {
      if (!model.actuated[i]) continue;
      model.armature[i] = test::randomVector(rng, 1, 0.001, 0.1)[0];
      model.damping[i] = test::randomVector(rng, 1, 0.0, 0.5)[0];
    }
    SCOPED_TRACE("tree " + std::to_string(t));
    test::MujocoReference ref(model, mj::loadXmlString(mj::exportMjcf(model), "driven.xml"),
                              /*passiveForces=*/true);
    Data data(model);
    Worst w;
    for (int s = 0; s < 50; ++s) {
      VecX q = test::randomVector(rng, model.nv, -2.5, 2.5);
      if (model.floatingBase) q[4] = test::randomVector(rng, 1, -1.2, 1.2)[0];
      const VecX v = test::randomVector(rng, model.nv, -3, 3);
      const VecX tau = test::randomVector(rng, model.nv, -10, 10);
      ref.evaluate(q, v, tau);
      crba(model, data, q);
      w.M = std::max(w.M, test::relativeError(data.M, ref.massMatrix()));
      w.bias =
          std::max(w.bias, test::relativeError(nonLinearEffects(model, data, q, v), ref.bias()));
      VecX total = tau;
      for (int i = 0; i < model.nv; ++i) total[i] -= model.damping[i] * v[i];
      w.acc = std::max(w.acc, test::relativeError(aba(model, data, q, v, total), ref.qacc()));
      // RNEA at MuJoCo's q̈ gives back the applied torque, armature included
      w.acc = std::max(w.acc, test::relativeError(rnea(model, data, q, v, ref.qacc()), total));
    }
    EXPECT_LT(w.M, kTolerance);
    EXPECT_LT(w.bias, kTolerance);
    EXPECT_LT(w.acc, kTolerance);
    worst.add(w);
    // the armature is what makes them agree: without it the mass matrices differ
    Model bare = model;
    std::fill(bare.armature.begin(), bare.armature.end(), 0.0);
    Data bareData(bare);
    crba(bare, bareData, VecX::Zero(bare.nv));
    ref.evaluate(VecX::Zero(bare.nv), VecX::Zero(bare.nv), VecX::Zero(bare.nv));
    EXPECT_GT(test::relativeError(bareData.M, ref.massMatrix()), 1e-4);
  }
  record("driven_trees", worst);
}

TEST(MjcfExport, ShippedModelsMatchNativeDynamics) {
  int checked = 0;
  std::mt19937 rng(11);
  Worst worst;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(COLLOCO_MODELS_DIR)) {
    if (entry.path().extension() != ".urdf") continue;
    for (bool floating : {false, true}) {
      SCOPED_TRACE(entry.path().string() + (floating ? " floating" : " fixed"));
      UrdfOptions uo;
      uo.floatingBase = floating;
      const Model model = loadUrdf(entry.path().string(), uo);
      if (floating) {
        // A massless root link on a floating base (e.g. a slider's rail) would need more than six
        // joints in one MuJoCo body; the export refuses it with a clear message.
        try {
          mj::exportMjcf(model);
        } catch (const std::invalid_argument& e) {
          std::printf("not exportable floating: %s (%s)\n", entry.path().c_str(), e.what());
          continue;
        }
      }
      worst.add(compareWithExport(model, rng, 100));
      ++checked;
    }
  }
  RecordProperty("models", checked);
  record("shipped_models", worst);
  if (checked == 0) GTEST_SKIP() << "no URDF under " << COLLOCO_MODELS_DIR;
}

TEST(MjcfExport, QuadrupedFloatingBaseMatches) {
  std::mt19937 rng(3);
  UrdfOptions uo;
  uo.floatingBase = true;
  const Model model = loadUrdfString(quadrupedTreeUrdf(), uo);
  record("quadruped", compareWithExport(model, rng, 200));
}

// Massless intermediate links (common in URDFs: a hip roll–pitch pair) are rejected by MuJoCo as
// moving bodies; the export merges their joints into the child body, which must stay exact.
TEST(MjcfExport, MasslessIntermediateLinksMatch) {
  const std::string inertia =
      "<inertial><origin xyz=\"0.05 0.02 -0.1\" rpy=\"0.3 -0.2 0.5\"/><mass value=\"1.3\"/>"
      "<inertia ixx=\"0.02\" iyy=\"0.015\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
  const auto joint = [](const std::string& name, const std::string& type, const std::string& parent,
                        const std::string& child, const std::string& xyz, const std::string& rpy,
                        const std::string& axis) {
    return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy +
           "\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-2\" upper=\"2\" effort=\"20\" velocity=\"5\"/></joint>";
  };
  const std::string urdf =
      "<robot name=\"massless\"><link name=\"base\">" + inertia + "</link>" +
      joint("roll", "revolute", "base", "m1", "0.1 -0.05 0", "0.2 0.1 -0.3", "1 0 0") +
      "<link name=\"m1\"/>" +
      joint("slide", "prismatic", "m1", "m2", "0 0.03 -0.02", "-0.4 0 0.2", "0.3 0.4 0.8") +
      "<link name=\"m2\"/>" +
      joint("pitch", "revolute", "m2", "thigh", "0.02 0 -0.05", "0 0.5 0", "0 1 0") +
      "<link name=\"thigh\">" + inertia + "</link>" +
      joint("knee", "revolute", "thigh", "shank", "0 0 -0.3", "0.1 0 0", "0 1 0.2") +
      "<link name=\"shank\">" + inertia + "</link></robot>";
  std::mt19937 rng(21);
  Worst worst;
  for (bool floating : {false, true}) {
    UrdfOptions uo;
    uo.floatingBase = floating;
    const Model model = loadUrdfString(urdf, uo);
    SCOPED_TRACE(floating ? "floating" : "fixed");
    worst.add(compareWithExport(model, rng, 200));
    const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "massless.xml");
    EXPECT_LT(mj_name2id(m.get(), mjOBJ_BODY, "m1"), 0);  // merged into thigh
    EXPECT_GE(mj_name2id(m.get(), mjOBJ_SITE, "thigh"), 0);
  }
  record("massless_links", worst);
}

// A floating quadruped with feet, soles, floor and motors, as the replay uses it.
Model quadruped() {
  UrdfOptions uo;
  uo.floatingBase = true;
  return loadUrdfString(quadrupedTreeUrdf(), uo);
}

std::vector<std::string> footLinks(const Model& model) {
  std::vector<std::string> feet;
  for (const Frame& f : model.frames) {
    if (f.isLink && f.name.find("foot") != std::string::npos) feet.push_back(f.name);
  }
  return feet;
}

TEST(MjcfExport, SceneCompilesWithActuatorsContactsAndFloor) {
  Model model = quadruped();
  const std::vector<std::string> feet = footLinks(model);
  ASSERT_EQ(feet.size(), 4u);
  mj::MjcfOptions opt;
  for (size_t k = 0; k < feet.size(); ++k) {
    model.addFrame(feet[k] + "_contact", feet[k], SE3(Mat3::Identity(), Vec3(0, 0, -0.01)));
    opt.contactSpheres.push_back({feet[k] + "_contact", k == 0 ? 0.03 : 0.0});
  }
  opt.contactBoxes.push_back({feet[1], Vec3(0.03, 0.02, 0.005), SE3()});
  opt.integrator = mj::Integrator::RK4;
  opt.timestep = 0.0005;
  opt.offscreenWidth = 800;
  opt.offscreenHeight = 600;
  const std::string xml = mj::exportMjcf(model, opt);
  const mj::ModelPtr m = mj::loadXmlString(xml, "scene.xml");

  EXPECT_EQ(m->nq, model.nq);
  EXPECT_EQ(m->nv, model.nv);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.0005);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_EQ(m->vis.global.offwidth, 800);
  EXPECT_EQ(m->vis.global.offheight, 600);
  EXPECT_GE(m->nlight, 1);
  EXPECT_GE(m->ncam, 1);
  // qpos == q: each native joint at its native index.
  for (int i = 0; i < model.nv; ++i) {
    const int j = mj_name2id(m.get(), mjOBJ_JOINT, model.jointName[i].c_str());
    ASSERT_GE(j, 0) << model.jointName[i];
    EXPECT_EQ(m->jnt_qposadr[j], i) << model.jointName[i];
    EXPECT_EQ(m->jnt_dofadr[j], i) << model.jointName[i];
  }
  // Motors on the actuated joints only, ±effort.
  int actuated = 0;
  for (int i = 0; i < model.nv; ++i) {
    const int a = mj_name2id(m.get(), mjOBJ_ACTUATOR, model.jointName[i].c_str());
    if (!model.actuated[i]) {
      EXPECT_LT(a, 0) << model.jointName[i];
      continue;
    }
    ++actuated;
    ASSERT_GE(a, 0) << model.jointName[i];
    EXPECT_EQ(m->actuator_trnid[2 * a],
              mj_name2id(m.get(), mjOBJ_JOINT, model.jointName[i].c_str()));
    EXPECT_EQ(m->actuator_gear[6 * a], 1.0);
    if (std::isfinite(model.effortLimit[i])) {
      EXPECT_EQ(m->actuator_ctrllimited[a], 1);
      EXPECT_EQ(m->actuator_ctrlrange[2 * a + 1], model.effortLimit[i]);
      EXPECT_EQ(m->actuator_ctrlrange[2 * a], -model.effortLimit[i]);
    }
  }
  EXPECT_EQ(m->nu, actuated);
  EXPECT_EQ(actuated, 12);
  // Floor, contact spheres (own and default radius), sole; sites at every frame.
  const int floor = mj_name2id(m.get(), mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  EXPECT_EQ(m->geom_type[floor], mjGEOM_PLANE);
  for (size_t k = 0; k < feet.size(); ++k) {
    const int g = mj_name2id(m.get(), mjOBJ_GEOM, (feet[k] + "_contact").c_str());
    ASSERT_GE(g, 0) << feet[k];
    EXPECT_EQ(m->geom_type[g], mjGEOM_SPHERE);
    EXPECT_EQ(m->geom_size[3 * g], k == 0 ? 0.03 : opt.contactRadius);
  }
  const int sole = mj_name2id(m.get(), mjOBJ_GEOM, feet[1].c_str());
  ASSERT_GE(sole, 0);
  EXPECT_EQ(m->geom_type[sole], mjGEOM_BOX);
  for (const Frame& f : model.frames) {
    EXPECT_GE(mj_name2id(m.get(), mjOBJ_SITE, f.name.c_str()), 0) << f.name;
  }
  for (int i = 5; i < model.nbodies; ++i) {
    EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, model.bodyName[i].c_str()), 0) << model.bodyName[i];
  }

  // Dropped from 0.3 m, it lands on its feet: contacts with the floor, only through the feet.
  mj::DataPtr d = mj::makeData(m.get());
  d->qpos[2] = 0.3;
  bool touched = false;
  for (int step = 0; step < 2000; ++step) {
    mj_step(m.get(), d.get());
    for (int c = 0; c < d->ncon; ++c) {
      const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
      EXPECT_TRUE(g1 == floor || g2 == floor);
      touched = true;
    }
  }
  EXPECT_TRUE(touched);
  for (int i = 0; i < m->nq; ++i) EXPECT_TRUE(std::isfinite(d->qpos[i]));
  EXPECT_GT(d->qpos[2], -0.5);  // did not fall through the floor
}

TEST(MjcfExport, SiteAndBodyPosesMatchNativeKinematics) {
  Model model = quadruped();
  for (const std::string& foot : footLinks(model))
    model.addFrame(
        foot + "_tip", foot,
        SE3(Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix(), Vec3(0.01, -0.02, -0.015)));
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "sites.xml");
  mj::DataPtr d = mj::makeData(m.get());
  Data data(model);
  std::mt19937 rng(2);
  double worst = 0;
  for (int s = 0; s < 50; ++s) {
    const VecX q = test::randomVector(rng, model.nq, -2, 2);
    for (int i = 0; i < model.nq; ++i) d->qpos[i] = q[i];
    mj_kinematics(m.get(), d.get());
    forwardKinematics(model, data, q);
    updateFramePlacements(model, data);
    for (size_t k = 0; k < model.frames.size(); ++k) {
      const int site = mj_name2id(m.get(), mjOBJ_SITE, model.frames[k].name.c_str());
      ASSERT_GE(site, 0);
      for (int r = 0; r < 3; ++r) {
        worst = std::max(worst, std::abs(d->site_xpos[3 * site + r] - data.oMf[k].p[r]));
        for (int c = 0; c < 3; ++c)
          worst =
              std::max(worst, std::abs(d->site_xmat[9 * site + 3 * r + c] - data.oMf[k].R(r, c)));
      }
    }
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("site pose worst abs error %.3g\n", worst);
}

TEST(MjcfExport, IsDeterministic) {
  Model a = quadruped();
  Model b = quadruped();
  mj::MjcfOptions opt;
  opt.contactSpheres.push_back({footLinks(a)[0], 0.02});
  EXPECT_EQ(mj::exportMjcf(a, opt), mj::exportMjcf(b, opt));
  std::mt19937 rng1(9), rng2(9);
  const Model t1 = loadUrdfString(test::randomTreeUrdf(rng1, {}, "t"));
  const Model t2 = loadUrdfString(test::randomTreeUrdf(rng2, {}, "t"));
  EXPECT_EQ(mj::exportMjcf(t1), mj::exportMjcf(t2));
}

TEST(MjcfExport, RejectsBadOptions) {
  const Model model = quadruped();
  mj::MjcfOptions unknown;
  unknown.contactSpheres.push_back({"no_such_frame", 0.02});
  EXPECT_THROW(mj::exportMjcf(model, unknown), std::invalid_argument);
  mj::MjcfOptions step;
  step.timestep = 0.0;
  EXPECT_THROW(mj::exportMjcf(model, step), std::invalid_argument);
  mj::MjcfOptions box;
  box.contactBoxes.push_back({footLinks(model)[0], Vec3(0.1, 0.0, 0.1), SE3()});
  EXPECT_THROW(mj::exportMjcf(model, box), std::invalid_argument);
}

TEST(MjcfExport, WritesAtomicallyAndLoadsFromFile) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("colloco_mjcf_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Model model = quadruped();
  const std::string path = (dir / "robot.xml").string();
  mj::writeMjcf(path, model);
  mj::writeMjcf(path, model);  // overwrite in place
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);  // no temporary left behind
  const mj::ModelPtr m = mj::loadXmlFile(path);
  EXPECT_EQ(m->nv, model.nv);
  EXPECT_THROW(mj::writeFileAtomically((dir / "missing" / "x.xml").string(), "x"),
               std::runtime_error);
  fs::remove_all(dir);
}

TEST(MujocoErrors, MalformedXmlThrowsInsteadOfExiting) {
  EXPECT_THROW(mj::loadXmlString("<mujoco><worldbody><body></mujoco>", "bad.xml"), mj::MujocoError);
  EXPECT_THROW(mj::loadXmlString("<mujoco><worldbody><body><joint type=\"hinge\"/></body>"
                                 "</worldbody></mujoco>",
                                 "massless.xml"),
               mj::MujocoError);
  EXPECT_THROW(mj::loadXmlFile("/nonexistent/colloco.xml"), mj::MujocoError);
  // mju_error itself (not only the compiler) becomes an exception.
  mj::installErrorHandlers();
  EXPECT_THROW(mju_error("deliberate test error"), mj::MujocoError);
}

}  // namespace
}  // namespace colloco
