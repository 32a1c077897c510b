// Synthetic URDF models for tests and benchmarks: random trees, chains, a quadruped-sized tree.
#pragma once

#include <random>
#include <string>

#include "colloco/dynamics/spatial.hpp"

namespace colloco {

struct RandomTreeOptions {
  int links = 10;                   ///< links besides the root
  double fixedFraction = 0.2;       ///< share of fixed joints
  double prismaticFraction = 0.25;  ///< share of prismatic joints (the rest is revolute)
};

/// A URDF with `links` random links under a root: random parents, joint types, axes, origins and
/// physically valid inertias (positive mass, principal moments satisfying the triangle
/// inequality, principal axes given by the inertial origin's rpy). Joint limits are ±3.
std::string randomTreeUrdf(std::mt19937& rng, const RandomTreeOptions& options,
                           const std::string& name = "random_tree");

/// A serial chain of `joints` revolute joints with random axes and inertias.
std::string randomChainUrdf(std::mt19937& rng, int joints, const std::string& name = "chain");

/// A quadruped-sized tree: a 1.2 kg trunk and four legs of three revolute joints (abduction,
/// hip, knee) with a foot link each; 12 joints, 18 dof with a floating base.
std::string quadrupedTreeUrdf(const std::string& name = "quadruped_tree");

/// A vector of n values uniform in [lo, hi].
VecX randomVector(std::mt19937& rng, int n, double lo, double hi);

}  // namespace colloco
