// Random kinematic trees as URDF documents, for tests and benchmarks.
#pragma once

#include <random>
#include <string>

#include "colloco/dynamics/spatial.hpp"

namespace colloco::test {

struct RandomTreeOptions {
  int links = 10;              ///< links besides the root
  double fixedFraction = 0.2;  ///< share of fixed joints
  double prismaticFraction = 0.25;
};

/// A URDF with `links` random links under a root: random parents, joint types, axes, origins and
/// physically valid inertias (positive mass, principal moments satisfying the triangle inequality).
std::string randomTreeUrdf(std::mt19937& rng, const RandomTreeOptions& options,
                           const std::string& name = "random_tree");

/// A vector of n values uniform in [lo, hi].
VecX randomVector(std::mt19937& rng, int n, double lo, double hi);

}  // namespace colloco::test
