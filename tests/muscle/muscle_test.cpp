// The paper's muscle relations (Figs. 1–3), the kick leg's muscle file, and exact derivatives of
// muscle torques and of the musculoskeletal dynamics against central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "colloco/model/synthetic.hpp"
#include "colloco/muscle/musculoskeletal_dynamics.hpp"
#include "support/alloc_counter.hpp"

namespace colloco {
namespace {

const std::string kLeg = std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf";
const std::string kMuscles = std::string(COLLOCO_MODELS_DIR) + "/kick_leg/muscles.yaml";

TEST(ForceVelocity, PaperFigure1Points) {
  const double vmax = -1.2;
  for (auto [c3, c4] : {std::pair{0.1, 0.02}, std::pair{1.0, 0.1}}) {
    EXPECT_DOUBLE_EQ(forceVelocity(0.0, vmax, c3, c4), 1.0);
    EXPECT_NEAR(forceVelocity(vmax, vmax, c3, c4), 0.0, 1e-15);
    EXPECT_NEAR(forceVelocity(1e6, vmax, c3, c4), 1.33, 1e-4) << "eccentric limit";
    EXPECT_GT(forceVelocity(0.1, vmax, c3, c4), 1.0);
    EXPECT_LT(forceVelocity(0.5 * vmax, vmax, c3, c4), 1.0);
    // continuous at zero from both sides
    EXPECT_NEAR(forceVelocity(1e-9, vmax, c3, c4), forceVelocity(-1e-9, vmax, c3, c4), 1e-6);
  }
  // a slow muscle (small c3) loses force faster with contraction than a fast one: at half the
  // maximum velocity f = 0.5 / (1 + 0.5 / c3)
  EXPECT_NEAR(forceVelocity(-0.6, vmax, 0.1, 0.02), 0.5 / 6.0, 1e-12);
  EXPECT_NEAR(forceVelocity(-0.6, vmax, 1.0, 0.1), 0.5 / 1.5, 1e-12);
}

TEST(TensionLength, PaperFigure2PeakAt1_1L0) {
  const double l0 = 0.1, c1 = 0.017, c2 = 0.015;
  EXPECT_DOUBLE_EQ(tensionLength(1.1 * l0, l0, c1, c2), 1.0);
  for (double x : {0.5, 0.8, 0.95, 1.05, 1.2, 1.5}) {
    EXPECT_LT(tensionLength(x * 1.1 * l0, l0, c1, c2), 1.0) << x;
  }
  // e^{−(0.2)³ / c1} at 80 % of the optimum, e^{−(0.2)³ / c2} at 120 %
  EXPECT_NEAR(tensionLength(0.8 * 1.1 * l0, l0, c1, c2), std::exp(-0.008 / c1), 1e-12);
  EXPECT_NEAR(tensionLength(1.2 * 1.1 * l0, l0, c1, c2), std::exp(-0.008 / c2), 1e-12);
}

TEST(Activation, PaperFigure3) {
  const double b1 = 7;
  EXPECT_EQ(activationFactor(0.0, b1), 0.0);
  EXPECT_NEAR(activationFactor(1.0 / 7.0, b1), 0.5, 1e-12) << "half force at b1 γ = 1";
  EXPECT_GT(activationFactor(1.0, b1), 0.997);
  // γ̇ = b2 (b3 u − γ): first-order rise to b3 u with time constant 1 / b2
  MuscleModel mm;
  VecX u(1), g(1), gd(1);
  u << 1.0;
  g << 0.25;
  activationDynamics(mm, u, g, gd);
  EXPECT_DOUBLE_EQ(gd[0], 7.0 * (1.0 - 0.25));
}

// Central differences of the scalar relations: h = 1e-6 gives truncation O(h²) ≈ 1e-12 and
// round-off O(ε / h) ≈ 1e-10 relative to the function's scale.
TEST(Relations, DerivativesMatchCentralDifferences) {
  const double h = 1e-6;
  for (double v : {-1.0, -0.5, -0.01, 0.01, 0.3, 2.0}) {
    double d;
    forceVelocity(v, -1.2, 0.5, 0.05, &d);
    const double fd =
        (forceVelocity(v + h, -1.2, 0.5, 0.05) - forceVelocity(v - h, -1.2, 0.5, 0.05)) / (2 * h);
    EXPECT_NEAR(d, fd, 1e-7 * std::max(1.0, std::abs(fd))) << v;
  }
  for (double l : {0.06, 0.1, 0.109, 0.111, 0.13, 0.15}) {
    double d;
    tensionLength(l, 0.1, 0.017, 0.015, &d);
    const double fd =
        (tensionLength(l + h, 0.1, 0.017, 0.015) - tensionLength(l - h, 0.1, 0.017, 0.015)) /
        (2 * h);
    EXPECT_NEAR(d, fd, 1e-6 * std::max(1.0, std::abs(fd))) << l;
  }
  for (double g : {0.01, 0.1, 0.3, 0.9}) {
    double d;
    activationFactor(g, 7, &d);
    const double fd = (activationFactor(g + h, 7) - activationFactor(g - h, 7)) / (2 * h);
    EXPECT_NEAR(d, fd, 1e-7 * std::max(1.0, std::abs(fd))) << g;
    // second derivative against central differences of the exact first derivative (same
    // truncation error, O(h²) ~ 1e-10 relative for these smooth values)
    double dp = 0, dm = 0;
    activationFactor(g + h, 7, &dp);
    activationFactor(g - h, 7, &dm);
    const double fd2 = (dp - dm) / (2 * h);
    EXPECT_NEAR(activationFactorSecondDerivative(g, 7), fd2, 1e-7 * std::max(1.0, std::abs(fd2)))
        << g;
  }
  EXPECT_EQ(activationFactorSecondDerivative(-0.1, 7), 0.0);
}

// Second derivatives of the relations, moment arms and passive torques against central
// differences of their exact first derivatives: with h = 1e-6 the truncation is O(h² f⁗) and
// the round-off O(ε |f'| / h) ≈ 1e-10 relative, so 1e-6 relative to max(1, |f''|) holds with
// room on these smooth branches (evaluation points away from the kinks).
TEST(Relations, SecondDerivativesMatchCentralDifferences) {
  const double h = 1e-6;
  auto check = [&](double exact, double dp, double dm, const std::string& what, double at) {
    const double fd = (dp - dm) / (2 * h);
    EXPECT_NEAR(exact, fd, 1e-6 * std::max(1.0, std::abs(fd))) << what << " at " << at;
  };
  for (double v : {-1.0, -0.5, -0.01, 0.01, 0.3, 2.0}) {
    double dp, dm;
    forceVelocity(v + h, -1.2, 0.5, 0.05, &dp);
    forceVelocity(v - h, -1.2, 0.5, 0.05, &dm);
    check(forceVelocitySecondDerivative(v, -1.2, 0.5, 0.05), dp, dm, "f_FV", v);
  }
  EXPECT_EQ(forceVelocitySecondDerivative(-1.5, -1.2, 0.5, 0.05), 0.0) << "clamped";
  for (double l : {0.06, 0.1, 0.109, 0.111, 0.13, 0.15}) {
    double dp, dm;
    tensionLength(l + h, 0.1, 0.017, 0.015, &dp);
    tensionLength(l - h, 0.1, 0.017, 0.015, &dm);
    check(tensionLengthSecondDerivative(l, 0.1, 0.017, 0.015), dp, dm, "f_TL", l);
  }
  const Model model = loadUrdf(kLeg);
  const MuscleModel mm = loadMuscles(kMuscles, model);
  for (const MuscleParameters& p : mm.muscles)
    for (const MomentArm& a : p.arms)
      for (double q : {-0.3, 0.4, 1.2, 2.0}) {
        double dp, dm;
        a.arm(q + h, &dp);
        a.arm(q - h, &dm);
        check(a.curvature(q), dp, dm, p.name, q);
      }
  ASSERT_FALSE(mm.passive.empty());
  for (const PassiveTorque& pt : mm.passive)
    for (double q : {-0.4, 0.3, 1.0, 2.2}) {
      double dp, dm;
      pt.torque(q + h, 0.0, &dp);
      pt.torque(q - h, 0.0, &dm);
      check(pt.curvature(q), dp, dm, "passive", q);
    }
}

// The Hessian of λᵀτ(q, q̇, γ) against central differences of the exact gradient λᵀ[∂τ/∂q,
// ∂τ/∂q̇, ∂τ/∂γ], on the kick leg (two biarticular muscles, passive torques) at random states with
// shortening and lengthening fibres. Step h = 1e-6: truncation O(h²) and round-off
// O(ε |∇φ| / h) ≈ 1e-10 |∇φ|; forces reach 10³ N, so the bound is 1e-6 relative to the largest
// entry. The same comparison against another weight's differences shows the check can fail.
TEST(MuscleTorques, WeightedHessianMatchesCentralDifferencesOfTheJacobian) {
  const Model model = loadUrdf(kLeg);
  const MuscleModel mm = loadMuscles(kMuscles, model);
  MuscleData md(mm);
  const int nv = 2, nm = mm.size(), n = 2 * nv + nm;
  std::mt19937 rng(11);
  auto gradient = [&](const VecX& y, const VecX& lambda) {
    muscleTorques(mm, md, y.head(nv), y.segment(nv, nv), y.tail(nm), true);
    VecX g(n);
    g << md.dtau_dq.transpose() * lambda, md.dtau_dv.transpose() * lambda,
        md.dtau_dgamma.transpose() * lambda;
    return g;
  };
  int lengthening = 0, shortening = 0;
  for (int trial = 0; trial < 40; ++trial) {
    VecX y(n);
    y << randomVector(rng, 1, -0.4, 1.5), randomVector(rng, 1, 0.1, 2.0),
        randomVector(rng, 2, -8, 8), randomVector(rng, nm, 0.01, 0.9);
    const VecX lambda = randomVector(rng, nv, -1.0, 1.0);
    MatX H(n, n);
    muscleTorqueWeightedHessian(mm, md, y.head(nv), y.segment(nv, nv), y.tail(nm), lambda, H);
    muscleTorques(mm, md, y.head(nv), y.segment(nv, nv), y.tail(nm), false);
    for (int i = 0; i < nm; ++i) (md.velocity[i] > 0 ? lengthening : shortening) += 1;
    const double h = 1e-6;
    MatX Hfd(n, n), HfdOther(n, n);
    const VecX other = lambda + VecX::Constant(nv, 0.1);
    for (int k = 0; k < n; ++k) {
      VecX yp = y, ym = y;
      yp[k] += h;
      ym[k] -= h;
      Hfd.col(k) = (gradient(yp, lambda) - gradient(ym, lambda)) / (2 * h);
      HfdOther.col(k) = (gradient(yp, other) - gradient(ym, other)) / (2 * h);
    }
    const double scale = std::max(1.0, Hfd.cwiseAbs().maxCoeff());
    EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale) << "symmetric";
    EXPECT_LT((H - Hfd).cwiseAbs().maxCoeff(), 1e-6 * scale) << "trial " << trial << "\n"
                                                             << H << "\n\n"
                                                             << Hfd;
    EXPECT_GT((H - HfdOther).cwiseAbs().maxCoeff(), 1e-3 * scale) << "another weight passes";
  }
  EXPECT_GT(lengthening, 10);
  EXPECT_GT(shortening, 10);
}

TEST(KickLegMuscles, FileAndMomentArms) {
  const Model model = loadUrdf(kLeg);
  const MuscleModel mm = loadMuscles(kMuscles, model);
  ASSERT_EQ(mm.size(), 5);
  EXPECT_EQ(mm.muscles[0].name, "hip_flexors");
  EXPECT_EQ(mm.muscles[4].name, "vasti");
  const MuscleParameters& vasti = mm.muscles[mm.index("vasti")];
  ASSERT_EQ(vasti.arms.size(), 1u);
  const MomentArm& arm = vasti.arms[0];
  // 0.06 m at 165° internal knee angle, 0.04 m at 45°; it extends the knee (negative sign)
  EXPECT_NEAR(arm.arm(M_PI - 165.0 * M_PI / 180.0), -0.06, 1e-4);
  EXPECT_NEAR(arm.arm(M_PI - 45.0 * M_PI / 180.0), -0.04, 1e-4);
  // the excursion is the integral of the arm: check by the trapezoidal rule
  double integral = 0.0;
  const int n = 20000;
  const double a = arm.qRef, b = 2.0;
  for (int k = 0; k < n; ++k) {
    const double s0 = a + (b - a) * k / n, s1 = a + (b - a) * (k + 1) / n;
    integral += 0.5 * (arm.arm(s0) + arm.arm(s1)) * (s1 - s0);
  }
  EXPECT_NEAR(arm.excursion(b), integral, 1e-9);
  // fibre length is optimal at the reference posture
  MuscleData md(mm);
  VecX q(2), v = VecX::Zero(2), g = VecX::Constant(5, 0.5);
  q << 0.2, 0.8;
  muscleTorques(mm, md, q, v, g, false);
  EXPECT_NEAR(md.length[mm.index("hip_flexors")], 0.11, 1e-15);
  EXPECT_NEAR(md.length[mm.index("vasti")], 0.08, 1e-15);
  // at full activation the vasti extend the knee (negative torque on the flexion coordinate)
  VecX only = VecX::Zero(5);
  only[mm.index("vasti")] = 1.0;
  muscleTorques(mm, md, q, v, only, false);
  EXPECT_LT(md.activeTorque[1], -200.0);
  EXPECT_DOUBLE_EQ(md.activeTorque[0], 0.0);
}

TEST(KickLegMuscles, BadFileIsAnError) {
  const Model model = loadUrdf(kLeg);
  EXPECT_THROW(loadMuscles("/nonexistent.yaml", model), std::runtime_error);
}

// Jacobians of muscle torques and of ẋ against central differences. With h = 1e-6 on unit-scale
// states the error is O(h²·f''') + O(ε·|f| / h); forces reach 10³ N, so the bound is relative to
// the largest entry: 1e-6 · max(1, |J|∞).
TEST(MusculoskeletalDynamics, JacobianMatchesCentralDifferences) {
  auto model = std::make_shared<Model>(loadUrdf(kLeg));
  auto mm = std::make_shared<MuscleModel>(loadMuscles(kMuscles, *model));
  MusculoskeletalDynamics dyn(model, mm);
  ASSERT_EQ(dyn.nx(), 9);
  ASSERT_EQ(dyn.nu(), 5);
  std::mt19937 rng(3);
  const int nx = dyn.nx(), nu = dyn.nu();
  VecX p(0);
  for (int trial = 0; trial < 30; ++trial) {
    VecX x(nx), u(nu);
    x << randomVector(rng, 1, -0.4, 1.5), randomVector(rng, 1, 0.1, 2.0),
        randomVector(rng, 2, -8, 8), randomVector(rng, 5, 0.01, 0.9);
    u = randomVector(rng, 5, 0.0, 1.0);
    VecX f(nx);
    MatX Jx(nx, nx), Ju(nx, nu), Jp(nx, 0);
    dyn.jacobian(0.0, x, u, p, f, Jx, Ju, Jp);
    VecX f0(nx);
    dyn.eval(0.0, x, u, p, f0);
    EXPECT_LT((f - f0).norm(), 1e-12 * (1 + f.norm()));
    const double h = 1e-6;
    MatX JxFd(nx, nx), JuFd(nx, nu);
    VecX fp(nx), fm(nx);
    for (int k = 0; k < nx; ++k) {
      VecX xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      dyn.eval(0.0, xp, u, p, fp);
      dyn.eval(0.0, xm, u, p, fm);
      JxFd.col(k) = (fp - fm) / (2 * h);
    }
    for (int k = 0; k < nu; ++k) {
      VecX up = u, um = u;
      up[k] += h;
      um[k] -= h;
      dyn.eval(0.0, x, up, p, fp);
      dyn.eval(0.0, x, um, p, fm);
      JuFd.col(k) = (fp - fm) / (2 * h);
    }
    const double scale = std::max(1.0, JxFd.cwiseAbs().maxCoeff());
    EXPECT_LT((Jx - JxFd).cwiseAbs().maxCoeff(), 1e-6 * scale) << "trial " << trial << "\n"
                                                               << Jx << "\n\n"
                                                               << JxFd;
    EXPECT_LT((Ju - JuFd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, JuFd.cwiseAbs().maxCoeff()));
  }
}

// The exact weighted Hessian of ẋ against central differences of wᵀ[Jx Ju] (the exact Jacobian),
// on the kick leg as given and with URDF damping and smoothed friction on both joints, at random
// states. h = 1e-6: truncation O(h²) and round-off O(ε |wᵀJ| / h) ≈ 1e-10 |wᵀJ|; entries reach
// 10⁴, so the bound is 1e-6 relative to the largest. Differences for another weight must not
// match (the check can fail).
TEST(MusculoskeletalDynamics, WeightedHessianMatchesCentralDifferencesOfTheJacobian) {
  for (bool friction : {false, true}) {
    auto base = loadUrdf(kLeg);
    if (friction)
      for (int i = 0; i < base.nv; ++i) {
        base.damping[i] = 0.7;
        base.coulombFriction[i] = 2.0;
      }
    auto model = std::make_shared<Model>(base);
    auto mm = std::make_shared<MuscleModel>(loadMuscles(kMuscles, *model));
    MusculoskeletalDynamics dyn(model, mm);
    ASSERT_TRUE(dyn.hasWeightedHessian());
    const int nx = dyn.nx(), nu = dyn.nu(), s = nx + nu;
    std::mt19937 rng(friction ? 5 : 4);
    VecX p(0), f(nx);
    MatX Jx(nx, nx), Ju(nx, nu), Jp(nx, 0);
    auto weightedJacobian = [&](const VecX& z, const VecX& w) {
      dyn.jacobian(0.0, z.head(nx), z.tail(nu), p, f, Jx, Ju, Jp);
      VecX g(s);
      g << Jx.transpose() * w, Ju.transpose() * w;
      return g;
    };
    for (int trial = 0; trial < 20; ++trial) {
      VecX z(s);
      z << randomVector(rng, 1, -0.4, 1.5), randomVector(rng, 1, 0.1, 2.0),
          randomVector(rng, 2, friction ? -0.5 : -8, friction ? 0.5 : 8),
          randomVector(rng, 5, 0.01, 0.9), randomVector(rng, 5, 0.0, 1.0);
      const VecX w = randomVector(rng, nx, -1.0, 1.0), other = w + VecX::Constant(nx, 0.2);
      dyn.jacobian(0.0, z.head(nx), z.tail(nu), p, f, Jx, Ju, Jp);
      MatX H(s, s);
      dyn.weightedHessian(0.0, z.head(nx), z.tail(nu), p, w, Jx, Ju, H);
      const double h = 1e-6;
      MatX Hfd(s, s), HfdOther(s, s);
      for (int k = 0; k < s; ++k) {
        VecX zp = z, zm = z;
        zp[k] += h;
        zm[k] -= h;
        Hfd.col(k) = (weightedJacobian(zp, w) - weightedJacobian(zm, w)) / (2 * h);
        HfdOther.col(k) = (weightedJacobian(zp, other) - weightedJacobian(zm, other)) / (2 * h);
      }
      const double scale = std::max(1.0, Hfd.cwiseAbs().maxCoeff());
      EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale) << "symmetric";
      EXPECT_LT((H - Hfd).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << (friction ? "friction, " : "") << "trial " << trial << "\n"
          << H << "\n\n"
          << Hfd;
      EXPECT_GT((H - HfdOther).cwiseAbs().maxCoeff(), 1e-3 * scale) << "another weight passes";
    }
  }
}

TEST(MusculoskeletalDynamics, WeightedHessianDoesNotAllocate) {
  auto model = std::make_shared<Model>(loadUrdf(kLeg));
  auto mm = std::make_shared<MuscleModel>(loadMuscles(kMuscles, *model));
  MusculoskeletalDynamics dyn(model, mm);
  VecX x = VecX::Constant(9, 0.3), u = VecX::Constant(5, 0.5), p(0), f(9), w = VecX::Ones(9);
  MatX Jx(9, 9), Ju(9, 5), Jp(9, 0), H(14, 14);
  dyn.jacobian(0.0, x, u, p, f, Jx, Ju, Jp);
  dyn.weightedHessian(0.0, x, u, p, w, Jx, Ju, H);
  test::AllocationGuard guard;
  dyn.weightedHessian(0.0, x, u, p, w, Jx, Ju, H);
  EXPECT_EQ(guard.count(), 0u);
}

TEST(MusculoskeletalDynamics, NoHeapAllocation) {
  auto model = std::make_shared<Model>(loadUrdf(kLeg));
  auto mm = std::make_shared<MuscleModel>(loadMuscles(kMuscles, *model));
  MusculoskeletalDynamics dyn(model, mm);
  VecX x = VecX::Constant(9, 0.3), u = VecX::Constant(5, 0.5), p(0), f(9);
  MatX Jx(9, 9), Ju(9, 5), Jp(9, 0);
  test::AllocationGuard guard;
  dyn.eval(0.0, x, u, p, f);
  dyn.jacobian(0.0, x, u, p, f, Jx, Ju, Jp);
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace colloco
