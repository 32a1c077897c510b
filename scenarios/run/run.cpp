#include "colloco/run/run.hpp"

#include <algorithm>
#include <cmath>

#include "colloco/run/robustness.hpp"

namespace colloco::run {

RenderSettings renderSettings(const YAML::Node& render, const std::string& file) {
  RenderSettings s;
  if (!render || render.IsNull()) return s;
  const YamlNode r(render, file, "render");
  r.expectKeys({"enabled", "width", "height", "fps", "speed", "snapshots", "ghost",
                "contact_forces", "camera"});
  s.enabled = r.boolean("enabled", true);
  s.width = r.integer("width", s.width);
  s.height = r.integer("height", s.height);
  s.fps = r.integer("fps", s.fps);
  s.snapshots = r.integer("snapshots", s.snapshots);
  s.speed = r.number("speed", s.speed);
  if (!(s.speed > 0.0 && s.speed <= 10.0))
    r.at("speed").fail("expected a playback speed in (0, 10]");
  s.ghost = r.boolean("ghost", s.ghost);
  s.contactForcesGiven = r.has("contact_forces");
  s.contactForces = r.boolean("contact_forces", s.contactForces);
  if (s.width < 16 || s.width > 4096 || s.width % 2)
    r.at("width").fail("expected an even width in 16..4096");
  if (s.height < 16 || s.height > 4096 || s.height % 2) {
    r.at("height").fail("expected an even height in 16..4096");
  }
  if (s.fps < 1 || s.fps > 240) r.at("fps").fail("expected frames per second in 1..240");
  if (s.snapshots < 1 || s.snapshots > 24) r.at("snapshots").fail("expected 1..24 snapshots");
  if (r.has("camera")) {
    const YamlNode c = r.at("camera");
    c.expectKeys({"distance", "azimuth", "elevation"});
    s.distance = c.number("distance", s.distance);
    s.azimuth = c.number("azimuth", s.azimuth);
    s.elevation = c.number("elevation", s.elevation);
  }
  return s;
}

mj::ReplayVideoOptions videoOptions(const RenderSettings& render, bool hasContacts) {
  mj::ReplayVideoOptions vo;
  vo.render.width = render.width;
  vo.render.height = render.height;
  vo.render.contactForces = render.contactForcesGiven ? render.contactForces : hasContacts;
  vo.render.camera.azimuth = render.azimuth;
  vo.render.camera.elevation = render.elevation;
  if (render.distance > 0) vo.render.camera.distance = render.distance;
  vo.video.fps = render.fps;
  vo.ghost = render.ghost;
  return vo;
}

namespace {
// The plan time of replay time t: within the cycle for a periodic replay.
double planTime(const Trajectory& plan, double period, double t) {
  const double t0 = plan.startTime();
  return period > 0 ? t0 + std::fmod(std::max(0.0, t - t0), period) : t;
}
}  // namespace

std::vector<mj::ReplayFrame> videoFrames(const ValidatedReplay& validated, double rate) {
  const mj::SolutionReplay& replay = validated.replay;
  const Trajectory& plan = validated.document.trajectory;
  std::vector<mj::ReplayFrame> frames = mj::replayFrames(replay.result, rate);
  // the drawn muscles (MuJoCo's tendons, in order) are those with a path
  std::vector<int> drawn;
  if (validated.input.muscles)
    for (int i = 0; i < validated.input.muscles->size(); ++i)
      if (!validated.input.muscles->muscles[i].path.empty()) drawn.push_back(i);
  const auto drawnActivations = [&](mj::ReplayFrame& f) {
    if (f.activation.size() == 0) return;
    VecX a(static_cast<int>(drawn.size()));
    for (size_t k = 0; k < drawn.size(); ++k) a[static_cast<int>(k)] = f.activation[drawn[k]];
    f.activation = a;
  };
  for (mj::ReplayFrame& f : frames) drawnActivations(f);
  const nlohmann::json& r = replay.report.value("replay", nlohmann::json::object());
  const double period = r.value("periodic", false) ? r.value("period_s", 0.0) : 0.0;
  for (mj::ReplayFrame& f : frames) {
    if (plan.phases.empty()) break;
    const int p = std::clamp(plan.phaseAt(planTime(plan, period, f.t)), 0,
                             static_cast<int>(plan.phases.size()) - 1);
    const std::string phase = "phase: " + plan.phases[p].name;
    f.overlay = f.overlay.empty() ? phase : phase + "\n" + f.overlay;
    if (f.qPlan.size() == 0) continue;
    for (const auto& foot : replay.result.metrics.feet) {
      const Vec3 force = mj::plannedContactForce(plan, validated.input.planForces, foot.geom,
                                                 planTime(plan, period, f.t));
      if (force.norm() > 0) f.planForces.push_back({foot.geom, force});
    }
  }
  // the struck ball's follow-through, from the replay's last frame on, at the same rate
  double next = frames.back().t + 1.0 / rate;
  for (const mj::ReplayFrame& f : replay.strike.frames) {
    if (f.t < next - 1e-9) continue;
    frames.push_back(f);
    frames.back().overlay = "follow-through";
    drawnActivations(frames.back());
    next += 1.0 / rate;
  }
  return frames;
}

std::vector<double> phaseSnapshotTimes(const Trajectory& plan, double period, double end) {
  if (plan.phases.size() < 2) return {};
  const double t0 = plan.startTime();
  const double cycleEnd = period > 0 ? t0 + period : plan.endTime();
  std::vector<double> times{t0};
  for (const TrajectoryPhase& ph : plan.phases) {
    const double a = ph.times.front(), b = std::min(ph.times.back(), cycleEnd);
    if (b <= a || a >= cycleEnd) continue;
    times.push_back(0.5 * (a + b));
  }
  if (end > times.back()) times.push_back(end);
  return times;
}

RunScenario runScenarioOf(const scenario::Scenario& s) {
  RunScenario sc{s.name, s.file, s.description, s.replay, s.validation, s.render, s.robustness};
  // bad render or robustness maps are bad input before any work
  renderSettings(sc.render, sc.file);
  if (sc.robustness && !sc.robustness.IsNull()) robustnessSpec(sc.robustness, sc.file);
  return sc;
}

RunScenario loadRunScenario(const std::string& path) {
  return runScenarioOf(scenario::loadScenario(path));
}

ValidatedReplay replayAndValidate(const RunScenario& sc, const std::string& solutionPath,
                                  const nlohmann::json& header) {
  ValidatedReplay out;
  out.document = mj::loadSolutionFile(solutionPath);
  out.input = mj::inputFromSolution(out.document);
  out.input.name = sc.name;
  out.input.replay = sc.replay;
  out.input.configFile = sc.file;
  out.replay = mj::replaySolution(out.input);
  for (auto it = header.begin(); it != header.end(); ++it) out.replay.report[it.key()] = it.value();
  out.replay.report["validation"] =
      validateScenarioReplay(out.replay.report["replay"], sc.validation, sc.file);
  out.passed = out.replay.report["validation"]["passed"].get<bool>();
  return out;
}

}  // namespace colloco::run
