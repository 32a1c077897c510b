// The figures of a run (scenarios/cli/run_figures.hpp), built from small synthetic replays of
// the shipped quadruped (floating base, point feet), humanoid (flat soles) and slider (fixed
// base): what each figure shows, its styles and legends, the figures that do not apply, and
// inputs that do not fit.
#include "run_figures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;
using cli::RunFigureData;
using report::Figure;
using report::Panel;
using report::Series;

const std::string kModels = std::string(COLLOCO_SOURCE_DIR) + "/models/";

// A replay of `model` over [0, 1) s at 50 samples: a sine motion, MuJoCo a little off the plan,
// the feet in stance in turns; and a two-phase plan on [0, 1] s with per-phase contacts.
struct Synthetic {
  Model model;
  mj::ReplayResult replay;
  Trajectory plan;
  RunFigureData data;

  Synthetic(Model m, const std::vector<cli::FigureFoot>& feet) : model(std::move(m)) {
    const int nv = model.nv, n = 50;
    const size_t nf = feet.size();
    for (int k = 0; k < n; ++k) {
      mj::ReplaySample s;
      s.t = 0.02 * k;
      s.qPlan = VecX::Zero(nv);
      for (int i = 0; i < nv; ++i) s.qPlan[i] = 0.1 * std::sin(3.0 * s.t + i);
      if (model.floatingBase) s.qPlan[2] = 0.3;
      s.q = s.qPlan + VecX::Constant(nv, 0.01 * s.t);
      s.vPlan = VecX::Constant(nv, std::cos(s.t));
      s.v = s.vPlan * 1.1;
      s.tauFeedforward = VecX::Zero(nv);
      s.tauApplied = VecX::Zero(nv);
      for (int i = 0; i < nv; ++i)
        if (model.actuated[i]) {
          s.tauFeedforward[i] = std::sin(5.0 * s.t);
          s.tauApplied[i] = s.tauFeedforward[i] + 0.2;
        }
      s.tauActuatorModel = VecX::Zero(nv);
      for (size_t f = 0; f < nf; ++f) {
        // foot f planned in stance in the first half for even f, the second half for odd f;
        // MuJoCo touches down 0.06 s late
        const bool firstHalf = s.t < 0.5;
        s.footPlanned.push_back((f % 2 == 0) == firstHalf);
        s.footContact.push_back((f % 2 == 0) ? s.t < 0.5 : s.t >= 0.56);
        s.footForce.push_back(s.footContact.back() ? Vec3(1.0, -2.0, 30.0) : Vec3::Zero());
        s.footCop.push_back(Vec3::Constant(kNaN));
      }
      replay.samples.push_back(s);
    }
    for (int p = 0; p < 2; ++p) {
      TrajectoryPhase ph;
      ph.name = p == 0 ? "first" : "second";
      ph.startTime = 0.5 * p;
      ph.times = {0.5 * p, 0.5 * p + 0.25, 0.5 * p + 0.5};
      ph.states = Eigen::MatrixXd::Zero(2 * nv, 3);
      for (int j = 0; j < 3; ++j) {
        ph.states.col(j).head(nv) = replay.samples[0].qPlan;
        if (model.floatingBase) ph.states(2, j) = 0.3;
      }
      ph.stateDerivatives = Eigen::MatrixXd::Zero(2 * nv, 3);
      int nu = 0;
      for (int i = 0; i < nv; ++i) nu += model.actuated[i];
      ph.controls = Eigen::MatrixXd::Constant(nu, 3, 0.5 * (p + 1));
      for (size_t f = 0; f < nf; ++f)
        if ((f % 2 == 0) == (p == 0)) ph.contacts.push_back(feet[f].name);
      plan.phases.push_back(ph);
    }
    data.model = &model;
    data.replay = &replay;
    data.plan = &plan;
    data.feet = feet;
  }

  // the plan's forces: f = (0, 0, 10 + grid index) on each stance foot of a phase
  void addPlanForces() {
    data.planForces.assign(plan.phases.size(), {});
    for (size_t p = 0; p < plan.phases.size(); ++p)
      for (const auto& c : plan.phases[p].contacts)
        data.planForces[p][c] = {Vec3(0, 0, 10), Vec3(0, 0, 11), Vec3(0, 0, 12)};
  }

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
};

