// What the kick's pictures show beyond the bodies: the muscles drawn along their paths and
// coloured by activation, the ball placed at the end of the swing and struck in MuJoCo, arrows,
// the camera that frames a whole motion, and the filmstrip's phase times.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/ball.hpp"
#include "colloco/mujoco/filmstrip.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/mujoco/render.hpp"
#include "colloco/mujoco/replay.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/mujoco/video.hpp"
#include "colloco/muscle/muscle.hpp"
#include "colloco/run/run.hpp"

namespace colloco {
namespace {

const std::string kLeg = std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf";
const std::string kMuscles = std::string(COLLOCO_MODELS_DIR) + "/kick_leg/muscles.yaml";

std::vector<mj::TendonPath> tendonsOf(const MuscleModel& muscles) {
  return mj::drawnMuscles(muscles);
}

// Pixels of the rest colour of a drawn muscle (blue) and of full activation (red).
int bluePixels(const mj::Image& img) {
  int n = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3)
    n += img.rgb[i + 2] > 120 && img.rgb[i + 2] > img.rgb[i] + 60 &&
         img.rgb[i + 2] > img.rgb[i + 1] + 40;
  return n;
}
// (a strongly saturated red: the thigh's skin tone has g/r ≈ 0.67)
int redPixels(const mj::Image& img) {
  int n = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3)
    n += img.rgb[i] > 100 && img.rgb[i + 1] < 0.45 * img.rgb[i] &&
         img.rgb[i + 2] < 0.45 * img.rgb[i];
  return n;
}

TEST(MuscleRender, EveryShippedMuscleHasAPathOnTheLegsFrames) {
  const Model model = loadUrdf(kLeg);
  const MuscleModel muscles = loadMuscles(kMuscles, model);
  ASSERT_EQ(muscles.size(), 5);
  for (const auto& mu : muscles.muscles) {
    EXPECT_GE(mu.path.size(), 2u) << mu.name;
    for (const auto& p : mu.path) EXPECT_GE(model.frameIndex(p.frame), 0) << mu.name;
  }
}

