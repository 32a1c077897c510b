// Bullet's inverse dynamics and mass matrix (the benchmark's peer) against colloco's RNEA and
// CRBA on the benchmark's models and on random trees, fixed and floating: the benchmark times
// the same quantities only if these agree.
#include <gtest/gtest.h>

#include <random>

#include "bullet_dynamics.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/model/synthetic.hpp"

namespace colloco {
namespace {

// Both engines are exact in exact arithmetic; only round-off separates them. Max-norm error
// relative to max(1, max-norm of colloco's value).
constexpr double kTolerance = 1e-10;

double relativeError(const MatX& a, const MatX& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// Largest relative disagreement of M and τ over `states` random states.
double worstDisagreement(const Model& model, bullet::BulletDynamics& bt, std::mt19937& rng,
                         int states) {
  Data data(model);
  double worst = 0.0;
  for (int s = 0; s < states; ++s) {
    const VecX q = randomVector(rng, model.nv, -1.5, 1.5);
    const VecX v = randomVector(rng, model.nv, -2, 2);
    const VecX a = randomVector(rng, model.nv, -3, 3);
    bt.setState(q, v, a);
    bt.inverseDynamics();
    bt.massMatrix();
    const VecX tau = rnea(model, data, q, v, a);
    const MatX M = crba(model, data, q);
    worst = std::max({worst, relativeError(bt.tau(), tau), relativeError(bt.M(), M)});
  }
  return worst;
}

std::vector<std::pair<std::string, Model>> models() {
  std::mt19937 rng(7);
  std::vector<std::pair<std::string, Model>> out;
  out.emplace_back("chain12", loadUrdfString(randomChainUrdf(rng, 12), {false}));
  out.emplace_back("quadruped18", loadUrdfString(quadrupedTreeUrdf(), {true}));
  for (bool floating : {false, true}) {
    for (int links : {5, 30, 32}) {
      RandomTreeOptions opt;
      opt.links = links;
      opt.fixedFraction = links == 5 ? 0.2 : 0.0;
      out.emplace_back(std::string(floating ? "floating" : "fixed") + std::to_string(links),
                       loadUrdfString(randomTreeUrdf(rng, opt), {floating}));
    }
  }
  return out;
}

TEST(BulletDynamics, MassMatrixAndInverseDynamicsAgreeWithColloco) {
  std::mt19937 rng(11);
  for (const auto& [name, model] : models()) {
    bullet::BulletDynamics bt(model);
    ASSERT_EQ(bt.nv(), model.nv) << name;
    EXPECT_LT(worstDisagreement(model, bt, rng, 5), kTolerance) << name;
  }
}

TEST(BulletDynamics, DisagreesWithADifferentModel) {
  // the comparison sees a changed mass or joint axis: Bullet built from a perturbed model
  std::mt19937 rng(3);
  RandomTreeOptions opt;
  opt.links = 8;
  const Model model = loadUrdfString(randomTreeUrdf(rng, opt), {true});
  Model heavier = model;
  heavier.inertia.back().mass *= 1.01;
  bullet::BulletDynamics btHeavier(heavier);
  EXPECT_GT(worstDisagreement(model, btHeavier, rng, 3), 1e-6);
  Model turned = model;
  turned.axis.back() = Vec3(turned.axis.back().y(), turned.axis.back().z(), turned.axis.back().x());
  bullet::BulletDynamics btTurned(turned);
  EXPECT_GT(worstDisagreement(model, btTurned, rng, 3), 1e-6);
}

}  // namespace
}  // namespace colloco
