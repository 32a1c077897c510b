// The data of report.html's interactive 3D replay: the drawn geoms of the exported MuJoCo model
// and the world poses of their bodies at a subsample of the replay, for the simulated robot and
// for the plan (the ghost), computed with MuJoCo's own kinematics. The page draws them with
// three.js (Debian's libjs-three, inlined into the page: threeJsSources()).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/mujoco/replay.hpp"
#include "colloco/mujoco/video.hpp"

namespace colloco::report {

struct ViewerOptions {
  /// At most this many frames, evenly spaced in time over the replay (first and last included).
  int maxFrames = 300;
  /// At most this many triangles over all mesh geoms: larger meshes are decimated by vertex
  /// clustering on a grid (coarser until they fit), so that the page stays small.
  int maxMeshTriangles = 40000;
  /// Geom groups drawn, as the video's renderer (RenderOptions::geomGroups): exportMjcf puts
  /// the collision-only spheres and capsules, sites and inertia stand-ins it does not draw in
  /// group 3.
  std::array<bool, 6> geomGroups = {true, true, true, false, false, false};
};

/// What viewerJson wrote, for the report (page size, decimation).
struct ViewerSummary {
  int frames = 0;
  int bodies = 0;  ///< bodies with drawn geoms (their poses are stored per frame)
  int geoms = 0;
  int meshTriangles = 0;          ///< triangles stored, after decimation
  int meshTrianglesOriginal = 0;  ///< triangles of the model's meshes
  bool ghost = false;             ///< the plan's poses are stored
};

/// The viewer's data as compact JSON text (numbers rounded to 0.1 mm and 1e-4 in quaternions):
///   {"geoms": [{"b", "type", "size", "rgba", "pos", "quat", "mesh"?}], "meshes": [{"v", "f"}],
///    "floor": {"z", "center": [x, y], "size"}, "center": [x, y, z], "radius", "follow",
///    "t": [s], "sim": [[x y z qw qx qy qz per stored body] per frame], "plan": same or null}
/// "center" and "radius" [m] bound the robot's geoms in the first frame (the camera frames
/// them); the floor square (side "size" [m]) covers the whole motion; "follow" is the stored
/// index of the root link (the body below the world the camera can follow), −1 if none.
/// Geom pos/quat are in the body frame (MuJoCo's geom_pos, geom_quat; quaternions w, x, y, z),
/// sizes are MuJoCo's geom_size [m], "b" indexes the stored bodies. World coordinates are
/// MuJoCo's (z up). Planes and height fields are not stored: the page draws its own floor at the
/// floor plane's height. `model` and `m` as for mj::Replayer (m compiled from exportMjcf(model));
/// the frames are the replay samples nearest to evenly spaced times (mj::replayFrames), posed by
/// mj::FramePoser. Throws std::invalid_argument when the replay has no samples or
/// options.maxFrames < 2.
std::string viewerJson(const Model& model, const mjModel* m, const mj::ReplayResult& replay,
                       const ViewerOptions& options = {}, ViewerSummary* summary = nullptr);

/// The same from video frames (e.g. run::videoFrames: with the muscles' activations and a struck
/// ball's follow-through, posed from ReplayFrame::qposMuJoCo), at most options.maxFrames of them
/// evenly spaced. Frames past the plan's end hold the ghost at the plan's last pose. The JSON
/// also has "tendons": [{"w": drawn radius [m], "n": path points}] for MuJoCo's tendons, "ten":
/// per frame the tendons' path points (x y z each, tendon after tendon, world), and "act": per
/// frame each tendon's activation in [0, 1] (null unless every frame has one per tendon). Throws
/// std::invalid_argument when there are no frames or options.maxFrames < 2.
std::string viewerJson(const Model& model, const mjModel* m,
                       const std::vector<mj::ReplayFrame>& frames,
                       const ViewerOptions& options = {}, ViewerSummary* summary = nullptr);

/// three.js and its OrbitControls as found when colloco was configured (libjs-three), joined for
/// one inline <script>. Throws std::runtime_error naming the file when it cannot be read.
std::string threeJsSources();

}  // namespace colloco::report
