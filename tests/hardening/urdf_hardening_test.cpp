// URDF input that used to crash colloco or load a wrong model: printf conversions in values and
// names (urdfdom used them as console_bridge format strings), values urdfdom cannot parse (it
// dropped the element), huge numbers in every numeric field, invalid UTF-8, and a chain deep
// enough to overflow a recursive tree walk.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

// A two-link arm that uses every numeric attribute colloco's URDF check reads; @key@ marks
// the value of each. Mass 1 kg on a revolute joint: it loads as it is.
const char* kTemplate = R"(<?xml version="1.0"?>
<robot name="probe">
  <material name="grey"><color rgba="@rgba@"/></material>
  <link name="base"/>
  <link name="@link@">
    <inertial>
      <origin xyz="@inertial_xyz@" rpy="@inertial_rpy@"/>
      <mass value="@mass@"/>
      <inertia ixx="@ixx@" ixy="@ixy@" ixz="@ixz@" iyy="@iyy@" iyz="@iyz@" izz="@izz@"/>
    </inertial>
    <visual>
      <origin xyz="@visual_xyz@" rpy="@visual_rpy@"/>
      <geometry><box size="@box@"/></geometry>
    </visual>
    <collision><geometry><cylinder radius="@cyl_radius@" length="@cyl_length@"/></geometry></collision>
    <collision><geometry><sphere radius="@sphere@"/></geometry></collision>
    <visual><geometry><mesh filename="arm.stl" scale="@scale@"/></geometry></visual>
  </link>
  <joint name="@joint@" type="revolute">
    <parent link="base"/>
    <child link="@link@"/>
    <origin xyz="@joint_xyz@" rpy="@joint_rpy@"/>
    <axis xyz="@axis@"/>
    <limit lower="@lower@" upper="@upper@" effort="@effort@" velocity="@velocity@"/>
    <dynamics damping="@damping@" friction="@friction@"/>
    <safety_controller soft_lower_limit="@soft_lower@" soft_upper_limit="@soft_upper@"
                       k_position="@k_position@" k_velocity="@k_velocity@"/>
    <calibration rising="@rising@" falling="@falling@"/>
  </joint>
</robot>
)";

struct Field {
  std::string key, value, attribute;
  bool bounded;  // magnitude limited to 1e9 (not a limit-like field)
};

const std::vector<Field> kFields = {
    {"rgba", "0.5 0.5 0.5 1", "rgba", true},
    {"inertial_xyz", "0 0 0.1", "xyz", true},
    {"inertial_rpy", "0 0 0", "rpy", true},
    {"mass", "1", "value", true},
    {"ixx", "0.01", "ixx", true},
    {"ixy", "0", "ixy", true},
    {"ixz", "0", "ixz", true},
    {"iyy", "0.01", "iyy", true},
    {"iyz", "0", "iyz", true},
    {"izz", "0.01", "izz", true},
    {"visual_xyz", "0 0 0", "xyz", true},
    {"visual_rpy", "0 0 0", "rpy", true},
    {"box", "0.1 0.1 0.1", "size", true},
    {"cyl_radius", "0.05", "radius", true},
    {"cyl_length", "0.2", "length", true},
    {"sphere", "0.05", "radius", true},
    {"scale", "1 1 1", "scale", true},
    {"joint_xyz", "0 0 0.5", "xyz", true},
    {"joint_rpy", "0 0 0", "rpy", true},
    {"axis", "0 1 0", "xyz", true},
    {"lower", "-1", "lower", false},
    {"upper", "1", "upper", false},
    {"effort", "10", "effort", false},
    {"velocity", "5", "velocity", false},
    {"damping", "0.1", "damping", true},
    {"friction", "0.01", "friction", true},
    {"soft_lower", "-0.9", "soft_lower_limit", false},
    {"soft_upper", "0.9", "soft_upper_limit", false},
    {"k_position", "10", "k_position", false},
    {"k_velocity", "1", "k_velocity", false},
    {"rising", "0.1", "rising", false},
    {"falling", "0.2", "falling", false},
};

