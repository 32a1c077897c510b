// A filmstrip: several snapshots of a motion side by side in one PNG, like the sequences of the
// paper's Figs. 5 and 7, small enough to commit as a README preview (6 snapshots of 320×240 are
// about 100–250 KB).
//
// PNG files are encoded and decoded by the `ffmpeg` program (its PNG codec, zlib level 9), the
// same dependency as the video, so the library needs no image library at link time.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/mujoco/render.hpp"
#include "colloco/mujoco/video.hpp"

namespace colloco::mj {

struct FilmstripOptions {
  int columns = 0;  ///< snapshots per row; <= 0: all in one row
  int gap = 4;      ///< pixels between snapshots and around the strip
  std::array<std::uint8_t, 3> background = {255, 255, 255};
};

/// The snapshots (all of one size) tiled row by row with `gap` pixels between and around them.
/// Throws std::invalid_argument if there are none or their sizes differ.
Image composeFilmstrip(const std::vector<Image>& snapshots, const FilmstripOptions& options = {});

struct PngOptions {
  /// Quantise to a 256-colour palette (about 3× smaller; renders have few distinct colours).
  bool palette = false;
  std::string ffmpeg = "ffmpeg";
};

/// Writes `image` as PNG atomically (temporary file, then rename). Throws std::invalid_argument
/// for an empty image and std::runtime_error naming the path when encoding or writing fails.
void writePng(const std::string& path, const Image& image, const PngOptions& options = {});

/// Width, height, bit depth and colour type from a PNG's IHDR chunk.
struct PngHeader {
  int width = 0, height = 0;
  int bitDepth = 0;
  int colorType = 0;  ///< 2: RGB, 3: palette, 6: RGBA, 0: grey, 4: grey + alpha
};
/// Reads the signature and IHDR; throws std::runtime_error naming the file if it is not a PNG.
PngHeader readPngHeader(const std::string& path);
/// Decodes a PNG (any colour type) to RGB24. Throws std::runtime_error naming the file.
Image readPng(const std::string& path, const std::string& ffmpeg = "ffmpeg");

struct ReplayFilmstripOptions {
  int snapshots = 6;  ///< evenly spaced in time, first and last frame included
  /// The snapshots' times [s] (each the nearest frame), in place of `snapshots` evenly spaced
  /// ones when not empty: e.g. the phases of one gait cycle.
  std::vector<double> times;
  /// Stills: MuJoCo's full quality (multisampling, shadows, reflections) at 320×240.
  RenderOptions render = [] {
    RenderOptions o = RenderOptions::highQuality(320, 240);
    o.fontScale = 100;
    return o;
  }();
  bool ghost = true;      ///< draw the plan as in the video
  bool timeLabel = true;  ///< "t = 0.53 s" on each snapshot
  FilmstripOptions strip;
  PngOptions png = [] {
    PngOptions o;
    o.palette = true;
    return o;
  }();
};

/// Renders `options.snapshots` frames of a replay (frames from replayFrames; poses as in
/// FramePoser) and tiles them.
Image renderReplayFilmstrip(const Model& model, const mjModel* m,
                            const std::vector<ReplayFrame>& frames,
                            const ReplayFilmstripOptions& options = {});
/// renderReplayFilmstrip written to `path` with writePng(options.png).
void writeReplayFilmstrip(const std::string& path, const Model& model, const mjModel* m,
                          const std::vector<ReplayFrame>& frames,
                          const ReplayFilmstripOptions& options = {});

}  // namespace colloco::mj