TEST(MuscleRender, PathErrorsNameTheFileAndKey) {
  const Model model = loadUrdf(kLeg);
  const std::string head =
      "muscles:\n  m:\n    max_isometric_force: 100\n    optimal_fibre_length: 0.1\n"
      "    max_contraction_velocity: -1\n    moment_arms:\n      hip: {arm: 0.05}\n";
  const auto message = [&](const std::string& path) {
    try {
      parseMuscles(head + "    path:\n" + path, "m.yaml", model);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string unknown = message(
      "      - {frame: nowhere, point: [0, 0, 0]}\n      - {frame: thigh, point: [0, 0, 0]}\n");
  EXPECT_NE(unknown.find("m.yaml"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("nowhere"), std::string::npos) << unknown;
  const std::string one = message("      - {frame: thigh, point: [0, 0, 0]}\n");
  EXPECT_NE(one.find("at least two points"), std::string::npos) << one;
  const std::string two =
      message("      - {frame: thigh, point: [0, 0]}\n      - {frame: shank, point: [0, 0, 0]}\n");
  EXPECT_NE(two.find("three finite coordinates"), std::string::npos) << two;
  // a good path parses
  const MuscleModel ok = parseMuscles(head +
                                          "    path:\n      - {frame: pelvis, point: [0.1, 0, 0]}\n"
                                          "      - {frame: thigh, point: [0.1, 0, -0.1]}\n",
                                      "m.yaml", model);
  ASSERT_EQ(ok.muscles[0].path.size(), 2u);
  EXPECT_EQ(ok.muscles[0].path[1].frame, "thigh");
  EXPECT_DOUBLE_EQ(ok.muscles[0].path[1].point.z(), -0.1);
}

TEST(MuscleRender, TendonsLeaveTheDynamicsUnchanged) {
  const Model model = loadUrdf(kLeg);
  const MuscleModel muscles = loadMuscles(kMuscles, model);
  mj::MjcfOptions plain, drawn;
  drawn.tendons = tendonsOf(muscles);
  const mj::ModelPtr a = mj::loadXmlString(mj::exportMjcf(model, plain), "a.xml");
  const mj::ModelPtr b = mj::loadXmlString(mj::exportMjcf(model, drawn), "b.xml");
  ASSERT_EQ(b->ntendon, 5);
  EXPECT_EQ(a->ntendon, 0);
  const mj::DataPtr da = mj::makeData(a.get()), db = mj::makeData(b.get());
  for (mjData* d : {da.get(), db.get()}) {
    d->qpos[0] = 0.4, d->qpos[1] = 1.1, d->qvel[0] = 3.0, d->qvel[1] = -7.0;
  }
  mj_forward(a.get(), da.get());
  mj_forward(b.get(), db.get());
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(da->qacc[i], db->qacc[i]) << i;
    EXPECT_EQ(da->qfrc_passive[i], db->qfrc_passive[i]) << i;
  }
  // the tendon runs through its points: its length is the polyline's
  EXPECT_GT(db->ten_length[0], 0.05);
}

TEST(MuscleRender, MusclesAreDrawnBlueAtRestAndRedWhenActive) {
  const Model model = loadUrdf(kLeg);
  const MuscleModel muscles = loadMuscles(kMuscles, model);
  mj::MjcfOptions mo;
  mo.tendons = tendonsOf(muscles);
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model, mo), "leg.xml");
  mj::RenderOptions ro;
  ro.width = 320;
  ro.height = 240;
  ro.skybox = false;
  ro.camera.distance = 1.6;
  ro.camera.elevation = -5;
  mj::Renderer renderer(m.get(), ro);
  const mj::FramePoser poser(model, m.get());
  const mj::DataPtr sim = mj::makeData(m.get()), plan = mj::makeData(m.get());
  mj::ReplayFrame f;
  f.qSim = VecX::Zero(2);
  f.qSim << 0.3, 0.8;
  f.activation = VecX::Zero(5);
  const mj::Image rest = poser.render(renderer, f, sim.get(), plan.get(), false, false);
  f.activation = VecX::Ones(5);
  const mj::Image active = poser.render(renderer, f, sim.get(), plan.get(), false, false);
  EXPECT_GT(bluePixels(rest), 300);
  EXPECT_GT(redPixels(active), 300);
  EXPECT_GT(bluePixels(rest), 4 * bluePixels(active) + 100);
  EXPECT_GT(redPixels(active), 4 * redPixels(rest) + 100);
  // one activation per drawn tendon, or none
  f.activation = VecX::Ones(4);
  EXPECT_THROW(poser.render(renderer, f, sim.get(), plan.get(), false, false),
               std::invalid_argument);
  EXPECT_THROW(renderer.setTendonColor(5, {1, 0, 0, 1}), std::out_of_range);
  EXPECT_THROW(renderer.setTendonColor(0, {2, 0, 0, 1}), std::invalid_argument);
  // the colour map's ends
  EXPECT_GT(mj::activationColor(0)[2], 0.8f);
  EXPECT_GT(mj::activationColor(1)[0], 0.8f);
  EXPECT_EQ(mj::activationColor(-3), mj::activationColor(0));
  EXPECT_EQ(mj::activationColor(7), mj::activationColor(1));
}

TEST(MuscleRender, BadTendonsAreErrors) {
  const Model model = loadUrdf(kLeg);
  mj::MjcfOptions mo;
  mo.tendons = {{"t", {{"thigh", Vec3::Zero()}}, 0.01, Eigen::Vector4d(1, 0, 0, 1)}};
  EXPECT_THROW(mj::exportMjcf(model, mo), std::invalid_argument);  // one point
  mo.tendons[0].points.push_back({"nowhere", Vec3::Zero()});
  EXPECT_THROW(mj::exportMjcf(model, mo), std::invalid_argument);  // unknown frame
  mo.tendons[0].points.back().frame = "shank";
  mo.tendons[0].width = 0;
  EXPECT_THROW(mj::exportMjcf(model, mo), std::invalid_argument);  // width
  mo.tendons[0].width = 0.01;
  EXPECT_NO_THROW(mj::exportMjcf(model, mo));
  mo.tendons.push_back(mo.tendons[0]);
  EXPECT_THROW(mj::exportMjcf(model, mo), std::invalid_argument);  // duplicate name
}

// The end of a kick: hip flexed, knee almost straight and extending fast.
struct KickEnd {
  Model model = loadUrdf(kLeg);
  VecX q = (VecX(2) << 0.5, 0.3).finished();
  VecX v = (VecX(2) << 0.0, -15.0).finished();
  mj::BallSpec spec = [] {
    mj::BallSpec s;
    s.striker = "ankle";
    return s;
  }();
};

// Distance from point p to the box of half sizes h at pose M (0 inside).
double boxDistance(const SE3& M, const Vec3& h, const Vec3& p) {
  const Vec3 l = M.actInvPoint(p);
  return (l.cwiseAbs() - h).cwiseMax(0.0).norm();
}

