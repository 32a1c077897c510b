// Offscreen rendering of MuJoCo scenes without a display: an OSMesa context (Mesa's software
// rasteriser, llvmpipe), MuJoCo's renderer into its offscreen framebuffer, frames read back as
// top-down RGB24 images.
//
// A Renderer draws one mjData (the simulated robot) and optionally a second mjData of the same
// model (the plan) as a translucent ghost over it or beside it, with a camera that follows the
// robot at a fixed distance, elevation and azimuth. Optional contact-force arrows.
//
// Cost (640×480, 2 cores, llvmpipe; see render_bench): about 25 ms per frame with MuJoCo's
// defaults (4× multisampling, 4096² shadow map, reflections), ~11 ms with offsamples = 0 and
// shadowSize = 1024, ~5 ms without shadows and reflections (RenderOptions' defaults). Context
// creation takes ~0.3 s: create one Renderer and reuse it for all frames. LP_NUM_THREADS sets
// llvmpipe's threads.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace colloco::mj {

/// The offscreen context or MuJoCo's renderer could not be set up or failed.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An 8-bit RGB image, rows top to bottom, pixel (x, y) at rgb[3 (y width + x) + c].
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 · width · height bytes

  Image() = default;
  Image(int w, int h, std::uint8_t fill = 0)
      : width(w), height(h), rgb(static_cast<size_t>(3) * w * h, fill) {}
  std::uint8_t* pixel(int x, int y) {
    return rgb.data() + 3 * (static_cast<size_t>(y) * width + x);
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgb.data() + 3 * (static_cast<size_t>(y) * width + x);
  }
};

/// What the camera looks at and from where. Angles follow MuJoCo's mjvCamera: the viewing
/// direction is (cos el cos az, cos el sin az, sin el), so azimuth 90° puts the camera on the −y
/// side looking along +y (a side view of a robot walking along x); elevation < 0 looks down.
struct CameraOptions {
  enum class Target {
    SubtreeCom,  ///< centre of mass of the tracked body's subtree (smooth for walking robots)
    BodyOrigin,  ///< origin of the tracked body
    Fixed,       ///< `lookat` below, constant
  };
  Target target = Target::SubtreeCom;
  std::string body;  ///< tracked body; empty: the first body below the world (the root link)
  /// Keep the look-at height of the first frame after construction / resetCamera(), so a walking
  /// robot's vertical bobbing does not shake the picture. A tracked body welded to the world (a
  /// fixed-base robot) holds the whole look-at point of the first frame.
  bool holdHeight = true;
  std::array<double, 3> lookat = {0, 0, 0};  ///< Target::Fixed: world point [m]
  std::array<double, 3> offset = {0, 0, 0};  ///< added to the tracked point [m]
  /// [m]; <= 0: automatic, from the first frame (after construction / resetCamera()): the
  /// robot's geoms fill about 70 % of the picture height.
  double distance = 0.0;
  double azimuth = 90.0;   ///< [deg]
  double elevation = -15;  ///< [deg]
};

/// The defaults keep rendering plus H.264 encoding of 640×480 above 30 frames/s on 2 cores
/// (render_bench measures them against other settings in the same run): the key light's shadows
/// with a 1024² map, no reflections, and anti-aliasing by a post-process pass (edge-directed
/// blending, antialiasEdges) rather than multisampling, which llvmpipe pays for with about half
/// the frame rate. highQuality() is for stills such as the filmstrip, where time does not matter.
struct RenderOptions {
  int width = 640;             ///< pixels (even, for H.264 yuv420p)
  int height = 480;            ///< pixels
  int offsamples = 0;          ///< multisampling of the offscreen buffer: 0 (fastest) … 8
  int shadowSize = 1024;       ///< shadow map size [pixels]; with shadows only
  bool shadows = true;         ///< mjRND_SHADOW (one extra pass per light: the dominant cost)
  bool antialias = true;       ///< antialiasEdges on every frame
  bool reflections = false;    ///< mjRND_REFLECTION (reflective floor)
  bool skybox = true;          ///< mjRND_SKYBOX
  bool contactForces = false;  ///< arrows of the contact forces (mjVIS_CONTACTFORCE)
  bool contactPoints = false;  ///< markers at the contact points (mjVIS_CONTACTPOINT)
  /// mjModel vis.map.force: an arrow is map.force · f / meanmass long (f [N], MuJoCo's mean body
  /// mass); 0: the robot's weight (the moving bodies but a ball) gives an arrow of 0.5 × the
  /// model's extent, whatever the robot's size
  double contactForceScale = 0.0;
  /// Geom groups drawn (0-5); exportMjcf puts visual capsules in group 1 and sites in group 3.
  std::array<bool, 6> geomGroups = {true, true, true, false, false, false};
  /// Ghost (the plan): its geoms' alpha is multiplied by ghostAlpha and their colour mixed with
  /// ghostTint by ghostTintWeight (0: keep the robot's colours).
  double ghostAlpha = 0.35;
  std::array<float, 3> ghostTint = {0.3f, 0.6f, 1.0f};
  double ghostTintWeight = 0.5;
  /// Ghost displacement in the world [m]: {0,0,0} draws it over the robot, e.g. {0, 0.5, 0}
  /// beside it.
  std::array<double, 3> ghostOffset = {0, 0, 0};
  int fontScale = 150;  ///< text overlay font: 50, 100, 150, 200, 250 or 300 (% of normal)
  int maxGeoms = 0;     ///< scene capacity; <= 0: enough for the robot, the ghost and contacts
  CameraOptions camera;

