// Filmstrip: tiling, PNG dimensions, a README-sized preview, PNG round trip and errors.
#include "colloco/mujoco/filmstrip.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "colloco/mujoco/handle.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;

mj::Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  mj::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = r, p[1] = g, p[2] = b;
    }
  return img;
}

TEST(Filmstrip, TilesSnapshotsWithGaps) {
  std::vector<mj::Image> shots = {solid(10, 8, 255, 0, 0), solid(10, 8, 0, 255, 0),
                                  solid(10, 8, 0, 0, 255)};
  mj::FilmstripOptions o;
  o.gap = 2;
  o.background = {1, 2, 3};
  const mj::Image strip = mj::composeFilmstrip(shots, o);
  EXPECT_EQ(strip.width, 3 * 10 + 4 * 2);
  EXPECT_EQ(strip.height, 8 + 2 * 2);
  EXPECT_EQ(strip.pixel(0, 0)[2], 3);     // background
  EXPECT_EQ(strip.pixel(2, 2)[0], 255);   // first snapshot
  EXPECT_EQ(strip.pixel(14, 2)[1], 255);  // second
  EXPECT_EQ(strip.pixel(26, 9)[2], 255);  // third
  EXPECT_EQ(strip.pixel(12, 5)[0], 1);    // gap between the first two
  o.columns = 2;
  const mj::Image grid = mj::composeFilmstrip(shots, o);
  EXPECT_EQ(grid.width, 2 * 10 + 3 * 2);
  EXPECT_EQ(grid.height, 2 * 8 + 3 * 2);

  EXPECT_THROW(mj::composeFilmstrip({}, o), std::invalid_argument);
  EXPECT_THROW(mj::composeFilmstrip({solid(10, 8, 0, 0, 0), solid(9, 8, 0, 0, 0)}, o),
               std::invalid_argument);
}

// A rendered-looking strip: the README preview is 6 frames of 320 × 240 and at most 300 KB.
TEST(Filmstrip, ReadmePreviewIsSmallAndRoundTrips) {
  const char* xml = R"(
<mujoco>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.15 0.2"
             width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" texuniform="true" reflectance="0.1"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.6 0.8 1" rgb2="0 0 0"
             width="256" height="256"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.1" material="grid"/>
    <body name="robot" pos="0 0 0.3">
      <freejoint/>
      <geom type="capsule" fromto="0 0 0 0.2 0 -0.2" size="0.04" rgba="0.1 0.5 0.8 1"/>
      <geom type="capsule" fromto="0 0 0 -0.2 0 -0.2" size="0.04" rgba="0.9 0.4 0.1 1"/>
    </body>
  </worldbody>
</mujoco>)";
  mj::ModelPtr m = mj::loadXmlString(xml, "robot.xml");
  mj::DataPtr d = mj::makeData(m.get());
  mj::RenderOptions ro = mj::RenderOptions::highQuality(320, 240);
  ro.fontScale = 100;
  mj::Renderer renderer(m.get(), ro);
  std::vector<mj::Image> shots;
  char label[32];
  for (int k = 0; k < 6; ++k) {
    d->qpos[0] = 0.3 * k;
    d->qpos[2] = 0.3 + 0.05 * std::sin(k);
    mj_forward(m.get(), d.get());
    std::snprintf(label, sizeof(label), "t = %.2f s", 0.2 * k);
    shots.push_back(renderer.render(d.get(), nullptr, label));
  }
  const mj::Image strip = mj::composeFilmstrip(shots);
  const std::string dir = test::makeTempDir("filmstrip");
  const std::string path = dir + "/filmstrip.png";
  mj::PngOptions po;
  po.palette = true;
  mj::writePng(path, strip, po);
  const mj::PngHeader h = mj::readPngHeader(path);
  EXPECT_EQ(h.width, 6 * 320 + 7 * 4);
  EXPECT_EQ(h.height, 240 + 2 * 4);
  EXPECT_LE(fs::file_size(path), 300u * 1024) << "small enough for a README preview";
  RecordProperty("filmstrip_bytes", std::to_string(fs::file_size(path)));

  // lossless RGB PNG round trip
  mj::writePng(dir + "/rgb.png", strip);
  const mj::Image back = mj::readPng(dir + "/rgb.png");
  ASSERT_EQ(back.width, strip.width);
  ASSERT_EQ(back.height, strip.height);
  EXPECT_EQ(back.rgb, strip.rgb);
  EXPECT_EQ(mj::readPngHeader(dir + "/rgb.png").colorType, 2);
  EXPECT_EQ(h.colorType, 3);  // palette
}

TEST(Filmstrip, PngErrors) {
  const std::string dir = test::makeTempDir("png");
  test::writeFile(dir + "/not.png", "hello, not a PNG at all, long enough to have a header");
  EXPECT_THROW(mj::readPngHeader(dir + "/not.png"), std::runtime_error);
  EXPECT_THROW(mj::readPngHeader(dir + "/missing.png"), std::runtime_error);
  EXPECT_THROW(mj::writePng(dir + "/no/such/folder.png", solid(4, 4, 0, 0, 0)), std::runtime_error);
  EXPECT_THROW(mj::writePng(dir + "/empty.png", mj::Image()), std::invalid_argument);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "only not.png: failures leave no file";
}

}  // namespace
}  // namespace colloco
