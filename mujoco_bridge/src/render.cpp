#include "colloco/mujoco/render.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"

namespace colloco::mj {

struct Renderer::Impl {
  ModelPtr model;  // our copy, with the vis settings of the options
  OSMesaContext context = nullptr;
  std::vector<unsigned char> osmesaBuffer;  // the context's (unused) window-system buffer
  mjvScene scene;
  mjrContext con;
  mjvOption opt;
  mjvCamera cam;
  mjvPerturb pert;
  bool sceneMade = false, conMade = false;
  int trackBody = 0;
  bool heightHeld = false;
  double heldHeight = 0.0;
  bool lookatHeld = false;  // fixed-base robots: the whole look-at point is held
  double heldLookat[3] = {0, 0, 0};
  double autoDistance = -1;               // CameraOptions::distance <= 0: set from the first frame
  std::vector<unsigned char> readBuffer;  // bottom-up RGB from mjr_readPixels
  std::vector<std::uint8_t> aaScratch;    // antialiasEdges' copy of the frame
  Image frame;

  ~Impl() {
    if (context) OSMesaMakeCurrent(context, osmesaBuffer.data(), GL_UNSIGNED_BYTE, 1, 1);
    if (conMade) mjr_freeContext(&con);
    if (sceneMade) mjv_freeScene(&scene);
    if (context) OSMesaDestroyContext(context);
  }

