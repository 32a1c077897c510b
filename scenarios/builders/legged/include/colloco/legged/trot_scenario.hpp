// Legged scenario files (scenarios/trot.yaml): a YAML front end to buildTrotProblem/solveTrot
// that writes the same solution document as scenario::solutionJson, so that `colloco run` and
// `colloco optimize` replay, validate and render it with the generic code.
//
// A legged scenario is recognised by a top-level `gait:` key (the generic single-phase schema
// has none). The keys every gait file shares are read by gait_scenario.hpp. The file is read
// strictly (colloco::YamlNode: unknown keys, wrong types and bad
// values are InputFileError "FILE:LINE: key 'a.b': reason"). Schema, every key optional except
// model.urdf and gait (defaults: TrotOptions):
//   name: trot                         # default: the file's stem
//   description: "..."
//   model:
//     urdf: ../models/quadruped/quadruped.urdf   # relative to the scenario file's folder
//     floating_base: true              # must be true
//     feet: {frames: [fl_foot, fr_foot, hl_foot, hr_foot], radius: 0.01396}
//   gait:
//     type: trot                       # the only gait so far
//     period: 0.5                      # full cycle T [s], fixed
//     speed: 0.1                       # average forward speed [m/s]; stride D = speed · T
//     phases:                          # one half-cycle phase; the other half is its mirror
//       - {name: trot_half, stance: [fl_foot, hr_foot], grid_points: 12}
//     mirror: {pairs: [[fl, fr], [hl, hr]], flip: [base_y, base_yaw, base_roll]}
//   constraints:
//     friction: 0.5                    # μ of the linearized pyramid
//     min_normal_force: 0.5            # [N]
//     clearance: {height: 0.015, margin: 0.001}   # [m]
//     touchdown: zero_velocity         # the only touchdown model (no impacts)
//     velocity_limit_scale: 1.0
//   objective: {type: effort, weight: 1.0}
//   guess: {type: default, body_height: 0.10}
//   solver: {ipopt: {tol: 1e-4, ...}, verbose: false}  # as in the generic schema
//   replay: {...}                      # mj::replaySetup's map; `periodic` defaults to
//                                      # {period: T, shift: {base_x: D}}, `foot_radius` to
//                                      # model.feet.radius
//   validation: {...}                  # as for every scenario
//   render: {...}
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/legged/gait_scenario.hpp"
#include "colloco/legged/trot.hpp"

namespace colloco::legged {

/// True when `path` is a YAML map with a top-level `gait` key. False for anything else,
/// including unreadable files (the generic loader then reports the error).
bool isLeggedScenario(const std::string& path);

/// A parsed legged scenario: the shared parts (GaitScenario; phaseName: the optimized
/// half-cycle phase) and the trot's own.
struct LeggedScenario : GaitScenario {
  std::vector<std::string> feet;  ///< model.feet.frames
  TrotOptions options;
};

/// Reads and checks `path`. gridOverride > 0 replaces the phase's grid points. Throws
/// InputFileError.
LeggedScenario loadLeggedScenario(const std::string& path, int gridOverride = 0);

/// The outcome of optimizing a legged scenario; its document's "gait" block holds the period,
/// speed, stride and mirror maps.
using LeggedScenarioSolution = GaitScenarioSolution<LeggedScenario, TrotSolution>;

/// Loads, builds, solves from the default guess. `progress`, if set, receives each iteration.
LeggedScenarioSolution optimizeLeggedScenario(
    const std::string& path, int gridOverride = 0,
    std::function<bool(const IterationInfo&)> progress = {});

}  // namespace colloco::legged
