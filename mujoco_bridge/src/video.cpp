#include "colloco/mujoco/video.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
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
std::string tail(const std::string& path) {
  return detail::readTail(path, 1500);
}

// Writes to a pipe with SIGPIPE blocked in this thread, so that a dead reader gives EPIPE
// instead of killing the process; a SIGPIPE raised by the write is consumed.
bool writeAll(std::FILE* f, const std::uint8_t* data, size_t n) {
  sigset_t pipeSet, old;
  sigemptyset(&pipeSet);
  sigaddset(&pipeSet, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipeSet, &old);
  sigset_t pendingBefore;
  sigpending(&pendingBefore);
  const bool wasPending = sigismember(&pendingBefore, SIGPIPE) == 1;
  const size_t written = std::fwrite(data, 1, n, f);
  const bool ok = written == n && std::fflush(f) == 0;
  if (!wasPending) {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE) == 1) {
      const timespec zero = {0, 0};
      sigtimedwait(&pipeSet, nullptr, &zero);
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height,
                         const VideoOptions& options)
    : path_(path), width_(width), height_(height) {
  if (width < 2 || height < 2 || width > 8192 || height > 8192)
    throw std::invalid_argument("video: size must be in [2, 8192], got " + std::to_string(width) +
                                "x" + std::to_string(height));
  if (options.fps <= 0 || options.fps > 1000)
    throw std::invalid_argument("video: fps must be in [1, 1000]");
  if (options.crf < 0 || options.crf > 51)
    throw std::invalid_argument("video: crf must be in [0, 51]");
  if (options.preset.empty() ||
      options.preset.find_first_not_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos)
    throw std::invalid_argument("video: bad libx264 preset '" + options.preset + "'");
  if (path.empty()) throw std::invalid_argument("video: empty output path");

  const std::string suffix = uniqueSuffix();
  tmpPath_ = path + ".tmp." + suffix;
  logPath_ = (fs::temp_directory_path() / ("colloco-ffmpeg-" + suffix + ".log")).string();

  std::ostringstream cmd;
  cmd << shellQuote(options.ffmpeg) << " -hide_banner -loglevel error -y -f rawvideo"
      << " -pix_fmt rgb24 -s " << width << "x" << height << " -r " << options.fps << " -i -"
      << " -an -c:v libx264 -preset " << options.preset << " -crf " << options.crf;
  if (width % 2 || height % 2) cmd << " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2'";
  cmd << " -pix_fmt yuv420p -movflags +faststart -f mp4 " << shellQuote(tmpPath_) << " 2>"
      << shellQuote(logPath_);
  pipe_ = ::popen(cmd.str().c_str(), "w");
  if (!pipe_)
    throw VideoError(path + ": cannot start " + options.ffmpeg + ": " + std::strerror(errno));
}

VideoWriter::~VideoWriter() {
  if (!finished_) abandon();
}

void VideoWriter::abandon() noexcept {
  if (pipe_) {
    // closing stdin ends ffmpeg; its output is discarded
    sigset_t pipeSet, old;
    sigemptyset(&pipeSet);
    sigaddset(&pipeSet, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipeSet, &old);
    ::pclose(pipe_);
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    pipe_ = nullptr;
  }
  std::error_code ignored;
  fs::remove(tmpPath_, ignored);
  fs::remove(logPath_, ignored);
}

void VideoWriter::write(const Image& frame) {
  if (frame.width != width_ || frame.height != height_ ||
      frame.rgb.size() != static_cast<size_t>(3) * width_ * height_)
    throw std::invalid_argument("video: frame of " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + " for a video of " +
                                std::to_string(width_) + "x" + std::to_string(height_));
  write(frame.rgb.data());
}

void VideoWriter::write(const std::uint8_t* rgb) {
  if (finished_ || !pipe_) throw VideoError(path_ + ": the video is already finished");
  if (!writeAll(pipe_, rgb, static_cast<size_t>(3) * width_ * height_)) {
    const std::string log = tail(logPath_);
    abandon();
    finished_ = true;
    throw VideoError(path_ + ": the encoder stopped accepting frames" +
                     (log.empty() ? std::string() : ": " + log));
  }
  ++frames_;
}