  void makeCurrent(int w, int h) {
    if (OSMesaGetCurrentContext() == context) return;
    if (!OSMesaMakeCurrent(context, osmesaBuffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw RenderError("OSMesa: cannot make the offscreen context current");
  }
};

namespace {
void checkOptions(const RenderOptions& o) {
  if (o.width < 2 || o.height < 2 || o.width > 8192 || o.height > 8192)
    throw std::invalid_argument("render: width and height must be in [2, 8192], got " +
                                std::to_string(o.width) + "x" + std::to_string(o.height));
  if (o.offsamples < 0 || o.offsamples > 16)
    throw std::invalid_argument("render: offsamples must be in [0, 16]");
  if (o.shadowSize < 16 || o.shadowSize > 16384)
    throw std::invalid_argument("render: shadowSize must be in [16, 16384]");
  if (!(o.ghostAlpha >= 0.0 && o.ghostAlpha <= 1.0))
    throw std::invalid_argument("render: ghostAlpha must be in [0, 1]");
  if (!(o.ghostTintWeight >= 0.0 && o.ghostTintWeight <= 1.0))
    throw std::invalid_argument("render: ghostTintWeight must be in [0, 1]");
  if (o.fontScale % 50 != 0 || o.fontScale < 50 || o.fontScale > 300)
    throw std::invalid_argument("render: fontScale must be 50, 100, ..., 300");
  if (!(o.contactForceScale >= 0.0))
    throw std::invalid_argument("render: contactForceScale must be >= 0");
  for (double x : o.camera.offset)
    if (!std::isfinite(x)) throw std::invalid_argument("render: camera offset must be finite");
  if (!std::isfinite(o.camera.distance) || !std::isfinite(o.camera.azimuth) ||
      !std::isfinite(o.camera.elevation))
    throw std::invalid_argument("render: camera distance and angles must be finite");
}
}  // namespace

Renderer::Renderer(const mjModel* m, const RenderOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  installErrorHandlers();
  if (!m) throw std::invalid_argument("render: null mjModel");
  checkOptions(options_);
  Impl& r = *impl_;
  const int w = options_.width, h = options_.height;

  // our own copy carries the offscreen size and quality settings read by mjr_makeContext
  r.model.reset(mj_copyModel(nullptr, m));
  if (!r.model) throw RenderError("render: cannot copy the mjModel");
  mjModel* mm = r.model.get();
  mm->vis.global.offwidth = w;
  mm->vis.global.offheight = h;
  mm->vis.quality.offsamples = options_.offsamples;
  mm->vis.quality.shadowsize = options_.shadowSize;
  if (options_.contactForceScale > 0) {
    mm->vis.map.force = static_cast<float>(options_.contactForceScale);
  } else {
    const int ball = mj_name2id(mm, mjOBJ_BODY, kBallBody);
    double mass = 0.0;
    for (int b = 1; b < mm->nbody; ++b)
      if (mm->body_weldid[b] != 0 && b != ball) mass += mm->body_mass[b];
    const double weight = mass * std::max(1e-9, std::abs(mm->opt.gravity[2]));
    if (weight > 0)
      mm->vis.map.force = static_cast<float>(0.5 * mm->stat.extent * mm->stat.meanmass / weight);
  }

  // tracked body
  if (options_.camera.body.empty()) {
    r.trackBody = mm->nbody > 1 ? 1 : 0;
  } else {
    r.trackBody = mj_name2id(mm, mjOBJ_BODY, options_.camera.body.c_str());
    if (r.trackBody < 0)
      throw std::invalid_argument("render: camera body '" + options_.camera.body +
                                  "' is not in the model");
  }

  // a current OpenGL context first: MuJoCo finds the GL functions in whatever context is current
  r.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.context) throw RenderError("OSMesa: cannot create an offscreen context");
  r.osmesaBuffer.assign(static_cast<size_t>(4) * w * h, 0);
  if (!OSMesaMakeCurrent(r.context, r.osmesaBuffer.data(), GL_UNSIGNED_BYTE, w, h))
    throw RenderError("OSMesa: cannot make the offscreen context current");

  mjv_defaultOption(&r.opt);
  mjv_defaultCamera(&r.cam);
  mjv_defaultPerturb(&r.pert);
  mjv_defaultScene(&r.scene);
  mjr_defaultContext(&r.con);

  for (int g = 0; g < 6 && g < mjNGROUP; ++g) r.opt.geomgroup[g] = options_.geomGroups[g] ? 1 : 0;
  r.opt.flags[mjVIS_CONTACTFORCE] = options_.contactForces ? 1 : 0;
  r.opt.flags[mjVIS_CONTACTPOINT] = options_.contactPoints ? 1 : 0;

  int maxGeoms = options_.maxGeoms;
  if (maxGeoms <= 0) maxGeoms = 2 * (mm->ngeom + mm->nsite) + 4 * std::max(mm->nconmax, 0) + 500;
  mjv_makeScene(mm, &r.scene, maxGeoms);
  r.sceneMade = true;
  r.scene.flags[mjRND_SHADOW] = options_.shadows ? 1 : 0;
  r.scene.flags[mjRND_REFLECTION] = options_.reflections ? 1 : 0;
  r.scene.flags[mjRND_SKYBOX] = options_.skybox ? 1 : 0;

  mjr_makeContext(mm, &r.con, options_.fontScale);
  r.conMade = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
  if (r.con.currentBuffer != mjFB_OFFSCREEN)
    throw RenderError("render: MuJoCo's offscreen framebuffer is not available");
  if (r.con.offWidth < w || r.con.offHeight < h)
    throw RenderError("render: MuJoCo's offscreen framebuffer is smaller than requested");

  r.readBuffer.assign(static_cast<size_t>(3) * w * h, 0);
  r.frame = Image(w, h);
}

Renderer::~Renderer() = default;

const mjModel* Renderer::model() const {
  return impl_->model.get();
}

void Renderer::resetCamera() {
  impl_->heightHeld = false;
  impl_->lookatHeld = false;
  impl_->autoDistance = -1;
}

void Renderer::setTendonColor(int tendon, const std::array<float, 4>& rgba) {
  mjModel* m = impl_->model.get();
  if (tendon < 0 || tendon >= m->ntendon)
    throw std::out_of_range("render: tendon " + std::to_string(tendon) + " of " +
                            std::to_string(m->ntendon));
  for (float c : rgba)
    if (!(c >= 0.0f && c <= 1.0f))
      throw std::invalid_argument("render: tendon colour outside [0, 1]");
  std::copy(rgba.begin(), rgba.end(), m->tendon_rgba + 4 * tendon);
}

namespace {
// Radius of the sphere about `center` that holds the robot's geoms (not the world's: floor, ...).
double robotRadius(const mjModel* m, const mjData* d, const double center[3]) {
  double r = 0.0;
  for (int i = 0; i < m->ngeom; ++i) {
    if (m->geom_bodyid[i] == 0 || m->geom_type[i] == mjGEOM_PLANE ||
        m->geom_type[i] == mjGEOM_HFIELD)
      continue;
    const double* p = d->geom_xpos + 3 * i;
    const double dist = std::sqrt((p[0] - center[0]) * (p[0] - center[0]) +
                                  (p[1] - center[1]) * (p[1] - center[1]) +
                                  (p[2] - center[2]) * (p[2] - center[2]));
    r = std::max(r, dist + m->geom_rbound[i]);
  }
  return r > 0 ? r : 0.5 * m->stat.extent;
}
}  // namespace

const Image& Renderer::render(mjData* d, mjData* ghost, const std::string& label,
                              const std::vector<Arrow>& arrows) {
  if (!d) throw std::invalid_argument("render: null mjData");
  Impl& r = *impl_;
  const mjModel* m = r.model.get();
  const int w = options_.width, h = options_.height;
  r.makeCurrent(w, h);

  // camera: look at the tracked point from a fixed distance, azimuth and elevation
  const CameraOptions& co = options_.camera;
  double target[3] = {co.lookat[0], co.lookat[1], co.lookat[2]};
  if (co.target == CameraOptions::Target::SubtreeCom) {
    for (int k = 0; k < 3; ++k) target[k] = d->subtree_com[3 * r.trackBody + k];
  } else if (co.target == CameraOptions::Target::BodyOrigin) {
    for (int k = 0; k < 3; ++k) target[k] = d->xpos[3 * r.trackBody + k];
  }
  // a robot welded to the world (fixed base): hold the look-at point of the first frame
  const bool fixedBase = m->body_weldid[r.trackBody] == 0;
  if (co.target != CameraOptions::Target::Fixed && fixedBase) {
    if (!r.lookatHeld) {
      std::copy(target, target + 3, r.heldLookat);
      r.lookatHeld = true;
    }
    std::copy(r.heldLookat, r.heldLookat + 3, target);
  } else if (co.target != CameraOptions::Target::Fixed && co.holdHeight) {
    if (!r.heightHeld) {
      r.heldHeight = target[2];
      r.heightHeld = true;
    }
    target[2] = r.heldHeight;
  }
  r.cam.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) r.cam.lookat[k] = target[k] + co.offset[k];
  // automatic distance: the robot of the first frame fills about two thirds of the picture height
  // (vertical field of view: the model's fovy, 45° by default)
  if (co.distance <= 0 && r.autoDistance < 0) {
    const double radius = robotRadius(m, d, r.cam.lookat);
    const double halfFov = 0.5 * m->vis.global.fovy * 3.14159265358979323846 / 180.0;
    r.autoDistance = std::max(0.1, radius / (0.7 * std::tan(halfFov)));
  }
  r.cam.distance = co.distance > 0 ? co.distance : r.autoDistance;
  r.cam.azimuth = co.azimuth;
  r.cam.elevation = co.elevation;

