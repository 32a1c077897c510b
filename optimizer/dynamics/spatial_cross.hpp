// Spatial cross products written out component by component (always inlined, no temporaries),
// shared by the derivative algorithms. Motions and forces are [angular; linear] 6-vectors.
#pragma once

#include "colloco/dynamics/spatial.hpp"

namespace colloco::detail {

/// m1 × m2 for two motions.
__attribute__((always_inline)) inline Vec6 motionCross(const Vec6& a, const Vec6& b) {
  Vec6 o;
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
  o[3] = a[1] * b[5] - a[2] * b[4] + a[4] * b[2] - a[5] * b[1];
  o[4] = a[2] * b[3] - a[0] * b[5] + a[5] * b[0] - a[3] * b[2];
  o[5] = a[0] * b[4] - a[1] * b[3] + a[3] * b[1] - a[4] * b[0];
  return o;
}

/// m ×* f for a motion m and a force f.
__attribute__((always_inline)) inline Vec6 forceCross(const Vec6& a, const Vec6& f) {
  Vec6 o;
  o[0] = a[1] * f[2] - a[2] * f[1] + a[4] * f[5] - a[5] * f[4];
  o[1] = a[2] * f[0] - a[0] * f[2] + a[5] * f[3] - a[3] * f[5];
  o[2] = a[0] * f[1] - a[1] * f[0] + a[3] * f[4] - a[4] * f[3];
  o[3] = a[1] * f[5] - a[2] * f[4];
  o[4] = a[2] * f[3] - a[0] * f[5];
  o[5] = a[0] * f[4] - a[1] * f[3];
  return o;
}

}  // namespace colloco::detail
