// The kick leg following a smooth swing under PD control, for the render and report tests:
// q_hip = hip · sin 2t, q_knee = knee · (1 − cos 3t), from t = 0 for `duration` seconds.
#pragma once

#include <cmath>

#include "colloco/model/model.hpp"
#include "colloco/mujoco/replay.hpp"

namespace colloco::test {

inline mj::ReplayResult legSwing(const Model& model, const mjModel* m, double duration, double hip,
                                 double knee) {
  mj::Replayer replayer(model, m);
  mj::ReplayOptions ro;
  ro.duration = duration;
  ro.kpDefault = 400;
  ro.kdDefault = 20;
  return replayer.run(
      [hip, knee](double t, VecX& q, VecX& v, VecX& u) {
        q = VecX::Zero(2);
        v = VecX::Zero(2);
        u = VecX::Zero(2);
        q[0] = hip * std::sin(2 * t);
        v[0] = 2 * hip * std::cos(2 * t);
        q[1] = knee * (1 - std::cos(3 * t));
        v[1] = 3 * knee * std::sin(3 * t);
      },
      ro);
}

}  // namespace colloco::test
