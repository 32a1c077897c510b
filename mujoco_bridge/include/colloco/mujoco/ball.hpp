// A ball struck at the end of a motion (the kick ends at ball impact): where the ball rests so
// that the striker meets it at the plan's final state, and the strike simulated in MuJoCo.
//
// The ball rests where the striker's shapes (its link's <collision> elements, else its <visual>
// ones) will be at the end of the plan, just ahead of them along the direction the striking point
// moves. MuJoCo then carries the replay on past the plan's end for a short follow-through with
// the leg's last torques held, and measures the ball's launch speed against the speed of the
// striking point at first contact.
#pragma once

#include <mujoco/mujoco.h>

#include <limits>
#include <string>
#include <vector>

#include "colloco/dynamics/spatial.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/mujoco/replay.hpp"
#include "colloco/mujoco/video.hpp"

namespace colloco::mj {

/// The ball and its strike. Defaults: a size-5 football (FIFA Laws of the Game, Law 2:
/// circumference 68–70 cm, so r ≈ 0.11 m; mass 410–450 g).
struct BallSpec {
  std::string striker;          ///< frame (link) whose shapes strike the ball
  double radius = 0.11;         ///< [m]
  double mass = 0.43;           ///< [kg]
  double followThrough = 0.05;  ///< simulated time after the end of the replay [s]
  double gap = 1e-3;            ///< distance between striker and ball at the plan's end [m]
  /// MuJoCo solref of the ball's contacts (BallOptions::solref)
  Eigen::Vector2d solref = Eigen::Vector2d(0.002, 0.3);
};

/// Where the ball rests for a strike at a given state.
struct BallPlacement {
  Vec3 centre = Vec3::Zero();           ///< ball centre, world [m]
  Vec3 strikerPoint = Vec3::Zero();     ///< the striker's point that meets the ball, world [m]
  Vec3 strikerVelocity = Vec3::Zero();  ///< that point's velocity at the state, world [m/s]
};

/// The ball placement for the state (q, v) of `model` (dims nq, nv): the support point p of the
/// striker's shapes (box, cylinder, sphere) along the direction d of p's own velocity (found by
/// fixed-point iteration), and the centre p + (radius + gap) d. Throws std::invalid_argument
/// when the striker is unknown, has no primitive shape, or does not move at that state.
BallPlacement placeBall(const Model& model, const BallSpec& spec, const VecX& q, const VecX& v);

/// MjcfOptions::ball for a placement.
BallOptions ballOptions(const BallSpec& spec, const BallPlacement& placement);

/// The strike, simulated.
struct StrikeResult {
  bool hit = false;  ///< the striker touched the ball
  /// times of the first and last states with a striker–ball contact [s] (NaN without a hit)
  double contactStart = std::numeric_limits<double>::quiet_NaN();
  double contactEnd = std::numeric_limits<double>::quiet_NaN();
  /// speed of the placement's striking point (fixed on the striker's body) at the last state
  /// before the first contact, or at the start without a hit [m/s]
  double footSpeed = 0.0;
  double ballSpeed = 0.0;            ///< ball speed when the last contact ended, or at the end
  Vec3 ballVelocity = Vec3::Zero();  ///< the same, world [m/s]
  std::vector<ReplayFrame> frames;   ///< every frameInterval from the start, with qposMuJoCo
};

/// Simulates `duration` seconds of MuJoCo model `m` (exported from `model` with a ball) from the
/// replay sample `start` (its time, q, v, the controller's applied torques and the actuator
/// model's torques, which are held), the ball at rest. `striker` is the placement's striking
/// point. Records frames every frameInterval (> 0) seconds. Throws std::invalid_argument when
/// `m` has no body "ball" or the sample does not fit the model.
StrikeResult simulateStrike(const Model& model, const mjModel* m, const ReplaySample& start,
                            const BallPlacement& placement, const std::string& strikerFrame,
                            double duration, double frameInterval);

}  // namespace colloco::mj
