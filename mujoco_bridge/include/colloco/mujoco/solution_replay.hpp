// Replaying a saved solution (the solution.json of `colloco optimize`) in MuJoCo: the adapters
// from a Trajectory to the Replayer's reference, the kick's muscles in the loop, the scenario's
// `replay` settings, and the report (report.json, timeseries.csv, model.xml).
//
// Trajectory layout. States are x = [q (nv); v (nv); γ (nm)] and are matched by name when the
// trajectory carries state names (joint names, "<joint>_velocity", "<muscle>_calcium", as the
// scenario builders write them), else by position. Controls are τ of the actuated joints in model
// order ("<joint>_effort") for torque-driven models, or muscle excitations ("<muscle>_excitation")
// for muscle models. A trajectory that does not fit the model is a SolutionError.
//
// The `replay` map of a scenario file (all keys optional):
//   replay:
//     timestep: 0.001          # MuJoCo step [s]
//     integrator: rk4          # euler | rk4 | implicit
//     control_rate: 1000       # controller updates per second (a whole number of steps)
//     gains: {kp: 100, kd: 5}  # numbers, or per-joint maps {hip: 300, knee: 200};
//                              # or {frequency: 30, damping_ratio: 1}: kp = ω² M_ii(q*(0)),
//                              # kd = 2 ζ ω M_ii(q*(0)) from the native mass matrix
//     saturate: true           # clamp the controller's τ at the URDF effort limits
//     muscles: in_loop         # muscle models: in_loop (muscles driven by the planned excitations
//                              # act on MuJoCo's state, PD is the reserve) or torque (the planned
//                              # muscle torques τ(q*, v*, γ*) as feedforward)
//     cycles: 1                # periodic plans: cycles to replay
//     periodic: {period: 0.5, shift: {base_x: 0.1}}   # the plan is one cycle of this period,
//                              # repeated with q shifted by `shift` per cycle
//     feet: [fl_foot, fr_foot] # contact spheres at these frames (default: every frame named in
//                              # the trajectory's phase contacts)
//     foot_radius: 0.02        # [m]
//     foot_boxes: {half_size: [0.055, 0.03, 0.004], offset: [0, 0, 0.004]}   # box geoms at the
//                              # feet instead of spheres (flat soles); offset: box centre in the
//                              # foot frame, default [0, 0, half_size z] (bottom face on the
//                              # frame's x-y plane); the geoms are named like the frames
//     fall_height: 0.05        # floating base: fell when base_z drops below [m]
//     contact: {friction: [1, 0.005, 0.0001], solref: [0.02, 1],
//               solimp: [0.9, 0.95, 0.001, 0.5, 2],
//               noslip_iterations: 10}   # MuJoCo's no-slip pass (0: off): sticking feet
//     compare_open_loop: true  # also replay feedforward only and report its joint errors
//     servo: true              # PD at every MuJoCo step on the held reference (false: the
//                              # whole torque held over the control period)
//     latency: 0.002           # the servo loop sees the state this long ago [s]
//     command_latency: 0.004   # references and feedforward reach the drives this late [s]
//     sensor_noise: {position: 0.001, velocity: 0.01, seed: 1}   # Gaussian std [rad, rad/s]
//     model: heavier.urdf      # the robot MuJoCo simulates, if not the plan's: a URDF with the
//                              # same joints (relative to the scenario), loaded like the plan's
//                              # model with the same drives; the controller keeps the plan's
//     muscle_strength: 0.8     # muscles in the loop: every maximal isometric force scaled
// The controller's torque is clamped to the plan's torque bounds (solution model.control_limits)
// intersected with the simulated robot's effort limits and torque-speed lines; MuJoCo's
// ctrlrange is that intersection.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "colloco/model/actuators.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/ball.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/mujoco/replay.hpp"
#include "colloco/muscle/muscle.hpp"
#include "colloco/trajectory/trajectory.hpp"

