// The figures `colloco run` and `colloco render` draw of a replayed solution, each comparing the
// plan with MuJoCo: joint positions and velocities, tracking error, torques (planned feedforward,
// applied, feedback) against the drive limits, the plan's controls, ground-reaction forces per
// contact, the gait diagram (stance per foot), foot heights against the swing clearance, the
// floating base's drift and orientation error, and the centre of pressure within each sole; for
// muscle models also the paper's Figs. 1–3, 10 and 11.
//
// A figure that does not apply to the run (no contacts, a fixed base, no flat sole) is not
// built: its builder returns std::nullopt. In every figure the plan is drawn with
// report::planSeries (dashed, thin, dark) and MuJoCo with report::simulationSeries (solid, thick,
// coloured), legends outside the data area and every axis with its unit.
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/mujoco/replay.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/muscle/muscle.hpp"
#include "colloco/report/figures.hpp"
#include "colloco/report/html.hpp"
#include "colloco/trajectory/trajectory.hpp"

namespace colloco::cli {

/// A contact foot of the replay: a frame of the model and MuJoCo's foot geom of the same name.
struct FigureFoot {
  std::string name;     ///< frame and foot geom name
  bool flat = false;    ///< a sole (flat contact); else a point contact (a sphere at the frame)
  double radius = 0.0;  ///< point contact: the sphere's radius [m] (frame height when in contact)
  double length = 0.0, width = 0.0;  ///< sole: extent along the frame's x and y axes [m], centred
};

/// The swing clearance of one plan phase (scenario constraints.clearance): a foot the phase
/// does not have in contact keeps its contact point above h(τ) = height·sin(π τ/T) −
/// margin·(1 − sin(π τ/T)), τ the time since the phase start and T the phase duration [s].
struct SwingClearance {
  bool active = false;
  double height = 0.0, margin = 0.0;  ///< [m]
};

/// Everything the run's figures are drawn from. The pointers are not owned and must be set.
struct RunFigureData {
  const Model* model = nullptr;
  const MuscleModel* muscles = nullptr;  ///< null: torque-driven
  const mj::ReplayResult* replay = nullptr;
  const Trajectory* plan = nullptr;
  /// The feet in the order of ReplaySample::footContact, footPlanned, footForce and footCop.
  std::vector<FigureFoot> feet;
  /// The drives' torque interval the replay clamped to, dim nv (±inf or empty: no limit)
  /// [N·m or N].
  VecX torqueLower, torqueUpper;
  /// Per plan phase, contact → the plan's force on the robot at each grid point (world axes [N]);
  /// mj::SolutionReplayInput::planForces. Empty: the plan has none.
  std::vector<std::map<std::string, std::vector<Vec3>>> planForces;
  /// Per plan phase, sole → the plan's centre of pressure at each grid point (world [m]).
  std::vector<std::map<std::string, std::vector<Vec3>>> planCops;
  /// Per plan phase (empty: no clearance anywhere).
  std::vector<SwingClearance> clearance;
  /// > 0: the plan is one cycle of this period [s], replayed cycle after cycle.
  double period = 0.0;
};

/// Throws std::invalid_argument when the data do not fit together: a null pointer, a sample
/// whose vectors are not of dim nv or whose foot vectors are not one per foot, torque limits not
/// of dim nv, plan forces or CoPs not one map per plan phase (or a contact's list not one per
/// grid point), or clearances not one per plan phase.
void checkRunFigureData(const RunFigureData& data);

// Each builder checks the data (checkRunFigureData) and returns the figure, or std::nullopt when
// it does not apply to the run.

/// Per actuated joint: q* (plan) and q (MuJoCo) over time [rad or m]. Null without samples.
std::optional<report::Figure> jointPositionFigure(const RunFigureData& data);
/// Per actuated joint: v* and v over time [rad/s or m/s]. Null without samples.
std::optional<report::Figure> jointVelocityFigure(const RunFigureData& data);
/// One panel: q* − q of every actuated joint, each in its own colour [rad or m].
std::optional<report::Figure> trackingErrorFigure(const RunFigureData& data);
/// Per actuated joint: the planned feedforward u_ff, the controller's applied τ (after
/// saturation), the feedback τ − u_ff, the actuator model's τ_act when it acts, and the drive
/// limits as horizontal lines where finite [N·m or N].
std::optional<report::Figure> torqueFigure(const RunFigureData& data);
/// The plan's controls on its grid (torques [N·m or N], muscle excitations [0–1]).
std::optional<report::Figure> controlsFigure(const RunFigureData& data);
/// Per foot: the normal force f_z and the tangential force ‖(f_x, f_y)‖, the plan's (linear
/// between grid points, zero in swing) against MuJoCo's floor force [N]. Null without feet or
/// without plan forces.
std::optional<report::Figure> groundReactionFigure(const RunFigureData& data);
/// The gait diagram: per foot a bar where the plan has it in stance and one where MuJoCo has it
/// on the floor, over time. Null without feet.
std::optional<report::Figure> gaitDiagramFigure(const RunFigureData& data);
/// Per foot: the height of its contact point above the floor (the sphere's bottom, z − radius,
/// or the sole's frame origin) from the native kinematics at q* and at q [m], and the clearance
/// bound z ≥ h(τ) where the plan has the foot in swing in a phase with a clearance. Null
/// without feet.
std::optional<report::Figure> footHeightFigure(const RunFigureData& data);
/// Floating base: the position drift p − p* of base x, y, z [m], and the orientation error
/// (yaw, pitch, roll of MuJoCo minus the plan's, and the angle of the rotation between them)
/// [deg]. Null for a fixed base.
std::optional<report::Figure> baseDriftFigure(const RunFigureData& data);
/// Per sole: the centre of pressure in the sole's frame (x, y) [m], the plan's at its grid
/// points and MuJoCo's at the samples where the sole bears load (more than 5 % of the body
/// weight shared by the feet), inside the sole's rectangle. Null without a flat foot that has
/// plan CoPs.
std::optional<report::Figure> copFigure(const RunFigureData& data);

/// The figure data of a replayed solution: the feet and the period from the replay's setup
/// (mj::replaySetup), the feet's shapes and the phases' clearances from the scenario file, and
/// the drive limits from the compiled MuJoCo model `m` (its motors' ctrlrange, as the replay
/// clamped to). Errors of the scenario file are InputFileError.
RunFigureData runFigureData(const mj::SolutionReplayInput& input, const mj::SolutionReplay& replay,
                            const mjModel* m, const std::string& scenarioFile);

/// Draws every figure that applies (PNG and SVG, report::plotFigure) into `dir` (created) and
/// returns them, paths relative to dir's parent ("figures/NAME.png"), with captions. A replay
/// of more than 2000 samples is drawn from every k-th sample and the last (at most 2000).
std::vector<report::FigureRef> writeRunFigures(const std::filesystem::path& dir,
                                               const RunFigureData& data);

}  // namespace colloco::cli