  mjv_updateScene(m, d, &r.opt, &r.pert, &r.cam, mjCAT_ALL, &r.scene);

  // the plan as a translucent ghost: its moving geoms only (not the floor), faded and tinted
  if (ghost) {
    const int first = r.scene.ngeom;
    mjv_addGeoms(m, ghost, &r.opt, &r.pert, mjCAT_DYNAMIC, &r.scene);
    const float a = static_cast<float>(options_.ghostAlpha);
    const float tw = static_cast<float>(options_.ghostTintWeight);
    for (int i = first; i < r.scene.ngeom; ++i) {
      mjvGeom& g = r.scene.geoms[i];
      for (int c = 0; c < 3; ++c) g.rgba[c] = (1 - tw) * g.rgba[c] + tw * options_.ghostTint[c];
      g.rgba[3] *= a;
      g.reflectance = 0;
      for (int k = 0; k < 3; ++k) g.pos[k] += static_cast<float>(options_.ghostOffset[k]);
    }
  }

  for (const Arrow& a : arrows) {
    const double len = std::hypot(a.to[0] - a.from[0], a.to[1] - a.from[1], a.to[2] - a.from[2]);
    if (!(len > 1e-6) || r.scene.ngeom >= r.scene.maxgeom) continue;
    mjvGeom& g = r.scene.geoms[r.scene.ngeom];
    const mjtNum size[3] = {0, 0, 0};
    mjv_initGeom(&g, mjGEOM_ARROW, size, nullptr, nullptr, a.rgba.data());
    const double width = a.width > 0 ? a.width : m->vis.scale.forcewidth * m->stat.meansize;
    mjv_makeConnector(&g, mjGEOM_ARROW, width, a.from[0], a.from[1], a.from[2], a.to[0], a.to[1],
                      a.to[2]);
    g.category = mjCAT_DECOR;
    ++r.scene.ngeom;
  }