// The template with every field at its default, `overrides` replacing some.
std::string urdf(const std::map<std::string, std::string>& overrides) {
  std::map<std::string, std::string> values = {{"link", "arm"}, {"joint", "shoulder"}};
  for (const auto& f : kFields) values[f.key] = f.value;
  for (const auto& [k, v] : overrides) values[k] = v;
  std::string text = kTemplate;
  for (const auto& [k, v] : values) {
    const std::string mark = "@" + k + "@";
    for (size_t at; (at = text.find(mark)) != std::string::npos;) text.replace(at, mark.size(), v);
  }
  return text;
}

// The first number of a vector value replaced by `number`.
std::string withFirst(const std::string& value, const std::string& number) {
  const size_t space = value.find(' ');
  return space == std::string::npos ? number : number + value.substr(space);
}

struct ModelRun {
  test::CommandResult result;
  std::string path;
};

// A binary STL of one triangle: the mesh the template's second visual names.
std::string oneTriangleStl() {
  std::string stl(80, '\0');
  const unsigned char count[4] = {1, 0, 0, 0};
  stl.append(reinterpret_cast<const char*>(count), 4);
  const float values[12] = {0, 0, 1, 0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0};
  stl.append(reinterpret_cast<const char*>(values), sizeof(values));
  stl.append(2, '\0');
  return stl;
}

ModelRun model(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name + ".urdf";
  test::writeFile(dir + "/arm.stl", oneTriangleStl());
  test::writeFile(path, text);
  return {test::runCommand(test::collocoBinary() + " model " + path), path};
}

TEST(UrdfHardening, TheTemplateLoads) {
  // the negative control of every case below: the unchanged template is a valid model
  const std::string dir = test::makeTempDir("colloco-urdf-template");
  const ModelRun r = model(dir, "probe", urdf({}));
  ASSERT_EQ(r.result.exitCode, 0) << r.result.err;
  EXPECT_NE(r.result.out.find("total mass 1 kg"), std::string::npos) << r.result.out;
}

TEST(UrdfHardening, PrintfConversionsInValuesExit2NamingTheFile) {
  const std::string dir = test::makeTempDir("colloco-urdf-printf");
  int k = 0;
  for (const char* key : {"joint_xyz", "inertial_xyz", "axis", "mass"}) {
    for (const char* text : {"%s%s%s%s", "%n", "%n %n %n", "%x%x%x%x%x%x%x%x%n"}) {
      SCOPED_TRACE(std::string(key) + " = " + text);
      const ModelRun r = model(dir, "case" + std::to_string(k++), urdf({{key, text}}));
      EXPECT_EQ(r.result.exitCode, 2) << r.result.err;
      EXPECT_NE(r.result.err.find(r.path), std::string::npos) << r.result.err;
      EXPECT_NE(r.result.err.find("is not a number"), std::string::npos) << r.result.err;
    }
  }
}

