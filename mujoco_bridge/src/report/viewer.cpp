#include "colloco/report/viewer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/video.hpp"
#include "colloco/util/file_io.hpp"

#ifndef COLLOCO_THREE_JS
#error "COLLOCO_THREE_JS (the path of three.min.js) is set by mujoco_bridge/CMakeLists.txt"
#endif
#ifndef COLLOCO_THREE_ORBIT_CONTROLS_JS
#error "COLLOCO_THREE_ORBIT_CONTROLS_JS is set by mujoco_bridge/CMakeLists.txt"
#endif

namespace colloco::report {

namespace {

// `x` with at most `decimals` decimals, trailing zeros dropped ("-0" as "0"); non-finite as 0
// (poses and sizes of a compiled model are finite).
void appendNumber(std::string& out, double x, int decimals) {
  if (!std::isfinite(x)) x = 0.0;
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  out += s;
}

template <typename T>
void appendArray(std::string& out, const T* x, int n, int decimals) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i) out += ',';
    appendNumber(out, static_cast<double>(x[i]), decimals);
  }
  out += ']';
}

const char* geomTypeName(int type) {
  switch (type) {
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_MESH:
      return "mesh";
    default:
      return nullptr;  // planes and height fields: the page draws its own floor
  }
}

struct TriangleMesh {
  std::vector<float> vertices;  // x y z per vertex
  std::vector<int> faces;       // three vertex indices per triangle
  int triangles() const { return static_cast<int>(faces.size() / 3); }
};

// Vertex clustering: vertices in one cell of a cubic grid become one vertex (their mean), and
// triangles that lose a corner that way are dropped. The cell grows until at most `target`
// triangles remain.
TriangleMesh decimate(const TriangleMesh& mesh, int target) {
  if (mesh.triangles() <= target || mesh.vertices.empty()) return mesh;
  float lo[3] = {mesh.vertices[0], mesh.vertices[1], mesh.vertices[2]};
  float hi[3] = {lo[0], lo[1], lo[2]};
  const int nv = static_cast<int>(mesh.vertices.size() / 3);
  for (int i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], mesh.vertices[3 * i + c]);
      hi[c] = std::max(hi[c], mesh.vertices[3 * i + c]);
    }
  const double diagonal = std::sqrt(std::pow(hi[0] - lo[0], 2) + std::pow(hi[1] - lo[1], 2) +
                                    std::pow(hi[2] - lo[2], 2));
  double cell = std::max(diagonal, 1e-9) / 256.0;
  TriangleMesh out;
  for (int attempt = 0; attempt < 64; ++attempt, cell *= 1.3) {
    std::map<std::tuple<long, long, long>, int> clusterOf;
    std::vector<double> sum;
    std::vector<int> count, index(nv);
    for (int i = 0; i < nv; ++i) {
      const auto key =
          std::make_tuple(std::lround(std::floor((mesh.vertices[3 * i] - lo[0]) / cell)),
                          std::lround(std::floor((mesh.vertices[3 * i + 1] - lo[1]) / cell)),
                          std::lround(std::floor((mesh.vertices[3 * i + 2] - lo[2]) / cell)));
      const auto [it, added] = clusterOf.emplace(key, static_cast<int>(count.size()));
      if (added) {
        sum.insert(sum.end(), {0.0, 0.0, 0.0});
        count.push_back(0);
      }
      index[i] = it->second;
      for (int c = 0; c < 3; ++c) sum[3 * it->second + c] += mesh.vertices[3 * i + c];
      ++count[it->second];
    }
    out.vertices.clear();
    out.faces.clear();
    for (size_t k = 0; k < count.size(); ++k)
      for (int c = 0; c < 3; ++c)
        out.vertices.push_back(static_cast<float>(sum[3 * k + c] / count[k]));
    for (int f = 0; f < mesh.triangles(); ++f) {
      const int a = index[mesh.faces[3 * f]], b = index[mesh.faces[3 * f + 1]],
                c = index[mesh.faces[3 * f + 2]];
      if (a == b || b == c || a == c) continue;
      out.faces.insert(out.faces.end(), {a, b, c});
    }
    if (out.triangles() <= target) break;
  }
  return out;
}

}  // namespace

