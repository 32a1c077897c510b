// The URDF's visuals in the MJCF export and in rendered frames: each link's visual is drawn where
// the native model puts it (through merged fixed joints too), meshes in STL, OBJ and COLLADA
// load and show their colours, visuals add no mass, and the collision shapes are an option.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/filmstrip.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/mujoco/render.hpp"
#include "colloco/util/file_io.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

const std::string kMeshRobot =
    std::string(COLLOCO_TEST_DATA_DIR) + "/mesh_robot/urdf/mesh_robot.urdf";

struct Shipped {
  const char* file;
  bool floating;
};
const Shipped kShipped[] = {{"kick_leg/leg.urdf", false},
                            {"quadruped/quadruped.urdf", true},
                            {"humanoid/humanoid.urdf", true},
                            {"a1_quadruped/a1.urdf", true},
                            {"biped/biped.urdf", true}};

bool reddish(const std::uint8_t* p) {
  return p[0] > 90 && p[0] > 2 * p[1] + 30 && p[0] > 2 * p[2] + 30;
}

// Pixels whose channel c clearly dominates the other two (MuJoCo's bluish sky and floor do not).
int dominantPixels(const mj::Image& img, int c) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.pixel(x, y);
      const int others = std::max(p[(c + 1) % 3], p[(c + 2) % 3]);
      if (p[c] > 70 && p[c] > 1.8 * others) ++n;
    }
  return n;
}

// Red pixels within `radius` pixels of the image centre.
int redNearCentre(const mj::Image& img, int radius) {
  int n = 0;
  for (int y = img.height / 2 - radius; y <= img.height / 2 + radius; ++y)
    for (int x = img.width / 2 - radius; x <= img.width / 2 + radius; ++x)
      if (reddish(img.pixel(x, y))) ++n;
  return n;
}

// A configuration away from zero: the floating base lifted 1 m above the floor and turned, every
// joint at a few tenths of a radian (or centimetres).
VecX pose(const Model& model) {
  VecX q = VecX::Zero(model.nq);
  for (int i = 0; i < model.nq; ++i) q[i] = 0.15 + 0.05 * (i % 4);
  if (model.floatingBase) {
    q.head<3>() = Vec3(0.2, -0.1, 1.0);
    q.segment<3>(3) = Vec3(0.4, 0.1, -0.1);
  }
  return q;
}

// MuJoCo's qpos for the native q, joint by joint (the export names MuJoCo's joints after them).
void setPose(const Model& model, const mjModel* m, mjData* d, const VecX& q) {
  for (int i = 0; i < model.nq; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, model.jointName[i].c_str());
    ASSERT_GE(j, 0) << model.jointName[i];
    d->qpos[m->jnt_qposadr[j]] = q[i];
  }
  mj_kinematics(m, d);
}

// World positions of each native shape's frame at q, from the native kinematics.
std::vector<Vec3> shapeCentres(const Model& model, const std::vector<LinkShape>& shapes,
                               const VecX& q) {
  Data data(model);
  forwardKinematics(model, data, q);
  std::vector<Vec3> out;
  for (const LinkShape& s : shapes)
    out.push_back(s.body < 0 ? s.placement.p : (data.oMi[s.body] * s.placement).p);
  return out;
}

// A frame looking at `lookat` in which only the geoms whose names start with `prefix` are drawn
// (group 1, pure red); every other drawn geom moves to a hidden group.
mj::Image isolatedFrame(const mjModel* m, mjData* d, const std::string& prefix, const Vec3& lookat,
                        double distance) {
  mjModel* copy = mj_copyModel(nullptr, m);
  for (int g = 0; g < copy->ngeom; ++g) {
    const char* name = mj_id2name(copy, mjOBJ_GEOM, g);
    const bool target = name && std::strncmp(name, prefix.c_str(), prefix.size()) == 0;
    if (target) {
      copy->geom_group[g] = 1;
      const float red[4] = {1, 0, 0, 1};
      std::memcpy(copy->geom_rgba + 4 * g, red, sizeof(red));
    } else if (copy->geom_group[g] != 0 || copy->geom_type[g] != mjGEOM_PLANE) {
      copy->geom_group[g] = 5;
    }
  }
  mj::RenderOptions o;
  o.width = 96;
  o.height = 72;
  o.camera.target = mj::CameraOptions::Target::Fixed;
  o.camera.lookat = {lookat.x(), lookat.y(), lookat.z()};
  o.camera.distance = distance;
  o.camera.azimuth = 120;
  o.camera.elevation = -25;
  mj::Image frame;
  {
    mj::Renderer renderer(copy, o);
    frame = renderer.render(d);
  }
  mj_deleteModel(copy);
  return frame;
}

