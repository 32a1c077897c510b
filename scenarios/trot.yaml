# Quadruped trot: whole body, 18-dof floating base, the diagonal pairs in stance in turn, with a
# short four-foot support between them (duty factor 0.6).
#
# One half cycle is optimized: all four feet in stance for 0.05 s, then fl_foot and hr_foot for
# 0.2 s. The mirror linkage makes the next half its left/right mirror image, advanced by half the
# stride, so the whole 0.5 s cycle is periodic. The mirror's joint pairs come from model.mirror and
# their signs from the kinematics. Contact forces are eliminated (constrained forward dynamics);
# the foot spheres roll on the floor, as they do in MuJoCo; the stance feet land at rest; the
# swing feet clear the floor by a sine profile. Speed: stride 0.05 m per 0.5 s = 0.1 m/s.
name: trot
description: "Whole-body quadruped trot at 0.1 m/s, 0.5 s cycle, mirror-periodic"
model:
  urdf: ../models/quadruped/quadruped.urdf
  actuators: ../models/quadruped/actuators.yaml   # geared DC drives: armature, torque-speed line
  floating_base: true
  contacts:                          # foot spheres, rolling without slip on the floor
    fl_foot: {type: point, radius: 0.01396, rolling: true}
    fr_foot: {type: point, radius: 0.01396, rolling: true}
    hl_foot: {type: point, radius: 0.01396, rolling: true}
    hr_foot: {type: point, radius: 0.01396, rolling: true}
  mirror: {pairs: [[fl, fr], [hl, hr]]}
bounds:
  positions:
    base_z: {min: 0.01396, max: 0.3}
    base_yaw: {min: -0.5, max: 0.5}
    base_pitch: {min: -0.5, max: 0.5}
    base_roll: {min: -0.5, max: 0.5}
constraints:
  friction: 0.3                      # linearized pyramid; a margin below the lowest floor
                                     # friction the robustness sweep samples (0.5)
  min_normal_force: 0.5
  clearance: {height: 0.015, margin: 0.001}
  touchdown: zero_velocity
phases:
  # The four-foot support carries the load from one diagonal pair to the other; with an
  # instantaneous switch the replayed speed depends on how each touchdown lands and the
  # robustness sweep spreads it over 0-14 %
  - name: four_foot_support
    duration: 0.05
    grid: {points: 4}
    contacts: [fl_foot, fr_foot, hl_foot, hr_foot]
    initial: {positions: {base_x: 0.0}}
  - name: diagonal_stance
    duration: 0.2
    grid: {points: 11}
    contacts: [fl_foot, hr_foot]
linkages:
  - {type: mirror, from: diagonal_stance, to: four_foot_support, shift: {base_x: 0.025}}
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
  gains: {kp: 24.0, kd: 0.12}  # x0.5 to x4 at 100 Hz to 1 kHz pass (tests/gaits/servo_sweep_test.cpp)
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
  forward_speed_error_cycle_mean_relative: {max: 0.10}   # and cycle by cycle, on average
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
robustness:                  # colloco robustness SOLUTION.json, and colloco run after the replay
  samples: 200
  seed: 1
  min_pass_rate: 0.9
  long_horizon_cycles: 50
  push_duration: 0.1
  factors:
    mass: {uniform: [0.9, 1.1]}                    # per link, mass and inertia together
    friction: {uniform: [0.5, 1.0]}                # floor and feet
    command_latency: {uniform: [0, 0.004]}         # [s] bus delay of references to the servos
    initial_position: {uniform: [-0.005, 0.005]}   # [m] base x, y, z
    initial_angle: {uniform: [-0.02, 0.02]}        # [rad] each joint
    push: {uniform: [0, 1.5]}                      # [N] on the 1.5 kg trunk: up to 0.1 g
