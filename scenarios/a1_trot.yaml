# Trot of a 12 kg quadruped with its maker's URDF as written (Unitree A1-class names, every
# abduction axis along +x): the mirror's pairs are detected from the names and its signs come
# from the kinematics; nothing in this file depends on the joint names but the bounds and the
# guess's pose.
#
# One half cycle is optimized (FL_foot and RR_foot in stance); the mirror linkage makes the
# next half its mirror image, so the whole 0.3 s cycle is periodic. Speed: stride 0.09 m per
# 0.3 s = 0.3 m/s.
#
# Why the bounds: with an effort objective alone the optimum stands on nearly straight legs
# (calf at its −0.92 rad limit) with the feet pulled under the body centre line (hips adducted to
# their limits) and the trunk pitched to its bound — cheap in torque but a narrow, tall stance on
# two points that a joint PD cannot hold in MuJoCo. The trunk is held at 0.24–0.26 m, the knees
# bent (calf ≤ −1.2 rad), the abduction within ±0.15 rad and the trunk's angles within ±0.1 rad.
# The short cycle (0.15 s per diagonal pair) keeps the tipping about the support diagonal small
# before the other pair lands: a 0.4 s cycle passes too but with 3x the trunk sway (0.033 rad rms).
name: a1_trot
description: "Trot of a 12 kg quadruped (A1 class) at 0.3 m/s, 0.3 s cycle, mirror-periodic"
model:
  urdf: ../models/a1_quadruped/a1.urdf
  actuators: ../models/a1_quadruped/actuators.yaml   # Unitree A1 motors: armature, torque-speed line
  floating_base: true
  contacts:                          # foot-sphere centres
    FL_foot: {type: point, radius: 0.02}
    FR_foot: {type: point, radius: 0.02}
    RL_foot: {type: point, radius: 0.02}
    RR_foot: {type: point, radius: 0.02}
bounds:
  positions:
    base_z: {min: 0.24, max: 0.26}
    base_yaw: {min: -0.1, max: 0.1}
    base_pitch: {min: -0.1, max: 0.1}
    base_roll: {min: -0.1, max: 0.1}
    FL_hip_joint: {min: -0.15, max: 0.15}
    FR_hip_joint: {min: -0.15, max: 0.15}
    RL_hip_joint: {min: -0.15, max: 0.15}
    RR_hip_joint: {min: -0.15, max: 0.15}
    FL_calf_joint: {max: -1.2}
    FR_calf_joint: {max: -1.2}
    RL_calf_joint: {max: -1.2}
    RR_calf_joint: {max: -1.2}
constraints:
  friction: 0.6                      # linearized pyramid, below the floor's mu = 1
  min_normal_force: 2.0
  clearance: {height: 0.04, margin: 0.002}
  touchdown: zero_velocity
phases:
  - name: trot_half
    duration: 0.15
    grid: {points: 12}
    contacts: [FL_foot, RR_foot]
    initial: {positions: {base_x: 0.0}}
linkages:
  - {type: mirror, shift: {base_x: 0.045}}
objective: {effort: 1.0}
guess:
  pose: {FL_thigh_joint: 0.8, FR_thigh_joint: 0.8, RL_thigh_joint: 0.8, RR_thigh_joint: 0.8,
         FL_calf_joint: -1.5, FR_calf_joint: -1.5, RL_calf_joint: -1.5, RR_calf_joint: -1.5}
solver:
  ipopt:
    tol: 1e-3
    constr_viol_tol: 1e-5
    mu_strategy: adaptive
    max_iter: 1000
replay:
  cycles: 12
  timestep: 0.0005
  integrator: euler
  control_rate: 1000
  gains: {kp: 80.0, kd: 1.5}   # kp 40 / kd 1 stays up but the trunk sways 0.07 rad rms
  fall_height: 0.1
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
  base_height_rms_m: {max: 0.02}
  base_orientation_rms_rad: {max: 0.05}
  support_force_ratio: {min: 0.9, max: 1.1}   # the floor carries the weight the plan carries
  friction_ratio: {min: 1.0}   # the floor offers the friction the plan assumed
  feedforward_beyond_drive_fraction: {max: 0.0}   # the drives can give the planned torques
render:
  camera: {azimuth: 60, elevation: -15}   # distance: framed automatically
