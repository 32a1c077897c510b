// Replay of a planned motion in MuJoCo under PD + feedforward control, and tracking metrics.
//
// MuJoCo integrates the model exported by exportMjcf (mjcf.hpp). The controller is a servo, as
// in a robot's joint drives: the reference q*, v* and the feedforward u_ff are sampled at the
// control rate and held (the position reference moving on as q*(t_k) + v*(t_k)(t − t_k), as a
// servo with velocity feedforward does), while the PD loop closes at every MuJoCo step on the
// measured state
// (MuJoCo's q, v, native order, mapped by joint name; optionally delayed by `latency` and with
// seeded Gaussian sensor noise):
//     τ = sat( u_ff(t_k) + Kp (q*(t_k) + v*(t_k)(t − t_k) − q̃) + Kd (v*(t_k) − ṽ) ),
// (with a command latency L, the plan at t_k − L in place of the plan at t_k),
// where sat clamps to the drive's torque interval at the current joint speed (the plan's torque
// bounds, the effort limit and the torque–speed line of colloco/model/actuators.hpp). With
// `servo` off the whole τ is computed at the control instants and held (zero-order hold), as a
// torque command sent over a bus would be. The floating base is never actuated. The reference is
// a callable, so any plan representation can be replayed.
//
// An optional ActuatorModel is part of the plant rather than of the controller (e.g. the kick's
// muscles): at every MuJoCo step it maps the time and MuJoCo's own q, v to generalized forces
// τ_act that are applied through qfrc_applied, in addition to the controller's τ. With muscles in
// the loop the controller's PD part is then the "reserve" torque, reported separately.
#pragma once

#include <mujoco/mujoco.h>

#include <functional>
#include <string>
#include <vector>

#include "colloco/dynamics/spatial.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/handle.hpp"

