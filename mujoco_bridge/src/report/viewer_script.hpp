// The script of report.html's 3D replay (see ReportPage::viewer in colloco/report/html.hpp).
#pragma once

namespace colloco::report::detail {

/// JavaScript run after three.js: reads the JSON of <script id="viewer-data">, builds the robot
/// (solid) and the plan (translucent ghost) from its geoms, a floor and lights, an orbit camera,
/// the time slider #viewer-time with play/pause #viewer-play and the ghost toggle #viewer-ghost,
/// and the "#t=..." and "#selftest" modes; messages go to #viewer-status.
const char* viewerScript();

}  // namespace colloco::report::detail
