# Humanoid walk with a double support: whole body, 18-dof floating base, flat feet.
#
# One step is optimized in two parts: a double support (both soles flat on the ground, one
# 6-D flat-contact dynamics with 12 rows; l_sole has just landed, r_sole is the trailing sole) and
# a single support on l_sole while r_sole swings (its four corners clear the floor by a sine
# profile). The mirror linkage from the single support to the double support makes the next step
# the left/right mirror image, advanced by the step length 0.05 m: r_sole lands flat and at rest
# at the start of the mirrored double support. Speed: 0.05 m per 0.4 s step = 0.125 m/s.
name: humanoid_walk_double_support
description: "Humanoid walk at 0.125 m/s, 0.4 s steps (0.1 s double support), mirror-periodic"
model:
  urdf: ../models/humanoid/humanoid.urdf
  floating_base: true
  contacts:                          # sole centres, on the sole surface
    l_sole: {type: flat, size: [0.11, 0.06]}
    r_sole: {type: flat, size: [0.11, 0.06]}
  mirror: {pairs: [[l, r]]}
bounds:
  positions:
    base_z: {min: 0.10, max: 0.35}
    base_yaw: {min: -0.5, max: 0.5}
    base_pitch: {min: -0.5, max: 0.5}
    base_roll: {min: -0.5, max: 0.5}
constraints:
  friction: 0.5
  min_normal_force: 1.0
  cop_margin: 0.005                  # the CoP stays 5 mm inside the sole edges
  torsional_friction: 0.01
  clearance: {height: 0.02, margin: 0.002}
  lateral_separation: {frames: [l_sole, r_sole], min: 0.07}   # soles 0.06 m wide: a 1 cm gap
  touchdown: zero_velocity
phases:
  - name: double_support
    duration: 0.1      # 0.08 (+ 0.32 s single support) turns and slows in the replay
    grid: {points: 5}   # 0.025 s intervals, as the single support's
    contacts: [l_sole, r_sole]
    initial: {positions: {base_x: 0.0}}
  - name: single_support
    duration: 0.3
    grid: {points: 12}  # 0.027 s intervals (with 4 + 10 points the replayed base turns more)
    contacts: [l_sole]
linkages:
  - {type: mirror, from: single_support, to: double_support, shift: {base_x: 0.05}}
objective: {effort: 1.0, velocity: 1.0e-3}
guess:
  base_height: 0.24
  sway: 0.01
solver:
  hessian: exact   # the exact second derivatives: the fastest of the three Hessians here
                   # (colloco bench gaits --scenario scenarios/humanoid_walk_double_support.yaml --hessian ...)
  ipopt:
    tol: 1e-4
    constr_viol_tol: 1e-6
    mu_strategy: adaptive
    max_iter: 1000
replay:
  cycles: 6                                          # 12 steps
  timestep: 0.0005
  integrator: euler
  control_rate: 1000
  gains: {kp: 45.0, kd: 0.08}   # kp 40 (kd 0.06) and 45 (kd 0.08) pass; kp 50 drifts (speed, yaw)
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
  support_force_ratio: {min: 0.9, max: 1.1}   # the floor carries the weight the plan carries
  friction_ratio: {min: 1.0}   # the floor offers the friction the plan assumed
  feedforward_beyond_drive_fraction: {max: 0.0}   # the drives can give the planned torques
render:
  width: 640
  height: 480
  fps: 30
  snapshots: 6
  ghost: true
  camera: {azimuth: 60, elevation: -10}   # distance: framed automatically
