// Offscreen rendering: frames are not blank, the robot is where it should be, the ghost and the
// contact-force arrows are drawn, rendering is deterministic, and bad options are errors.
#include "colloco/mujoco/render.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/mujoco/filmstrip.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"

namespace colloco {
namespace {

// A red box on a free joint above a grey floor.
const char* kBoxXml = R"(
<mujoco>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.1" rgba="0.8 0.8 0.8 1"/>
    <body name="box" pos="0 0 0.2">
      <freejoint/>
      <geom name="box" type="box" size="0.1 0.1 0.1" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>)";

// Pixels that are clearly red (the box; the floor is grey, the sky bluish).
int redPixels(const mj::Image& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.pixel(x, y);
      if (p[0] > 90 && p[0] > 2 * p[1] + 30 && p[0] > 2 * p[2] + 30) ++n;
    }
  return n;
}

double variance(const mj::Image& img) {
  double sum = 0, sum2 = 0;
  for (std::uint8_t v : img.rgb) {
    sum += v;
    sum2 += double(v) * v;
  }
  const double n = static_cast<double>(img.rgb.size());
  return sum2 / n - (sum / n) * (sum / n);
}

int differingPixels(const mj::Image& a, const mj::Image& b, int threshold = 30) {
  int n = 0;
  for (size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    const int d = std::abs(a.rgb[i] - b.rgb[i]) + std::abs(a.rgb[i + 1] - b.rgb[i + 1]) +
                  std::abs(a.rgb[i + 2] - b.rgb[i + 2]);
    if (d > threshold) ++n;
  }
  return n;
}

// Saves the frame when COLLOCO_RENDER_DUMP names a folder (to look at the pictures).
void dump(const mj::Image& img, const std::string& name) {
  if (const char* dir = std::getenv("COLLOCO_RENDER_DUMP"))
    mj::writePng(std::string(dir) + "/" + name + ".png", img);
}

mj::RenderOptions fixedCamera(int w = 320, int h = 240) {
  mj::RenderOptions o;
  o.width = w;
  o.height = h;
  o.offsamples = 0;
  o.shadowSize = 1024;
  o.camera.target = mj::CameraOptions::Target::Fixed;
  o.camera.lookat = {0, 0, 0.15};
  o.camera.distance = 1.5;
  return o;
}

TEST(Render, FrameIsNotBlankAndShowsTheRobot) {
  mj::ModelPtr m = mj::loadXmlString(kBoxXml, "box.xml");
  mj::DataPtr d = mj::makeData(m.get());
  mj_forward(m.get(), d.get());
  mj::Renderer renderer(m.get(), fixedCamera());
  const mj::Image frame = renderer.render(d.get(), nullptr, "t = 0.00 s");
  dump(frame, "box");
  ASSERT_EQ(frame.width, 320);
  ASSERT_EQ(frame.height, 240);
  ASSERT_EQ(frame.rgb.size(), 3u * 320 * 240);
  EXPECT_GT(variance(frame), 100.0);
  const int inView = redPixels(frame);
  EXPECT_GT(inView, 320 * 240 / 50) << "the red box covers a visible part of the frame";

  // the box far away: no red left
  d->qpos[0] = 50.0;
  mj_forward(m.get(), d.get());
  const mj::Image away = renderer.render(d.get());
  dump(away, "box_away");
  EXPECT_LT(redPixels(away), 20);
  EXPECT_GT(variance(away), 10.0) << "floor and sky remain";
}

TEST(Render, ImageIsUprightBoxBelowSky) {
  // the floor (grey, bright) fills the bottom rows, the sky the top rows: rows are flipped
  mj::ModelPtr m = mj::loadXmlString(kBoxXml, "box.xml");
  mj::DataPtr d = mj::makeData(m.get());
  d->qpos[0] = 50.0;
  mj_forward(m.get(), d.get());
  mj::RenderOptions o = fixedCamera();
  o.camera.elevation = -5;
  o.reflections = false;
  o.shadows = false;
  mj::Renderer renderer(m.get(), o);
  const mj::Image frame = renderer.render(d.get());
  auto rowMean = [&](int y) {
    double s = 0;
    for (int x = 0; x < frame.width; ++x) s += frame.pixel(x, y)[0] + frame.pixel(x, y)[1];
    return s / frame.width;
  };
  // MuJoCo's default sky is dark at the top; the lit grey floor is bright at the bottom
  EXPECT_GT(rowMean(frame.height - 2), rowMean(1));
}