std::vector<cli::FigureFoot> quadrupedFeet() {
  std::vector<cli::FigureFoot> feet;
  for (const char* f : {"fl_foot", "fr_foot", "hl_foot", "hr_foot"}) {
    cli::FigureFoot foot;
    foot.name = f;
    foot.radius = 0.014;
    feet.push_back(foot);
  }
  return feet;
}

Synthetic quadruped() {
  return Synthetic(loadUrdf(kModels + "quadruped/quadruped.urdf", {true}), quadrupedFeet());
}
Synthetic slider() {
  return Synthetic(loadUrdf(kModels + "examples/slider.urdf"), {});
}

const Series* findSeries(const Panel& p, const std::string& label) {
  for (const Series& s : p.series)
    if (s.label == label) return &s;
  return nullptr;
}

bool outside(const Panel& p) {
  return p.legend == "off" || p.legend.rfind("outside", 0) == 0 || p.legend == "below";
}

// the plan's and MuJoCo's series of a panel differ in dash, width and colour
void expectPlanAndSimulationStylesDiffer(const Series& plan, const Series& sim) {
  EXPECT_TRUE(plan.dashed || plan.dashType > 1) << plan.label;
  EXPECT_FALSE(sim.dashed) << sim.label;
  EXPECT_LT(plan.width, sim.width);
  EXPECT_NE(plan.color, sim.color);
}

TEST(RunFigures, JointPositionsComparePlanAndMujocoWithUnitsAndOutsideLegends) {
  Synthetic s = quadruped();
  const auto f = cli::jointPositionFigure(s.data);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->panels.size(), 12u) << "one panel per actuated joint";
  for (const Panel& p : f->panels) {
    EXPECT_TRUE(outside(p)) << p.legend;
    EXPECT_EQ(p.xLabel, "t [s]");
    EXPECT_EQ(p.yLabel, "q [rad]");
    const Series* plan = findSeries(p, "plan");
    const Series* sim = findSeries(p, "MuJoCo");
    ASSERT_TRUE(plan && sim);
    expectPlanAndSimulationStylesDiffer(*plan, *sim);
    const int i = s.model.jointIndex(p.title);
    ASSERT_GE(i, 6) << "actuated joints only";
    EXPECT_EQ(plan->y[7], s.replay.samples[7].qPlan[i]);
    EXPECT_EQ(sim->y[7], s.replay.samples[7].q[i]);
  }
  const auto v = cli::jointVelocityFigure(s.data);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->panels[0].yLabel, "v [rad/s]");
  const int i = s.model.jointIndex(v->panels[0].title);
  EXPECT_EQ(findSeries(v->panels[0], "MuJoCo")->y[3], s.replay.samples[3].v[i]);
  // a prismatic joint is in metres
  Synthetic sl = slider();
  const auto fs = cli::jointPositionFigure(sl.data);
  ASSERT_TRUE(fs);
  bool metres = false;
  for (const Panel& p : fs->panels) metres = metres || p.yLabel == "q [m]";
  EXPECT_TRUE(metres);
  // no samples: no figure
  s.replay.samples.clear();
  EXPECT_FALSE(cli::jointPositionFigure(s.data));
  EXPECT_FALSE(cli::torqueFigure(s.data));
}

TEST(RunFigures, TrackingErrorGivesEachJointItsOwnColour) {
  Synthetic s = quadruped();
  const auto f = cli::trackingErrorFigure(s.data);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->panels.size(), 1u);
  const Panel& p = f->panels[0];
  EXPECT_EQ(p.series.size(), 12u);
  std::set<std::string> colours;
  for (const Series& x : p.series) colours.insert(x.color);
  EXPECT_EQ(colours.size(), p.series.size()) << "12 joints, 12 colours";
  EXPECT_TRUE(outside(p));
  EXPECT_EQ(p.yLabel, "q* − q [rad]");
  EXPECT_NEAR(p.series[0].y[10], s.replay.samples[10].qPlan[6] - s.replay.samples[10].q[6], 1e-15);
}