TEST(Ball, RestsJustAheadOfTheShoeAlongItsMotion) {
  KickEnd k;
  const mj::BallPlacement b = mj::placeBall(k.model, k.spec, k.q, k.v);
  const Vec3 d = b.strikerVelocity.normalized();
  // the centre is radius + gap ahead of the striking point, along that point's velocity
  EXPECT_NEAR((b.centre - b.strikerPoint).norm(), k.spec.radius + k.spec.gap, 1e-12);
  EXPECT_GT((b.centre - b.strikerPoint).normalized().dot(d), 1 - 1e-12);
  // the shoe moves forward (+x) at the end of the swing: the knee extends
  EXPECT_GT(d.x(), 0.8);
  // the shoe box (the ankle link's visual) is outside the ball, by the gap
  const LinkShape* shoe = nullptr;
  for (const auto& s : k.model.visuals)
    if (s.link == "ankle") shoe = &s;
  ASSERT_NE(shoe, nullptr);
  Data data(k.model);
  forwardKinematics(k.model, data, k.q);
  const SE3 M = data.oMi[shoe->body] * shoe->placement;
  const double dist = boxDistance(M, 0.5 * shoe->geometry.boxSize, b.centre);
  EXPECT_NEAR(dist, k.spec.radius + k.spec.gap, 1e-6);
  // the striking point is the box's support point: no corner reaches further along d
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1 ? 0.5 : -0.5) * shoe->geometry.boxSize.x(),
                      (c & 2 ? 0.5 : -0.5) * shoe->geometry.boxSize.y(),
                      (c & 4 ? 0.5 : -0.5) * shoe->geometry.boxSize.z());
    EXPECT_LE(d.dot(M.actPoint(corner)), d.dot(b.strikerPoint) + 1e-9);
  }
}

TEST(Ball, PlacementErrors) {
  KickEnd k;
  EXPECT_THROW(mj::placeBall(k.model, k.spec, k.q, VecX::Zero(2)), std::invalid_argument);
  k.spec.striker = "nowhere";
  EXPECT_THROW(mj::placeBall(k.model, k.spec, k.q, k.v), std::invalid_argument);
  k.spec.striker = "pelvis";  // the fixed pelvis does not move
  EXPECT_THROW(mj::placeBall(k.model, k.spec, k.q, k.v), std::invalid_argument);
}

// The strike from the kick's end state with no torque: the leg's momentum alone.
mj::StrikeResult strike(const KickEnd& k, const Vec3& shift, std::string* xml = nullptr) {
  mj::BallPlacement b = mj::placeBall(k.model, k.spec, k.q, k.v);
  b.centre += shift;
  mj::MjcfOptions mo;
  mo.timestep = 0.0005;
  mo.ball = mj::ballOptions(k.spec, b);
  const std::string text = mj::exportMjcf(k.model, mo);
  if (xml) *xml = text;
  const mj::ModelPtr m = mj::loadXmlString(text, "leg.xml");
  mj::ReplaySample s;
  s.t = 0.2;
  s.q = k.q;
  s.v = k.v;
  s.tauApplied = VecX::Zero(2);
  return mj::simulateStrike(k.model, m.get(), s, b, "ankle", 0.05, 0.005);
}

TEST(Ball, TheStrikeLaunchesTheBallAlongTheShoe) {
  KickEnd k;
  std::string xml;
  const mj::StrikeResult r = strike(k, Vec3::Zero(), &xml);
  EXPECT_NE(xml.find("<freejoint name=\"ball\"/>"), std::string::npos);
  EXPECT_NE(xml.find("ball_striker/0"), std::string::npos);
  ASSERT_TRUE(r.hit);
  EXPECT_NEAR(r.contactStart, 0.2, 0.01);  // the ball sits a millimetre ahead of the shoe
  const mj::BallPlacement b = mj::placeBall(k.model, k.spec, k.q, k.v);
  // the shoe's speed at contact: the planned end speed (no torque over a millimetre)
  EXPECT_NEAR(r.footSpeed, b.strikerVelocity.norm(), 0.01 * b.strikerVelocity.norm());
  // momentum and energy bound the launch: 0 < v_ball <= (1 + e) v_foot with e <= 1; a leg far
  // heavier than the ball gives it at least the foot's speed times M/(M+m) (m = 0.43 kg)
  EXPECT_GT(r.ballSpeed, 0.5 * r.footSpeed);
  EXPECT_LT(r.ballSpeed, 2.0 * r.footSpeed);
  EXPECT_GT(r.ballVelocity.normalized().dot(b.strikerVelocity.normalized()), std::cos(0.6));
  // frames every 5 ms, with the whole MuJoCo pose (the ball moves away)
  ASSERT_GE(r.frames.size(), 10u);
  const auto &first = r.frames.front().qposMuJoCo, last = r.frames.back().qposMuJoCo;
  ASSERT_FALSE(first.empty());
  EXPECT_GT(std::hypot(last[2] - first[2], last[3] - first[3], last[4] - first[4]), 0.05);
}

