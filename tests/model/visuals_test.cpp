// URDF <visual> and <collision> elements in the model: geometry, poses on the native bodies
// (through merged fixed joints), colours, mesh paths; bad geometry is an error naming the file and
// the link; and the shapes leave every mass and inertia as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "colloco/dynamics/crba.hpp"
#include "colloco/model/model.hpp"
#include "colloco/util/file_io.hpp"

namespace colloco {
namespace {

const std::string kMeshRobot =
    std::string(COLLOCO_TEST_DATA_DIR) + "/mesh_robot/urdf/mesh_robot.urdf";

SE3 rpyPose(const Vec3& xyz, double roll, double pitch, double yaw) {
  const Mat3 R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                  Eigen::AngleAxisd(roll, Vec3::UnitX()))
                     .toRotationMatrix();
  return SE3(R, xyz);
}

bool samePose(const SE3& a, const SE3& b, double tol = 1e-12) {
  return a.R.isApprox(b.R, tol) && (a.p - b.p).norm() < tol;
}

// A root link with a box, a revolute link "a" with two visuals and a collision, and a link "b"
// welded to "a" by a fixed joint with its own offset and rotation.
const char* kShapes = R"(<robot name="shapes">
  <material name="teal"><color rgba="0 0.5 0.5 1"/></material>
  <link name="base">
    <visual><geometry><box size="0.4 0.2 0.1"/></geometry></visual>
  </link>
  <link name="a">
    <inertial><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual name="upper">
      <origin xyz="0 0 -0.1" rpy="0.1 0.2 0.3"/>
      <geometry><cylinder radius="0.03" length="0.2"/></geometry>
      <material name="teal"/>
    </visual>
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="inline"><color rgba="1 0.5 0 0.8"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1"/>
      <geometry><cylinder radius="0.04" length="0.25"/></geometry>
    </collision>
  </link>
  <link name="b">
    <inertial><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual>
      <origin xyz="0.05 0 0"/>
      <geometry><box size="0.1 0.02 0.02"/></geometry>
    </visual>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 -0.2" rpy="0 0 1.5707963267948966"/></joint>
</robot>)";

TEST(Visuals, ListsPosesAndColours) {
  const Model m = loadUrdfString(kShapes);
  ASSERT_EQ(m.visuals.size(), 4u);
  ASSERT_EQ(m.collisions.size(), 1u);

  const LinkShape& base = m.visuals[0];
  EXPECT_EQ(base.link, "base");
  EXPECT_EQ(base.body, -1) << "the fixed root link is the world";
  EXPECT_EQ(base.geometry.type, Geometry::Type::Box);
  EXPECT_TRUE(base.geometry.boxSize.isApprox(Vec3(0.4, 0.2, 0.1)));
  EXPECT_TRUE(base.rgba.isApprox(kDefaultVisualRgba)) << "no material: the default grey";

  const LinkShape& upper = m.visuals[1];
  EXPECT_EQ(upper.link, "a");
  EXPECT_EQ(upper.name, "upper");
  EXPECT_EQ(upper.body, 0);
  EXPECT_EQ(upper.geometry.type, Geometry::Type::Cylinder);
  EXPECT_DOUBLE_EQ(upper.geometry.radius, 0.03);
  EXPECT_DOUBLE_EQ(upper.geometry.length, 0.2);
  EXPECT_TRUE(samePose(upper.placement, rpyPose(Vec3(0, 0, -0.1), 0.1, 0.2, 0.3)));
  EXPECT_EQ(upper.material, "teal");
  EXPECT_TRUE(upper.rgba.isApprox(Eigen::Vector4d(0, 0.5, 0.5, 1))) << "the top-level material";

  const LinkShape& ball = m.visuals[2];
  EXPECT_EQ(ball.geometry.type, Geometry::Type::Sphere);
  EXPECT_DOUBLE_EQ(ball.geometry.radius, 0.05);
  EXPECT_TRUE(ball.rgba.isApprox(Eigen::Vector4d(1, 0.5, 0, 0.8), 1e-7)) << "inline colour";

  // link b is merged into body a: its visual is placed through the fixed joint
  const LinkShape& welded = m.visuals[3];
  EXPECT_EQ(welded.link, "b");
  EXPECT_EQ(welded.body, 0);
  const SE3 aMb = rpyPose(Vec3(0, 0, -0.2), 0, 0, M_PI / 2);
  EXPECT_TRUE(samePose(welded.placement, aMb * SE3(Mat3::Identity(), Vec3(0.05, 0, 0))));
  EXPECT_TRUE((welded.placement.p - Vec3(0, 0.05, -0.2)).norm() < 1e-12)
      << "x of b is y of a: " << welded.placement.p.transpose();

  const LinkShape& collision = m.collisions[0];
  EXPECT_EQ(collision.link, "a");
  EXPECT_EQ(collision.body, 0);
  EXPECT_DOUBLE_EQ(collision.geometry.radius, 0.04);
  EXPECT_TRUE(samePose(collision.placement, SE3(Mat3::Identity(), Vec3(0, 0, -0.1))));
}

