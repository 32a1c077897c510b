#include "colloco/shooting/rk45.hpp"

#include <algorithm>
#include <cmath>

namespace colloco {

bool Rk45::integrate(const Rhs& rhs, double t0, double t1, Eigen::VectorXd& x) {
  // Dormand-Prince coefficients
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                          a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                          a64 = 49.0 / 176, a65 = -5103.0 / 18656;
  static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                          b6 = 11.0 / 84;
  // b - b* (error weights)
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                          e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
  const int n = static_cast<int>(x.size());
  for (auto& k : k_) k.resize(n);
  y_.resize(n);
  ynew_.resize(n);
  err_.resize(n);
  const double span = t1 - t0;
  if (span == 0) return true;
  double h = options_.initialStep > 0 ? options_.initialStep : span / 100;
  h = std::min(h, span);
  double t = t0;
  rhs(t, x, k_[0]);
  ++stats_.rhsEvaluations;
  int steps = 0;
  while (t < t1) {
    if (++steps > options_.maxSteps) return false;
    if (t + h > t1) h = t1 - t;
    y_ = x + h * a21 * k_[0];
    rhs(t + c2 * h, y_, k_[1]);
    y_ = x + h * (a31 * k_[0] + a32 * k_[1]);
    rhs(t + c3 * h, y_, k_[2]);
    y_ = x + h * (a41 * k_[0] + a42 * k_[1] + a43 * k_[2]);
    rhs(t + c4 * h, y_, k_[3]);
    y_ = x + h * (a51 * k_[0] + a52 * k_[1] + a53 * k_[2] + a54 * k_[3]);
    rhs(t + c5 * h, y_, k_[4]);
    y_ = x + h * (a61 * k_[0] + a62 * k_[1] + a63 * k_[2] + a64 * k_[3] + a65 * k_[4]);
    rhs(t + h, y_, k_[5]);
    ynew_ = x + h * (b1 * k_[0] + b3 * k_[2] + b4 * k_[3] + b5 * k_[4] + b6 * k_[5]);
    rhs(t + h, ynew_, k_[6]);
    stats_.rhsEvaluations += 6;
    err_ = h * (e1 * k_[0] + e3 * k_[2] + e4 * k_[3] + e5 * k_[4] + e6 * k_[5] + e7 * k_[6]);
    double errNorm = 0;
    for (int i = 0; i < n; ++i) {
      const double sc = options_.absoluteTolerance +
                        options_.relativeTolerance * std::max(std::abs(x[i]), std::abs(ynew_[i]));
      errNorm = std::max(errNorm, std::abs(err_[i]) / sc);
    }
    if (!std::isfinite(errNorm)) return false;
    if (errNorm <= 1.0) {
      t = (t + h >= t1 || t1 - (t + h) < 1e-14 * std::abs(span)) ? t1 : t + h;
      x = ynew_;
      k_[0] = k_[6];  // first same as last
      ++stats_.acceptedSteps;
    } else {
      ++stats_.rejectedSteps;
    }
    const double factor = errNorm == 0 ? 5.0 : std::clamp(0.9 * std::pow(errNorm, -0.2), 0.2, 5.0);
    h *= factor;
  }
  return x.allFinite();
}

}  // namespace colloco