TEST(RunFigures, TorquesShowFeedforwardAppliedFeedbackAndTheDriveLimits) {
  Synthetic s = quadruped();
  s.data.torqueLower = VecX::Constant(s.model.nv, -2.5);
  s.data.torqueUpper = VecX::Constant(s.model.nv, 3.0);
  const auto f = cli::torqueFigure(s.data);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->panels.size(), 12u);
  for (const Panel& p : f->panels) {
    EXPECT_EQ(p.yLabel, "τ [N·m]");
    EXPECT_TRUE(outside(p));
    const Series* ff = findSeries(p, "feedforward (plan)");
    const Series* applied = findSeries(p, "applied (MuJoCo)");
    const Series* fb = findSeries(p, "feedback");
    ASSERT_TRUE(ff && applied && fb);
    expectPlanAndSimulationStylesDiffer(*ff, *applied);
    EXPECT_NEAR(fb->y[5], applied->y[5] - ff->y[5], 1e-15);
    EXPECT_NEAR(fb->y[5], 0.2, 1e-12);
    // the limits: two horizontal lines over the whole time axis, at the interval's ends
    std::vector<double> levels;
    for (const Series& x : p.series) {
      if (x.label != "drive limit" && !(x.label.empty() && x.dashType == 3)) continue;
      ASSERT_EQ(x.y.size(), 2u);
      EXPECT_EQ(x.y[0], x.y[1]);
      EXPECT_EQ(x.x.front(), s.replay.samples.front().t);
      EXPECT_EQ(x.x.back(), s.replay.samples.back().t);
      levels.push_back(x.y[0]);
    }
    EXPECT_EQ(levels, (std::vector<double>{-2.5, 3.0})) << p.title;
    EXPECT_FALSE(findSeries(p, "actuator model")) << "no actuator model acts";
  }
  // open drives: no limit lines
  s.data.torqueLower = VecX::Constant(s.model.nv, -HUGE_VAL);
  s.data.torqueUpper = VecX::Constant(s.model.nv, HUGE_VAL);
  const auto open = cli::torqueFigure(s.data);
  ASSERT_TRUE(open);
  for (const Panel& p : open->panels) {
    EXPECT_EQ(p.series.size(), 3u);
    EXPECT_FALSE(findSeries(p, "drive limit"));
  }
}

TEST(RunFigures, GroundReactionForcesOnePlanAndOneMujocoSeriesPerContactAndComponent) {
  Synthetic s = quadruped();
  s.addPlanForces();
  const auto f = cli::groundReactionFigure(s.data);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->panels.size(), 4u) << "one panel per foot";
  for (size_t k = 0; k < 4; ++k) {
    const Panel& p = f->panels[k];
    EXPECT_EQ(p.title, s.data.feet[k].name);
    EXPECT_EQ(p.yLabel, "force [N]");
    EXPECT_TRUE(outside(p));
    const Series* plan = findSeries(p, "normal f_z, plan");
    const Series* sim = findSeries(p, "normal f_z, MuJoCo");
    ASSERT_TRUE(plan && sim);
    ASSERT_TRUE(findSeries(p, "tangential |f_xy|, plan") &&
                findSeries(p, "tangential |f_xy|, MuJoCo"));
    expectPlanAndSimulationStylesDiffer(*plan, *sim);
    for (size_t j = 0; j < s.replay.samples.size(); ++j) {
      const mj::ReplaySample& smp = s.replay.samples[j];
      EXPECT_EQ(sim->y[j], smp.footForce[k].z());
      // the plan's: 10 N at the phase start, 11 N at its middle grid point, zero in swing
      const double local = smp.t < 0.5 ? smp.t : smp.t - 0.5;
      const bool stance = (k % 2 == 0) == (smp.t < 0.5);
      EXPECT_NEAR(plan->y[j], stance ? 10.0 + local / 0.25 : 0.0, 1e-9) << k << " " << smp.t;
    }
    EXPECT_NEAR(findSeries(p, "tangential |f_xy|, MuJoCo")->y[0],
                s.replay.samples[0].footContact[k] ? std::sqrt(5.0) : 0.0, 1e-12);
  }
  // no plan forces, or no feet: no figure
  s.data.planForces.clear();
  EXPECT_FALSE(cli::groundReactionFigure(s.data));
  Synthetic sl = slider();
  sl.addPlanForces();
  EXPECT_FALSE(cli::groundReactionFigure(sl.data));
}

