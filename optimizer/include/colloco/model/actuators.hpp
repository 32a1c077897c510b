// Joint drives: a motor behind a gear, as it enters the dynamics, the plan's limits and MuJoCo.
//
// A drive of joint i (output side, the joint's units) is described by
//   gear G (motor turns per joint turn), rotor inertia J_r [kg·m²] on the motor side,
//   viscous damping d [N·m·s/rad] and Coulomb friction f [N·m] at the joint,
//   peak torque τ_max [N·m] (the drive's current limit), and
//   a torque–speed line from the stall torque τ_s [N·m] and the no-load speed ω_0 [rad/s].
// Applied to a Model it
//   - adds the reflected rotor inertia J_r G² to the joint's armature (M_ii),
//   - adds d and f to the joint's passive damping and Coulomb friction (colloco/dynamics/
//     passive.hpp: smooth in the plan, MuJoCo's damping and frictionloss in the replay),
//   - lowers the effort limit to τ_max (the URDF's <limit effort> stays the bound where it is
//     lower), so that the plan's control bounds and MuJoCo's ctrlrange are the same numbers,
//   - sets the voltage limit of a DC drive: with k = τ_s / ω_0, the torque at joint speed ω lies in
//       −τ_s − k ω <= τ <= τ_s − k ω
//     (|τ| <= τ_s (1 − |ω| / ω_0) when the drive does work; braking may exceed it up to τ_max).
//     The plan imposes it as a path constraint, the replay clamps the drive's torque to it.
// Prismatic joints read every quantity per metre instead of per radian.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace colloco {

struct Actuator {
  std::string type;  ///< the name the file gives this drive (reports)
  double gear = 1.0;
  double rotorInertia = 0.0;                                     ///< J_r [kg·m²], motor side
  double damping = 0.0;                                          ///< [N·m·s/rad], joint side
  double friction = 0.0;                                         ///< [N·m], joint side
  double peakTorque = std::numeric_limits<double>::infinity();   ///< τ_max [N·m]
  double stallTorque = std::numeric_limits<double>::infinity();  ///< τ_s [N·m]
  double noLoadSpeed = std::numeric_limits<double>::infinity();  ///< ω_0 [rad/s]

  double armature() const { return rotorInertia * gear * gear; }
  /// True when the torque–speed line constrains anything (τ_s and ω_0 finite).
  bool hasTorqueSpeedLimit() const;
};

/// Drive per joint name.
using ActuatorMap = std::map<std::string, Actuator>;

/// Reads a scenario's `model.actuators`: either a file name (relative to `directory`) of a YAML
/// file with the same two keys, or the map itself:
///   types:                          # named drives, each with any of the keys below
///     xm430: {gear: 353.5, rotor_inertia: 9.0e-8, damping: 0.0, friction: 0.0,
///             peak_torque: 4.1, stall_torque: 4.1, no_load_speed: 4.82}
///   joints: {"*": xm430, l_knee: other}   # joint → type; "*" every actuated joint not named
/// Every name must be an actuated joint of `model`; every value finite and >= 0 (gear > 0,
/// stall torque and no-load speed > 0). Throws InputFileError naming the file and key.
ActuatorMap readActuators(const YamlNode& node, const Model& model, const std::string& directory);

/// Applies the drives to the model as described at the top of this file. Throws ModelError for a
/// joint the model does not have or that is not actuated.
void applyActuators(Model& model, const ActuatorMap& actuators);

/// The torque interval [lo, hi] the drive of joint i allows at joint speed v, intersected with
/// ±model.effortLimit[i] (either side may be ±inf).
void torqueSpeedBounds(const Model& model, int i, double v, double& lo, double& hi);

/// The same drives as JSON-ready values: joint → {type, gear, rotor_inertia, ...}; infinite
/// limits are omitted. actuatorsFromValues is its inverse, with the type labels per joint (throws
/// std::invalid_argument naming the joint and key).
std::map<std::string, std::map<std::string, double>> actuatorValues(const ActuatorMap& actuators);
ActuatorMap actuatorsFromValues(const std::map<std::string, std::map<std::string, double>>& values,
                                const std::map<std::string, std::string>& types = {});

}  // namespace colloco
