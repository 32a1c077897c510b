#include "colloco/run/run.hpp"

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

mj::ReplayVideoOptions videoOptions(const RenderSettings& render) {
  mj::ReplayVideoOptions vo;
  vo.render.width = render.width;
  vo.render.height = render.height;
  vo.render.contactForces = render.contactForces;
  vo.render.camera.azimuth = render.azimuth;
  vo.render.camera.elevation = render.elevation;
  if (render.distance > 0) vo.render.camera.distance = render.distance;
  vo.video.fps = render.fps;
  vo.ghost = render.ghost;
  return vo;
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