TEST(RunFigures, GaitDiagramMarksStanceExactlyWhereTheFootIsInContact) {
  Synthetic s = quadruped();
  const auto f = cli::gaitDiagramFigure(s.data);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->panels.size(), 1u);
  const Panel& p = f->panels[0];
  EXPECT_TRUE(outside(p));
  ASSERT_EQ(p.yTics.size(), 4u);
  ASSERT_EQ(p.series.size(), 8u) << "two bars per foot";
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(p.yTics[k].second, s.data.feet[k].name);
    const Series& planned = p.series[2 * k];
    const Series& contact = p.series[2 * k + 1];
    EXPECT_NE(planned.color, contact.color);
    for (size_t j = 0; j < s.replay.samples.size(); ++j) {
      EXPECT_EQ(std::isfinite(planned.y[j]), s.replay.samples[j].footPlanned[k]) << k << " " << j;
      EXPECT_EQ(std::isfinite(contact.y[j]), s.replay.samples[j].footContact[k]) << k << " " << j;
      // each bar on its foot's row: the planned above, MuJoCo's below
      if (std::isfinite(planned.y[j])) {
        EXPECT_GT(planned.y[j], p.yTics[k].first);
      }
      if (std::isfinite(contact.y[j])) {
        EXPECT_LT(contact.y[j], p.yTics[k].first);
      }
    }
  }
  EXPECT_EQ(p.series[0].label, "plan: stance");
  EXPECT_EQ(p.series[1].label, "MuJoCo: on the floor");
  // a foot never on the floor gets no MuJoCo bar
  for (auto& smp : s.replay.samples) smp.footContact[1] = false;
  const auto lifted = cli::gaitDiagramFigure(s.data);
  ASSERT_TRUE(lifted);
  EXPECT_EQ(lifted->panels[0].series.size(), 7u);
  // no feet: no figure
  EXPECT_FALSE(cli::gaitDiagramFigure(slider().data));
}

TEST(RunFigures, FootHeightsFromTheKinematicsAgainstTheClearance) {
  Synthetic s = quadruped();
  s.data.clearance = {{true, 0.02, 0.001}, {false, 0.0, 0.0}};
  const auto f = cli::footHeightFigure(s.data);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->panels.size(), 4u);
  Data data(s.model);
  for (size_t k = 0; k < 4; ++k) {
    const Panel& p = f->panels[k];
    EXPECT_EQ(p.yLabel, "sphere bottom height [m]");
    const Series* plan = findSeries(p, "plan");
    const Series* sim = findSeries(p, "MuJoCo");
    ASSERT_TRUE(plan && sim);
    expectPlanAndSimulationStylesDiffer(*plan, *sim);
    const int frame = s.model.frameIndex(s.data.feet[k].name);
    const size_t j = 12;
    forwardKinematics(s.model, data, s.replay.samples[j].q);
    EXPECT_NEAR(sim->y[j], framePlacement(s.model, data, frame).p.z() - 0.014, 1e-12);
    forwardKinematics(s.model, data, s.replay.samples[j].qPlan);
    EXPECT_NEAR(plan->y[j], framePlacement(s.model, data, frame).p.z() - 0.014, 1e-12);
    // the bound: only in the first phase (the only one with a clearance), for its swing feet
    const Series* bound = findSeries(p, "clearance bound");
    if (k % 2 == 0) {
      EXPECT_FALSE(bound) << "feet 0 and 2 stand in the first phase and the second has none";
      continue;
    }
    ASSERT_TRUE(bound);
    for (size_t i = 0; i < s.replay.samples.size(); ++i) {
      const double t = s.replay.samples[i].t;
      if (t >= 0.5) {
        EXPECT_TRUE(std::isnan(bound->y[i])) << t;
      } else {
        const double sine = std::sin(M_PI * t / 0.5);
        EXPECT_NEAR(bound->y[i], 0.02 * sine - 0.001 * (1 - sine), 1e-12) << t;
      }
    }
  }
  // without a clearance: heights only
  s.data.clearance.clear();
  const auto plain = cli::footHeightFigure(s.data);
  ASSERT_TRUE(plain);
  for (const Panel& p : plain->panels) EXPECT_FALSE(findSeries(p, "clearance bound"));
  EXPECT_FALSE(cli::footHeightFigure(slider().data));
}

