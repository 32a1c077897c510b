// report.html of `colloco run` and `colloco render`: the page assembled from report.json, the
// solve report, the robustness summary, the figures and the replay (for the 3D viewer).
#pragma once

#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/mujoco/replay.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/report/html.hpp"
#include "colloco/report/viewer.hpp"
#include "run_scenario.hpp"

namespace colloco::cli {

/// What the page is made of. References must outlive the call.
struct RunPageInput {
  const RunScenario& scenario;
  const SolveReport& solve;
  const std::string& runId;
  /// report.json as written so far: its "replay" (every metric and setting) and "validation"
  /// ("checks", "recommended").
  const nlohmann::json& report;
  bool passed;  ///< the validation verdict
  /// The robustness sweep's summary (robustness.json's document); null: no sweep ran.
  const nlohmann::json& robustness;
  const std::vector<report::FigureRef>& figures;
  std::string video, filmstrip;  ///< paths relative to the page (empty: none)
  /// The replay for the 3D viewer: the plan's model, the compiled replay model (model.xml), and
  /// the replay's samples. m null: no viewer.
  const Model& model;
  const mjModel* m;
  const mj::ReplayResult& replay;
  /// The video's frames (run::videoFrames), when given the viewer's poses, muscles and ball come
  /// from them instead of `replay`.
  const std::vector<mj::ReplayFrame>* frames = nullptr;
};

/// The report page:
/// - "Checks": each validation check with value, limit, margin and result; booleans as words
///   ("yes"/"no"; "fell"/"did not fall" for the fall checks);
/// - "Replay metrics": every other entry of report.json's "replay" that is not a setting or an
///   open-loop result, nested objects and lists flattened to dotted names
///   ("feet.fl_foot.slip_m"), rows named like the keys;
/// - "Run": NLP size, solver status, iterations, time, objective, run id;
/// - "Replay settings": the MuJoCo integrator and solver options of model.xml and the replay
///   section's settings (timestep, control rate, gains, servo, latencies, noise, plant, muscles);
/// - "Open loop": the replay without feedback against the closed loop, when it ran;
/// - the 3D replay (report::viewerJson), the video, the filmstrip, the figures, and "Robustness"
///   when a sweep ran.
/// Throws std::runtime_error when three.js cannot be read (the viewer inlines it).
report::ReportPage runReportPage(const RunPageInput& in, report::ViewerSummary* viewer = nullptr);

}  // namespace colloco::cli
