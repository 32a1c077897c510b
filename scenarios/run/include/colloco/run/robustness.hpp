// Robustness sweeps: how often a plan holds in MuJoCo under seeded perturbations of the plant,
// the controller and the start; how far each factor can move from its nominal value before the
// plan fails; and how the plan drifts over a long horizon.
//
// The `robustness` map of a scenario file:
//   robustness:
//     samples: 200            # Monte-Carlo samples (each a full MuJoCo replay)
//     seed: 1                 # the sweep is a function of the seed alone
//     push_duration: 0.1      # [s] of each push
//     terrain_cell: 0.02      # [m] cell size of the height field (with a terrain factor)
//     margins: true           # one-at-a-time margins by bisection (default true)
//     bisections: 6           # bisection steps per margin
//     long_horizon_cycles: 50 # periodic plans: one unperturbed replay this long (0: none)
//     checks: [fell, cycles]  # the validation checks that judge a sample (default below)
//     min_pass_rate: 0.9      # the sweep passes when this share of samples passes (0: no
//                             # verdict, the default)
//     factors:                # each with a distribution: {uniform: [lo, hi]} or
//                             # {normal: [mean, std]}
//       mass: {uniform: [0.9, 1.1]}        # scale of each link's mass and inertia (per link)
//       inertia: {uniform: [0.9, 1.1]}     # scale of each link's rotational inertia (per link)
//       com_offset: {uniform: [0, 0.005]}  # [m] shift of each link's centre of mass, random
//                                          # direction per link
//       payload: {uniform: [0, 0.5]}       # [kg] point mass added at the base's centre of mass
//       friction: {uniform: [0.5, 1.0]}    # sliding friction coefficient of every geom
//       contact_stiffness: {uniform: [0.5, 2]}  # scale of the contact stiffness: MuJoCo's solref
//                                          # time constant / sqrt(scale)
//       contact_damping: {uniform: [0.5, 2]}    # scale of solref's damping ratio
//       kp: {uniform: [0.8, 1.25]}         # scale of every proportional gain
//       kd: {uniform: [0.8, 1.25]}         # scale of every derivative gain
//       latency: {uniform: [0, 0.004]}     # [s] delay of the state the servo loop reads,
//                                          # rounded to whole MuJoCo steps
//       command_latency: {uniform: [0, 0.004]}  # [s] delay of the references and feedforward
//                                          # on their way to the drives
//       position_noise: {uniform: [0, 0.001]}   # [rad or m] std of the sensor noise
//       velocity_noise: {uniform: [0, 0.01]}    # [rad/s or m/s]
//       initial_position: {uniform: [-0.005, 0.005]}  # [m] error of each base translation
//       initial_angle: {uniform: [-0.02, 0.02]}       # [rad] error of each revolute joint
//       initial_base_angle: {uniform: [-0.02, 0.02]}  # [rad] error of base yaw, pitch, roll
//       initial_velocity: {uniform: [-0.05, 0.05]}    # [rad/s or m/s] error of each speed
//       push: {uniform: [0, 5]}            # [N] horizontal force on the base at a random time
//                                          # and heading, for push_duration
//       terrain: {uniform: [0, 0.005]}     # [m] standard deviation of the floor's height: a
//                                          # MuJoCo height field of terrain_cell cells, each
//                                          # cell's height seeded Gaussian noise
// Factors left out stay at their nominal values: scales 1, offsets and pushes 0, and friction,
// latencies and sensor noise as the scenario's `replay` sets them.
//
// Judging. A sample passes when the checks named in `checks` pass. By default these are the
// scenario's validation checks (or the recommended ones) without support_force_ratio and
// friction_ratio: those two compare the simulated plant against the plan's model, so a sweep over
// masses and friction fails them by construction. The unperturbed replay is judged by all checks.
//
// Jobs. A sweep is a list of jobs: the unperturbed replay, the samples, one margin search per
// factor and direction, and the long-horizon replay. Each job is a function of the seed and its
// index alone (its random numbers come from a generator seeded by both), so results are the same
// for any thread count and any split into shards. A shard I/N evaluates the jobs j with
// j mod N = I − 1; merging all N partial results gives the complete sweep's result exactly.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "colloco/run/run.hpp"

