# Humanoid walk: whole body, 18-dof floating base, single support with instantaneous transfer,
# flat feet.
#
# One step is optimized (l_sole in stance, a 6-D flat contact); the mirror linkage makes the next
# step its left/right mirror image, advanced by the step length 0.05 m, so the 0.8 s cycle of two
# steps is periodic. The swing sole lands flat and at rest exactly when the stance sole lifts off;
# its four corners clear the floor by a sine profile. Speed: 0.05 m per 0.4 s step = 0.125 m/s.
name: humanoid_walk
description: "Humanoid walk at 0.125 m/s, 0.4 s steps, single support, mirror-periodic"
model:
  urdf: ../models/humanoid/humanoid.urdf
  actuators: ../models/humanoid/actuators.yaml    # XM430-W350 servos: armature, torque-speed line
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
  - name: step_left_stance
    duration: 0.4
    grid: {points: 12}
    contacts: [l_sole]
    initial: {positions: {base_x: 0.0}}
linkages:
  - {type: mirror, from: step_left_stance, to: step_left_stance, shift: {base_x: 0.05}}
objective: {effort: 1.0, velocity: 1.0e-3}
guess:
  base_height: 0.24
  sway: 0.01
solver:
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
  gains: {kp: 60.0, kd: 0.12}   # x0.5 to x4 at 100 Hz to 1 kHz pass (tests/gaits/servo_sweep_test.cpp)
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
  forward_speed_error_cycle_mean_relative: {max: 0.10}   # and cycle by cycle, on average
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
robustness:                  # colloco robustness SOLUTION.json, and colloco run after the replay
  samples: 200
  seed: 1
  min_pass_rate: 0.9
  long_horizon_cycles: 50
  push_duration: 0.1
  factors:
    mass: {uniform: [0.9, 1.1]}                    # per link, mass and inertia together
    friction: {uniform: [0.5, 1.0]}                # floor and soles
    command_latency: {uniform: [0, 0.004]}         # [s] bus delay of references to the servos
    initial_position: {uniform: [-0.005, 0.005]}   # [m] base x, y, z
    initial_angle: {uniform: [-0.02, 0.02]}        # [rad] each joint
    push: {uniform: [0, 3]}                        # [N] on the 3.1 kg robot: up to 0.1 g
