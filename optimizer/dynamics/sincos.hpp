// Sines and cosines of all joint coordinates at once (internal, not installed).
#pragma once

#include <cmath>

#include "colloco/dynamics/spatial.hpp"

namespace colloco::detail {

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < x.size(), within about one unit in the last place of
/// std::sin and std::cos. The argument is reduced by
/// the nearest multiple k of π/2 (π/2 split in three parts, the first two with 30-bit mantissas,
/// so k·part is exact for |k| < 2²³), sin and cos of the remainder |r| ≤ π/4 come from their
/// Taylor polynomials (to r¹⁵ and r¹⁶: truncation below 5e-17), and k mod 4 picks the quadrant.
/// Arguments of magnitude above 1e5 (and non-finite ones) go to std::sin and std::cos. Cheaper
/// than the library's sincos, which also handles arguments of any size.
template <class In>
inline void sinCosAll(const In& x, VecX& s, VecX& c) {
  constexpr double kTwoOverPi = 0.6366197723675814;
  constexpr double kPiOver2a = 1.570796325802803;
  constexpr double kPiOver2b = 9.920935791635221e-10;
  constexpr double kPiOver2c = 5.170182981794105e-19;
  constexpr double kLargest = 1e5;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    if (!(std::abs(xi) <= kLargest)) {
      s[i] = std::sin(xi);
      c[i] = std::cos(xi);
      continue;
    }
    const double k = std::nearbyint(xi * kTwoOverPi);
    const double r = ((xi - k * kPiOver2a) - k * kPiOver2b) - k * kPiOver2c;
    const double r2 = r * r;
    // Taylor coefficients 1/n!, alternating in sign
    const double sp =
        r + r * r2 *
                (-1.0 / 6 +
                 r2 * (1.0 / 120 +
                       r2 * (-1.0 / 5040 +
                             r2 * (1.0 / 362880 +
                                   r2 * (-1.0 / 39916800 +
                                         r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000)))))));
    const double cp =
        1.0 +
        r2 * (-0.5 +
              r2 * (1.0 / 24 +
                    r2 * (-1.0 / 720 +
                          r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
                                                    r2 * (1.0 / 479001600 +
                                                          r2 * (-1.0 / 87178291200 +
                                                                r2 * (1.0 / 20922789888000))))))));
    // quadrant k mod 4 = 0, 1, 2, 3: sin x = sp, cp, −sp, −cp; cos x = cp, −sp, −cp, sp
    const int quadrant = static_cast<int>(static_cast<long long>(k) & 3);
    const double sinAbs = (quadrant & 1) ? cp : sp;
    const double cosAbs = (quadrant & 1) ? sp : cp;
    s[i] = (quadrant & 2) ? -sinAbs : sinAbs;
    c[i] = (quadrant == 1 || quadrant == 2) ? -cosAbs : cosAbs;
  }
}

}  // namespace colloco::detail
