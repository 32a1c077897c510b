#include "colloco/mujoco/filmstrip.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "process_util.hpp"

namespace colloco::mj {

namespace {

namespace fs = std::filesystem;
using detail::shellQuote;
using detail::uniqueSuffix;
std::string readText(const std::string& path) {
  return detail::readTail(path, 1000);
}

// Runs `cmd` (a shell command) with `n` bytes on its stdin, SIGPIPE blocked in this thread.
// Returns the exit status as from pclose.
int runWithInput(const std::string& cmd, const std::uint8_t* data, size_t n) {
  sigset_t pipeSet, old;
  sigemptyset(&pipeSet);
  sigaddset(&pipeSet, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipeSet, &old);
  sigset_t before;
  sigpending(&before);
  const bool wasPending = sigismember(&before, SIGPIPE) == 1;
  int status = -1;
  if (std::FILE* p = ::popen(cmd.c_str(), "w")) {
    const bool ok = std::fwrite(data, 1, n, p) == n;
    status = ::pclose(p);
    if (!ok && status == 0) status = -1;
  }
  if (!wasPending) {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE) == 1) {
      const timespec zero = {0, 0};
      sigtimedwait(&pipeSet, nullptr, &zero);
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return status;
}

bool exitedOk(int status) {
  return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

Image composeFilmstrip(const std::vector<Image>& snapshots, const FilmstripOptions& options) {
  if (snapshots.empty()) throw std::invalid_argument("filmstrip: no snapshots");
  const int w = snapshots[0].width, h = snapshots[0].height;
  for (const Image& s : snapshots)
    if (s.width != w || s.height != h || s.rgb.size() != static_cast<size_t>(3) * w * h)
      throw std::invalid_argument("filmstrip: snapshots must all have the same size");
  if (w <= 0 || h <= 0) throw std::invalid_argument("filmstrip: empty snapshots");
  if (options.gap < 0) throw std::invalid_argument("filmstrip: gap must be >= 0");
  const int n = static_cast<int>(snapshots.size());
  const int cols = options.columns > 0 ? std::min(options.columns, n) : n;
  const int rows = (n + cols - 1) / cols;
  const int g = options.gap;
  Image strip(cols * w + (cols + 1) * g, rows * h + (rows + 1) * g);
  for (int y = 0; y < strip.height; ++y)
    for (int x = 0; x < strip.width; ++x)
      std::memcpy(strip.pixel(x, y), options.background.data(), 3);
  for (int k = 0; k < n; ++k) {
    const int x0 = g + (k % cols) * (w + g), y0 = g + (k / cols) * (h + g);
    for (int y = 0; y < h; ++y)
      std::memcpy(strip.pixel(x0, y0 + y), snapshots[k].pixel(0, y), static_cast<size_t>(3) * w);
  }
  return strip;
}

void writePng(const std::string& path, const Image& image, const PngOptions& options) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(3) * image.width * image.height)
    throw std::invalid_argument(path + ": cannot write an empty or inconsistent image");
  const std::string suffix = uniqueSuffix();
  const std::string tmp = path + ".tmp." + suffix;
  const std::string log = (fs::temp_directory_path() / ("colloco-png-" + suffix + ".log")).string();
  std::ostringstream cmd;
  cmd << shellQuote(options.ffmpeg) << " -hide_banner -loglevel error -y -f rawvideo"
      << " -pix_fmt rgb24 -s " << image.width << "x" << image.height << " -i -";
  if (options.palette)
    cmd << " -vf 'split[a][b];[a]palettegen=max_colors=256:stats_mode=full[p];"
           "[b][p]paletteuse=dither=none'";
  cmd << " -frames:v 1 -c:v png -compression_level 9 -pred mixed -f image2 " << shellQuote(tmp)
      << " 2>" << shellQuote(log);
  const int status = runWithInput(cmd.str(), image.rgb.data(), image.rgb.size());
  std::error_code ignored;
  if (!exitedOk(status) || !fs::exists(tmp) || !detail::completePng(tmp)) {
    const std::string why = readText(log);
    fs::remove(tmp, ignored);
    fs::remove(log, ignored);
    throw std::runtime_error(path + ": cannot write the PNG" +
                             (why.empty() ? std::string() : ": " + why));
  }
  fs::remove(log, ignored);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ignored);
    throw std::runtime_error(path + ": cannot write the PNG: " + ec.message());
  }
}