  const mjrRect viewport = {0, 0, w, h};
  mjr_render(viewport, &r.scene, &r.con);
  if (!label.empty())
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label.c_str(), nullptr, &r.con);
  mjr_readPixels(r.readBuffer.data(), nullptr, viewport, &r.con);

  // OpenGL rows are bottom-up
  const size_t row = static_cast<size_t>(3) * w;
  for (int y = 0; y < h; ++y)
    std::memcpy(r.frame.rgb.data() + row * y, r.readBuffer.data() + row * (h - 1 - y), row);
  if (options_.antialias) antialiasEdges(r.frame, r.aaScratch);
  return r.frame;
}

void antialiasEdges(Image& image, std::vector<std::uint8_t>& scratch, int threshold) {
  const int w = image.width, h = image.height;
  if (w < 3 || h < 3) return;
  const size_t n = static_cast<size_t>(w) * h;
  // the frame's copy, then its luminance
  scratch.resize(4 * n);
  std::uint8_t* src = scratch.data();
  std::uint8_t* lum = src + 3 * n;
  std::memcpy(src, image.rgb.data(), 3 * n);
  for (size_t i = 0; i < n; ++i)
    lum[i] = static_cast<std::uint8_t>(
        (77 * src[3 * i] + 150 * src[3 * i + 1] + 29 * src[3 * i + 2]) >> 8);
  for (int y = 1; y + 1 < h; ++y) {
    const std::uint8_t* row = lum + static_cast<size_t>(y) * w;
    for (int x = 1; x + 1 < w; ++x) {
      const int c = row[x], no = row[x - w], so = row[x + w], ea = row[x + 1], we = row[x - 1];
      const int lo = std::min({c, no, so, ea, we}), hi = std::max({c, no, so, ea, we});
      if (hi - lo < std::max(threshold, hi >> 3)) continue;
      // an edge across which luminance changes vertically (north–south) or horizontally: blend
      // with the two neighbours across it
      const size_t i = static_cast<size_t>(y) * w + x;
      const bool vertical = std::abs(no + so - 2 * c) >= std::abs(ea + we - 2 * c);
      const size_t step = vertical ? static_cast<size_t>(w) : 1;
      const std::uint8_t *p = src + 3 * i, *a = src + 3 * (i - step), *b = src + 3 * (i + step);
      std::uint8_t* out = image.rgb.data() + 3 * i;
      for (int k = 0; k < 3; ++k)
        out[k] = static_cast<std::uint8_t>((2 * p[k] + a[k] + b[k] + 2) >> 2);
    }
  }
}

}  // namespace colloco::mj
