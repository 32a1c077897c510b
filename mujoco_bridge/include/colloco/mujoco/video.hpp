// H.264 video of rendered frames, and the video of a replay (the simulated robot with the plan as
// a ghost).
//
// Frames are piped as raw RGB24 to an `ffmpeg` process (libx264, yuv420p, +faststart so that a
// browser can start playing before the whole file is loaded). The file appears atomically: ffmpeg
// writes a temporary file next to the target, which is renamed only after ffmpeg exited with
// status 0, so a reader never sees a half-written video.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "colloco/dynamics/spatial.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/render.hpp"
#include "colloco/mujoco/replay.hpp"

namespace colloco::mj {

/// The encoder failed (ffmpeg missing, exited non-zero, or the output cannot be written); the
/// message includes the end of ffmpeg's log.
class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VideoOptions {
  int fps = 30;                     ///< frames per second (> 0)
  std::string preset = "veryfast";  ///< libx264 preset
  int crf = 23;                     ///< libx264 constant rate factor, 0 (lossless) … 51
  std::string ffmpeg = "ffmpeg";    ///< the encoder program (PATH lookup)
};

/// An H.264 mp4 written frame by frame. Odd sizes are padded by one pixel (yuv420p needs even
/// sizes). Not copyable. If finish() is not called (e.g. an exception unwinds), the destructor
/// stops ffmpeg and removes the temporary file: no output appears.
class VideoWriter {
 public:
  /// Starts the encoder. Throws std::invalid_argument for bad sizes or options and VideoError if
  /// ffmpeg cannot be started.
  VideoWriter(const std::string& path, int width, int height, const VideoOptions& options = {});
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends a frame of the writer's size (top-down RGB24). Throws std::invalid_argument for a
  /// wrong size and VideoError if the encoder died.
  void write(const Image& frame);
  /// Appends 3 · width · height bytes of top-down RGB24.
  void write(const std::uint8_t* rgb);
  /// Closes the stream, waits for ffmpeg, checks its exit status and renames the file into place.
  /// Throws VideoError (and removes the temporary file) on failure. Idempotent after success.
  void finish();

  int frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  void abandon() noexcept;
  std::string path_, tmpPath_, logPath_;
  int width_, height_;
  std::FILE* pipe_ = nullptr;
  int frames_ = 0;
  bool finished_ = false;
  bool succeeded_ = false;
};

/// One video frame of a replay: simulated and planned state at time t (native order, dim nv).
struct ReplayFrame {
  double t = 0.0;
  VecX qSim, vSim;  ///< vSim may be empty (then zero)
  VecX tauSim;      ///< applied joint forces (may be empty): reproduces the contact forces
  VecX qPlan;       ///< may be empty: no ghost in this frame
  /// The whole MuJoCo qpos (dim m->nq), or empty. When given it replaces the pose set from qSim:
  /// frames of a simulation with bodies the native model does not have (a struck ball).
  std::vector<double> qposMuJoCo;
  /// Activation in [0, 1] of each MuJoCo tendon in order (the drawn muscles), or empty (the
  /// model's colours): drawn from blue (0) to red (1).
  VecX activation;
  /// Lines under the time label (e.g. the phase and the stance feet); may be empty.
  std::string overlay;
  /// The plan's contact forces, drawn as arrows at the ghost's geom of that name (its lowest
  /// point) when the renderer draws contact forces: (geom, world force [N]).
  std::vector<std::pair<std::string, Vec3>> planForces;
};

/// The colour of a drawn muscle at activation a ∈ [0, 1] (clamped): blue at rest to red at full
/// activation, as OpenSim draws muscles.
std::array<float, 4> activationColor(double a);

/// Frames at t_k = t_0 + k / fps, k = 0, 1, … while t_k ≤ t_end (+ half a sample), each the replay
/// sample nearest to t_k, with its actuator activations and, when the replay tracked feet, the
/// feet in MuJoCo contact as the overlay ("stance: LF RH", or "stance: none"). Throws
/// std::invalid_argument if fps <= 0 or there are no samples.
std::vector<ReplayFrame> replayFrames(const ReplayResult& replay, double fps);

/// Poses MuJoCo data for a replay frame: `sim` from qSim, vSim and tauSim (as actuator controls
/// on the motors named like the actuated joints) followed by mj_forward, so contacts and their
/// forces are those of the simulation; `plan` (may be null) from qPlan with mj_kinematics.
/// `model` and `m` as for Replayer.
class FramePoser {
 public:
  FramePoser(const Model& model, const mjModel* m);
  /// Returns whether the frame has a plan pose (and `plan` was set).
  bool pose(const ReplayFrame& frame, mjData* sim, mjData* plan) const;
  /// Poses the frame (pose()), colours the renderer's tendons by frame.activation and renders it
  /// with the label "t = 0.53 s" and frame.overlay (when `label`), the plan as a ghost when
  /// `ghost` and the frame has one. Throws std::invalid_argument when frame.activation is neither
  /// empty nor of the model's tendon count.
  const Image& render(Renderer& renderer, const ReplayFrame& frame, mjData* sim, mjData* plan,
                      bool ghost, bool label) const;

 private:
  const mjModel* m_;
  Replayer replayer_;
  std::vector<int> actuatorOf_;  ///< per native joint, −1 if none
};

/// `camera` with what it leaves automatic (distance <= 0) set to frame the robot over all
/// `frames` (every frame posed as FramePoser does; the robot's geoms, not the floor, and a ball
/// to strike where it rests): a robot welded to the world gets a fixed look-at point at the centre
/// of the space its geoms sweep and the distance that fits that space in the picture; a floating
/// robot keeps the tracking camera, at the distance that fits the largest reach of its geoms around
/// the tracked point. `aspect` is the picture's width / height. A camera with distance > 0 is
/// returned as it is.
CameraOptions framedCamera(const Model& model, const mjModel* m,
                           const std::vector<ReplayFrame>& frames, const CameraOptions& camera,
                           double aspect);

struct ReplayVideoOptions {
  RenderOptions render;   ///< size, quality, camera, ghost, contact forces
  VideoOptions video;     ///< video.fps is also the frame rate used to pick the frames
  bool ghost = true;      ///< draw the plan
  bool timeLabel = true;  ///< "t = 0.53 s" in the corner
  /// Called after each frame with (frames done, total), e.g. for a progress line.
  std::function<void(int, int)> progress;
};

/// Renders every frame (see FramePoser) and encodes them to `path` (H.264 mp4, written
/// atomically). Returns the number of frames. The frames should come from
/// replayFrames(replay, options.video.fps).
int writeReplayVideo(const std::string& path, const Model& model, const mjModel* m,
                     const std::vector<ReplayFrame>& frames,
                     const ReplayVideoOptions& options = {});

}  // namespace colloco::mj