// For every link with visuals: with only that link's visuals drawn, in red, a camera aimed at the
// native model's position of its first visual sees red at the centre of the frame.
void expectEachLinkDrawnWhereTheModelPutsIt(const Model& model, const mjModel* m) {
  mj::DataPtr d = mj::makeData(m);
  const VecX q = pose(model);
  setPose(model, m, d.get(), q);
  const std::vector<Vec3> centres = shapeCentres(model, model.visuals, q);
  std::set<std::string> done;
  for (size_t k = 0; k < model.visuals.size(); ++k) {
    const LinkShape& v = model.visuals[k];
    if (!done.insert(v.link).second) continue;
    SCOPED_TRACE(model.name + ": link " + v.link);
    const std::string first = v.link + "/visual0";
    const int g = mj_name2id(m, mjOBJ_GEOM, first.c_str());
    ASSERT_GE(g, 0) << "the export has the geom " << first;
    const double distance = 4.0 * m->geom_rbound[g];
    const mj::Image at = isolatedFrame(m, d.get(), v.link + "/visual", centres[k], distance);
    EXPECT_GE(redNearCentre(at, 4), 20) << "the link's visual is at the centre of the view";
    // the same camera moved sideways by three times the visual's size sees none of it
    const mj::Image beside =
        isolatedFrame(m, d.get(), v.link + "/visual",
                      centres[k] + Vec3(0, 0, 3.0 * m->geom_rbound[g] + 0.02), distance);
    EXPECT_EQ(redNearCentre(beside, 4), 0) << "and nowhere else";
  }
}

TEST(RenderVisuals, ShippedModelsDrawEachLinkWhereItIs) {
  for (const Shipped& s : kShipped) {
    SCOPED_TRACE(s.file);
    const Model model = loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/" + s.file, {s.floating});
    ASSERT_FALSE(model.visuals.empty());
    mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "model.xml");
    // every link that has mass has a visual
    std::set<std::string> drawn;
    for (const LinkShape& v : model.visuals) drawn.insert(v.link);
    for (int i = model.floatingBase ? 5 : 0; i < model.nbodies; ++i) {
      if (model.inertia[i].mass > 0.0) {
        EXPECT_TRUE(drawn.count(model.bodyName[i])) << model.bodyName[i] << " has no visual";
      }
    }
    expectEachLinkDrawnWhereTheModelPutsIt(model, m.get());
    // the whole robot with its own colours (saved when COLLOCO_RENDER_DUMP names a folder)
    if (const char* dir = std::getenv("COLLOCO_RENDER_DUMP")) {
      mj::DataPtr d = mj::makeData(m.get());
      VecX q = pose(model);
      if (model.floatingBase) q.segment<3>(3).setZero();
      setPose(model, m.get(), d.get(), q);
      mj::RenderOptions o = mj::RenderOptions::highQuality(480, 360);
      o.camera.azimuth = 135;
      mj::Renderer renderer(m.get(), o);
      mj::writePng(std::string(dir) + "/" + model.name + "_visuals.png", renderer.render(d.get()));
    }
  }
}

TEST(RenderVisuals, ExportCarriesTheUrdfColoursAndNoMass) {
  for (const Shipped& s : kShipped) {
    SCOPED_TRACE(s.file);
    const Model model = loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/" + s.file, {s.floating});
    mj::ModelPtr with = mj::loadXmlString(mj::exportMjcf(model), "with.xml");
    mj::MjcfOptions bare;
    bare.visualGeoms = false;
    mj::ModelPtr without = mj::loadXmlString(mj::exportMjcf(model, bare), "without.xml");
    std::map<std::string, int> count;
    for (const LinkShape& v : model.visuals) {
      const std::string name = v.link + "/visual" + std::to_string(count[v.link]++);
      const int g = mj_name2id(with.get(), mjOBJ_GEOM, name.c_str());
      ASSERT_GE(g, 0) << name;
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(with->geom_rgba[4 * g + c], v.rgba[c], 1e-6) << name;
      EXPECT_EQ(with->geom_contype[g], 0);
      EXPECT_EQ(with->geom_conaffinity[g], 0);
      EXPECT_EQ(with->geom_group[g], 1);
    }
    ASSERT_EQ(with->nbody, without->nbody);
    for (int b = 0; b < with->nbody; ++b) {
      EXPECT_EQ(with->body_mass[b], without->body_mass[b]);
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(with->body_inertia[3 * b + c], without->body_inertia[3 * b + c]);
    }
  }
}