TEST(Render, TrackingCameraFollowsTheRobot) {
  mj::ModelPtr m = mj::loadXmlString(kBoxXml, "box.xml");
  mj::DataPtr d = mj::makeData(m.get());
  mj::RenderOptions o = fixedCamera();
  o.camera.target = mj::CameraOptions::Target::BodyOrigin;
  o.camera.body = "box";
  mj::Renderer renderer(m.get(), o);
  mj_forward(m.get(), d.get());
  const int atOrigin = redPixels(renderer.render(d.get()));
  d->qpos[0] = 30.0;  // far along x: a tracking camera keeps it in the middle
  mj_forward(m.get(), d.get());
  const mj::Image far = renderer.render(d.get());
  EXPECT_NEAR(redPixels(far), atOrigin, 0.1 * atOrigin);
  // the box is in the central third of the image
  long sx = 0, n = 0;
  for (int y = 0; y < far.height; ++y)
    for (int x = 0; x < far.width; ++x) {
      const auto* p = far.pixel(x, y);
      if (p[0] > 90 && p[0] > 2 * p[1] + 30 && p[0] > 2 * p[2] + 30) sx += x, ++n;
    }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(double(sx) / n, far.width / 2.0, far.width / 6.0);
}

TEST(Render, GhostIsTranslucentAndOffset) {
  mj::ModelPtr m = mj::loadXmlString(kBoxXml, "box.xml");
  mj::DataPtr d = mj::makeData(m.get()), ghost = mj::makeData(m.get());
  mj_forward(m.get(), d.get());
  ghost->qpos[1] = 0.45;  // the plan beside the robot
  mj_kinematics(m.get(), ghost.get());
  mj::RenderOptions o = fixedCamera();
  o.camera.azimuth = 90;  // looking along +y: the ghost is behind; look from above instead
  o.camera.elevation = -60;
  mj::Renderer renderer(m.get(), o);
  const mj::Image plain = renderer.render(d.get());
  const mj::Image withGhost = renderer.render(d.get(), ghost.get());
  dump(withGhost, "ghost");
  const int changed = differingPixels(plain, withGhost);
  EXPECT_GT(changed, 320 * 240 / 100) << "the ghost is drawn";
  // the robot itself is unchanged (opaque red remains about the same)
  EXPECT_NEAR(redPixels(withGhost), redPixels(plain), 0.1 * redPixels(plain));
  // translucent: the ghost pixels mix with the floor, they are not the opaque red of the robot
  mj::RenderOptions opaque = o;
  opaque.ghostAlpha = 1.0;
  opaque.ghostTintWeight = 0.0;
  mj::Renderer opaqueRenderer(m.get(), opaque);
  const mj::Image opaqueGhost = opaqueRenderer.render(d.get(), ghost.get());
  EXPECT_GT(redPixels(opaqueGhost), redPixels(withGhost) + changed / 4);
}

TEST(Render, ContactForceArrows) {
  mj::ModelPtr m = mj::loadXmlString(kBoxXml, "box.xml");
  mj::DataPtr d = mj::makeData(m.get());
  d->qpos[2] = 0.099;  // resting on the floor, slightly penetrating: contact forces
  mj_forward(m.get(), d.get());
  ASSERT_GT(d->ncon, 0);
  mj::RenderOptions o = fixedCamera();
  o.camera.elevation = -10;
  o.camera.distance = 2.0;
  mj::Renderer without(m.get(), o);
  o.contactForces = true;
  o.contactForceScale = 0.1;
  mj::Renderer with(m.get(), o);
  const mj::Image a = without.render(d.get()), b = with.render(d.get());
  dump(b, "forces");
  EXPECT_GT(differingPixels(a, b), 200) << "force arrows drawn";
}

TEST(Render, DeterministicAndSeveralRenderersCoexist) {
  mj::ModelPtr m = mj::loadXmlString(kBoxXml, "box.xml");
  mj::DataPtr d = mj::makeData(m.get());
  mj_forward(m.get(), d.get());
  mj::Renderer r1(m.get(), fixedCamera(160, 120));
  mj::Renderer r2(m.get(), fixedCamera(200, 100));
  const mj::Image a = r1.render(d.get());
  const mj::Image b = r2.render(d.get());
  const mj::Image c = r1.render(d.get());
  EXPECT_EQ(a.rgb, c.rgb);
  EXPECT_EQ(b.width, 200);
  EXPECT_GT(redPixels(b), 50);
}

TEST(Render, ExportedLegModelRenders) {
  const Model model = loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf");
  mj::MjcfOptions mo;
  mo.visualRadius = 0.03;
  mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model, mo), "leg.xml");
  mj::DataPtr d = mj::makeData(m.get());
  mj_forward(m.get(), d.get());
  mj::RenderOptions o;
  o.width = 320;
  o.height = 240;
  mj::Renderer renderer(m.get(), o);  // default camera: tracks the root subtree
  const mj::Image straight = renderer.render(d.get());
  d->qpos[0] = 1.2;  // hip flexed
  d->qpos[1] = 1.0;
  mj_forward(m.get(), d.get());
  const mj::Image flexed = renderer.render(d.get());
  dump(flexed, "leg");
  EXPECT_GT(variance(flexed), 100.0);
  EXPECT_GT(differingPixels(straight, flexed), 300) << "the leg is visible and moved";
}

