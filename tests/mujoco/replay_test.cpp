// Replay under PD + feedforward in MuJoCo: exactness on MuJoCo's own rollouts, determinism, and
// tracking of a plan computed by the native engine.
#include "colloco/mujoco/replay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "support/random_tree.hpp"

namespace colloco {
namespace {

// A rollout recorded at the control instants t_k = k·Tc: state before the control and the control
// applied (held) over [t_k, t_k + Tc]. Written with MuJoCo directly, independent of the Replayer.
struct Recording {
  double period = 0;
  std::vector<VecX> q, v, u;

  // Reference that returns the sample nearest to t.
  mj::Reference reference() const {
    return [this](double t, VecX& qs, VecX& vs, VecX& us) {
      const long k = std::clamp<long>(std::lround(t / period), 0, static_cast<long>(q.size()) - 1);
      qs = q[k];
      vs = v[k];
      us = u[k];
    };
  }
};

Recording recordRollout(const Model& model, const mjModel* m, const VecX& q0, int controls,
                        int stepsPerControl, std::mt19937& rng) {
  mj::DataPtr data = mj::makeData(m);
  mjData* d = data.get();
  std::vector<int> qadr, vadr, act;
  for (int i = 0; i < model.nv; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, model.jointName[i].c_str());
    qadr.push_back(m->jnt_qposadr[j]);
    vadr.push_back(m->jnt_dofadr[j]);
    act.push_back(model.actuated[i] ? mj_name2id(m, mjOBJ_ACTUATOR, model.jointName[i].c_str())
                                    : -1);
  }
  for (int i = 0; i < model.nv; ++i) d->qpos[qadr[i]] = q0[i];
  mj_forward(m, d);
  Recording rec;
  rec.period = stepsPerControl * m->opt.timestep;
  const VecX phase = test::randomVector(rng, model.nv, 0, 6.28);
  for (int k = 0; k <= controls; ++k) {
    VecX q(model.nv), v(model.nv), u = VecX::Zero(model.nv);
    for (int i = 0; i < model.nv; ++i) {
      q[i] = d->qpos[qadr[i]];
      v[i] = d->qvel[vadr[i]];
      if (act[i] < 0) continue;
      u[i] = 0.5 * std::sin(8.0 * k * rec.period + phase[i]);
      if (std::isfinite(model.effortLimit[i]))
        u[i] = std::clamp(u[i], -model.effortLimit[i], model.effortLimit[i]);
    }
    rec.q.push_back(q);
    rec.v.push_back(v);
    rec.u.push_back(u);
    for (int i = 0; i < model.nv; ++i) {
      if (act[i] >= 0) d->ctrl[act[i]] = u[i];
    }
    for (int s = 0; s < stepsPerControl; ++s) mj_step(m, d);
  }
  return rec;
}

bool bitwiseEqual(const mj::ReplayResult& a, const mj::ReplayResult& b) {
  if (a.samples.size() != b.samples.size()) return false;
  for (size_t k = 0; k < a.samples.size(); ++k) {
    const auto& x = a.samples[k];
    const auto& y = b.samples[k];
    if (x.t != y.t || x.q != y.q || x.v != y.v || x.tauApplied != y.tauApplied ||
        x.footContact != y.footContact)
      return false;
  }
  return true;
}

TEST(Replay, RecordedRolloutReplaysFeedforwardOnlyFixedBase) {
  std::mt19937 rng(4);
  test::RandomTreeOptions topt;
  topt.links = 8;
  const Model model = loadUrdfString(test::randomTreeUrdf(rng, topt, "tree"));
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "tree.xml");
  const VecX q0 = test::randomVector(rng, model.nv, -0.5, 0.5);
  const Recording rec = recordRollout(model, m.get(), q0, 500, 2, rng);  // 1 s at 500 Hz

  mj::Replayer replayer(model, m.get());
  mj::ReplayOptions opt;
  opt.duration = 1.0;
  opt.controlRate = 500;
  opt.openLoop = true;
  const mj::ReplayResult r1 = replayer.run(rec.reference(), opt);
  const mj::ReplayResult r2 = replayer.run(rec.reference(), opt);
  EXPECT_EQ(r1.metrics.samples, 501);
  EXPECT_LT(r1.metrics.jointMax, 1e-6);
  EXPECT_EQ(r1.metrics.feedbackRatio, 0.0);
  EXPECT_TRUE(bitwiseEqual(r1, r2));
  std::printf("fixed-base open-loop replay of a MuJoCo rollout: joint max error %.3g rad\n",
              r1.metrics.jointMax);
  // the motion is not trivial
  double travel = 0;
  for (const VecX& q : rec.q) travel = std::max(travel, (q - rec.q.front()).cwiseAbs().maxCoeff());
  EXPECT_GT(travel, 0.05);
}