namespace colloco::run {

/// What a factor perturbs.
enum class FactorKind {
  Mass,
  Inertia,
  ComOffset,
  Payload,
  Friction,
  ContactStiffness,
  ContactDamping,
  Kp,
  Kd,
  Latency,
  CommandLatency,
  PositionNoise,
  VelocityNoise,
  InitialPosition,
  InitialAngle,
  InitialBaseAngle,
  InitialVelocity,
  Push,
  Terrain
};

/// A factor's distribution: uniform on [a, b], or normal with mean a and standard deviation b.
struct Distribution {
  enum class Kind { Uniform, Normal } kind = Kind::Uniform;
  double a = 0.0, b = 0.0;
  double lower() const { return kind == Kind::Uniform ? a : a - 3.0 * b; }  ///< of its bulk
  double upper() const { return kind == Kind::Uniform ? b : a + 3.0 * b; }
};

struct FactorSpec {
  std::string name;  ///< the key in `factors`
  FactorKind kind = FactorKind::Mass;
  Distribution distribution;
  double nominal = 0.0;  ///< the unperturbed value (from the scenario's replay where it has one)
  /// The domain a value may take (e.g. scales > 0, latency >= 0); margins search within it.
  double domainLower = 0.0, domainUpper = HUGE_VAL;
};

struct RobustnessSpec {
  int samples = 100;
  unsigned seed = 1;
  double pushDuration = 0.1;  ///< [s]
  double terrainCell = 0.02;  ///< [m]
  bool margins = true;
  int bisections = 6;
  int longHorizonCycles = 0;
  double minPassRate = 0.0;         ///< 0: the sweep gives no verdict
  std::vector<std::string> checks;  ///< empty: the default (see above)
  std::vector<FactorSpec> factors;  ///< in file order
  YAML::Node source;                ///< the map as read (fingerprinted)
};

/// Reads a `robustness` map (InputFileError naming `file`, the line and key: unknown factor,
/// negative or reversed range, value outside the factor's domain). Nominal values that come
/// from the replay (friction, latency, sensor noise) are filled in by robustnessSweep.
RobustnessSpec robustnessSpec(const YAML::Node& section, const std::string& file);

struct SweepOptions {
  int samples = -1;     ///< >= 0 overrides the spec's
  long long seed = -1;  ///< >= 0 overrides the spec's
  int threads = 0;      ///< 0: every core
  int shardIndex = 1;   ///< 1-based
  int shardCount = 1;
  bool noMargins = false;      ///< skip the margin searches
  int longHorizonCycles = -1;  ///< >= 0 overrides the spec's
  /// Called from worker threads (serialized) after each job: done, total and failed samples so
  /// far. May be null.
  std::function<void(int done, int total, int failed)> progress;
};

/// Runs this shard's jobs of the sweep of the solution at `solutionPath` under `scenario`'s
/// replay and validation settings and `spec`. Returns the partial document:
/// {"kind": "colloco.robustness.partial", "sweep": {fingerprint, samples, seed, jobs, shard,
/// shards, ...}, "jobs": [...]}; with one shard it is complete and summarizeRobustness turns it
/// into robustness.json. Throws InputFileError or mj::SolutionError on bad input, before any
/// replay.
nlohmann::json robustnessSweep(const RunScenario& scenario, const std::string& solutionPath,
                               const RobustnessSpec& spec, const SweepOptions& options = {});

/// Combines partial documents of one sweep (same fingerprint and shard count, every shard once)
/// into one complete partial document. `names` label the documents in messages. Throws
/// std::invalid_argument naming the file for documents of different sweeps, repeated or
/// missing shards, or a malformed document.
nlohmann::json mergeRobustnessParts(const std::vector<nlohmann::json>& parts,
                                    const std::vector<std::string>& names);

/// robustness.json from a complete partial document:
///   pass_rate, wilson_95 [lo, hi], samples, samples_passed, samples_failed;
///   nominal: the unperturbed verdict and its metrics;
///   metrics: per judged metric, median, p95 and worst over the samples;
///   failures: per failed sample, its index, factor values, the checks that failed, and the
///     first with its time: a fall when it happened; else, of the checks whose value builds up
///     over the run (joint_rms_rad, joint_max_rad, base_orientation_rms_rad, base_height_rms_m,
///     base_position_rms_m, forward_speed_error_relative from the base's travel since the start,
///     forward_speed_error_cycle_mean_relative over the completed cycles, contact_agreement),
///     the one whose running value left its limit for good earliest, and
///     from when; else the first failed check in validation order, without a time;
///   sensitivity: factors ranked by |point-biserial correlation| between the factor's value and
///     failure, with the pass rate in the lower and upper half of its samples;
///   margins: per factor and direction, the last passing value found by bisection, whether a
///     failure was bracketed, and the check that failed beyond it; breaks_first: the factor whose
///     margin is the smallest fraction of its sampled range;
///   long_horizon: cycles held, fell, drift of the base from the plan (final, max, per cycle).
/// Throws std::invalid_argument for an incomplete document.
nlohmann::json summarizeRobustness(const nlohmann::json& complete);

/// Figures of robustness.json into DIR (robustness_pass_rate, robustness_metrics,
/// robustness_margins, .png and .svg). Returns their file stems relative to DIR.
std::vector<std::string> writeRobustnessFigures(const std::string& dir,
                                                const nlohmann::json& summary);

}  // namespace colloco::run