TEST(Visuals, FloatingBaseAndLockedJointsCarryTheShapes) {
  // floating: the root link's shapes ride on the last virtual body
  const Model floating = loadUrdfString(kShapes, {true});
  EXPECT_EQ(floating.visuals[0].body, 5);
  EXPECT_EQ(floating.visuals[3].body, 6);
  // a locked joint merges link a (and b) into the root at the locked angle
  UrdfOptions locked;
  locked.lockedJoints["j"] = 0.4;
  locked.floatingBase = true;
  const Model m = loadUrdfString(kShapes, locked);
  ASSERT_EQ(m.nbodies, 6);
  for (const LinkShape& v : m.visuals) EXPECT_EQ(v.body, 5) << v.link;
  const SE3 rootMa(Eigen::AngleAxisd(0.4, Vec3::UnitY()).toRotationMatrix(), Vec3(0, 0, 0.5));
  EXPECT_TRUE(samePose(m.visuals[1].placement, rootMa * rpyPose(Vec3(0, 0, -0.1), 0.1, 0.2, 0.3)));
}

TEST(Visuals, MeshPathsAreResolvedToAbsoluteFiles) {
  const Model m = loadUrdf(kMeshRobot, {true});
  ASSERT_EQ(m.visuals.size(), 3u);
  const std::filesystem::path root =
      std::filesystem::absolute(std::string(COLLOCO_TEST_DATA_DIR) + "/mesh_robot")
          .lexically_normal();
  for (const LinkShape& v : m.visuals) EXPECT_EQ(v.geometry.type, Geometry::Type::Mesh);
  // a relative name, against the URDF's folder
  EXPECT_EQ(m.visuals[0].geometry.meshFile, (root / "meshes/tetrahedron.stl").string());
  EXPECT_TRUE(m.visuals[0].rgba.isApprox(Eigen::Vector4d(0.9, 0.1, 0.1, 1), 1e-7));
  EXPECT_EQ(m.visuals[1].geometry.meshFile, (root / "meshes/cube.obj").string());
  EXPECT_TRUE(m.visuals[1].geometry.meshScale.isApprox(Vec3(1.5, 1, 1)));
  // package://mesh_robot/ is the URDF's ancestor folder named mesh_robot
  EXPECT_EQ(m.visuals[2].geometry.meshFile, (root / "meshes/octahedron.dae").string());
  EXPECT_TRUE(std::filesystem::path(m.visuals[2].geometry.meshFile).is_absolute());
  // the tip is welded to the arm 0.5 m out: its visual is on the arm's body
  EXPECT_EQ(m.visuals[2].link, "tip");
  EXPECT_EQ(m.visuals[2].body, m.visuals[1].body);
  EXPECT_TRUE((m.visuals[2].placement.p - Vec3(0.5, 0, 0.1)).norm() < 1e-12);
  ASSERT_EQ(m.collisions.size(), 1u);
  EXPECT_EQ(m.collisions[0].geometry.type, Geometry::Type::Sphere);
}

TEST(Visuals, FileUrlsAndLoadingFromAStringResolveMeshes) {
  const std::string meshes = std::string(COLLOCO_TEST_DATA_DIR) + "/mesh_robot/meshes";
  const std::string absolute =
      std::filesystem::absolute(meshes + "/cube.obj").lexically_normal().string();
  const std::string urdf = R"(<robot name="one"><link name="base"/>
    <link name="a"><inertial><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
      <visual><geometry><mesh filename="file://)" +
                           absolute + R"("/></geometry></visual>
      <visual><geometry><mesh filename="tetrahedron.stl"/></geometry></visual></link>
    <joint name="j" type="continuous"><parent link="base"/><child link="a"/>
      <axis xyz="0 1 0"/></joint></robot>)";
  // relative names against the folder of the source name given
  const Model m = loadUrdfString(urdf, {}, meshes + "/in_memory.urdf");
  ASSERT_EQ(m.visuals.size(), 2u);
  EXPECT_EQ(m.visuals[0].geometry.meshFile, absolute);
  EXPECT_EQ(m.visuals[1].geometry.meshFile,
            std::filesystem::absolute(meshes + "/tetrahedron.stl").lexically_normal().string());
  // from another folder the relative name is missing
  EXPECT_THROW(loadUrdfString(urdf, {}, "/nonexistent/in_memory.urdf"), ModelError);
}