void VideoWriter::finish() {
  if (finished_) {
    if (succeeded_) return;
    throw VideoError(path_ + ": the video was abandoned");
  }
  sigset_t pipeSet, old;
  sigemptyset(&pipeSet);
  sigaddset(&pipeSet, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipeSet, &old);
  const int status = ::pclose(pipe_);
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  pipe_ = nullptr;
  finished_ = true;
  const bool exitedOk = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  const bool ok = exitedOk && detail::completeMp4(tmpPath_);
  if (!ok || frames_ == 0) {
    std::string why;
    if (frames_ == 0)
      why = "no frames were written";
    else if (exitedOk)
      why = "the encoder exited 0 but the file is incomplete (no moov box; a full disk?)";
    else if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 127)
      why = "the encoder program was not found";
    else
      why = "the encoder failed (status " + std::to_string(status) + ")";
    const std::string log = tail(logPath_);
    std::error_code ignored;
    fs::remove(tmpPath_, ignored);
    fs::remove(logPath_, ignored);
    throw VideoError(path_ + ": " + why + (log.empty() ? std::string() : ": " + log));
  }
  std::error_code ec;
  fs::rename(tmpPath_, path_, ec);
  std::error_code ignored;
  fs::remove(logPath_, ignored);
  if (ec) {
    fs::remove(tmpPath_, ignored);
    throw VideoError(path_ + ": cannot move the video into place: " + ec.message());
  }
  succeeded_ = true;
}

std::vector<ReplayFrame> replayFrames(const ReplayResult& replay, double fps) {
  if (!(fps > 0)) throw std::invalid_argument("video: fps must be > 0");
  const auto& s = replay.samples;
  if (s.empty()) throw std::invalid_argument("video: the replay has no samples");
  const double t0 = s.front().t, t1 = s.back().t;
  const double dt = 1.0 / fps;
  const double slack = s.size() > 1 ? 0.5 * (t1 - t0) / static_cast<double>(s.size() - 1) : 0.0;
  std::vector<ReplayFrame> frames;
  size_t j = 0;
  for (long k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    if (t > t1 + slack + 1e-12) break;
    // nearest sample: samples are in increasing time
    while (j + 1 < s.size() && std::abs(s[j + 1].t - t) <= std::abs(s[j].t - t)) ++j;
    ReplayFrame f;
    f.t = t;
    f.qSim = s[j].q;
    f.vSim = s[j].v;
    f.tauSim = s[j].tauApplied;
    f.qPlan = s[j].qPlan;
    frames.push_back(std::move(f));
  }
  return frames;
}

FramePoser::FramePoser(const Model& model, const mjModel* m) : m_(m), replayer_(model, m) {
  for (int i = 0; i < model.nv; ++i)
    actuatorOf_.push_back(
        model.actuated[i] ? mj_name2id(m, mjOBJ_ACTUATOR, model.jointName[i].c_str()) : -1);
}

bool FramePoser::pose(const ReplayFrame& frame, mjData* sim, mjData* plan) const {
  const int nv = static_cast<int>(actuatorOf_.size());
  if (frame.qSim.size() != nv || (frame.vSim.size() != 0 && frame.vSim.size() != nv) ||
      (frame.tauSim.size() != 0 && frame.tauSim.size() != nv) ||
      (frame.qPlan.size() != 0 && frame.qPlan.size() != nv))
    throw std::invalid_argument("video: replay frame at t = " + std::to_string(frame.t) +
                                " has states of the wrong size (model nv = " + std::to_string(nv) +
                                ")");
  const VecX zero = VecX::Zero(nv);
  replayer_.writeState(sim, frame.qSim, frame.vSim.size() ? frame.vSim : zero);
  mju_zero(sim->ctrl, m_->nu);
  if (frame.tauSim.size())
    for (int i = 0; i < nv; ++i)
      if (actuatorOf_[i] >= 0) sim->ctrl[actuatorOf_[i]] = frame.tauSim[i];
  sim->time = frame.t;
  mj_forward(m_, sim);
  if (!plan || frame.qPlan.size() == 0) return false;
  replayer_.writeState(plan, frame.qPlan, zero);
  plan->time = frame.t;
  mj_kinematics(m_, plan);
  return true;
}

int writeReplayVideo(const std::string& path, const Model& model, const mjModel* m,
                     const std::vector<ReplayFrame>& frames, const ReplayVideoOptions& options) {
  if (frames.empty()) throw std::invalid_argument(path + ": no frames to encode");
  FramePoser poser(model, m);
  Renderer renderer(m, options.render);
  DataPtr sim = makeData(m), plan = makeData(m);
  VideoWriter video(path, options.render.width, options.render.height, options.video);
  const int total = static_cast<int>(frames.size());
  char label[64];
  for (int k = 0; k < total; ++k) {
    const bool hasPlan = poser.pose(frames[k], sim.get(), options.ghost ? plan.get() : nullptr);
    if (options.timeLabel) std::snprintf(label, sizeof(label), "t = %.2f s", frames[k].t);
    video.write(
        renderer.render(sim.get(), hasPlan ? plan.get() : nullptr, options.timeLabel ? label : ""));
    if (options.progress) options.progress(k + 1, total);
  }
  video.finish();
  return total;
}

}  // namespace colloco::mj