TEST(RenderVisuals, FixedBaseFloorIsBelowTheVisuals) {
  // the kick leg hangs from its pelvis; its foot box reaches 0.07 m below the ankle
  const Model model = loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf");
  mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "leg.xml");
  mj::DataPtr d = mj::makeData(m.get());
  mj_kinematics(m.get(), d.get());
  const int floor = mj_name2id(m.get(), mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  const int foot = mj_name2id(m.get(), mjOBJ_GEOM, "ankle/visual0");
  ASSERT_GE(foot, 0);
  // the box is axis-aligned at q = 0: its bottom face is half its height below its centre
  const double bottom = d->geom_xpos[3 * foot + 2] - m->geom_size[3 * foot + 2];
  EXPECT_NEAR(bottom, -0.4365 - 0.449 - 0.07, 1e-9);
  EXPECT_LT(d->geom_xpos[3 * floor + 2], bottom);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m.get(), mjOBJ_GEOM, g);
    if (name && std::strstr(name, "/visual")) {
      EXPECT_LT(d->geom_xpos[3 * floor + 2], d->geom_xpos[3 * g + 2] - m->geom_rbound[g]) << name;
    }
  }
}

TEST(RenderVisuals, StlObjAndColladaMeshesLoadAndShowTheirColours) {
  const Model model = loadUrdf(kMeshRobot, {true});
  const std::string folder = test::makeTempDir("colloco-meshes") + "/converted";
  mj::MjcfOptions mo;
  mo.meshFolder = folder;
  const std::string xml = mj::exportMjcf(model, mo);
  // STL and OBJ by their own files, the COLLADA file converted into the mesh folder
  const std::string meshes =
      std::filesystem::path(model.visuals[0].geometry.meshFile).parent_path().string();
  EXPECT_NE(xml.find("file=\"" + meshes + "/tetrahedron.stl\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("file=\"" + meshes + "/cube.obj\" scale=\"1.5 1 1\""), std::string::npos)
      << xml;
  std::vector<std::filesystem::path> converted;
  for (const auto& e : std::filesystem::directory_iterator(folder)) converted.push_back(e.path());
  ASSERT_EQ(converted.size(), 1u);
  EXPECT_EQ(converted[0].extension(), ".stl");
  EXPECT_EQ(converted[0].filename().string().rfind("octahedron-", 0), 0u);
  EXPECT_NE(xml.find("file=\"" + converted[0].string() + "\""), std::string::npos);
  std::string stl;
  ASSERT_EQ(readWholeFile(converted[0].string(), stl), "");
  ASSERT_EQ(stl.size(), 84u + 8 * 50) << "eight triangles in a binary STL";
  // the same export again reuses the converted file and gives the same document
  EXPECT_EQ(mj::exportMjcf(model, mo), xml);

  mj::ModelPtr m = mj::loadXmlString(xml, "mesh_robot.xml");
  ASSERT_EQ(m->nmesh, 3);
  // the octahedron's vertices, after the COLLADA unit (cm): 6 cm from the centre
  const int oct = mj_name2id(m.get(), mjOBJ_GEOM, "tip/visual0");
  ASSERT_GE(oct, 0);
  const int mesh = m->geom_dataid[oct];
  float extent = 0;
  for (int v = m->mesh_vertadr[mesh]; v < m->mesh_vertadr[mesh] + m->mesh_vertnum[mesh]; ++v)
    for (int c = 0; c < 3; ++c) extent = std::max(extent, std::abs(m->mesh_vert[3 * v + c]));
  EXPECT_NEAR(extent, 0.06, 1e-6) << "centimetres scaled to metres";
  // visuals add no mass: the bodies weigh what the native bodies do
  for (int i = 5; i < model.nbodies; ++i) {
    const int b = mj_name2id(m.get(), mjOBJ_BODY, model.bodyName[i].c_str());
    ASSERT_GE(b, 0) << model.bodyName[i];
    EXPECT_DOUBLE_EQ(m->body_mass[b], model.inertia[i].mass) << model.bodyName[i];
  }

  // the whole robot from the side: red, green and blue each cover part of the frame
  mj::DataPtr d = mj::makeData(m.get());
  setPose(model, m.get(), d.get(), [&] {
    VecX q = VecX::Zero(model.nq);
    q[2] = 0.5;
    return q;
  }());
  mj::RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.camera.target = mj::CameraOptions::Target::Fixed;
  o.camera.lookat = {0.3, 0, 0.6};
  o.camera.distance = 1.0;
  o.camera.elevation = -10;
  mj::Renderer renderer(m.get(), o);
  const mj::Image frame = renderer.render(d.get());
  if (const char* dir = std::getenv("COLLOCO_RENDER_DUMP"))
    mj::writePng(std::string(dir) + "/mesh_robot.png", frame);
  EXPECT_GT(dominantPixels(frame, 0), 150) << "the red STL tetrahedron";
  EXPECT_GT(dominantPixels(frame, 1), 150) << "the green OBJ cube";
  EXPECT_GT(dominantPixels(frame, 2), 150) << "the blue COLLADA octahedron";

  expectEachLinkDrawnWhereTheModelPutsIt(model, m.get());
}