// A link without visual geometry is drawn as the uniform box of its mass and inertia: a 2 kg slab
// whose inertia is that of a 0.4 x 0.2 x 0.1 m box becomes a box of half extents 0.2, 0.1 and
// 0.05 m, and it is what the frame shows.
TEST(Render, LinkWithoutVisualIsItsInertiaBox) {
  const double m = 2.0, a = 0.4, b = 0.2, c = 0.1;
  const auto moment = [&](double u, double v) { return m / 12.0 * (u * u + v * v); };
  const std::string urdf =
      "<robot name=\"slab\"><link name=\"slab\"><inertial><mass value=\"2\"/>"
      "<inertia ixx=\"" +
      std::to_string(moment(b, c)) + "\" iyy=\"" + std::to_string(moment(a, c)) + "\" izz=\"" +
      std::to_string(moment(a, b)) + "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link></robot>";
  const Model model = loadUrdfString(urdf, {true}, "slab");
  const std::string xml = mj::exportMjcf(model, {});
  const size_t box = xml.find("type=\"box\"");
  ASSERT_NE(box, std::string::npos) << xml;
  const size_t size = xml.find("size=\"", box);
  ASSERT_NE(size, std::string::npos);
  std::istringstream in(xml.substr(size + 6));
  std::vector<double> half(3);
  in >> half[0] >> half[1] >> half[2];
  std::sort(half.begin(), half.end());
  // std::to_string keeps six decimals of the moments: the extents agree to about 1e-5
  EXPECT_NEAR(half[0], c / 2, 1e-4);
  EXPECT_NEAR(half[1], b / 2, 1e-4);
  EXPECT_NEAR(half[2], a / 2, 1e-4);

  const auto frame = [&](bool visuals) {
    mj::MjcfOptions mo;
    mo.visualGeoms = visuals;
    mj::ModelPtr mm = mj::loadXmlString(mj::exportMjcf(model, mo), "slab.xml");
    mj::DataPtr d = mj::makeData(mm.get());
    d->qpos[2] = 0.15;
    mj_forward(mm.get(), d.get());
    mj::Renderer renderer(mm.get(), fixedCamera());
    return renderer.render(d.get());
  };
  const mj::Image with = frame(true), without = frame(false);
  dump(with, "inertia_box");
  EXPECT_GT(differingPixels(with, without), 2000) << "the box is drawn";
}

TEST(Render, BadOptionsAreErrors) {
  mj::ModelPtr m = mj::loadXmlString(kBoxXml, "box.xml");
  mj::RenderOptions o;
  o.width = 0;
  EXPECT_THROW(mj::Renderer(m.get(), o), std::invalid_argument);
  o = {};
  o.ghostAlpha = 2;
  EXPECT_THROW(mj::Renderer(m.get(), o), std::invalid_argument);
  o = {};
  o.fontScale = 120;
  EXPECT_THROW(mj::Renderer(m.get(), o), std::invalid_argument);
  o = {};
  o.camera.body = "no_such_body";
  EXPECT_THROW(mj::Renderer(m.get(), o), std::invalid_argument);
  EXPECT_THROW(mj::Renderer(nullptr, {}), std::invalid_argument);
}

TEST(Antialias, EdgesAreBlendedFlatAreasKept) {
  // a hard black/white diagonal step and a flat grey patch
  mj::Image img(40, 20, 128);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      const std::uint8_t v = x > y ? 255 : 0;
      std::uint8_t* p = img.pixel(x, y);
      p[0] = p[1] = p[2] = v;
    }
  const mj::Image before = img;
  std::vector<std::uint8_t> scratch;
  mj::antialiasEdges(img, scratch);
  int blended = 0;
  for (int y = 1; y < 19; ++y)
    for (int x = 1; x < 19; ++x) {
      const int v = img.pixel(x, y)[0];
      const bool edge = std::abs(x - y) <= 1;
      if (!edge) {
        EXPECT_EQ(v, before.pixel(x, y)[0]) << x << "," << y;  // away from the edge: unchanged
      } else if (v != 0 && v != 255) {
        ++blended;
        EXPECT_TRUE(v == 64 || v == 191 || v == 128) << v;  // half itself, a quarter each side
      }
    }
  EXPECT_GE(blended, 30);  // the staircase's pixels on both sides of the step
  // the flat patch and the border are unchanged
  for (int y = 0; y < 20; ++y)
    for (int x = 22; x < 40; ++x) EXPECT_EQ(img.pixel(x, y)[0], 128) << x << "," << y;
  for (int x = 0; x < 40; ++x) EXPECT_EQ(img.pixel(x, 0)[0], before.pixel(x, 0)[0]);
  // a contrast below the threshold is left alone
  mj::Image faint(10, 10, 100);
  for (int y = 0; y < 10; ++y)
    for (int x = 5; x < 10; ++x)
      faint.pixel(x, y)[0] = faint.pixel(x, y)[1] = faint.pixel(x, y)[2] = 110;
  const mj::Image faintBefore = faint;
  mj::antialiasEdges(faint, scratch);
  EXPECT_EQ(faint.rgb, faintBefore.rgb);
}

}  // namespace
}  // namespace colloco