TEST(RunFigures, BaseDriftAndOrientationErrorForAFloatingBaseOnly) {
  Synthetic s = quadruped();
  const auto f = cli::baseDriftFigure(s.data);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->panels.size(), 2u);
  EXPECT_EQ(f->panels[0].yLabel, "drift [m]");
  EXPECT_EQ(f->panels[1].yLabel, "angle [deg]");
  ASSERT_EQ(f->panels[0].series.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(f->panels[0].series[i].label, s.model.jointName[i]);
    EXPECT_NEAR(f->panels[0].series[i].y[20],
                s.replay.samples[20].q[i] - s.replay.samples[20].qPlan[i], 1e-15);
  }
  const Series* angle = findSeries(f->panels[1], "rotation angle between them");
  ASSERT_TRUE(angle);
  EXPECT_NEAR(
      angle->y[20],
      mj::baseOrientationError(s.replay.samples[20].qPlan, s.replay.samples[20].q) * 180 / M_PI,
      1e-9);
  EXPECT_GT(angle->y[20], 0.0);
  for (const Panel& p : f->panels) EXPECT_TRUE(outside(p));
  EXPECT_FALSE(cli::baseDriftFigure(slider().data)) << "fixed base";
}

TEST(RunFigures, CentreOfPressureInsideTheSoleRectangle) {
  std::vector<cli::FigureFoot> soles;
  for (const char* n : {"l_sole", "r_sole"}) {
    cli::FigureFoot foot;
    foot.name = n;
    foot.flat = true;
    foot.length = 0.11;
    foot.width = 0.06;
    soles.push_back(foot);
  }
  Synthetic s(loadUrdf(kModels + "humanoid/humanoid.urdf", {true}), soles);
  // MuJoCo's CoP: 2 cm ahead of the sole's centre while loaded; the plan's at the centre
  Data data(s.model);
  for (auto& smp : s.replay.samples) {
    forwardKinematics(s.model, data, smp.q);
    for (size_t k = 0; k < 2; ++k)
      if (smp.footContact[k])
        smp.footCop[k] = framePlacement(s.model, data, s.model.frameIndex(soles[k].name))
                             .actPoint(Vec3(0.02, -0.01, 0.0));
  }
  s.data.planCops.assign(2, {});
  for (size_t p = 0; p < 2; ++p)
    for (const auto& c : s.plan.phases[p].contacts) {
      std::vector<Vec3> cops;
      for (int j = 0; j < 3; ++j) {
        forwardKinematics(s.model, data, s.plan.phases[p].states.col(j).head(s.model.nv));
        cops.push_back(
            framePlacement(s.model, data, s.model.frameIndex(c)).actPoint(Vec3(-0.01, 0, 0)));
      }
      s.data.planCops[p][c] = cops;
    }
  const auto f = cli::copFigure(s.data);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->panels.size(), 2u);
  for (const Panel& p : f->panels) {
    EXPECT_EQ(p.xLabel, "x along the sole [m]");
    EXPECT_EQ(p.yLabel, "y across the sole [m]");
    EXPECT_TRUE(outside(p));
    const Series* sole = findSeries(p, "sole");
    ASSERT_TRUE(sole);
    EXPECT_EQ(*std::max_element(sole->x.begin(), sole->x.end()), 0.055);
    EXPECT_EQ(*std::min_element(sole->y.begin(), sole->y.end()), -0.03);
    const Series* sim = findSeries(p, "MuJoCo (loaded samples)");
    const Series* plan = findSeries(p, "plan (grid points)");
    ASSERT_TRUE(sim && plan);
    EXPECT_NE(sim->color, plan->color);
    EXPECT_EQ(plan->x.size(), 3u) << "one phase's grid points per sole";
    for (size_t i = 0; i < sim->x.size(); ++i) {
      EXPECT_NEAR(sim->x[i], 0.02, 1e-9);
      EXPECT_NEAR(sim->y[i], -0.01, 1e-9);
    }
    // the loaded samples only: 25 on the floor in the first half, 22 in the second
    EXPECT_GE(sim->x.size(), 22u);
    EXPECT_LE(sim->x.size(), 25u);
    for (double x : plan->x) EXPECT_NEAR(x, -0.01, 1e-9);
  }
  // point feet, or no plan CoPs: no figure
  s.data.planCops.clear();
  EXPECT_FALSE(cli::copFigure(s.data));
  Synthetic q = quadruped();
  q.data.planCops.assign(2, {});
  EXPECT_FALSE(cli::copFigure(q.data));
}