  /// MuJoCo's own quality: 4× multisampling, 4096² shadow map, shadows and reflections.
  static RenderOptions highQuality(int width = 640, int height = 480) {
    RenderOptions o;
    o.width = width;
    o.height = height;
    o.offsamples = 4;
    o.antialias = false;  // multisampled
    o.shadowSize = 4096;
    o.shadows = true;
    o.reflections = true;
    return o;
  }
};

/// An arrow drawn into the scene (e.g. a planned contact force), world coordinates [m].
struct Arrow {
  std::array<double, 3> from = {0, 0, 0}, to = {0, 0, 0};
  std::array<float, 4> rgba = {0.3f, 0.6f, 1.0f, 0.8f};
  double width = 0.0;  ///< shaft radius [m]; <= 0: MuJoCo's contact-force arrow width
};

/// Post-process anti-aliasing of `image` in place (in the manner of FXAA): where a pixel's
/// luminance differs from its 4-neighbourhood by more than `threshold` (0–255) and by more than
/// 1/8 of the local maximum, it is blended with its two neighbours across the edge (the direction
/// of the larger second difference), half its own colour and a quarter of each. Other pixels and
/// the border rows and columns are unchanged. `scratch` is resized to the image's size (reuse it
/// to avoid allocations).
void antialiasEdges(Image& image, std::vector<std::uint8_t>& scratch, int threshold = 16);

/// An OSMesa context, a MuJoCo render context and a scene for one model. Not copyable; not
/// thread-safe (one Renderer per thread). Several Renderers may coexist: each call makes its own
/// context current.
class Renderer {
 public:
  /// Copies `m` (so that the offscreen size, multisampling and shadow settings can be set on the
  /// copy: the caller's model is not modified) and creates the contexts. Throws
  /// std::invalid_argument for bad options and RenderError when the context cannot be created.
  Renderer(const mjModel* m, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders `d` (the caller has run mj_forward or at least mj_kinematics, and mj_forward when
  /// contact forces are drawn) and, if `ghost` is not null, the plan `ghost` (mj_kinematics done)
  /// as a translucent ghost. `label` is written in the top-left corner (e.g. "t = 0.50 s").
  /// Returns the frame, valid until the next call. Both mjData must belong to the model given to
  /// the constructor (or one of the same sizes).
  /// `arrows` are drawn too (arrows shorter than 1e-6 m are skipped).
  const Image& render(mjData* d, mjData* ghost = nullptr, const std::string& label = "",
                      const std::vector<Arrow>& arrows = {});

  /// Forgets the held look-at point or height and the automatic distance: the next frame sets
  /// them again (e.g. before rendering another motion).
  void resetCamera();

  /// Sets the colour of tendon `tendon` (0 … ntendon − 1; e.g. a drawn muscle, MjcfOptions::
  /// tendons) in the renderer's copy of the model, for the following frames. Throws
  /// std::out_of_range for another index and std::invalid_argument for a component outside [0, 1].
  void setTendonColor(int tendon, const std::array<float, 4>& rgba);

  const RenderOptions& options() const { return options_; }
  /// The renderer's own copy of the model (its vis settings adjusted).
  const mjModel* model() const;
  int width() const { return options_.width; }
  int height() const { return options_.height; }

 private:
  struct Impl;
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace colloco::mj