TEST(Ball, ABallOffThePathIsNotHit) {
  KickEnd k;
  const mj::StrikeResult r = strike(k, Vec3(0, 0.3, 0));  // 30 cm beside the shoe
  EXPECT_FALSE(r.hit);
  EXPECT_LT(r.ballSpeed, 0.05);  // it stays on its tee
}

TEST(Ball, TheReplayStartsWithTheBallAtRest) {
  KickEnd k;
  mj::MjcfOptions mo;
  mo.ball = mj::ballOptions(k.spec, mj::placeBall(k.model, k.spec, k.q, k.v));
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(k.model, mo), "leg.xml");
  const mj::Replayer replayer(k.model, m.get());
  const mj::DataPtr d = mj::makeData(m.get());
  replayer.writeState(d.get(), k.q, k.v);
  const int adr = m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "ball")];
  for (int i = 0; i < 7; ++i) EXPECT_EQ(d->qpos[adr + i], m->qpos0[adr + i]) << i;
  EXPECT_NEAR(d->qpos[adr + 3], 1.0, 1e-12);  // a unit quaternion, not zeros
}

TEST(Ball, TheBallIsDrawnWhereItRests) {
  KickEnd k;
  mj::MjcfOptions plain, withBall;
  withBall.ball = mj::ballOptions(k.spec, mj::placeBall(k.model, k.spec, k.q, k.v));
  const Vec3 at = withBall.ball.position;
  auto picture = [&](const mj::MjcfOptions& mo) {
    const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(k.model, mo), "leg.xml");
    mj::RenderOptions ro;
    ro.width = 160;
    ro.height = 120;
    ro.camera.target = mj::CameraOptions::Target::Fixed;
    ro.camera.lookat = {at.x(), at.y(), at.z()};
    ro.camera.distance = 1.2;
    mj::Renderer renderer(m.get(), ro);
    const mj::Replayer replayer(k.model, m.get());
    const mj::DataPtr d = mj::makeData(m.get());
    replayer.writeState(d.get(), VecX::Zero(2), VecX::Zero(2));  // the leg hangs, away
    mj_forward(m.get(), d.get());
    return renderer.render(d.get());
  };
  const mj::Image without = picture(plain), with = picture(withBall);
  // the ball (white and black panels) fills the middle of the picture, a 0.11 m sphere seen
  // from 1.2 m: about 26 pixels across
  int changed = 0, white = 0;
  for (int y = 40; y < 80; ++y)
    for (int x = 60; x < 100; ++x) {
      const auto *a = without.pixel(x, y), *b = with.pixel(x, y);
      changed += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 60;
      white += b[0] > 200 && b[1] > 200 && b[2] > 200;
    }
  EXPECT_GT(changed, 300);  // of the ~550 pixels the ball covers
  EXPECT_GT(white, 100);
}

TEST(Ball, BallBelowTheFloorIsAnError) {
  KickEnd k;
  mj::MjcfOptions mo;
  mo.ball = mj::ballOptions(k.spec, mj::placeBall(k.model, k.spec, k.q, k.v));
  mo.floorHeight = mo.ball.position.z();  // the floor through the ball's centre
  EXPECT_THROW(mj::exportMjcf(k.model, mo), std::invalid_argument);
  mo.floorHeight = mo.ball.position.z() - k.spec.radius;  // resting on the floor: no tee
  const std::string xml = mj::exportMjcf(k.model, mo);
  EXPECT_EQ(xml.find("ball_tee"), std::string::npos);
}

TEST(Arrows, AnArrowIsDrawn) {
  const Model model = loadUrdf(kLeg);
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "leg.xml");
  mj::RenderOptions ro;
  ro.width = 320;
  ro.height = 240;
  ro.camera.distance = 2.0;
  mj::Renderer renderer(m.get(), ro);
  const mj::DataPtr d = mj::makeData(m.get());
  mj_forward(m.get(), d.get());
  const mj::Image none = renderer.render(d.get());
  mj::Arrow a;
  a.from = {0.3, 0, -0.5};
  a.to = {0.3, 0, 0.1};
  a.rgba = {1, 0, 0, 1};
  a.width = 0.03;
  const mj::Image one = renderer.render(d.get(), nullptr, "", {a});
  EXPECT_GT(redPixels(one), redPixels(none) + 300);
  // arrows beyond the scene's capacity or of no length are skipped, not an error
  a.to = a.from;
  EXPECT_EQ(redPixels(renderer.render(d.get(), nullptr, "", {a})), redPixels(none));
}

