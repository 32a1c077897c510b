// Humanoid walk scenario files (scenarios/humanoid_walk.yaml): a YAML front end to
// buildWalkProblem/solveWalk that writes the same solution document as scenario::solutionJson, so
// that `colloco run` and `colloco optimize` replay, validate and render it with the generic code
// (the same arrangement as colloco::legged's trot_scenario.hpp, whose structs these mirror).
//
// A humanoid walk is recognised by `gait: {type: walk}` (the trot uses the same top-level `gait`
// key with `type: trot`; `colloco run` asks isHumanoidScenario first). The keys every gait file
// shares are read by colloco::legged's gait_scenario.hpp. The file is read strictly
// (colloco::YamlNode: unknown keys, wrong types and bad values are InputFileError
// "FILE:LINE: key 'a.b': reason"). Schema, every key optional except model.urdf and gait.type
// (defaults: WalkOptions):
//   name: humanoid_walk                # default: the file's stem
//   description: "..."
//   model:
//     urdf: ../models/humanoid/humanoid.urdf   # relative to the scenario file's folder
//     floating_base: true              # must be true
//     soles: {frames: [l_sole, r_sole], size: [0.11, 0.06]}   # sole length x width [m]
//   gait:
//     type: walk                       # selects this reader
//     step_time: 0.4                   # one step T [s], fixed; a cycle is two steps
//     speed: 0.125                     # average forward speed [m/s]; step length L = speed · T
//     phases:                          # the optimized step; the next one is its mirror
//       - {name: step_left_stance, stance: [l_sole], grid_points: 12}
//     transfer: instantaneous          # the only transfer model (no double support)
//     mirror: {pairs: [[l, r]], flip: [base_y, base_yaw, base_roll]}   # checked
//   constraints:
//     friction: 0.5                    # μ of the linearized pyramid
//     min_normal_force: 1.0            # [N]
//     cop_margin: 0.005                # [m]
//     torsional_friction: 0.01         # |n_z| <= this · f_z [m]
//     clearance: {height: 0.02, margin: 0.002}   # [m]
//     foot_separation: 0.07            # y_l − y_r of the sole centres [m]
//     touchdown: zero_velocity         # the only touchdown model (no impacts)
//     velocity_limit_scale: 1.0
//   objective: {type: effort, weight: 1.0, velocity_regularization: 1e-3}
//   guess: {type: default, body_height: 0.24, foot_y: 0.04, sway: 0.01}
//   solver: {ipopt: {tol: 1e-4, ...}, verbose: false}  # as in the trot (limited_memory only)
//   replay: {...}                      # mj::replaySetup's map; defaults filled from the gait:
//                                      # periodic {period: 2 T, shift: {base_x: 2 L}},
//                                      # feet: model.soles.frames, foot_boxes: the sole size
//                                      # with half_thickness 0.004 m
//   validation: {...}                  # as for every scenario
//   render: {...}
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/humanoid/walk.hpp"
#include "colloco/legged/gait_scenario.hpp"

namespace colloco::humanoid {

/// True when `path` is a YAML map whose top-level `gait` map has `type: walk`. False for
/// anything else, including unreadable files (the other loaders then report the error).
bool isHumanoidScenario(const std::string& path);

/// A parsed humanoid walk scenario: the shared parts (legged::GaitScenario; phaseName: the
/// optimized step) and the walk's own.
struct HumanoidScenario : legged::GaitScenario {
  std::vector<std::string> soles;  ///< model.soles.frames
  WalkOptions options;
};

/// Reads and checks `path`. gridOverride > 0 replaces the phase's grid points (at least 3).
/// Throws InputFileError.
HumanoidScenario loadHumanoidScenario(const std::string& path, int gridOverride = 0);

/// The outcome of optimizing a humanoid walk scenario; its document's "gait" block holds the
/// step time, period, speed, step length and mirror maps, and "model" the sole size.
using HumanoidScenarioSolution = legged::GaitScenarioSolution<HumanoidScenario, WalkSolution>;

/// Loads, builds, solves from the default guess. `progress`, if set, receives each iteration.
HumanoidScenarioSolution optimizeHumanoidScenario(
    const std::string& path, int gridOverride = 0,
    std::function<bool(const IterationInfo&)> progress = {});

}  // namespace colloco::humanoid