TEST(Replay, RecordedRolloutReplaysFeedforwardOnlyFloatingWithContact) {
  UrdfOptions uo;
  uo.floatingBase = true;
  Model model = loadUrdfString(quadrupedTreeUrdf(), uo);
  mj::MjcfOptions mopt;
  for (const Frame& f : std::vector<Frame>(model.frames)) {
    if (f.isLink && f.name.find("foot") != std::string::npos)
      mopt.contactSpheres.push_back({f.name, 0.02});
  }
  ASSERT_EQ(mopt.contactSpheres.size(), 4u);
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model, mopt), "quadruped.xml");
  VecX q0 = VecX::Zero(model.nv);
  q0[2] = 0.35;  // dropped onto the floor: contacts during the rollout
  std::mt19937 rng(8);
  const Recording rec = recordRollout(model, m.get(), q0, 400, 2, rng);  // 0.8 s at 500 Hz

  mj::Replayer replayer(model, m.get());
  mj::ReplayOptions opt;
  opt.duration = 0.8;
  opt.controlRate = 500;
  opt.openLoop = true;
  opt.cyclePeriod = 0.2;
  for (const auto& s : mopt.contactSpheres) opt.footGeoms.push_back(s.frame);
  const mj::ReplayResult r1 = replayer.run(rec.reference(), opt);
  const mj::ReplayResult r2 = replayer.run(rec.reference(), opt);
  EXPECT_LT(r1.metrics.jointMax, 1e-6);
  EXPECT_LT(r1.metrics.basePositionMax, 1e-6);
  EXPECT_LT(r1.metrics.baseOrientationMax, 1e-6);
  EXPECT_LT(std::abs(r1.metrics.forwardSpeedError), 1e-6);
  EXPECT_TRUE(bitwiseEqual(r1, r2));
  EXPECT_FALSE(r1.metrics.fell);  // only the feet can touch the floor here
  EXPECT_EQ(r1.metrics.cycles, 4.0);
  bool anyContact = false;
  for (const auto& s : r1.samples)
    for (bool c : s.footContact) anyContact = anyContact || c;
  EXPECT_TRUE(anyContact);
  std::printf("floating open-loop replay with contact: joint max %.3g rad, base %.3g m, %.3g rad\n",
              r1.metrics.jointMax, r1.metrics.basePositionMax, r1.metrics.baseOrientationMax);
}

// A plan from the native engine, q*(t) = q0 + A sin(ω t) with u_ff = RNEA(q*, v*, a*), tracked
// in MuJoCo: PD + feedforward follows it closely, feedforward alone drifts more.
TEST(Replay, NativeInverseDynamicsPlanTracks) {
  std::mt19937 rng(6);
  const Model model = loadUrdfString(randomChainUrdf(rng, 4, "chain"));
  mj::MjcfOptions mopt;
  mopt.integrator = mj::Integrator::RK4;
  mopt.timestep = 0.0005;
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model, mopt), "chain.xml");
  const VecX q0 = test::randomVector(rng, model.nv, -0.5, 0.5);
  const VecX amp = test::randomVector(rng, model.nv, 0.1, 0.3);
  const double w = 3.0;
  auto data = std::make_shared<Data>(model);
  const mj::Reference plan = [&, data](double t, VecX& q, VecX& v, VecX& u) {
    const VecX s = (w * t) * VecX::Ones(model.nv);
    q = q0 + amp.cwiseProduct(s.array().sin().matrix());
    v = w * amp.cwiseProduct(s.array().cos().matrix());
    const VecX a = -w * w * amp.cwiseProduct(s.array().sin().matrix());
    u = rnea(model, *data, q, v, a);
  };
  // gains from the mass matrix at q0: natural frequency 40 rad/s, damping ratio 1
  Data d0(model);
  crba(model, d0, q0);
  mj::ReplayOptions opt;
  opt.duration = 2.0;
  opt.controlRate = 1000;
  opt.kp = 1600.0 * d0.M.diagonal();
  opt.kd = 80.0 * d0.M.diagonal();
  mj::Replayer replayer(model, m.get());
  const mj::ReplayResult closed = replayer.run(plan, opt);
  opt.openLoop = true;
  const mj::ReplayResult open = replayer.run(plan, opt);
  std::printf(
      "native plan in MuJoCo: PD+ff joint RMS %.3g rad (max %.3g, feedback ratio %.3g); "
      "ff only RMS %.3g rad\n",
      closed.metrics.jointRms, closed.metrics.jointMax, closed.metrics.feedbackRatio,
      open.metrics.jointRms);
  EXPECT_LT(closed.metrics.jointMax, 1e-2);
  EXPECT_LT(closed.metrics.feedbackRatio, 0.2);
  EXPECT_LE(closed.metrics.jointRms, open.metrics.jointRms);
  ASSERT_EQ(closed.metrics.joints.size(), static_cast<size_t>(model.nv));
  EXPECT_EQ(closed.metrics.joints[0].joint, model.jointName[0]);
}

