# Humanoid walk (issue 9): whole-body, 18-dof floating base, single support with instantaneous
# transfer, flat feet.
#
# Read by colloco::humanoid (scenarios/builders/humanoid/, schema in
# include/colloco/humanoid/walk_scenario.hpp): `gait: {type: walk}` selects it in `colloco run`
# and `colloco optimize` (the trot uses the same `gait` key with type trot). The keys mirror
# WalkOptions of buildWalkProblem one to one:
#
#   model.urdf             URDF path, relative to this file; loaded with a floating base
#   model.soles            contact frames (sole centres, on the sole surface) and sole size
#                          [length, width] in m; the builder adds four corner frames per sole
#   gait.type              "walk": one step optimized (left stance), the next is its mirror
#   gait.step_time         duration of one step [s], fixed (a gait cycle is two steps)
#   gait.speed             target average forward speed [m/s]; step length L = speed * step_time,
#                          enforced as base_x(T) = base_x(0) + L through the mirror linkage
#   gait.phases            the optimized step: name, stance sole (6-D flat-foot contact), grid
#                          points
#   gait.transfer          "instantaneous": no double-support phase; the swing foot lands at
#                          rest and flat exactly when the stance foot lifts off
#   gait.mirror            side prefixes swapped by the left/right mirror and the coordinates
#                          whose sign flips (position and velocity); checked against the builder's
#   constraints.friction   mu of the linearized friction pyramid |f_x|, |f_y| <= mu f_z
#   constraints.min_normal_force   f_z >= this [N]
#   constraints.cop_margin the centre of pressure stays this far inside the sole edges [m]
#   constraints.torsional_friction |n_z| <= this * f_z [m]
#   constraints.clearance  swing-sole corners z >= h(t), h = height sin(pi t/T) - margin (1 - sin)
#   constraints.foot_separation    y_left_sole - y_right_sole >= this [m] (sole width 0.06)
#   constraints.touchdown  "zero_velocity": the stance sole flat at z = 0 and at rest at the step
#                          start; the 6-D contact (zero sole acceleration) keeps it there
#   constraints.velocity_limit_scale   multiplies the URDF joint velocity limits
#   objective              effort: integral of tau' tau * weight, plus velocity_regularization *
#                          integral of v' v
#   guess                  "default": torso at body_height moving along x with a lateral sway,
#                          soles flat, swing sole on an arc, 6-D leg IK, inverse dynamics with
#                          the base rows balanced by the stance wrench
#   solver.ipopt           Ipopt options passed through (solveWalk's defaults otherwise)
#   replay                 MuJoCo replay (PD + feedforward) of the full cycle (the step and its
#                          mirror); `periodic` defaults to {period: 2 T, shift: {base_x: 2 L}},
#                          `feet` to model.soles.frames, `foot_boxes` to the sole size with a
#                          4 mm half thickness (box soles, bottom face on the sole plane)
#   validation             issue 9's acceptance thresholds on report.json's "replay"
#                          (cycles >= 5 is 10 steps)
name: humanoid_walk
description: "Humanoid walk at 0.125 m/s, 0.4 s steps, single support, mirror-periodic (issue 9)"
model:
  urdf: ../models/humanoid/humanoid.urdf
  floating_base: true
  soles:
    frames: [l_sole, r_sole]
    size: [0.11, 0.06]
gait:
  type: walk
  step_time: 0.4
  speed: 0.125
  phases:
    - name: step_left_stance
      stance: [l_sole]
      grid_points: 12
  transfer: instantaneous
  mirror:
    pairs: [[l, r]]
    flip: [base_y, base_yaw, base_roll]
constraints:
  friction: 0.5
  min_normal_force: 1.0
  cop_margin: 0.005
  torsional_friction: 0.01
  clearance: {height: 0.02, margin: 0.002}
  foot_separation: 0.07
  touchdown: zero_velocity
  velocity_limit_scale: 1.0
objective:
  type: effort
  weight: 1.0
  velocity_regularization: 1.0e-3
guess:
  type: default
  body_height: 0.24
  foot_y: 0.04
  sway: 0.01
solver:
  ipopt:
    tol: 1e-4
    constr_viol_tol: 1e-6
    mu_strategy: adaptive
    max_iter: 1000
replay:
  cycles: 6                                          # 12 steps
  periodic: {period: 0.8, shift: {base_x: 0.1}}      # one cycle (two steps), advanced by 2 L
  timestep: 0.0005
  integrator: euler
  control_rate: 1000
  gains: {kp: 45.0, kd: 0.08}   # kp 40-50, kd 0.06-0.08 pass; kp <= 30 falls, kd >= 0.1 chatters
  feet: [l_sole, r_sole]
  foot_boxes: {half_size: [0.055, 0.03, 0.004]}      # the 0.11 x 0.06 m soles, 8 mm thick
  fall_height: 0.15
  contact:
    friction: [1.0, 0.005, 0.0001]
    solref: [0.005, 1.0]
    noslip_iterations: 10   # MuJoCo's soft friction lets the loaded sole creep; the plan's sticks
validation:
  cycles: {min: 5}
  fell: {equals: false}
  joint_rms_rad: {max: 0.05}
  forward_speed_error_relative: {max: 0.10}
  contact_agreement: {min: 0.90}
  base_orientation_rms_rad: {max: 0.05}
render:
  width: 640
  height: 480
  fps: 30
  snapshots: 6
  ghost: true
  camera: {azimuth: 60, elevation: -10, distance: 0.7}