std::string viewerJson(const Model& model, const mjModel* m, const mj::ReplayResult& replay,
                       const ViewerOptions& options, ViewerSummary* summary) {
  if (options.maxFrames < 2) throw std::invalid_argument("viewer: maxFrames must be at least 2");
  if (replay.samples.empty()) throw std::invalid_argument("viewer: the replay has no samples");
  // frames evenly spaced over the replay, at most maxFrames of them
  const double t0 = replay.samples.front().t, t1 = replay.samples.back().t;
  std::vector<mj::ReplayFrame> frames;
  if (t1 > t0) {
    frames = mj::replayFrames(replay, (options.maxFrames - 1) / (t1 - t0));
    if (static_cast<int>(frames.size()) > options.maxFrames) frames.resize(options.maxFrames);
  } else {
    frames = mj::replayFrames(replay, 1.0);
  }
  return viewerJson(model, m, frames, options, summary);
}

std::string viewerJson(const Model& model, const mjModel* m,
                       const std::vector<mj::ReplayFrame>& allFrames, const ViewerOptions& options,
                       ViewerSummary* summary) {
  if (options.maxFrames < 2) throw std::invalid_argument("viewer: maxFrames must be at least 2");
  if (allFrames.empty()) throw std::invalid_argument("viewer: no frames");
  // at most maxFrames of them, evenly spaced, the first and the last included
  std::vector<mj::ReplayFrame> frames;
  const size_t n = allFrames.size(), keep = std::min(n, static_cast<size_t>(options.maxFrames));
  for (size_t k = 0; k < keep; ++k)
    frames.push_back(allFrames[keep == 1 ? 0 : (k * (n - 1) + (keep - 1) / 2) / (keep - 1)]);
  // the plan as a ghost where the frames have it; frames past the plan's end (a struck ball's
  // follow-through) hold its last pose
  const bool ghost = frames.front().qPlan.size() != 0;
  for (size_t k = 1; k < frames.size() && ghost; ++k)
    if (frames[k].qPlan.size() == 0) frames[k].qPlan = frames[k - 1].qPlan;

  // the drawn geoms and the bodies that carry them
  std::vector<int> geoms, storedBody(m->nbody, -1), bodies;
  std::vector<int> meshOf(m->nmesh, -1), meshes;
  double floorZ = NAN;
  for (int g = 0; g < m->ngeom; ++g) {
    const int group = m->geom_group[g];
    if (m->geom_type[g] == mjGEOM_PLANE && m->geom_bodyid[g] == 0 && std::isnan(floorZ))
      floorZ = m->geom_pos[3 * g + 2];
    if (!geomTypeName(m->geom_type[g])) continue;
    if (group < 0 || group >= 6 || !options.geomGroups[group]) continue;
    const int mat = m->geom_matid[g];
    const float* rgba = mat >= 0 ? m->mat_rgba + 4 * mat : m->geom_rgba + 4 * g;
    if (rgba[3] <= 0.0f) continue;
    if (m->geom_type[g] == mjGEOM_MESH) {
      const int id = m->geom_dataid[g];
      if (id < 0) continue;
      if (meshOf[id] < 0) {
        meshOf[id] = static_cast<int>(meshes.size());
        meshes.push_back(id);
      }
    }
    const int b = m->geom_bodyid[g];
    if (storedBody[b] < 0) {
      storedBody[b] = static_cast<int>(bodies.size());
      bodies.push_back(b);
    }
    geoms.push_back(g);
  }

  std::string out = "{\"geoms\":[";
  for (size_t k = 0; k < geoms.size(); ++k) {
    const int g = geoms[k];
    const int mat = m->geom_matid[g];
    const float* rgba = mat >= 0 ? m->mat_rgba + 4 * mat : m->geom_rgba + 4 * g;
    if (k) out += ',';
    out += "{\"b\":" + std::to_string(storedBody[m->geom_bodyid[g]]) + ",\"type\":\"" +
           geomTypeName(m->geom_type[g]) + "\",\"size\":";
    appendArray(out, m->geom_size + 3 * g, 3, 5);
    out += ",\"rgba\":";
    appendArray(out, rgba, 4, 3);
    out += ",\"pos\":";
    appendArray(out, m->geom_pos + 3 * g, 3, 5);
    out += ",\"quat\":";
    appendArray(out, m->geom_quat + 4 * g, 4, 5);
    if (m->geom_type[g] == mjGEOM_MESH)
      out += ",\"mesh\":" + std::to_string(meshOf[m->geom_dataid[g]]);
    out += '}';
  }
  // meshes, decimated to share maxMeshTriangles in proportion to their sizes
  long totalTriangles = 0;
  for (int id : meshes) totalTriangles += m->mesh_facenum[id];
  int storedTriangles = 0;
  out += "],\"meshes\":[";
  for (size_t k = 0; k < meshes.size(); ++k) {
    const int id = meshes[k];
    TriangleMesh mesh;
    const int nv = m->mesh_vertnum[id], nf = m->mesh_facenum[id];
    mesh.vertices.assign(m->mesh_vert + 3 * m->mesh_vertadr[id],
                         m->mesh_vert + 3 * (m->mesh_vertadr[id] + nv));
    mesh.faces.assign(m->mesh_face + 3 * m->mesh_faceadr[id],
                      m->mesh_face + 3 * (m->mesh_faceadr[id] + nf));
    if (totalTriangles > options.maxMeshTriangles) {
      const long share = static_cast<long>(options.maxMeshTriangles) * nf / totalTriangles;
      mesh = decimate(mesh, static_cast<int>(std::max(12L, share)));
    }
    storedTriangles += mesh.triangles();
    if (k) out += ',';
    out += "{\"v\":";
    appendArray(out, mesh.vertices.data(), static_cast<int>(mesh.vertices.size()), 4);
    out += ",\"f\":[";
    for (size_t i = 0; i < mesh.faces.size(); ++i) {
      if (i) out += ',';
      out += std::to_string(mesh.faces[i]);
    }
    out += "]}";
  }
  out += ']';

  // the poses, and the box the robot sweeps (geom centres ± bounding radii)
  const mj::FramePoser poser(model, m);
  mj::DataPtr sim = mj::makeData(m), plan = mj::makeData(m);
  // boxes of the whole motion (for the floor) and of the first frame (for the camera)
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double lo0[3] = {0, 0, 0}, hi0[3] = {0, 0, 0};
  std::string times = "[", simPoses = "[", planPoses = ghost ? "[" : "null";
  // one frame: x y z qw qx qy qz of each stored body, in one flat list
  // the drawn tendons (muscles): their path points per frame, and the frames' activations
  std::string tendonPoints = "[", activations = "[";
  const bool activated =
      m->ntendon > 0 && std::all_of(frames.begin(), frames.end(), [&](const mj::ReplayFrame& f) {
        return f.activation.size() == m->ntendon;
      });
  std::vector<int> tendonPointCount(m->ntendon, 0);
  const auto appendTendons = [&](const mjData* d, const mj::ReplayFrame& f) {
    for (int i = 0; i < m->ntendon; ++i) tendonPointCount[i] = d->ten_wrapnum[i];
    tendonPoints += '[';
    bool first = true;
    for (int i = 0; i < m->ntendon; ++i)
      for (int w = d->ten_wrapadr[i]; w < d->ten_wrapadr[i] + d->ten_wrapnum[i]; ++w)
        for (int c = 0; c < 3; ++c) {
          if (!first) tendonPoints += ',';
          first = false;
          appendNumber(tendonPoints, d->wrap_xpos[3 * w + c], 4);
        }
    tendonPoints += ']';
    if (activated) appendArray(activations, f.activation.data(), m->ntendon, 3);
  };
  const auto appendPoses = [&](std::string& s, const mjData* d) {
    s += '[';
    for (size_t j = 0; j < bodies.size(); ++j) {
      const double pose[7] = {d->xpos[3 * bodies[j]],      d->xpos[3 * bodies[j] + 1],
                              d->xpos[3 * bodies[j] + 2],  d->xquat[4 * bodies[j]],
                              d->xquat[4 * bodies[j] + 1], d->xquat[4 * bodies[j] + 2],
                              d->xquat[4 * bodies[j] + 3]};
      for (int c = 0; c < 7; ++c) {
        if (j || c) s += ',';
        appendNumber(s, pose[c], 4);
      }
    }
    s += ']';
  };
  for (size_t k = 0; k < frames.size(); ++k) {
    poser.pose(frames[k], sim.get(), ghost ? plan.get() : nullptr);
    if (k) {
      times += ',';
      simPoses += ',';
      if (ghost) planPoses += ',';
    }
    appendNumber(times, frames[k].t, 4);
    appendPoses(simPoses, sim.get());
    if (ghost) appendPoses(planPoses, plan.get());
    if (k) tendonPoints += ',';
    if (k && activated) activations += ',';
    appendTendons(sim.get(), frames[k]);
    for (int g : geoms) {
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], sim->geom_xpos[3 * g + c] - m->geom_rbound[g]);
        hi[c] = std::max(hi[c], sim->geom_xpos[3 * g + c] + m->geom_rbound[g]);
      }
    }
    if (k == 0) {
      std::copy(lo, lo + 3, lo0);
      std::copy(hi, hi + 3, hi0);
    }
  }
  times += ']';
  simPoses += ']';
  if (ghost) planPoses += ']';
  if (geoms.empty())
    for (int c = 0; c < 3; ++c) lo[c] = hi[c] = lo0[c] = hi0[c] = 0.0;
  if (std::isnan(floorZ)) floorZ = std::min(0.0, lo[2]);
  double center[3], floorCenter[2], radius = 0.0;
  for (int c = 0; c < 3; ++c) {
    center[c] = 0.5 * (lo0[c] + hi0[c]);
    radius += std::pow(0.5 * (hi0[c] - lo0[c]), 2);
    if (c < 2) floorCenter[c] = 0.5 * (lo[c] + hi[c]);
  }
  radius = std::max(0.05, std::sqrt(radius));
  // the body the camera follows: the root link (the first body below the world)
  int follow = -1;
  for (int b = 1; b < m->nbody && follow < 0; ++b)
    if (m->body_parentid[b] == 0 && storedBody[b] >= 0) follow = storedBody[b];
  out += ",\"floor\":{\"z\":";
  appendNumber(out, floorZ, 4);
  out += ",\"center\":";
  appendArray(out, floorCenter, 2, 4);
  out += ",\"size\":";
  appendNumber(out, std::max(hi[0] - lo[0], hi[1] - lo[1]) + 6.0 * radius, 3);
  out += "},\"center\":";
  appendArray(out, center, 3, 4);
  out += ",\"radius\":";
  appendNumber(out, radius, 4);
  out += ",\"follow\":" + std::to_string(follow);
  out += ",\"t\":" + times + ",\"sim\":" + simPoses + ",\"plan\":" + planPoses;
  // tendons: width and number of path points each (MuJoCo's wrap points of a site path)
  out += ",\"tendons\":[";
  for (int i = 0; i < m->ntendon; ++i) {
    if (i) out += ',';
    out += "{\"w\":";
    appendNumber(out, m->tendon_width[i], 4);
    out += ",\"n\":" + std::to_string(tendonPointCount[i]) + "}";
  }
  out += "],\"ten\":" + tendonPoints + "]";
  out += ",\"act\":" + (activated ? activations + "]" : std::string("null")) + "}";

  if (summary) {
    summary->frames = static_cast<int>(frames.size());
    summary->bodies = static_cast<int>(bodies.size());
    summary->geoms = static_cast<int>(geoms.size());
    summary->meshTriangles = storedTriangles;
    summary->meshTrianglesOriginal = static_cast<int>(totalTriangles);
    summary->ghost = ghost;
  }
  return out;
}

std::string threeJsSources() {
  std::string out;
  for (const char* path : {COLLOCO_THREE_JS, COLLOCO_THREE_ORBIT_CONTROLS_JS}) {
    std::string text;
    const std::string why = readWholeFile(path, text);
    if (!why.empty())
      throw std::runtime_error(std::string(path) +
                               ": cannot read three.js for report.html (Debian package "
                               "libjs-three, installed by scripts/setup): " +
                               why);
    out += text;
    out += "\n;\n";
  }
  return out;
}

}  // namespace colloco::report