TEST(RunFigures, DataThatDoNotFitAreRejected) {
  Synthetic s = quadruped();
  EXPECT_NO_THROW(cli::checkRunFigureData(s.data));
  {
    Synthetic bad = quadruped();
    bad.replay.samples[3].q.resize(5);
    EXPECT_THROW(cli::jointPositionFigure(bad.data), std::invalid_argument);
  }
  {
    Synthetic bad = quadruped();
    bad.replay.samples[3].footContact.pop_back();
    EXPECT_THROW(cli::gaitDiagramFigure(bad.data), std::invalid_argument);
  }
  {
    Synthetic bad = quadruped();
    bad.data.torqueLower = VecX::Zero(3);
    bad.data.torqueUpper = VecX::Zero(3);
    EXPECT_THROW(cli::torqueFigure(bad.data), std::invalid_argument);
  }
  {
    Synthetic bad = quadruped();
    bad.addPlanForces();
    bad.data.planForces.pop_back();
    EXPECT_THROW(cli::groundReactionFigure(bad.data), std::invalid_argument);
    bad.addPlanForces();
    bad.data.planForces[0].begin()->second.pop_back();
    EXPECT_THROW(cli::groundReactionFigure(bad.data), std::invalid_argument);
  }
  {
    Synthetic bad = quadruped();
    bad.data.clearance = {{true, 0.02, 0.0}};
    EXPECT_THROW(cli::footHeightFigure(bad.data), std::invalid_argument);
  }
  {
    Synthetic bad = quadruped();
    bad.data.feet[0].name = "no_such_frame";
    EXPECT_THROW(cli::footHeightFigure(bad.data), std::invalid_argument);
  }
  {
    Synthetic bad = quadruped();
    bad.data.plan = nullptr;
    EXPECT_THROW(cli::baseDriftFigure(bad.data), std::invalid_argument);
  }
}

TEST(RunFigures, WriteRunFiguresDrawsWhatAppliesAsPngAndSvg) {
  Synthetic s = quadruped();
  s.addPlanForces();
  s.data.torqueLower = VecX::Constant(s.model.nv, -2.5);
  s.data.torqueUpper = VecX::Constant(s.model.nv, 3.0);
  const std::string dir = test::makeTempDir("run-figures");
  const auto refs = cli::writeRunFigures(fs::path(dir) / "figures", s.data);
  std::set<std::string> names;
  for (const auto& r : refs) {
    names.insert(r.path);
    EXPECT_FALSE(r.caption.empty()) << r.path;
    EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / r.path)) << r.path;
    fs::path svg = fs::path(dir) / r.path;
    svg.replace_extension(".svg");
    EXPECT_TRUE(fs::is_regular_file(svg)) << svg;
  }
  for (const char* n :
       {"figures/joints.png", "figures/joint_velocities.png", "figures/tracking_error.png",
        "figures/torques.png", "figures/controls.png", "figures/ground_reaction_forces.png",
        "figures/gait_diagram.png", "figures/foot_heights.png", "figures/base_drift.png"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_FALSE(names.count("figures/cop.png")) << "point feet have no sole";
  // the fixed-base slider without contacts: none of the contact or base figures
  Synthetic sl = slider();
  const std::string dir2 = test::makeTempDir("run-figures-slider");
  std::set<std::string> written;
  for (const auto& r : cli::writeRunFigures(fs::path(dir2) / "figures", sl.data))
    written.insert(fs::path(r.path).stem().string());
  EXPECT_TRUE(written.count("joints"));
  for (const char* n :
       {"ground_reaction_forces", "gait_diagram", "foot_heights", "base_drift", "cop"})
    EXPECT_FALSE(written.count(n)) << n;
  for (const auto& e : fs::directory_iterator(fs::path(dir2) / "figures"))
    EXPECT_TRUE(written.count(e.path().stem().string())) << e.path();
}

}  // namespace
}  // namespace colloco