PngHeader readPngHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  unsigned char b[29] = {};
  in.read(reinterpret_cast<char*>(b), sizeof(b));
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() < 29 || std::memcmp(b, signature, 8) != 0 || std::memcmp(b + 12, "IHDR", 4) != 0)
    throw std::runtime_error(path + ": not a PNG file");
  auto be32 = [&](int at) {
    return static_cast<int>((static_cast<unsigned>(b[at]) << 24) | (b[at + 1] << 16) |
                            (b[at + 2] << 8) | b[at + 3]);
  };
  PngHeader h;
  h.width = be32(16);
  h.height = be32(20);
  h.bitDepth = b[24];
  h.colorType = b[25];
  if (h.width <= 0 || h.height <= 0) throw std::runtime_error(path + ": PNG with an empty image");
  return h;
}

Image readPng(const std::string& path, const std::string& ffmpeg) {
  const PngHeader header = readPngHeader(path);
  const std::string cmd = shellQuote(ffmpeg) + " -hide_banner -loglevel error -i " +
                          shellQuote(path) +
                          " -frames:v 1 -f rawvideo -pix_fmt rgb24 - 2>/dev/null";
  Image img(header.width, header.height);
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error(path + ": cannot start " + ffmpeg + " to decode the PNG");
  const size_t got = std::fread(img.rgb.data(), 1, img.rgb.size(), p);
  // drain anything beyond the expected size so that ffmpeg exits
  char sink[4096];
  while (std::fread(sink, 1, sizeof(sink), p) > 0) {
  }
  const int status = ::pclose(p);
  if (!exitedOk(status) || got != img.rgb.size())
    throw std::runtime_error(path + ": cannot decode the PNG");
  return img;
}

Image renderReplayFilmstrip(const Model& model, const mjModel* m,
                            const std::vector<ReplayFrame>& frames,
                            const ReplayFilmstripOptions& options) {
  if (frames.empty()) throw std::invalid_argument("filmstrip: no replay frames");
  if (options.snapshots < 1) throw std::invalid_argument("filmstrip: snapshots must be >= 1");
  FramePoser poser(model, m);
  RenderOptions ro = options.render;
  ro.camera = framedCamera(model, m, frames, ro.camera, double(ro.width) / ro.height);
  Renderer renderer(m, ro);
  DataPtr sim = makeData(m), plan = makeData(m);
  const int last = static_cast<int>(frames.size()) - 1;
  std::vector<int> indices;
  if (options.times.empty()) {
    const int n = options.snapshots;
    for (int k = 0; k < n; ++k)
      indices.push_back(n == 1 ? 0 : static_cast<int>(std::lround(double(k) * last / (n - 1))));
  } else {
    for (double t : options.times) {
      if (!std::isfinite(t)) throw std::invalid_argument("filmstrip: snapshot time not finite");
      // the frame nearest to t (frames are in increasing time)
      int best = 0;
      for (int i = 1; i <= last; ++i)
        if (std::abs(frames[i].t - t) < std::abs(frames[best].t - t)) best = i;
      indices.push_back(best);
    }
  }
  std::vector<Image> shots;
  for (int index : indices)
    shots.push_back(poser.render(renderer, frames[index], sim.get(), plan.get(), options.ghost,
                                 options.timeLabel));
  return composeFilmstrip(shots, options.strip);
}

void writeReplayFilmstrip(const std::string& path, const Model& model, const mjModel* m,
                          const std::vector<ReplayFrame>& frames,
                          const ReplayFilmstripOptions& options) {
  writePng(path, renderReplayFilmstrip(model, m, frames, options), options.png);
}

}  // namespace colloco::mj