// A command latency L delays what the drives receive: the feedforward recorded at t is the
// plan's at t − L (the plan's start value before L), while the tracking error is measured
// against the plan at t; without it, the feedforward is the plan's at t.
TEST(Replay, CommandLatencyDelaysTheCommands) {
  std::mt19937 rng(8);
  const Model model = loadUrdfString(randomChainUrdf(rng, 3, "chain"));
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "chain.xml");
  mj::Replayer replayer(model, m.get());
  const double w = 5.0;
  const mj::Reference plan = [&](double t, VecX& q, VecX& v, VecX& u) {
    q = VecX::Constant(model.nv, 0.2 * std::sin(w * t));
    v = VecX::Constant(model.nv, 0.2 * w * std::cos(w * t));
    u = VecX::Constant(model.nv, 0.3 * std::sin(w * t));
  };
  mj::ReplayOptions opt;
  opt.duration = 0.5;
  opt.controlRate = 1000;
  opt.kpDefault = 20.0;
  opt.kdDefault = 0.5;
  const mj::ReplayResult prompt = replayer.run(plan, opt);
  opt.commandLatency = 0.02;
  const mj::ReplayResult late = replayer.run(plan, opt);
  ASSERT_EQ(prompt.samples.size(), late.samples.size());
  for (const auto& s : late.samples) {
    const double expected = 0.3 * std::sin(w * std::max(0.0, s.t - 0.02));
    EXPECT_NEAR(s.tauFeedforward[0], expected, 1e-12) << "t = " << s.t;
    EXPECT_NEAR(s.qPlan[0], 0.2 * std::sin(w * s.t), 1e-12) << "t = " << s.t;
  }
  for (const auto& s : prompt.samples)
    EXPECT_NEAR(s.tauFeedforward[0], 0.3 * std::sin(w * s.t), 1e-12) << "t = " << s.t;
  EXPECT_GT(late.metrics.jointRms, prompt.metrics.jointRms);
  opt.commandLatency = -0.01;
  EXPECT_THROW(replayer.run(plan, opt), std::invalid_argument);
}

// The start's offsets and a push reach the simulation: the first sample is the plan's state plus
// the offsets; a push changes nothing before it starts and the motion after it.
TEST(Replay, InitialOffsetsAndPushesReachTheSimulation) {
  std::mt19937 rng(9);
  const Model model = loadUrdfString(randomChainUrdf(rng, 3, "chain"));
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "chain.xml");
  mj::Replayer replayer(model, m.get());
  const mj::Reference still = [&](double, VecX& q, VecX& v, VecX& u) {
    q = VecX::Constant(model.nv, 0.1);
    v = u = VecX::Zero(model.nv);
  };
  mj::ReplayOptions opt;
  opt.duration = 0.3;
  opt.kpDefault = 5.0;
  opt.kdDefault = 0.1;
  const mj::ReplayResult calm = replayer.run(still, opt);
  mj::ReplayOptions offset = opt;
  offset.initialPositionOffset = test::randomVector(rng, model.nv, -0.05, 0.05);
  offset.initialVelocityOffset = test::randomVector(rng, model.nv, -0.5, 0.5);
  const mj::ReplayResult started = replayer.run(still, offset);
  for (int i = 0; i < model.nv; ++i) {
    EXPECT_DOUBLE_EQ(started.samples[0].q[i], 0.1 + offset.initialPositionOffset[i]);
    EXPECT_DOUBLE_EQ(started.samples[0].v[i], offset.initialVelocityOffset[i]);
  }
  mj::ReplayOptions pushed = opt;
  pushed.pushes.push_back({model.bodyName.back(), 0.1, 0.05, Vec3(0.0, 20.0, 20.0)});
  const mj::ReplayResult hit = replayer.run(still, pushed);
  double before = 0.0, after = 0.0;
  for (size_t k = 0; k < hit.samples.size(); ++k) {
    const double d = (hit.samples[k].q - calm.samples[k].q).norm();
    (hit.samples[k].t <= 0.1 ? before : after) += d;
  }
  EXPECT_EQ(before, 0.0);
  EXPECT_GT(after, 1e-3);
  pushed.pushes[0].body = "no_such_body";
  EXPECT_THROW(replayer.run(still, pushed), std::invalid_argument);
}