TEST(UrdfHardening, BadVisualAndCollisionGeometryExit2NamingTheFileAndLink) {
  const std::string dir = test::makeTempDir("colloco-urdf-geometry");
  struct Case {
    std::string key, value, reason;
  };
  const std::vector<Case> cases = {
      {"box", "0.1 -0.1 0.1", "<visual>: <box> size must be a finite number > 0"},
      {"box", "0 0.1 0.1", "<visual>: <box> size must be a finite number > 0"},
      {"cyl_radius", "-0.05", "<collision>: <cylinder> radius must be a finite number > 0"},
      {"cyl_length", "0", "<collision>: <cylinder> length must be a finite number > 0"},
      {"sphere", "-1", "<collision>: <sphere> radius must be a finite number > 0"},
      {"scale", "1 1 -1", "<visual>: <mesh> scale must be a finite number > 0"},
  };
  int k = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key + " = " + c.value);
    const ModelRun r = model(dir, "geometry" + std::to_string(k++), urdf({{c.key, c.value}}));
    EXPECT_EQ(r.result.exitCode, 2) << r.result.err;
    EXPECT_NE(r.result.err.find(r.path + ": link 'arm' " + c.reason), std::string::npos)
        << r.result.err;
  }
  // the mesh file missing, of an unknown format, or in a package that is no ancestor folder
  std::string missing = urdf({});
  missing.replace(missing.find("arm.stl"), 7, "meshes/gone.stl");
  const ModelRun gone = model(dir, "missing", missing);
  EXPECT_EQ(gone.result.exitCode, 2) << gone.result.err;
  EXPECT_NE(gone.result.err.find(gone.path + ": link 'arm' <visual>: mesh file '" + dir +
                                 "/meshes/gone.stl' does not exist"),
            std::string::npos)
      << gone.result.err;
  std::string unknown = urdf({});
  unknown.replace(unknown.find("arm.stl"), 7, "arm.step");
  test::writeFile(dir + "/arm.step", "ISO-10303-21;");
  const ModelRun step = model(dir, "unknown", unknown);
  EXPECT_EQ(step.result.exitCode, 2) << step.result.err;
  EXPECT_NE(step.result.err.find(step.path + ": link 'arm' <visual>: mesh 'arm.step': unknown mesh "
                                             "format 'step'"),
            std::string::npos)
      << step.result.err;
  std::string package = urdf({});
  package.replace(package.find("arm.stl"), 7, "package://no_such_package/arm.stl");
  const ModelRun pkg = model(dir, "package", package);
  EXPECT_EQ(pkg.result.exitCode, 2) << pkg.result.err;
  EXPECT_NE(pkg.result.err.find(pkg.path + ": link 'arm' <visual>: mesh "
                                           "'package://no_such_package/arm.stl': no folder named "
                                           "'no_such_package' contains the URDF"),
            std::string::npos)
      << pkg.result.err;
  // a visual's material needs a name (urdfdom would refuse the document without saying why)
  std::string unnamed = urdf({});
  unnamed.replace(unnamed.find("</visual>"), 0, "<material><color rgba=\"1 0 0 1\"/></material>");
  const ModelRun mat = model(dir, "material", unnamed);
  EXPECT_EQ(mat.result.exitCode, 2) << mat.result.err;
  EXPECT_NE(mat.result.err.find("link 'arm' <visual> <material>: missing attribute 'name'"),
            std::string::npos)
      << mat.result.err;
}

TEST(UrdfHardening, PrintfConversionsInNames) {
  const std::string dir = test::makeTempDir("colloco-urdf-names");
  // a name is any text: it loads and is printed as it is, never interpreted
  const ModelRun ok = model(dir, "names", urdf({{"link", "%s%s%n"}, {"joint", "%n%s%s%s"}}));
  ASSERT_EQ(ok.result.exitCode, 0) << ok.result.err;
  EXPECT_NE(ok.result.out.find("%n%s%s%s"), std::string::npos) << ok.result.out;
  // and where urdfdom would have put it into an error message, colloco reports it itself
  std::string twice = urdf({{"link", "%s%s%s%n"}});
  twice.insert(twice.find("<joint"), "<link name=\"%s%s%s%n\"/>\n");
  const ModelRun r = model(dir, "duplicate", twice);
  EXPECT_EQ(r.result.exitCode, 2) << r.result.err;
  EXPECT_NE(r.result.err.find(r.path), std::string::npos) << r.result.err;
  EXPECT_NE(r.result.err.find("declared twice"), std::string::npos) << r.result.err;
}

TEST(UrdfHardening, UnparsableMassIsAnErrorNotADroppedInertial) {
  const std::string dir = test::makeTempDir("colloco-urdf-mass");
  int k = 0;
  for (const char* text : {"abc", "NaN", "inf", "1e309", "", "1.5kg", "-1e400", "0x10"}) {
    SCOPED_TRACE(std::string("mass = '") + text + "'");
    const ModelRun r = model(dir, "mass" + std::to_string(k++), urdf({{"mass", text}}));
    EXPECT_EQ(r.result.exitCode, 2) << r.result.err;
    EXPECT_NE(r.result.err.find(r.path + ":8: link 'arm' <inertial> <mass> value"),
              std::string::npos)
        << r.result.err;
  }
}