TEST(RenderVisuals, VisualOfALinkMergedThroughAFixedJointIsWhereTheLinkIs) {
  // link "hand" is welded to "forearm" 0.4 m along its x and turned; its box is drawn there
  const char* urdf = R"(<robot name="welded">
    <link name="base"/>
    <link name="forearm"><inertial><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
      <visual><origin xyz="0.2 0 0" rpy="0 1.5708 0"/>
        <geometry><cylinder radius="0.02" length="0.4"/></geometry></visual></link>
    <link name="hand"><inertial><mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
      <visual><origin xyz="0.05 0 0"/><geometry><box size="0.1 0.06 0.03"/></geometry></visual>
    </link>
    <joint name="elbow" type="revolute"><parent link="base"/><child link="forearm"/>
      <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
      <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="wrist" type="fixed"><parent link="forearm"/><child link="hand"/>
      <origin xyz="0.4 0 0" rpy="0 0 0.7"/></joint>
  </robot>)";
  const Model model = loadUrdfString(urdf, {}, "welded.urdf");
  ASSERT_EQ(model.nbodies, 1);
  ASSERT_EQ(model.visuals.size(), 2u);
  EXPECT_EQ(model.visuals[1].body, 0) << "the hand's visual rides on the forearm's body";
  mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "welded.xml");
  for (double elbow : {0.0, 0.8}) {
    SCOPED_TRACE("elbow " + std::to_string(elbow));
    mj::DataPtr d = mj::makeData(m.get());
    VecX q = VecX::Constant(1, elbow);
    setPose(model, m.get(), d.get(), q);
    const Vec3 hand = shapeCentres(model, model.visuals, q)[1];
    // the box centre: 0.4 m out along the turned forearm, then 0.05 m along the hand's x
    const Vec3 expected =
        Vec3(0, 0, 0.5) +
        Eigen::AngleAxisd(elbow, Vec3::UnitY()) *
            (Vec3(0.4, 0, 0) + Eigen::AngleAxisd(0.7, Vec3::UnitZ()) * Vec3(0.05, 0, 0));
    EXPECT_LT((hand - expected).norm(), 1e-12);
    const mj::Image at = isolatedFrame(m.get(), d.get(), "hand/visual", hand, 0.35);
    EXPECT_GE(redNearCentre(at, 4), 40);
    // at the forearm's joint, where an unmerged visual would be, there is none of the hand
    const mj::Image elbowView =
        isolatedFrame(m.get(), d.get(), "hand/visual", Vec3(0, 0, 0.5), 0.35);
    EXPECT_EQ(redNearCentre(elbowView, 4), 0);
  }
}