namespace colloco::mj {

/// A solution that cannot be replayed: malformed file, NaN, or a plan for another model. The
/// message names the file (when known) and the field.
class SolutionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Rows of one trajectory phase for the model's quantities (−1: absent).
struct TrajectoryLayout {
  std::vector<int> q, v;          ///< state rows of q_i, v_i, dim nv
  std::vector<int> gamma;         ///< state rows of γ_m, dim nm (empty: torque-driven)
  std::vector<int> controlJoint;  ///< torque-driven: joint of control c (dim nu), else empty
  std::vector<int> excitation;    ///< muscle-driven: control row of muscle m (dim nm)
};

/// The layout of `phase` for `model` (and `muscles`, null if torque-driven); throws
/// SolutionError when the phase does not fit (dimensions, unknown names).
TrajectoryLayout trajectoryLayout(const Model& model, const MuscleModel* muscles,
                                  const TrajectoryPhase& phase);

/// What the reference's u_ff is for a muscle-driven plan.
enum class MuscleFeedforward {
  None,          ///< u_ff = 0 (the muscles act through a MuscleActuator)
  PlannedTorque  ///< u_ff = muscle torques at the planned state τ(q*, v*, γ*)
};

/// Reference for the Replayer from a trajectory: q*, v* from the states (cubic Hermite), u_ff
/// from the controls on the actuated joints (torque-driven) or per `feedforward` (muscles).
/// The trajectory and models are copied/shared into the callable. Throws SolutionError when the
/// trajectory does not fit the model.
Reference trajectoryReference(std::shared_ptr<const Model> model, const Trajectory& trajectory,
                              std::shared_ptr<const MuscleModel> muscles = nullptr,
                              MuscleFeedforward feedforward = MuscleFeedforward::None);

/// The kick's muscles in the loop: calcium γ integrated from the planned excitations u(t)
/// (γ̇ = b2 (b3 u − γ), exact for u linear over each step: with s = u̇,
/// γ(t+h) = b3 (u(t+h) − s/b2) + (γ(t) − b3 (u(t) − s/b2)) e^{−b2 h}), and joint torques
/// τ = τ_active + τ_passive = muscleTorques(q, v, γ) from MuJoCo's own q, v. γ starts at the
/// plan's γ*(t0). No heap allocation in step().
class MuscleActuator : public ActuatorModel {
 public:
  MuscleActuator(std::shared_ptr<const Model> model, std::shared_ptr<const MuscleModel> muscles,
                 const Trajectory& trajectory);
  void reset(double t0, const VecX& q, const VecX& v) override;
  void step(double t, double dt, const VecX& q, const VecX& v, VecX& tau) override;
  /// Each muscle's activation f_AD(γ) (dim nm).
  void activations(VecX& a) const override;
  /// Current calcium concentrations (dim nm).
  const VecX& gamma() const { return gamma_; }
  /// Largest |γ − γ*(t)| seen since reset (after each step, against the plan at t + dt).
  double maxCalciumDeviation() const { return maxGammaDev_; }

