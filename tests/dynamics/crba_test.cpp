// CRBA's mass matrix on trees whose first bodies are massless (the root chain crba projects
// through the first massive body's composite inertia), against the mass matrix read column by
// column from RNEA.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/model/model.hpp"
#include "support/random_tree.hpp"
#include "support/urdf_parts.hpp"

namespace colloco {
namespace {

// A tree below `top`: body (massive) with two branches, one ending in a prismatic joint.
std::string branches(const std::string& top) {
  return test::massiveLink("body", 1.3, "0.05 -0.02 0.1") +
         test::massiveLink("left", 0.4, "0 0 -0.2") +
         test::massiveLink("right", 0.3, "0.1 0 -0.15") +
         test::massiveLink("tip", 0.05, "0 0.01 -0.05") +
         test::urdfJoint("j_body", "revolute", top, "body", "0.02 0.03 -0.1", "0.2 0.1 -0.3",
                         "0.36 0.48 0.8") +
         test::urdfJoint("j_left", "revolute", "body", "left", "0 0.1 0", "0 0 0", "0 1 0") +
         test::urdfJoint("j_right", "revolute", "body", "right", "0 -0.1 0", "0.5 0 0.2", "1 0 0") +
         test::urdfJoint("j_tip", "prismatic", "right", "tip", "0 0 -0.3", "0 0 0", "0 0 1");
}

// Fixed base: a prismatic joint along a rotated non-principal axis and a revolute joint about −z,
// both moving massless links, above the tree.
std::string masslessChainUrdf() {
  return "<robot name=\"chain\"><link name=\"base\"/><link name=\"rail\"/><link name=\"turn\"/>" +
         test::urdfJoint("j_rail", "prismatic", "base", "rail", "0.1 -0.2 0.3", "0.3 -0.5 0.7",
                         "0.6 0 0.8") +
         test::urdfJoint("j_turn", "revolute", "rail", "turn", "0 0.1 0", "0 0 0", "0 0 -1") +
         branches("turn") + "</robot>";
}

// Floating base whose URDF root link is massless and has one child: the root chain is the six
// virtual joints and the root link's.
std::string masslessHubUrdf() {
  return "<robot name=\"hub\"><link name=\"hub\"/>" + branches("hub") + "</robot>";
}

// A massless body with two massive children: no root chain below it.
std::string masslessForkUrdf() {
  return "<robot name=\"fork\"><link name=\"base\"/><link name=\"fork\"/>" +
         test::massiveLink("a", 0.7, "0 0 -0.1") + test::massiveLink("b", 0.5, "0.1 0 0") +
         test::urdfJoint("j_fork", "revolute", "base", "fork", "0 0 0.5", "0 0 0", "0 1 0") +
         test::urdfJoint("j_a", "revolute", "fork", "a", "0.1 0 0", "0.3 0 0", "0 0.6 0.8") +
         test::urdfJoint("j_b", "prismatic", "fork", "b", "-0.1 0 0", "0 0 0", "1 0 0") +
         "</robot>";
}

// M e_k = rnea(q, 0, e_k) − rnea(q, 0, 0), plus the armature on the diagonal.
MatX massFromRnea(const Model& model, const VecX& q) {
  Data data(model);
  const int n = model.nv;
  const VecX zero = VecX::Zero(n);
  const VecX bias = rnea(model, data, q, zero, zero);
  MatX M(n, n);
  for (int k = 0; k < n; ++k) {
    M.col(k) = rnea(model, data, q, zero, VecX::Unit(n, k)) - bias;
  }
  return M;
}

bool isAncestorOrSelf(const Model& model, int a, int i) {
  for (int j = i; j >= 0; j = model.parent[j]) {
    if (j == a) return true;
  }
  return false;
}

void expectMassMatrix(const Model& model, int expectedRootChain) {
  Data data(model);
  ASSERT_EQ(data.rootChain, expectedRootChain);
  const int n = model.nv;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = test::randomVector(rng, n, -2, 2);
    // entries between bodies on different branches are not written: a marker stays
    data.M.setConstant(7.0);
    crba(model, data, q);
    const MatX ref = massFromRnea(model, q);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (isAncestorOrSelf(model, j, i) || isAncestorOrSelf(model, i, j)) {
          EXPECT_NEAR(data.M(i, j), ref(i, j), 1e-12 * (1.0 + ref.norm())) << i << ", " << j;
        } else {
          EXPECT_EQ(data.M(i, j), 7.0) << i << ", " << j;
          EXPECT_NEAR(ref(i, j), 0.0, 1e-12 * (1.0 + ref.norm())) << i << ", " << j;
        }
      }
    }
  }
}

TEST(CrbaRootChain, FixedBaseMasslessPrismaticAndRevolute) {
  expectMassMatrix(loadUrdfString(masslessChainUrdf()), 2);
}

TEST(CrbaRootChain, FloatingBaseWithMasslessRootLink) {
  expectMassMatrix(loadUrdfString(masslessHubUrdf(), {true}), 6);
}

TEST(CrbaRootChain, MasslessForkIsNoChain) {
  expectMassMatrix(loadUrdfString(masslessForkUrdf()), 0);
}

TEST(CrbaRootChain, FloatingRandomTreesWithArmature) {
  for (int seed = 0; seed < 6; ++seed) {
    std::mt19937 rng(300 + seed);
    test::RandomTreeOptions opt;
    opt.links = 4 + 5 * seed;
    Model model = loadUrdfString(test::randomTreeUrdf(rng, opt), {seed % 2 == 0});
    for (int i = 0; i < model.nv; ++i) model.armature[i] = 0.01 * (i + 1);
    expectMassMatrix(model, seed % 2 == 0 ? 5 : 0);
  }
}

// The reference itself: a wrong M (the chain's armature dropped) differs from RNEA's.
TEST(CrbaRootChain, ReferenceDetectsAWrongMatrix) {
  Model model = loadUrdfString(masslessChainUrdf());
  model.armature[0] = 0.5;
  Data data(model);
  const VecX q = VecX::Constant(model.nv, 0.3);
  crba(model, data, q);
  MatX wrong = data.M;
  wrong(0, 0) -= model.armature[0];
  const MatX ref = massFromRnea(model, q);
  EXPECT_NEAR(data.M(0, 0), ref(0, 0), 1e-12);
  EXPECT_GT(std::abs(wrong(0, 0) - ref(0, 0)), 0.1);
}

}  // namespace
}  // namespace colloco