TEST(RenderVisuals, CollisionShapesAreAnOptionTranslucentInGroupTwo) {
  const Model model = loadUrdf(kMeshRobot, {true});
  mj::MjcfOptions mo;
  mo.meshFolder = test::makeTempDir("colloco-meshes-collision");
  mj::ModelPtr plain = mj::loadXmlString(mj::exportMjcf(model, mo), "plain.xml");
  EXPECT_LT(mj_name2id(plain.get(), mjOBJ_GEOM, "base/collision0"), 0) << "off by default";
  mo.collisionGeoms = true;
  mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model, mo), "collision.xml");
  const int g = mj_name2id(m.get(), mjOBJ_GEOM, "base/collision0");
  ASSERT_GE(g, 0);
  EXPECT_EQ(m->geom_type[g], mjGEOM_SPHERE);
  EXPECT_NEAR(m->geom_size[3 * g], 0.07, 1e-12);
  EXPECT_EQ(m->geom_group[g], 2);
  EXPECT_LT(m->geom_rgba[4 * g + 3], 1.0f);
  EXPECT_EQ(m->geom_contype[g], 0);
  EXPECT_EQ(m->geom_conaffinity[g], 0);
  EXPECT_DOUBLE_EQ(m->body_mass[m->geom_bodyid[g]], model.inertia[5].mass) << "no mass added";
  // drawn: the frame changes where the translucent sphere is
  const auto frame = [&](const mjModel* mm) {
    mj::DataPtr d = mj::makeData(mm);
    VecX q = VecX::Zero(model.nq);
    q[2] = 0.5;
    setPose(model, mm, d.get(), q);
    mj::RenderOptions o;
    o.width = 160;
    o.height = 120;
    o.camera.target = mj::CameraOptions::Target::Fixed;
    o.camera.lookat = {0, 0, 0.55};
    o.camera.distance = 0.6;
    mj::Renderer renderer(mm, o);
    return renderer.render(d.get());
  };
  const mj::Image a = frame(plain.get()), b = frame(m.get());
  int differing = 0;
  for (size_t i = 0; i + 2 < a.rgb.size(); i += 3)
    if (std::abs(a.rgb[i] - b.rgb[i]) + std::abs(a.rgb[i + 1] - b.rgb[i + 1]) +
            std::abs(a.rgb[i + 2] - b.rgb[i + 2]) >
        30)
      ++differing;
  EXPECT_GT(differing, 500);
}

TEST(RenderVisuals, AsciiStlIsConvertedForMuJoCo) {
  // MuJoCo 2.2.2 reads binary STL only: an ASCII one goes through Assimp
  const std::string dir = test::makeTempDir("colloco-ascii-stl");
  std::string stl = "solid tetrahedron\n";
  const double v[4][3] = {
      {0.05, 0.05, 0.05}, {0.05, -0.05, -0.05}, {-0.05, 0.05, -0.05}, {-0.05, -0.05, 0.05}};
  const int faces[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  for (const auto& f : faces) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int k : f)
      stl += "   vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " +
             std::to_string(v[k][2]) + "\n";
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid tetrahedron\n";
  test::writeFile(dir + "/ascii.stl", stl);
  test::writeFile(dir + "/robot.urdf", R"(<robot name="ascii"><link name="base"/>
    <link name="arm"><inertial><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
      <visual><geometry><mesh filename="ascii.stl"/></geometry></visual></link>
    <joint name="j" type="continuous"><parent link="base"/><child link="arm"/>
      <axis xyz="0 1 0"/></joint></robot>)");
  const Model model = loadUrdf(dir + "/robot.urdf");
  mj::MjcfOptions mo;
  mo.meshFolder = dir + "/converted";
  const std::string xml = mj::exportMjcf(model, mo);
  EXPECT_EQ(xml.find("file=\"" + dir + "/ascii.stl\""), std::string::npos) << "not as it is";
  EXPECT_NE(xml.find("file=\"" + dir + "/converted/ascii-"), std::string::npos) << xml;
  mj::ModelPtr m = mj::loadXmlString(xml, "ascii.xml");
  ASSERT_EQ(m->nmesh, 1);
  EXPECT_EQ(m->mesh_facenum[0], 4);
}

TEST(RenderVisuals, UnreadableMeshIsAnExportErrorNamingTheLinkAndFile) {
  // a file with a mesh extension that Assimp cannot read
  const std::string dir = test::makeTempDir("colloco-bad-mesh");
  test::writeFile(dir + "/broken.dae", "this is not COLLADA");
  test::writeFile(dir + "/robot.urdf", R"(<robot name="broken"><link name="base"/>
    <link name="arm"><inertial><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
      <visual><geometry><mesh filename="broken.dae"/></geometry></visual></link>
    <joint name="j" type="continuous"><parent link="base"/><child link="arm"/>
      <axis xyz="0 1 0"/></joint></robot>)");
  const Model model = loadUrdf(dir + "/robot.urdf");
  mj::MjcfOptions mo;
  mo.meshFolder = dir + "/converted";
  try {
    mj::exportMjcf(model, mo);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("link 'arm'"), std::string::npos) << what;
    EXPECT_NE(what.find(dir + "/broken.dae: cannot read the mesh"), std::string::npos) << what;
  }
  EXPECT_TRUE(!std::filesystem::exists(dir + "/converted") ||
              std::filesystem::is_empty(dir + "/converted"))
      << "nothing written";
}

}  // namespace
}  // namespace colloco