void expectModelError(const std::string& text, const std::string& source,
                      const std::string& expected) {
  try {
    loadUrdfString(text, {}, source);
    ADD_FAILURE() << "no error, expected: " << expected;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(Visuals, BadGeometryNamesTheFileAndTheLink) {
  const std::string source = std::string(COLLOCO_TEST_DATA_DIR) + "/mesh_robot/urdf/variant.urdf";
  std::string text;
  ASSERT_EQ(readWholeFile(kMeshRobot, text), "");
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  expectModelError(replaced("../meshes/tetrahedron.stl", "../meshes/missing.stl"), source,
                   source + ": link 'base' <visual>: mesh file '");
  expectModelError(replaced("../meshes/tetrahedron.stl", "../meshes/missing.stl"), source,
                   "mesh_robot/meshes/missing.stl' does not exist");
  expectModelError(
      replaced("../meshes/cube.obj", "../meshes/cube.blend"), source,
      source + ": link 'arm' <visual>: mesh '../meshes/cube.blend': unknown mesh format");
  expectModelError(replaced("package://mesh_robot/", "package://elsewhere/"), source,
                   source +
                       ": link 'tip' <visual>: mesh 'package://elsewhere/meshes/"
                       "octahedron.dae': no folder named 'elsewhere'");
  expectModelError(replaced("scale=\"1.5 1 1\"", "scale=\"1.5 0 1\""), source,
                   source + ": link 'arm' <visual>: <mesh> scale must be a finite number > 0");
  expectModelError(
      replaced("<sphere radius=\"0.07\"/>", "<sphere radius=\"-0.07\"/>"), source,
      source + ": link 'base' <collision>: <sphere> radius must be a finite number > 0");
  expectModelError(replaced("<sphere radius=\"0.07\"/>", "<box size=\"0.1 -0.2 0.1\"/>"), source,
                   source + ": link 'base' <collision>: <box> size must be a finite number > 0");
  expectModelError(replaced("<sphere radius=\"0.07\"/>", "<sphere radius=\"nan\"/>"), source,
                   "link 'base' <collision> <sphere> radius: 'nan' is not a finite number");
  expectModelError(replaced("rgba=\"0.1 0.8 0.1 1\"", "rgba=\"0.1 1.8 0.1 1\""), source,
                   "link 'arm' <visual> <material> <color> rgba: '0.1 1.8 0.1 1' has a component "
                   "outside [0, 1]");
}

// The shipped models with and without their <visual> and <collision> elements have the same
// bodies, joints, masses and inertias, and the same mass matrix.
TEST(Visuals, ShippedModelsDynamicsUnchangedByShapes) {
  for (const char* name : {"kick_leg/leg.urdf", "quadruped/quadruped.urdf",
                           "humanoid/humanoid.urdf", "a1_quadruped/a1.urdf", "biped/biped.urdf"}) {
    SCOPED_TRACE(name);
    const std::string path = std::string(COLLOCO_MODELS_DIR) + "/" + name;
    std::string text;
    ASSERT_EQ(readWholeFile(path, text), "");
    const std::regex shapes("<(visual|collision)[ >][\\s\\S]*?</\\1>");
    const std::string bare = std::regex_replace(text, shapes, "");
    ASSERT_NE(bare, text) << "the shipped model has visuals";
    for (bool floating : {false, true}) {
      const Model with = loadUrdf(path, {floating});
      const Model without = loadUrdfString(bare, {floating}, path);
      EXPECT_FALSE(with.visuals.empty());
      EXPECT_TRUE(without.visuals.empty());
      ASSERT_EQ(with.nbodies, without.nbodies);
      EXPECT_EQ(with.totalMass(), without.totalMass());
      EXPECT_EQ(with.jointName, without.jointName);
      for (int i = 0; i < with.nbodies; ++i) {
        EXPECT_EQ(with.inertia[i].mass, without.inertia[i].mass) << with.bodyName[i];
        EXPECT_EQ(with.inertia[i].com, without.inertia[i].com) << with.bodyName[i];
        EXPECT_EQ(with.inertia[i].inertiaCom, without.inertia[i].inertiaCom) << with.bodyName[i];
        EXPECT_EQ(with.jointPlacement[i].p, without.jointPlacement[i].p);
      }
      Data a(with), b(without);
      const VecX q = VecX::LinSpaced(with.nq, -0.3, 0.4);
      crba(with, a, q);
      crba(without, b, q);
      EXPECT_EQ(a.M, b.M);
      // every link with a visual is a link of the model
      for (const LinkShape& v : with.visuals) EXPECT_GE(with.frameIndex(v.link), 0) << v.link;
    }
  }
}

}  // namespace
}  // namespace colloco
