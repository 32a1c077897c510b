# Pronking jump of a 12 kg quadruped (A1 class, its maker's URDF): all four feet in stance, then
# a flight phase with no contact, periodic: the feet land at rest at the start of the stance;
# in flight the base follows its ballistic path and the feet clear the floor.
name: a1_jump
description: "Pronking jump of a 12 kg quadruped (A1 class): four-foot stance, then flight, periodic"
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
    base_z: {min: 0.20, max: 0.34}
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
  touchdown: zero_velocity
phases:
  - name: stance
    duration: 0.2
    grid: {points: 10}
    contacts: [FL_foot, FR_foot, RL_foot, RR_foot]
    initial: {positions: {base_x: 0.0}}
  - name: flight
    duration: 0.08
    grid: {points: 8}
    constraints: {clearance: {height: 0.02, margin: 0.002}}
linkages:
  - {type: periodic, from: flight, to: stance, shift: {base_x: 0.056}}
objective: {effort: 1.0}
guess:
  pose: {FL_thigh_joint: 0.8, FR_thigh_joint: 0.8, RL_thigh_joint: 0.8, RR_thigh_joint: 0.8,
         FL_calf_joint: -1.5, FR_calf_joint: -1.5, RL_calf_joint: -1.5, RR_calf_joint: -1.5}
solver:
  hessian: exact   # the exact second derivatives: the fastest of the three Hessians here
                   # (colloco bench gaits --scenario scenarios/a1_jump.yaml --hessian ...)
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