namespace colloco::mj {

/// The plan at time t [s]: q*(t), v*(t) and the feedforward generalized forces u_ff(t), each
/// resized by the callee or already of dim model.nv, native joint order. u_ff entries of
/// unactuated joints are ignored.
using Reference = std::function<void(double t, VecX& q, VecX& v, VecX& uff)>;

/// Generalized forces produced by a model of the actuators that runs inside the simulation (e.g.
/// muscles driven by planned excitations). Stateful: reset() before a run, then step() once per
/// MuJoCo step, in time order. Implementations should not allocate in step().
class ActuatorModel {
 public:
  virtual ~ActuatorModel() = default;
  /// Called once at the start time t0 with MuJoCo's initial state (dim nv, native order).
  virtual void reset(double t0, const VecX& q, const VecX& v) = 0;
  /// The forces for the step [t, t + dt] from the state at t (dims nv); tau is already of dim nv.
  /// The model advances its internal state (e.g. calcium) to t + dt.
  virtual void step(double t, double dt, const VecX& q, const VecX& v, VecX& tau) = 0;
  /// The current activation of each of the model's actuators in [0, 1], for drawing (e.g. a
  /// muscle's f_AD(γ)); resizes `a`. The default has none (size 0).
  virtual void activations(VecX& a) const { a.resize(0); }
};

/// The planned contact state of foot k (index into ReplayOptions::footGeoms) at time t: true
/// when the plan has that foot in stance.
using ContactSchedule = std::function<bool(double t, int foot)>;

/// The angle [rad] of the rotation between the planned and the simulated floating-base
/// orientations (q[3..5] = yaw, pitch, roll of each; dims nv).
double baseOrientationError(const VecX& qPlan, const VecX& q);

/// A periodic plan repeated: at time t in cycle c = floor((t − startTime) / period), the plan is
/// oneCycle(startTime + (t − startTime − c·period)) with q shifted by c·shift (dim nv, e.g. the
/// stride length on base_x); v and u_ff are not shifted. Times before startTime use cycle 0.
Reference periodicReference(Reference oneCycle, double startTime, double period, VecX shift);

/// A push: a constant world-frame force on a body's centre of mass over [time, time + duration).
struct Push {
  std::string body;           ///< MuJoCo body name (exportMjcf names bodies after the URDF links)
  double time = 0.0;          ///< start [s], plan time
  double duration = 0.1;      ///< [s]
  Vec3 force = Vec3::Zero();  ///< world axes [N]
};

struct ReplayOptions {
  double startTime = 0.0;     ///< plan time at which the replay starts (MuJoCo starts there)
  double duration = 1.0;      ///< simulated time [s]
  double controlRate = 1000;  ///< controller updates per second; a whole number of MuJoCo steps
  bool openLoop = false;      ///< Kp = Kd = 0: feedforward only (a diagnostic)
  VecX kp, kd;                ///< per-joint gains, dim nv (native order); empty: the defaults
  double kpDefault = 100.0;   ///< [N·m/rad or N/m]
  double kdDefault = 5.0;     ///< [N·m·s/rad or N·s/m]
  bool saturate = true;       ///< clamp τ to the drive's interval (where finite)
  /// PD at every MuJoCo step on the held reference (a servo); false: τ held over the period.
  bool servo = true;
  /// The plan's torque bounds per joint, dim nv (empty: ±effort limit); τ is clamped to their
  /// intersection with the drive's limits.
  VecX torqueLower, torqueUpper;
  /// The servo loop sees the state this long ago [s], a whole number of MuJoCo steps: a
  /// feedback loop closed through a bus or a central controller.
  double latency = 0.0;
  /// The drives receive each command (reference and feedforward) this long after the plan's
  /// time [s]: the command at t is the plan at t − commandLatency (clamped at the start), while
  /// the servo loop reads its own encoders without delay. Metrics compare with the plan at t.
  double commandLatency = 0.0;
  double positionNoise = 0.0;          ///< std of the Gaussian noise on each measured q [rad or m]
  double velocityNoise = 0.0;          ///< std of the noise on each measured v [rad/s or m/s]
  unsigned seed = 1;                   ///< of the sensor noise
  double fallHeight = -1e300;          ///< floating base: fell when base_z drops below this [m]
  std::string floorGeom = "floor";     ///< for the fall check and foot contacts
  std::vector<std::string> footGeoms;  ///< geoms allowed to touch the floor; contacts recorded
  double cyclePeriod = 0.0;   ///< > 0: a periodic gait; ReplayMetrics::cycles counts its cycles
  bool recordSamples = true;  ///< keep the time series (ReplayResult::samples)
  /// Forces of an in-simulation actuator model (not owned; may be null). With it, u_ff from the
  /// reference is still added by the controller (pass zero u_ff for a pure reserve controller).
  ActuatorModel* actuatorModel = nullptr;
  /// Planned stance per foot geom (may be empty): contact-schedule agreement and foot slip.
  ContactSchedule plannedStance;
  /// Added to the plan's start state, dim nv each (empty: none): an initial-state error.
  VecX initialPositionOffset, initialVelocityOffset;
  /// External pushes on bodies (e.g. the base), applied through xfrc_applied.
  std::vector<Push> pushes;
};

/// One control instant: plan and simulation, dim nv each (native order).
struct ReplaySample {
  double t = 0.0;
  VecX qPlan, vPlan, q, v;
  VecX tauFeedforward;    ///< u_ff on actuated joints, 0 elsewhere
  VecX tauApplied;        ///< after saturation; τ_fb = tauApplied − tauFeedforward
  VecX tauActuatorModel;  ///< τ_act of the actuator model at t (0 without one)
  VecX activation;        ///< the actuator model's activations at t (ActuatorModel::activations)
  std::vector<bool> footContact;  ///< per ReplayOptions::footGeoms: touching the floor
  std::vector<bool> footPlanned;  ///< per foot: planned stance (false without a schedule)
  /// per foot: the floor's force on the foot geom, summed over its contacts, world axes [N]
  std::vector<Vec3> footForce;
  /// per foot: the centre of pressure of the floor's normal forces on the foot geom, world
  /// coordinates [m]; NaN when the foot bears no normal force
  std::vector<Vec3> footCop;
};

/// Per foot: contact-schedule agreement and slip.
struct FootTracking {
  std::string geom;
  double agreement = 0.0;  ///< fraction of samples where planned stance/swing = MuJoCo contact
  double slip = 0.0;  ///< horizontal travel of the geom centre while planned stance and in contact
  double stanceFraction = 0.0;   ///< fraction of samples in MuJoCo contact
  double plannedFraction = 0.0;  ///< fraction of samples planned in stance
};

struct JointTracking {
  std::string joint;
  double rms = 0.0;  ///< RMS of q* − q over the samples [rad or m]
  double max = 0.0;  ///< max |q* − q|
};

struct ReplayMetrics {
  std::vector<JointTracking> joints;  ///< actuated joints, native order
  double jointRms = 0.0;              ///< over all actuated joints and samples
  double jointMax = 0.0;
  bool hasBase = false;  ///< floating base: the base metrics below are meaningful
  double basePositionRms = 0.0, basePositionMax = 0.0;        ///< ‖p* − p‖ of the base [m]
  double baseOrientationRms = 0.0, baseOrientationMax = 0.0;  ///< angle of R*ᵀR [rad]
  double planForwardSpeed = 0.0;   ///< (x*(T) − x*(0)) / T, base_x [m/s]
  double simForwardSpeed = 0.0;    ///< same for the simulation
  double forwardSpeedError = 0.0;  ///< simForwardSpeed − planForwardSpeed [m/s]
  /// ‖τ_fb‖ / ‖τ_ff‖, 2-norms over joints and samples; τ_ff = u_ff + τ_act (the actuator model's
  /// forces are feedforward: they come from the plan, not from the tracking error)
  double feedbackRatio = 0.0;
  double controllerTorqueRms = 0.0;  ///< RMS of the controller's τ over actuated joints, samples
  double feedbackTorqueRms = 0.0;    ///< RMS of τ_fb = τ − u_ff over actuated joints, samples
  double actuatorModelTorqueRms = 0.0;  ///< RMS of τ_act over the same joints and samples
  std::vector<FootTracking> feet;       ///< per ReplayOptions::footGeoms
  bool hasContactSchedule = false;      ///< plannedStance was given (agreement meaningful)
  double contactAgreement = 0.0;        ///< mean of the feet's agreement
  double footSlipMax = 0.0;             ///< largest per-foot slip [m]
  double saturatedFraction = 0.0;  ///< share of controller evaluations × joints clamped at a limit
  /// share of controller evaluations × joints whose planned torque u_ff alone lies outside the
  /// drive's interval at the planned speed v* (a plan the simulated drives cannot follow)
  double feedforwardOutsideFraction = 0.0;
  bool fell = false;     ///< base below fallHeight or a non-foot geom on the floor
  double fellAt = -1.0;  ///< time of the fall, −1 if none
  int samples = 0;
  double cycles = 0.0;  ///< cycles completed before the end or the fall (with cyclePeriod > 0)
};

struct ReplayResult {
  std::vector<ReplaySample> samples;  ///< at every control instant, including start and end
  ReplayMetrics metrics;
};

/// Replays references on one compiled MuJoCo model of a native model (the Model/Data split:
/// the mjModel is shared and constant, each run uses its own fresh mjData).
class Replayer {
 public:
  /// `m` must contain a hinge or slide joint named like each native joint and a motor named like
  /// each actuated joint (as exportMjcf writes it); throws std::invalid_argument otherwise.
  /// `model` and `m` must outlive the Replayer.
  Replayer(const Model& model, const mjModel* m);

  /// Runs from the plan's state at options.startTime for options.duration. Deterministic: the
  /// same reference and options give bitwise identical results.
  ReplayResult run(const Reference& reference, const ReplayOptions& options) const;

  /// MuJoCo's state in native order (dims nv).
  void readState(const mjData* d, VecX& q, VecX& v) const;
  /// Sets MuJoCo's qpos, qvel from a native state (dims nv); other coordinates (e.g. a free ball)
  /// get their rest pose m->qpos0 and zero velocity.
  void writeState(mjData* d, const VecX& q, const VecX& v) const;

 private:
  const Model& model_;
  const mjModel* m_;
  std::vector<int> qposAdr_, dofAdr_, actuatorOf_;  ///< per native joint; actuator −1 if none
};

}  // namespace colloco::mj
