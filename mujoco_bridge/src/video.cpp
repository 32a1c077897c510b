#include "colloco/mujoco/video.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "colloco/mujoco/mjcf.hpp"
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
    f.activation = s[j].activation;
    const auto& feet = replay.metrics.feet;
    if (!feet.empty() && s[j].footContact.size() == feet.size()) {
      f.overlay = "stance:";
      bool any = false;
      for (size_t k = 0; k < feet.size(); ++k)
        if (s[j].footContact[k]) f.overlay += " " + feet[k].geom, any = true;
      if (!any) f.overlay += " none";
    }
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
  if (!frame.qposMuJoCo.empty()) {
    if (frame.qposMuJoCo.size() != static_cast<size_t>(m_->nq))
      throw std::invalid_argument(
          "video: replay frame at t = " + std::to_string(frame.t) + " has a MuJoCo qpos of size " +
          std::to_string(frame.qposMuJoCo.size()) + ", the model nq = " + std::to_string(m_->nq));
    std::copy(frame.qposMuJoCo.begin(), frame.qposMuJoCo.end(), sim->qpos);
  }
  sim->time = frame.t;
  mj_forward(m_, sim);
  if (!plan || frame.qPlan.size() == 0) return false;
  replayer_.writeState(plan, frame.qPlan, zero);
  plan->time = frame.t;
  mj_kinematics(m_, plan);
  return true;
}

std::array<float, 4> activationColor(double a) {
  const float x = static_cast<float>(std::clamp(std::isfinite(a) ? a : 0.0, 0.0, 1.0));
  const float rest[3] = {0.15f, 0.3f, 0.95f}, full[3] = {0.95f, 0.1f, 0.08f};
  return {rest[0] + x * (full[0] - rest[0]), rest[1] + x * (full[1] - rest[1]),
          rest[2] + x * (full[2] - rest[2]), 1.0f};
}

const Image& FramePoser::render(Renderer& renderer, const ReplayFrame& frame, mjData* sim,
                                mjData* plan, bool ghost, bool label) const {
  if (frame.activation.size() != 0) {
    if (frame.activation.size() != m_->ntendon)
      throw std::invalid_argument("video: replay frame at t = " + std::to_string(frame.t) +
                                  " has " + std::to_string(frame.activation.size()) +
                                  " activations for " + std::to_string(m_->ntendon) + " tendons");
    for (int i = 0; i < m_->ntendon; ++i)
      renderer.setTendonColor(i, activationColor(frame.activation[i]));
  }
  const bool hasPlan = pose(frame, sim, ghost ? plan : nullptr);
  std::string text;
  if (label) {
    char t[32];
    std::snprintf(t, sizeof(t), "t = %.2f s", frame.t);
    text = t;
    if (!frame.overlay.empty()) text += "\n" + frame.overlay;
  }
  // the plan's contact forces from its feet, scaled as MuJoCo scales its own force arrows
  std::vector<Arrow> arrows;
  if (hasPlan && renderer.options().contactForces) {
    const mjModel* rm = renderer.model();
    const double scale = rm->vis.map.force / std::max(rm->stat.meanmass, 1e-9);
    const auto& offset = renderer.options().ghostOffset;
    for (const auto& [geom, force] : frame.planForces) {
      const int g = mj_name2id(m_, mjOBJ_GEOM, geom.c_str());
      if (g < 0) continue;
      Arrow a;
      for (int k = 0; k < 3; ++k) a.from[k] = plan->geom_xpos[3 * g + k] + offset[k];
      a.from[2] -= m_->geom_type[g] == mjGEOM_SPHERE ? m_->geom_size[3 * g] : 0.0;
      for (int k = 0; k < 3; ++k) a.to[k] = a.from[k] + scale * force[k];
      const auto& tint = renderer.options().ghostTint;
      a.rgba = {tint[0], tint[1], tint[2], 0.9f};
      arrows.push_back(a);
    }
  }
  return renderer.render(sim, hasPlan ? plan : nullptr, text, arrows);
}

