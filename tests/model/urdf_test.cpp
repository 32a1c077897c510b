// URDF → Model: joints, limits, merged fixed links, frames, the floating base; and a check that
// the tests' allocation counter really counts (otherwise every no-allocation test is vacuous).
#include <gtest/gtest.h>

#include <memory>

#include "colloco/dynamics/crba.hpp"
#include "colloco/model/model.hpp"
#include "support/alloc_counter.hpp"

namespace colloco {
namespace {

const std::string kLeg = std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf";

TEST(AllocationCounter, CountsHeapAllocations) {
  test::AllocationGuard guard;
  auto p = std::make_unique<double[]>(16);
  p[3] = 1.0;
  EXPECT_GE(guard.count(), 1u);
}

TEST(Urdf, KickLegJointsLimitsAndFrames) {
  const Model m = loadUrdf(kLeg);
  ASSERT_EQ(m.nv, 2);
  EXPECT_EQ(m.jointName[0], "hip");
  EXPECT_EQ(m.jointName[1], "knee");
  EXPECT_EQ(m.parent[1], 0);
  EXPECT_DOUBLE_EQ(m.lowerLimit[0], -0.6);
  EXPECT_DOUBLE_EQ(m.upperLimit[1], 2.4);
  EXPECT_DOUBLE_EQ(m.effortLimit[0], 400);
  EXPECT_DOUBLE_EQ(m.velocityLimit[1], 40);
  EXPECT_TRUE(m.axis[0].isApprox(Vec3(0, -1, 0)));
  // the fixed ankle link is a frame on the shank, 0.449 m below the knee
  const int ankle = m.frameIndex("ankle");
  ASSERT_GE(ankle, 0);
  EXPECT_EQ(m.frames[ankle].body, 1);
  EXPECT_TRUE(m.frames[ankle].placement.p.isApprox(Vec3(0, 0, -0.449)));
  EXPECT_EQ(m.frames[m.frameIndex("pelvis")].body, -1) << "the fixed root is the world";
  EXPECT_NEAR(m.totalMass(), 10.62 + 4.28, 1e-12) << "the fixed pelvis does not move";
}

TEST(Urdf, FixedLinksMergeTheirInertia) {
  // a body made of two links joined by a fixed joint equals one body with the summed inertia
  const std::string two = R"(<robot name="two"><link name="base"/>
    <link name="a"><inertial><origin xyz="0 0 -0.1"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
    <link name="b"><inertial><origin xyz="0.1 0 0" rpy="0 0.3 0"/><mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.02"/></inertial></link>
    <joint name="j" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/></joint>
    <joint name="weld" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0 -0.3"/></joint>
  </robot>)";
  const Model m = loadUrdfString(two);
  ASSERT_EQ(m.nbodies, 1);
  EXPECT_NEAR(m.inertia[0].mass, 3.0, 1e-15);
  // centre of mass: (1·(0,0,−0.1) + 2·(0.1,0,−0.3)) / 3
  EXPECT_TRUE(m.inertia[0].com.isApprox(Vec3(0.2 / 3, 0, -0.7 / 3), 1e-14));
  // the inertia about the joint axis (y) through the origin, by the parallel-axis theorem:
  // 0.02 + 1·0.1² (link a) + [Iyy of b rotated about y stays 0.01] + 2·(0.1² + 0.3²) (link b)
  Data data(m);
  VecX q = VecX::Zero(1);
  crba(m, data, q);
  EXPECT_NEAR(data.M(0, 0), 0.02 + 0.01 + 0.01 + 2 * (0.01 + 0.09), 1e-14);
  EXPECT_GE(m.frameIndex("b"), 0);
}

TEST(Urdf, FloatingBaseCoordinates) {
  const Model m = loadUrdf(kLeg, {true});
  ASSERT_EQ(m.nv, 8);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(m.jointName[k], kFloatingBaseJointNames[k]);
    EXPECT_FALSE(m.actuated[k]);
  }
  EXPECT_EQ(m.jointType[0], JointType::Prismatic);
  EXPECT_EQ(m.jointType[3], JointType::Revolute);
  EXPECT_TRUE(m.axis[3].isApprox(Vec3::UnitZ())) << "yaw first";
  EXPECT_TRUE(m.axis[5].isApprox(Vec3::UnitX())) << "roll last";
  EXPECT_NEAR(m.inertia[5].mass, 11.0, 1e-12) << "the root link rides on the last virtual joint";
  EXPECT_EQ(m.parent[6], 5);
  EXPECT_NEAR(m.totalMass(), 11.0 + 10.62 + 4.28, 1e-12);
}

TEST(Urdf, AddFrameAndErrors) {
  Model m = loadUrdf(kLeg);
  const int toe = m.addFrame("toe", "ankle", SE3(Mat3::Identity(), Vec3(0.1, 0, 0)));
  EXPECT_EQ(m.frames[toe].body, 1);
  EXPECT_TRUE(m.frames[toe].placement.p.isApprox(Vec3(0.1, 0, -0.449)));
  EXPECT_THROW(m.addFrame("toe", "ankle", SE3()), ModelError);
  EXPECT_THROW(m.addFrame("heel", "no_such_link", SE3()), ModelError);
  EXPECT_THROW(loadUrdf("/nonexistent.urdf"), ModelError);
}

}  // namespace
}  // namespace colloco