 private:
  void excitation(double t, VecX& u);
  std::shared_ptr<const Model> model_;
  std::shared_ptr<const MuscleModel> muscles_;
  Trajectory trajectory_;
  std::vector<TrajectoryLayout> layouts_;  ///< per phase
  MuscleData md_;
  VecX gamma_, u0_, u1_, x_, uPhase_;
  double maxGammaDev_ = 0.0;
};

/// A solution file as read: the document and its trajectory. The three paths are as stored when
/// absolute; relative ones are stored relative to the solution file's folder and given here
/// resolved against it (usable from the current working directory).
struct SolutionDocument {
  std::string file;
  nlohmann::json doc;  ///< the document as stored (paths unresolved)
  Trajectory trajectory;
  std::string scenarioFile;  ///< "scenario.file" resolved, empty if absent
  std::string urdf;          ///< "model.urdf" resolved, empty if absent
  std::string musclesFile;   ///< "model.muscles_file" resolved, empty if absent
  bool floatingBase = false;
  std::map<std::string, double> lockedJoints;  ///< "model.locked_joints" (UrdfOptions)
  bool balanceInertia = false;                 ///< "model.balance_inertia" (UrdfOptions)
  std::vector<std::string> joints;             ///< "model.joints", empty if absent
  ActuatorMap actuators;                       ///< "model.actuators" (the drives, per joint)
  /// "model.control_limits": the plan's torque bounds per actuated joint [lo, hi] (±inf: open).
  std::map<std::string, std::pair<double, double>> controlLimits;
  /// "contact_forces": per trajectory phase, contact → the plan's force on the robot at each grid
  /// point (world axes [N]); empty when the file has none.
  std::vector<std::map<std::string, std::vector<Vec3>>> planForces;
  /// "contact_forces" ... "cop": per trajectory phase, sole contact → the plan's centre of
  /// pressure at each grid point (world coordinates [m], on the floor); soles only.
  std::vector<std::map<std::string, std::vector<Vec3>>> planCops;
  /// "contact_model.friction": the friction coefficient the plan's constraints allow (0: none).
  double planFriction = 0.0;
  /// "plan_checks": the plan between its nodes and re-integrated (null when absent).
  nlohmann::json planChecks;
};

/// Reads and checks a solution file (JSON object with a "trajectory"; NaN or null values, wrong
/// types and missing fields are SolutionError naming the file and the field).
SolutionDocument loadSolutionFile(const std::string& path);
/// The same from the text of the solution file `path` (relative paths in it are resolved against
/// the folder of `path`).
SolutionDocument parseSolutionDocument(const std::string& text, const std::string& path);

/// Everything a replay needs.
struct SolutionReplayInput {
  std::string name;  ///< used in the report ("scenario")
  std::shared_ptr<const Model> model;
  std::shared_ptr<const MuscleModel> muscles;  ///< null: torque-driven
  Trajectory trajectory;
  std::vector<std::string> solutionJoints;  ///< joint names the solution declares (may be empty)
  YAML::Node replay;                        ///< the scenario's `replay` map (null: defaults)
  std::string configFile;                   ///< file of `replay`, for messages
  /// How the model was loaded and its drives: replay.model loads another URDF the same way.
  UrdfOptions urdfOptions;
  ActuatorMap actuators;
  /// The plan's torque bounds per joint (empty: ±effort limit), see SolutionDocument.
  std::map<std::string, std::pair<double, double>> controlLimits;
  /// The plan's contact forces per trajectory phase (SolutionDocument::planForces; may be empty).
  std::vector<std::map<std::string, std::vector<Vec3>>> planForces;
  /// The plan's centres of pressure of its soles per phase (SolutionDocument::planCops).
  std::vector<std::map<std::string, std::vector<Vec3>>> planCops;
  double planFriction = 0.0;  ///< SolutionDocument::planFriction
  nlohmann::json planChecks;  ///< SolutionDocument::planChecks
};

/// The model (and muscles) named in the solution's "model" section, loaded from the URDF and
/// muscle files it gives. Throws SolutionError when they are missing or unusable.
SolutionReplayInput inputFromSolution(const SolutionDocument& solution);

struct SolutionReplayOptions {
  int cycles = 0;         ///< > 0 overrides replay.cycles (periodic plans)
  bool openLoop = false;  ///< feedforward only (and muscles, for the kick)
  bool recordTimeseries = true;
  /// false: no open-loop comparison replay, whatever replay.compare_open_loop says
  bool compareOpenLoop = true;
  /// Changes the plant, the controller or the start before the run (e.g. one sample of a
  /// robustness sweep). Called once on the compiled MuJoCo model, which belongs to this replay
  /// alone, and on the replay options set up from the scenario; mj_setConst then recomputes the
  /// model's derived constants (subtree masses, constraint weights). Null: none. Reported
  /// metrics that compare against the plan's model (plant_mass_kg) still describe the unperturbed
  /// plant.
  std::function<void(mjModel& m, ReplayOptions& ro)> perturb;
  /// > 0: the floor is a height field of this many points per side (MjcfOptions::terrainCells),
  /// flat at the floor's height unless `perturb` sets its data (mjModel::hfield_data)
  int terrainCells = 0;
  double terrainHalfSize = 2.0, terrainMaxHeight = 0.1;  ///< [m], MjcfOptions
};

/// The result of replaySolution.
struct SolutionReplay {
  nlohmann::json report;  ///< {"scenario", "model", "replay": {...}}
  std::string mjcf;       ///< the exported model.xml
  std::string timeseriesCsv;
  ReplayResult result;  ///< the run behind the report
  /// With replay.ball: the follow-through after the replay's end (frames for the video).
  StrikeResult strike;
};

/// The MJCF options and replay options that `input.replay` describes (InputFileError naming the
/// file and key for a bad value).
struct ReplaySetup {
  std::string plantUrdf;  ///< replay.model resolved (empty: the plan's model)
  double muscleStrength = 1.0;
  MjcfOptions mjcf;
  ReplayOptions replay;
  bool musclesInLoop = true;
  bool compareOpenLoop = true;
  int cycles = 1;
  double period = 0.0;  ///< > 0: periodic plan of this period
  VecX shift;           ///< per-cycle shift of q (dim nv)
  /// replay.ball: a ball at the plan's end, struck in a follow-through after the replay
  std::optional<BallSpec> ball;
  std::string ballKey;  ///< its key in the scenario, for messages
};
ReplaySetup replaySetup(const SolutionReplayInput& input, const SolutionReplayOptions& options);

/// The muscles that have a drawn path (MuscleParameters::path), in the muscle file's order, as
/// MJCF tendons of the same names (drawn 16 mm thick).
std::vector<TendonPath> drawnMuscles(const MuscleModel& muscles);

/// The plan's force on contact `contact` at plan time t, world axes [N]: `planForces` (per phase
/// of `plan`, contact → the force at each grid point; SolutionReplayInput::planForces) linear
/// between grid points; zero where the plan has that contact in swing or gives no forces.
Vec3 plannedContactForce(const Trajectory& plan,
                         const std::vector<std::map<std::string, std::vector<Vec3>>>& planForces,
                         const std::string& contact, double t);

/// The checks replaySolution makes before it simulates: a model, the solution's joint names
/// against it, the trajectory (increasing times, finite values, at least one phase) and every
/// phase's layout (trajectoryLayout). Throws SolutionError.
void checkReplayInput(const SolutionReplayInput& input);

/// Checks the input (joint names against the model, trajectory layout, NaN), exports the MJCF,
/// replays and measures. The "replay" object holds joint_rms_rad, joint_max_rad, fell, cycles,
/// base_position_rms_m and base_orientation_rms_rad (null without floating base),
/// base_height_rms_m (RMS of z* − z of the base), forward_speed_error (sim − plan [m/s]),
/// forward_speed_error_relative (|sim − plan| / |plan|) and contact_agreement (null where not
/// applicable), feedback_ratio,
/// "joints" (per joint), "feet", and for muscle models "muscles" (reserve and muscle torque RMS
/// and their ratio). Contact forces, the plan's (solution "contact_forces", linear between grid
/// points, zero in swing) against MuJoCo's floor force on each foot geom at every control sample:
/// normal_force_rms_error_bw (RMS of f_z,sim − f_z,plan over feet and samples, over the plan's
/// body weight), support_force_ratio (mean total f_z in MuJoCo over the plan's: 1 when the floor
/// carries the weight the plan carries), impact_peak_bw, friction_use_max_sim and
/// friction_use_max_plan (largest |f_t| / (μ_sim f_z) over loaded samples), plan_friction,
/// sim_friction and friction_ratio (μ_sim / μ_plan), and per foot "contact_forces"; null without
/// contacts. For soles, cop_error_rms_m and cop_error_max_m (also per foot): the distance between
/// MuJoCo's centre of pressure and the plan's, each in the sole's frame at its own state, over
/// the samples where both bear load. Gait events, per foot against the plan's schedule (null
/// without one): touchdown_timing_error_rms_s / _max_s and liftoff_timing_error_rms_s / _max_s
/// (MuJoCo's event of the same kind nearest to each planned one, within halfway to the foot's
/// neighbouring planned events), gait_events_planned and gait_events_missed (planned events MuJoCo
/// does not show). Cycle by cycle, for periodic floating-base plans:
/// cycle_forward_speed_error_relative (per completed cycle, |Δx − Δx*| / |Δx*| of base_x), its mean
/// forward_speed_error_cycle_mean_relative and max forward_speed_error_cycle_max_relative, and
/// base_drift_per_cycle_mean_m / _max_m (the change over a cycle of the horizontal base position
/// error). Saturation: saturated_fraction, feedforward_beyond_drive_fraction, and
/// torque_bounds_beyond_drive (joints whose planned bounds exceed the simulated drive's). The
/// plan's own checks (solution "plan_checks", colloco/scenario/plan_checks.hpp) as
/// plan_state_bounds_violated_fraction, plan_path_violated_fraction and
/// plan_reintegration_drift_max (null when the solution has none).
/// Throws SolutionError (bad solution) or InputFileError (bad replay map).
SolutionReplay replaySolution(const SolutionReplayInput& input,
                              const SolutionReplayOptions& options = {});

/// Writes DIR/model.xml, DIR/report.json (replay.report, 1-space indented) and
/// DIR/timeseries.csv, each atomically; creates DIR. Throws std::runtime_error naming the path.
void writeReplayOutputs(const std::string& dir, const SolutionReplay& replay);

}  // namespace colloco::mj
