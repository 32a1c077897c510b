#pragma once
// Adaptive Dormand-Prince 5(4) integrator with error control (the direct-shooting baseline's).

#include <Eigen/Core>
#include <functional>

namespace colloco {

struct Rk45Options {
  double relativeTolerance = 1e-10;
  double absoluteTolerance = 1e-10;
  double initialStep = 0.0;  ///< 0: (t1 - t0) / 100
  int maxSteps = 100000;
};

struct Rk45Stats {
  int acceptedSteps = 0;
  int rejectedSteps = 0;
  int rhsEvaluations = 0;
};

/// Integrates xdot = rhs(t, x) from t0 to t1 in place (x: dim n). rhs(t, x, xdot) must fill
/// xdot (dim n). Workspace is kept between calls of the same size (no allocation after the
/// first). Returns false if maxSteps is exceeded or the state becomes non-finite.
class Rk45 {
 public:
  using Rhs = std::function<void(double, const Eigen::VectorXd&, Eigen::VectorXd&)>;
  explicit Rk45(Rk45Options options = {}) : options_(options) {}
  bool integrate(const Rhs& rhs, double t0, double t1, Eigen::VectorXd& x);
  const Rk45Stats& stats() const { return stats_; }
  void resetStats() { stats_ = {}; }

 private:
  Rk45Options options_;
  Rk45Stats stats_;
  Eigen::VectorXd k_[7], y_, ynew_, err_;
};

}  // namespace colloco
