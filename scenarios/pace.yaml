# Quadruped pace: whole body, 18-dof floating base, the lateral pairs in stance in turn.
#
# One half cycle is optimized (fl_foot and hl_foot in stance); the mirror linkage makes the next
# half its left/right mirror image (fr_foot and hr_foot), advanced by half the stride, so the
# whole 0.25 s cycle is periodic. The mirror's joint pairs come from model.mirror and their signs
# from the kinematics. Contact forces are eliminated (constrained forward dynamics); the stance
# feet land at rest; the swing feet clear the floor by a sine profile. Speed: stride 0.025 m per
# 0.25 s = 0.1 m/s.
#
# Why a short cycle: with both support feet on one side the base is only held on a line and
# rolls off it while a pair is in the air; a 0.125 s half cycle leaves it too little time to roll
# far, so the replay stays on the planned contact schedule (at a 0.3-0.5 s cycle its feet fall
# out of the planned schedule and it walks well off the planned speed).
# Why kd = 0.08: the swing legs need the damping to follow the fast half cycle; with kd 0.03
# they lag, scuff at touchdown and the replay is about 20 % slow; kp 3-5 with kd 0.07-0.08 pass.
name: pace
description: "Whole-body quadruped pace at 0.1 m/s, 0.25 s cycle, mirror-periodic"
model:
  urdf: ../models/quadruped/quadruped.urdf
  floating_base: true
  contacts:                          # foot-sphere centres
    fl_foot: {type: point, radius: 0.01396}
    fr_foot: {type: point, radius: 0.01396}
    hl_foot: {type: point, radius: 0.01396}
    hr_foot: {type: point, radius: 0.01396}
  mirror: {pairs: [[fl, fr], [hl, hr]]}
bounds:
  positions:
    base_z: {min: 0.01396, max: 0.3}
    base_yaw: {min: -0.5, max: 0.5}
    base_pitch: {min: -0.5, max: 0.5}
    base_roll: {min: -0.5, max: 0.5}
constraints:
  friction: 0.5                      # linearized pyramid, below the floor's mu = 1
  min_normal_force: 0.5
  clearance: {height: 0.015, margin: 0.001}
  touchdown: zero_velocity
phases:
  - name: pace_half
    duration: 0.125
    grid: {points: 12}
    contacts: [fl_foot, hl_foot]
    initial: {positions: {base_x: 0.0}}
linkages:
  - {type: mirror, from: pace_half, to: pace_half, shift: {base_x: 0.0125}}
objective: {effort: 1.0}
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
  gains: {kp: 5.0, kd: 0.08}   # leg inertias ~5e-5 kg m^2: a 1 kHz ZOH PD is unstable above kd ~0.1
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
