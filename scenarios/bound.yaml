# Quadruped bound: whole body, 18-dof floating base, the front pair and the hind pair in stance
# in turn.
#
# Both half cycles are optimized (the robot is not front-back symmetric): front feet, then hind
# feet, continuous at the transfer; the periodic linkage closes the 0.25 s cycle, advanced by the
# stride 0.025 m (0.1 m/s). Each pair lands at rest when the other lifts off.
#
# Why these settings: a pair in stance holds the base only on the line through its two feet, so
# the base pitches about it while the other pair swings; 0.125 s phases keep that short (0.25 s
# phases fall in the replay). base_z >= 0.10 m: left free the effort optimum crouches at 0.074 m,
# and the replay of that crouch rocks in pitch and runs 25 % fast. The pitch bound (±0.1 rad) and
# the velocity weight 0.1 keep the base steady and the motion smooth. Gains kp 3 / kd 0.06: the
# replay's speed depends on the gains (kp 2.5-3 with kd 0.055-0.065 pass, kd 0.08 runs 15-20 %
# fast, kp 3.5 loses contact agreement).
name: bound
description: "Whole-body quadruped bound at 0.1 m/s, 0.25 s cycle, periodic"
model:
  urdf: ../models/quadruped/quadruped.urdf
  floating_base: true
  contacts:                          # foot-sphere centres
    fl_foot: {type: point, radius: 0.01396}
    fr_foot: {type: point, radius: 0.01396}
    hl_foot: {type: point, radius: 0.01396}
    hr_foot: {type: point, radius: 0.01396}
bounds:
  positions:
    base_z: {min: 0.10, max: 0.3}
    base_yaw: {min: -0.5, max: 0.5}
    base_pitch: {min: -0.1, max: 0.1}
    base_roll: {min: -0.5, max: 0.5}
constraints:
  friction: 0.5                      # linearized pyramid, below the floor's mu = 1
  min_normal_force: 0.5
  clearance: {height: 0.015, margin: 0.001}
  touchdown: zero_velocity
phases:
  - name: front_stance
    duration: 0.125
    grid: {points: 12}
    contacts: [fl_foot, fr_foot]
    initial: {positions: {base_x: 0.0}}
  - name: hind_stance
    duration: 0.125
    grid: {points: 12}
    contacts: [hl_foot, hr_foot]
linkages:
  - {type: periodic, from: hind_stance, to: front_stance, shift: {base_x: 0.025}}
objective: {effort: 1.0, velocity: 0.1}
guess:
  base_height: 0.10
solver:
  # tol 1e-3 / constr_viol_tol 1e-5: constr_viol_tol is the binding stop criterion; 1e-4 / 1e-6
  # take about twice the iterations for an objective 3.7 % lower and the same replay
  ipopt:
    tol: 1e-3
    constr_viol_tol: 1e-5
    mu_strategy: adaptive
    max_iter: 1000
replay:
  cycles: 11
  timestep: 0.0005
  integrator: euler
  control_rate: 1000
  gains: {kp: 3.0, kd: 0.06}   # leg inertias ~5e-5 kg m^2: a 1 kHz ZOH PD is unstable above kd ~0.1
  fall_height: 0.05
  contact:
    friction: [1.0, 0.005, 0.0001]
    solref: [0.005, 1.0]
    noslip_iterations: 10   # MuJoCo's soft friction lets loaded feet creep; the plan's stick
validation:
  cycles: {min: 10}
  fell: {equals: false}
  joint_rms_rad: {max: 0.05}
  forward_speed_error_relative: {max: 0.10}
  contact_agreement: {min: 0.90}
  base_height_rms_m: {max: 0.01}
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
  camera: {azimuth: 60, elevation: -15}   # distance: framed automatically
