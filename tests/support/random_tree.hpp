// Random trees for tests: the library's synthetic models under the test namespace.
#pragma once

#include "colloco/model/model.hpp"
#include "colloco/model/synthetic.hpp"

namespace colloco::test {
using colloco::RandomTreeOptions;
using colloco::randomTreeUrdf;
using colloco::randomVector;

/// Random tree number `index` of the derivative tests: 3..30 links (30 for index 0), a fixed
/// base for even and a floating base for odd indices, revolute, prismatic and fixed (merged)
/// joints; every third tree has drives, a reflected rotor inertia on each actuated joint.
inline Model numberedRandomTree(std::mt19937& rng, int index) {
  RandomTreeOptions opt;
  opt.links = 3 + (index * 7) % 28;
  if (index == 0) opt.links = 30;
  Model model = loadUrdfString(randomTreeUrdf(rng, opt), {index % 2 == 1});
  if (index % 3 == 0)
    for (int i = 0; i < model.nv; ++i)
      if (model.actuated[i]) model.armature[i] = randomVector(rng, 1, 0.001, 0.05)[0];
  return model;
}
}  // namespace colloco::test