TEST(FramedCamera, AFixedRobotsWholeSwingIsInView) {
  const Model model = loadUrdf(kLeg);
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model), "leg.xml");
  std::vector<mj::ReplayFrame> frames;
  for (int k = 0; k <= 20; ++k) {
    mj::ReplayFrame f;
    f.t = 0.01 * k;
    f.qSim = VecX::Zero(2);
    f.qSim << -0.6 + 2.4 * k / 20.0, 2.0 * (1 - k / 20.0);
    frames.push_back(f);
  }
  mj::CameraOptions c;
  c.azimuth = 90;
  c.elevation = -10;
  const mj::CameraOptions framed = mj::framedCamera(model, m.get(), frames, c, 4.0 / 3.0);
  EXPECT_EQ(framed.target, mj::CameraOptions::Target::Fixed);
  ASSERT_GT(framed.distance, 0);
  // every drawn geom of every frame is in the picture
  const double az = framed.azimuth * M_PI / 180, el = framed.elevation * M_PI / 180;
  const Vec3 forward(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Vec3 lookat(framed.lookat[0], framed.lookat[1], framed.lookat[2]);
  const Vec3 eye = lookat - framed.distance * forward;
  const Vec3 right = forward.cross(Vec3::UnitZ()).normalized(), up = right.cross(forward);
  const double halfFov = 0.5 * m->vis.global.fovy * M_PI / 180;
  const mj::FramePoser poser(model, m.get());
  const mj::DataPtr d = mj::makeData(m.get());
  for (const auto& f : frames) {
    poser.pose(f, d.get(), nullptr);
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] == 0 || m->geom_group[g] > 2) continue;
      const Vec3 p(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
      // inside the picture: within the vertical half field of view and, for the 4:3 picture,
      // the horizontal one
      const Vec3 rel = p - eye;
      const double depth = rel.dot(forward);
      ASSERT_GT(depth, 0) << "frame t = " << f.t << ", geom " << g;
      EXPECT_LT(std::abs(rel.dot(up)) / depth, std::tan(halfFov))
          << "t = " << f.t << ", geom " << g;
      EXPECT_LT(std::abs(rel.dot(right)) / depth, 4.0 / 3.0 * std::tan(halfFov))
          << "t = " << f.t << ", geom " << g;
    }
  }
  // a camera with a distance is left as it is
  c.distance = 3.0;
  EXPECT_EQ(mj::framedCamera(model, m.get(), frames, c, 4.0 / 3.0).distance, 3.0);
  EXPECT_EQ(mj::framedCamera(model, m.get(), frames, c, 4.0 / 3.0).target,
            mj::CameraOptions::Target::SubtreeCom);
}

// A plan of `names` phases, each [start, start + length].
Trajectory phases(const std::vector<std::pair<std::string, double>>& names) {
  Trajectory t;
  double start = 0;
  for (const auto& [name, length] : names) {
    TrajectoryPhase p;
    p.name = name;
    p.startTime = start;
    p.times = {start, start + 0.5 * length, start + length};
    p.states = Eigen::MatrixXd::Zero(1, 3);
    p.stateDerivatives = Eigen::MatrixXd::Zero(1, 3);
    p.controls = Eigen::MatrixXd::Zero(0, 3);
    t.phases.push_back(p);
    start += length;
  }
  return t;
}

TEST(Filmstrip, SnapshotsAtThePhasesOfOneCycle) {
  const Trajectory plan = phases({{"a", 0.1}, {"b", 0.3}, {"c", 0.1}});
  const std::vector<double> times = run::phaseSnapshotTimes(plan, 0.0, 0.5);
  ASSERT_EQ(times.size(), 5u);  // the first frame, each phase's middle, the last frame
  const double expected[] = {0.0, 0.05, 0.25, 0.45, 0.5};
  for (size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], expected[i], 1e-12) << i;
  // a replay of many cycles: the phases of the first cycle, then the last frame
  // (phase c starts at the cycle's end, so it has no snapshot of its own)
  const std::vector<double> cycles = run::phaseSnapshotTimes(plan, 0.4, 4.0);
  ASSERT_EQ(cycles.size(), 4u);
  EXPECT_NEAR(cycles[2], 0.25, 1e-12);
  EXPECT_NEAR(cycles[3], 4.0, 1e-12);
  // one phase: evenly spaced snapshots (none given)
  EXPECT_TRUE(run::phaseSnapshotTimes(phases({{"swing", 0.2}}), 0.0, 0.2).empty());
}

}  // namespace
}  // namespace colloco
