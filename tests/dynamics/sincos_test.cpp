// The dynamics' batched sine and cosine against the C library's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../../optimizer/dynamics/sincos.hpp"

namespace colloco {
namespace {

TEST(SinCosAll, AgreesWithTheLibraryToAFewUlp) {
  std::mt19937 rng(5);
  // joint angles, several turns, and the edge of the reduced range (1e5) and beyond it
  for (double range : {1.0, 4.0, 100.0, 1e5, 1e7}) {
    std::uniform_real_distribution<double> u(-range, range);
    VecX x(1001), s(1001), c(1001);
    for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
    x[0] = 0.0;
    x[1] = M_PI / 4;
    x[2] = -M_PI / 2;
    x[3] = 3 * M_PI;
    detail::sinCosAll(x, s, c);
    for (int i = 0; i < x.size(); ++i) {
      // absolute error: the reduction's remainder is exact to ~1e-16 relative to |x| ≤ 1e5
      const double bound = 4e-16 * std::max(1.0, std::abs(x[i]) * 1e-5);
      EXPECT_NEAR(s[i], std::sin(x[i]), bound) << x[i];
      EXPECT_NEAR(c[i], std::cos(x[i]), bound) << x[i];
    }
  }
}

TEST(SinCosAll, EverySizeAndNonFiniteArguments) {
  for (int n = 0; n < 10; ++n) {
    VecX x = VecX::LinSpaced(n, -2.0, 7.0), s = VecX::Constant(n, 9.0), c = s;
    detail::sinCosAll(x, s, c);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(s[i], std::sin(x[i]), 4e-16);
      EXPECT_NEAR(c[i], std::cos(x[i]), 4e-16);
    }
  }
  VecX x(3), s(3), c(3);
  x << std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 0.5;
  detail::sinCosAll(x, s, c);
  EXPECT_TRUE(std::isnan(s[0]) && std::isnan(c[0]));
  EXPECT_TRUE(std::isnan(s[1]) && std::isnan(c[1]));
  EXPECT_DOUBLE_EQ(s[2], std::sin(0.5));
}

}  // namespace
}  // namespace colloco
