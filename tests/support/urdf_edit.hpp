// Small edits of URDF text for tests: joint dynamics on every movable joint, scaled masses.
#pragma once

#include <functional>
#include <string>
#include <utility>

namespace colloco::test {

/// The URDF with `<dynamics damping="d" friction="f"/>` added to every non-fixed joint, (d, f)
/// from `values(k)` for the k-th such joint in document order. Joints must not already have one.
std::string withJointDynamics(const std::string& urdf,
                              const std::function<std::pair<double, double>(int)>& values);

/// The URDF with every link's mass and rotational inertia (ixx ... izz) multiplied by `factor`:
/// the same robot, `factor` times as heavy, with the same centres of mass.
std::string withScaledMasses(const std::string& urdf, double factor);

}  // namespace colloco::test