TEST(Replay, SaturatesAtEffortLimits) {
  std::mt19937 rng(12);
  const Model model = loadUrdfString(randomChainUrdf(rng, 2, "chain"));
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "chain.xml");
  mj::Replayer replayer(model, m.get());
  mj::ReplayOptions opt;
  opt.duration = 0.1;
  const mj::Reference huge = [&](double, VecX& q, VecX& v, VecX& u) {
    q = VecX::Constant(model.nv, 1.0);
    v = VecX::Zero(model.nv);
    u = VecX::Constant(model.nv, 1e9);
  };
  const mj::ReplayResult r = replayer.run(huge, opt);
  for (const auto& s : r.samples) {
    for (int i = 0; i < model.nv; ++i) {
      ASSERT_TRUE(std::isfinite(model.effortLimit[i]));
      EXPECT_EQ(s.tauApplied[i], model.effortLimit[i]);
    }
  }
  EXPECT_EQ(r.metrics.saturatedFraction, 1.0);
}

TEST(Replay, PeriodicReferenceShiftsEachCycle) {
  const mj::Reference cycle = [](double t, VecX& q, VecX& v, VecX& u) {
    q = VecX::Constant(7, t);  // a ramp: x advances 0.5 per cycle of 0.5 s
    v = VecX::Ones(7);
    u = VecX::Constant(7, 2.0);
  };
  VecX shift = VecX::Zero(7);
  shift[0] = 0.5;
  const mj::Reference gait = mj::periodicReference(cycle, 1.0, 0.5, shift);
  VecX q, v, u;
  gait(1.2, q, v, u);
  EXPECT_DOUBLE_EQ(q[0], 1.2);
  gait(1.7, q, v, u);  // cycle 1: 1.2 + 0.5
  EXPECT_DOUBLE_EQ(q[0], 1.7);
  EXPECT_DOUBLE_EQ(q[1], 1.2);  // not shifted
  gait(2.45, q, v, u);          // cycle 2
  EXPECT_DOUBLE_EQ(q[0], 1.45 + 1.0);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(u[0], 2.0);
}

TEST(Replay, RejectsBadSetups) {
  std::mt19937 rng(1);
  const Model model = loadUrdfString(randomChainUrdf(rng, 2, "chain"));
  mj::MjcfOptions noMotors;
  noMotors.actuators = false;
  const mj::ModelPtr bare = mj::loadXmlString(mj::exportMjcf(model, noMotors), "bare.xml");
  EXPECT_THROW(mj::Replayer(model, bare.get()), std::invalid_argument);
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "chain.xml");
  mj::Replayer replayer(model, m.get());
  mj::ReplayOptions opt;
  opt.controlRate = 300;  // 3.33 steps of 1 ms
  const mj::Reference still = [&](double, VecX& q, VecX& v, VecX& u) {
    q = v = u = VecX::Zero(model.nv);
  };
  EXPECT_THROW(replayer.run(still, opt), std::invalid_argument);
  opt.controlRate = 1000;
  const mj::Reference wrong = [](double, VecX& q, VecX& v, VecX& u) { q = v = u = VecX::Zero(1); };
  EXPECT_THROW(replayer.run(wrong, opt), std::invalid_argument);
}

}  // namespace
}  // namespace colloco
