// Rendering plus H.264 encoding throughput at 640×480 (the product's video path): the kick leg
// with its muscles and the plan ghost, frames piped to ffmpeg (libx264 veryfast), for the
// default quality against the previous default and other settings, in the same run.
//
//   render_bench [--frames N] [--width W] [--height H]
//
// Prints frames per second for rendering alone and for rendering + encoding. llvmpipe's thread
// count comes from LP_NUM_THREADS (default: the number of cores). Refuses Debug builds.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/mujoco/render.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/mujoco/video.hpp"
#include "colloco/muscle/muscle.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Config {
  const char* name;
  int offsamples, shadowSize;
  bool shadows, reflections, antialias;
};

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace colloco;
  const std::string buildType = COLLOCO_BUILD_TYPE;
  std::printf("render_bench: build type %s\n", buildType.c_str());
  if (buildType == "Debug" || buildType.empty()) {
    std::fprintf(stderr,
                 "render_bench: refusing to report timings of a %s build; configure with "
                 "-DCMAKE_BUILD_TYPE=Release\n",
                 buildType.empty() ? "unspecified" : buildType.c_str());
    return 2;
  }
  int frames = 150, width = 640, height = 480;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--frames"))
      frames = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--width"))
      width = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--height"))
      height = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: render_bench [--frames N] [--width W] [--height H]\n");
      return 2;
    }
  }
  if (frames < 1 || width < 2 || height < 2) {
    std::fprintf(stderr, "render_bench: bad arguments\n");
    return 2;
  }
  const char* lp = std::getenv("LP_NUM_THREADS");
  std::printf("%d frames of %dx%d, LP_NUM_THREADS=%s\n", frames, width, height,
              lp ? lp : "(unset)");

  const Model model = loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf");
  mj::MjcfOptions mo;
  mo.visualRadius = 0.03;
  // the muscles drawn, as the kick's video draws them
  const MuscleModel muscles =
      loadMuscles(std::string(COLLOCO_MODELS_DIR) + "/kick_leg/muscles.yaml", model);
  mo.tendons = mj::drawnMuscles(muscles);
  mo.offscreenWidth = width;
  mo.offscreenHeight = height;
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model, mo), "leg.xml");
  const mj::DataPtr sim = mj::makeData(m.get()), plan = mj::makeData(m.get());
  auto pose = [&](int k) {
    const double t = k / 30.0;
    sim->qpos[0] = 0.8 * std::sin(2 * t);
    sim->qpos[1] = 0.6 * (1 - std::cos(3 * t));
    plan->qpos[0] = sim->qpos[0] + 0.05;
    plan->qpos[1] = sim->qpos[1] - 0.05;
    mj_forward(m.get(), sim.get());
    mj_kinematics(m.get(), plan.get());
  };

  // The product's default (RenderOptions{}) against the settings it replaced (no multisampling,
  // shadows or reflections) and against MuJoCo's own quality, in the same run.
  const mj::RenderOptions def;
  const Config configs[] = {
      {"previous default: no AA, shadows, reflections", 0, 1024, false, false, false},
      {"default (RenderOptions)", def.offsamples, def.shadowSize, def.shadows, def.reflections,
       def.antialias},
      {"highQuality: 4x MSAA, 4096 shadow, reflections", 4, 4096, true, true, false},
      {"4x MSAA, shadow 1024", 4, 1024, true, false, false},
      {"2x MSAA, shadow 1024", 2, 1024, true, false, false},
      {"shadow 1024, no AA", 0, 1024, true, false, false},
      {"shadow 2048, post-process AA", 0, 2048, true, false, true},
  };
  const std::string out =
      (std::filesystem::temp_directory_path() / "colloco_render_bench.mp4").string();
  std::printf("%-48s %12s %14s %16s\n", "settings", "context [s]", "render [fps]",
              "render+h264 [fps]");
  double encoded[2] = {0, 0};  // render + h264 fps of the previous and the current default
  for (const Config& c : configs) {
    mj::RenderOptions ro;
    ro.width = width;
    ro.height = height;
    ro.offsamples = c.offsamples;
    ro.shadowSize = c.shadowSize;
    ro.shadows = c.shadows;
    ro.reflections = c.reflections;
    ro.antialias = c.antialias;
    const auto t0 = Clock::now();
    mj::Renderer renderer(m.get(), ro);
    pose(0);
    renderer.render(sim.get(), plan.get(), "t = 0.00 s");  // warm-up: shaders, shadow map
    const auto t1 = Clock::now();
    char label[32];
    for (int k = 0; k < frames; ++k) {
      pose(k);
      std::snprintf(label, sizeof(label), "t = %.2f s", k / 30.0);
      renderer.render(sim.get(), plan.get(), label);
    }
    const auto t2 = Clock::now();
    {
      mj::VideoWriter video(out, width, height);
      for (int k = 0; k < frames; ++k) {
        pose(k);
        std::snprintf(label, sizeof(label), "t = %.2f s", k / 30.0);
        video.write(renderer.render(sim.get(), plan.get(), label));
      }
      video.finish();
    }
    const auto t3 = Clock::now();
    std::printf("%-48s %12.2f %14.1f %16.1f\n", c.name, seconds(t0, t1), frames / seconds(t1, t2),
                frames / seconds(t2, t3));
    std::fflush(stdout);
    const size_t index = static_cast<size_t>(&c - configs);
    if (index < 2) encoded[index] = frames / seconds(t2, t3);
  }
  std::printf(
      "default: %.1f fps render + h264 (%s 30 fps), %.2f x the previous default's %.1f fps\n",
      encoded[1], encoded[1] >= 30 ? ">=" : "BELOW", encoded[1] / encoded[0], encoded[0]);
  std::filesystem::remove(out);
  return 0;
}