CameraOptions framedCamera(const Model& model, const mjModel* m,
                           const std::vector<ReplayFrame>& frames, const CameraOptions& camera,
                           double aspect) {
  if (camera.distance > 0 || frames.empty() || !(aspect > 0)) return camera;
  FramePoser poser(model, m);
  DataPtr d = makeData(m);
  const int root =
      camera.body.empty() ? (m->nbody > 1 ? 1 : 0) : mj_name2id(m, mjOBJ_BODY, camera.body.c_str());
  if (root < 0) return camera;
  const bool fixed = m->body_weldid[root] == 0;
  const int ball = mj_name2id(m, mjOBJ_BODY, kBallBody);
  // the robot's drawn geoms (bounding spheres) over the frames, relative to the tracked point
  struct Sphere {
    Vec3 p;
    double r;
  };
  std::vector<Sphere> spheres;
  const size_t stride = std::max<size_t>(1, frames.size() / 60);
  Vec3 lo = Vec3::Constant(HUGE_VAL), hi = Vec3::Constant(-HUGE_VAL);
  for (size_t k = 0; k < frames.size(); k += stride) {
    poser.pose(frames[k], d.get(), nullptr);
    const Vec3 c = fixed ? Vec3::Zero() : Vec3(Eigen::Map<const Vec3>(d->subtree_com + 3 * root));
    for (int g = 0; g < m->ngeom; ++g) {
      const int b = m->geom_bodyid[g];
      // a ball to strike is framed where it rests, not where it flies
      if (b == 0 || (b == ball && k > 0) || m->geom_type[g] == mjGEOM_PLANE ||
          m->geom_rbound[g] <= 0)
        continue;
      if (m->geom_group[g] > 2) continue;  // not drawn (sites, the joints' hidden capsules)
      const Vec3 p = Eigen::Map<const Vec3>(d->geom_xpos + 3 * g) - c;
      const double r = m->geom_rbound[g];
      spheres.push_back({p, r});
      lo = lo.cwiseMin(p - Vec3::Constant(r));
      hi = hi.cwiseMax(p + Vec3::Constant(r));
    }
  }
  if (spheres.empty()) return camera;
  CameraOptions out = camera;
  Vec3 centre = Vec3::Zero();  // look-at, relative to the tracked point
  if (fixed) {
    centre = 0.5 * (lo + hi);
    out.target = CameraOptions::Target::Fixed;
    for (int i = 0; i < 3; ++i) out.lookat[i] = centre[i] + camera.offset[i];
    out.offset = {0, 0, 0};
  } else {
    centre = Vec3(camera.offset[0], camera.offset[1], camera.offset[2]);
  }
  // MuJoCo's camera axes (mjvCamera): forward from azimuth and elevation, right and up
  const double deg = 3.14159265358979323846 / 180.0;
  const double az = camera.azimuth * deg, el = camera.elevation * deg;
  const Vec3 forward(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Vec3 right = forward.cross(Vec3::UnitZ()).normalized();
  const Vec3 up = right.cross(forward);
  // every sphere inside 90 % of the vertical and horizontal half fields of view; a robot that
  // moves about its tracked point gets 75 %: room for its strides and force arrows
  const double fill = fixed ? 0.9 : 0.75;
  const double tanY = fill * std::tan(0.5 * m->vis.global.fovy * deg), tanX = aspect * tanY;
  double distance = 0.1;
  for (const Sphere& s : spheres) {
    const Vec3 rel = s.p - centre;
    const double depth = forward.dot(rel);  // along the view, beyond the look-at point
    distance = std::max({distance, (std::abs(up.dot(rel)) + s.r) / tanY - depth + s.r,
                         (std::abs(right.dot(rel)) + s.r) / tanX - depth + s.r});
  }
  out.distance = distance;
  return out;
}

int writeReplayVideo(const std::string& path, const Model& model, const mjModel* m,
                     const std::vector<ReplayFrame>& frames, const ReplayVideoOptions& options) {
  if (frames.empty()) throw std::invalid_argument(path + ": no frames to encode");
  FramePoser poser(model, m);
  RenderOptions ro = options.render;
  ro.camera = framedCamera(model, m, frames, ro.camera, double(ro.width) / ro.height);
  Renderer renderer(m, ro);
  DataPtr sim = makeData(m), plan = makeData(m);
  VideoWriter video(path, options.render.width, options.render.height, options.video);
  const int total = static_cast<int>(frames.size());
  for (int k = 0; k < total; ++k) {
    video.write(
        poser.render(renderer, frames[k], sim.get(), plan.get(), options.ghost, options.timeLabel));
    if (options.progress) options.progress(k + 1, total);
  }
  video.finish();
  return total;
}

}  // namespace colloco::mj