TEST(UrdfHardening, HugeNumberInEveryNumericField) {
  const std::string dir = test::makeTempDir("colloco-urdf-huge");
  int k = 0;
  for (const auto& f : kFields) {
    std::vector<std::string> huge = {"1e309", "-1e309", "1e999999"};
    if (f.bounded) huge.push_back("1e300");
    for (const auto& h : huge) {
      SCOPED_TRACE(f.key + " = " + h);
      const ModelRun r =
          model(dir, "huge" + std::to_string(k++), urdf({{f.key, withFirst(f.value, h)}}));
      EXPECT_EQ(r.result.exitCode, 2) << r.result.err;
      EXPECT_NE(r.result.err.find(r.path), std::string::npos) << r.result.err;
      EXPECT_NE(r.result.err.find(" " + f.attribute + ": '" + h), std::string::npos)
          << r.result.err;
    }
  }
}

TEST(UrdfHardening, InvalidUtf8AndNulBytes) {
  const std::string dir = test::makeTempDir("colloco-urdf-utf8");
  for (const std::string& bytes : {std::string("\xff"), std::string("\xc0\xaf"),
                                   std::string("\xed\xa0\x80"), std::string("a\0b", 3)}) {
    const ModelRun r = model(dir, "utf8", urdf({{"link", "arm" + bytes}}));
    EXPECT_EQ(r.result.exitCode, 2) << r.result.err;
    EXPECT_NE(r.result.err.find(r.path + ":5:"), std::string::npos) << r.result.err;
  }
  // valid UTF-8 in a name is fine
  const ModelRun ok = model(dir, "ok", urdf({{"link", "Arm\xc3\xa9"}}));
  EXPECT_EQ(ok.result.exitCode, 0) << ok.result.err;
}

TEST(UrdfHardening, DeepNestingIsRefusedBeforeTheXmlParser) {
  const std::string dir = test::makeTempDir("colloco-urdf-deep");
  std::string deep = "<robot name=\"deep\"><link name=\"a\">";
  for (int i = 0; i < 200000; ++i) deep += "<x>";
  for (int i = 0; i < 200000; ++i) deep += "</x>";
  deep += "</link></robot>";
  const ModelRun r = model(dir, "deep", deep);
  EXPECT_EQ(r.result.exitCode, 2) << r.result.err;
  EXPECT_NE(r.result.err.find("nested more than"), std::string::npos) << r.result.err;
}

TEST(UrdfHardening, HundredThousandLinkChainLoads) {
  const int n = 100000;
  std::string text = "<robot name=\"chain\">\n<link name=\"l0\"/>\n";
  text.reserve(static_cast<size_t>(n) * 300);
  for (int i = 1; i <= n; ++i) {
    const std::string a = std::to_string(i - 1), b = std::to_string(i);
    text += "<link name=\"l" + b +
            "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" "
            "iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n<joint name=\"j" +
            b + "\" type=\"continuous\"><parent link=\"l" + a + "\"/><child link=\"l" + b +
            "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/></joint>\n";
  }
  text += "</robot>\n";
  const std::string path = test::makeTempDir("colloco-urdf-chain") + "/chain.urdf";
  test::writeFile(path, text);
  const auto start = std::chrono::steady_clock::now();
  const Model m = loadUrdf(path);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(m.nv, n);
  EXPECT_EQ(m.parent[n - 1], n - 2);
  EXPECT_EQ(m.jointName[n - 1], "j" + std::to_string(n));
  EXPECT_EQ(m.frames.size(), static_cast<size_t>(n + 1));
  EXPECT_NEAR(m.totalMass(), n, 1e-6);
  RecordProperty("load_seconds", std::to_string(seconds));
}

}  // namespace
}  // namespace colloco
