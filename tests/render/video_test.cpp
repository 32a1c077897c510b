// H.264 video: the file decodes (ffprobe: codec, size, frame count), it appears atomically, a
// replay of the kick leg becomes a video and a filmstrip, and encoder failures are errors.
#include "colloco/mujoco/video.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "colloco/mujoco/filmstrip.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "support/leg_swing.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;

struct Probe {
  std::string codec;
  int width = 0, height = 0, frames = 0;
};

Probe probe(const std::string& path) {
  const test::CommandResult r = test::runCommand(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,nb_read_frames -of json '" +
      path + "'");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto& s = j.at("streams").at(0);
  Probe p;
  p.codec = s.at("codec_name").get<std::string>();
  p.width = s.at("width").get<int>();
  p.height = s.at("height").get<int>();
  p.frames = std::stoi(s.at("nb_read_frames").get<std::string>());
  return p;
}

// Frames with a moving pattern, no renderer involved.
mj::Image pattern(int w, int h, int k) {
  mj::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>((x + 3 * k) % 256);
      p[1] = static_cast<std::uint8_t>((y * 2) % 256);
      p[2] = static_cast<std::uint8_t>(((x / 16 + y / 16 + k) % 2) * 200);
    }
  return img;
}

TEST(Video, EncodesH264WithTheExpectedFramesAndSize) {
  const std::string dir = test::makeTempDir("video");
  const std::string path = dir + "/video.mp4";
  mj::VideoOptions vo;
  vo.fps = 25;
  mj::VideoWriter video(path, 160, 120, vo);
  for (int k = 0; k < 17; ++k) video.write(pattern(160, 120, k));
  EXPECT_FALSE(fs::exists(path)) << "the video appears only when finished";
  video.finish();
  EXPECT_EQ(video.frames(), 17);
  ASSERT_TRUE(fs::exists(path));
  const Probe p = probe(path);
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.width, 160);
  EXPECT_EQ(p.height, 120);
  EXPECT_EQ(p.frames, 17);
  // no temporary files left behind
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(Video, OddSizeIsPadded) {
  const std::string path = test::makeTempDir("video") + "/odd.mp4";
  mj::VideoWriter video(path, 101, 75);
  for (int k = 0; k < 3; ++k) video.write(pattern(101, 75, k));
  video.finish();
  const Probe p = probe(path);
  EXPECT_EQ(p.width, 102);
  EXPECT_EQ(p.height, 76);
  EXPECT_EQ(p.frames, 3);
}

TEST(Video, AbandonedVideoLeavesNothing) {
  const std::string dir = test::makeTempDir("video");
  {
    mj::VideoWriter video(dir + "/video.mp4", 64, 48);
    video.write(pattern(64, 48, 0));
    // destroyed without finish(), as when an exception unwinds
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Video, FailuresAreErrors) {
  const std::string dir = test::makeTempDir("video");
  // an output folder that does not exist: ffmpeg fails, nothing is left
  mj::VideoWriter bad(dir + "/missing/video.mp4", 64, 48);
  bool threw = false;
  try {
    for (int k = 0; k < 50; ++k) bad.write(pattern(64, 48, k));
    bad.finish();
  } catch (const mj::VideoError& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("video.mp4"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(threw);
  EXPECT_TRUE(fs::is_empty(dir));

  mj::VideoOptions missing;
  missing.ffmpeg = "/nonexistent/ffmpeg";
  mj::VideoWriter noEncoder(dir + "/video.mp4", 64, 48, missing);
  EXPECT_THROW(
      {
        for (int k = 0; k < 50; ++k) noEncoder.write(pattern(64, 48, k));
        noEncoder.finish();
      },
      mj::VideoError);
  EXPECT_FALSE(fs::exists(dir + "/video.mp4"));

  mj::VideoWriter sized(dir + "/sized.mp4", 64, 48);
  EXPECT_THROW(sized.write(pattern(32, 48, 0)), std::invalid_argument);
  EXPECT_THROW(mj::VideoWriter(dir + "/x.mp4", 0, 48), std::invalid_argument);
  mj::VideoOptions fps;
  fps.fps = 0;
  EXPECT_THROW(mj::VideoWriter(dir + "/x.mp4", 64, 48, fps), std::invalid_argument);
}

// The kick leg following a smooth swing under PD control.
struct LegReplay {
  Model model = loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf");
  mj::ModelPtr m = [this] {
    mj::MjcfOptions mo;
    mo.visualRadius = 0.03;
    return mj::loadXmlString(mj::exportMjcf(model, mo), "leg.xml");
  }();
  mj::ReplayResult result = test::legSwing(model, m.get(), 0.5, 0.8, 0.6);
};

TEST(Video, ReplayFramesAtTheFrameRate) {
  LegReplay leg;
  const std::vector<mj::ReplayFrame> frames = mj::replayFrames(leg.result, 20);
  ASSERT_EQ(frames.size(), 11u);  // t = 0, 0.05, ..., 0.5
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_NEAR(frames[k].t, 0.05 * k, 1e-12);
    EXPECT_EQ(frames[k].qSim.size(), 2);
    EXPECT_EQ(frames[k].qPlan.size(), 2);
  }
  EXPECT_NEAR(frames[10].qPlan[0], 0.8 * std::sin(1.0), 1e-6);
  EXPECT_THROW(mj::replayFrames(leg.result, 0), std::invalid_argument);
  EXPECT_THROW(mj::replayFrames(mj::ReplayResult{}, 30), std::invalid_argument);
}

TEST(Video, ReplayVideoAndFilmstrip) {
  LegReplay leg;
  const std::string dir = test::makeTempDir("replay_video");
  mj::ReplayVideoOptions vo;
  vo.render.width = 160;
  vo.render.height = 120;
  vo.render.offsamples = 0;
  vo.render.fontScale = 100;
  vo.video.fps = 20;
  int progressCalls = 0;
  vo.progress = [&](int done, int total) {
    ++progressCalls;
    EXPECT_LE(done, total);
  };
  const auto frames = mj::replayFrames(leg.result, vo.video.fps);
  const int n = mj::writeReplayVideo(dir + "/video.mp4", leg.model, leg.m.get(), frames, vo);
  EXPECT_EQ(n, 11);
  EXPECT_EQ(progressCalls, 11);
  const Probe p = probe(dir + "/video.mp4");
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.width, 160);
  EXPECT_EQ(p.height, 120);
  EXPECT_EQ(p.frames, 11);

  mj::ReplayFilmstripOptions fo;
  fo.snapshots = 4;
  fo.render.width = 120;
  fo.render.height = 90;
  fo.strip.gap = 2;
  mj::writeReplayFilmstrip(dir + "/filmstrip.png", leg.model, leg.m.get(), frames, fo);
  const mj::PngHeader h = mj::readPngHeader(dir + "/filmstrip.png");
  EXPECT_EQ(h.width, 4 * 120 + 5 * 2);
  EXPECT_EQ(h.height, 90 + 2 * 2);
}

}  // namespace
}  // namespace colloco
