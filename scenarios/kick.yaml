# Time-optimal kick of the two-joint, five-muscle leg (Stelzer & von Stryk, Section V-B):
# minimise t_f. 9 states (hip, knee angles and velocities, five calcium concentrations), 5 muscle
# excitations in [0, 1]. All 9 initial states and 3 final conditions are fixed, so the NLP has
# the paper's sizes: 10 grid points -> 129 variables, 81 equality constraints; 60 -> 829, 531.
name: kick
description: time-optimal instep kick from a backswing to ball impact
model:
  urdf: ../models/kick_leg/leg.urdf
  muscles: ../models/kick_leg/muscles.yaml
phase:
  name: swing
  duration: {min: 0.02, max: 1.0, guess: 0.2}
  grid: {points: 20, scheme: hermite_simpson}
  initial:                         # backswing, at rest, muscles at a resting calcium level
    positions: {hip: -0.35, knee: 1.6}
    velocities: {hip: 0.0, knee: 0.0}
    calcium: 0.05
  final:                           # ball impact: knee nearly straight (internal angle ~163 deg)
    positions: {hip: 0.5, knee: 0.3}
    velocities: {hip: 0.0}
objective: time
guess:
  controls: 0.3
# The exact Hessian of the Lagrangian (the muscle-driven dynamics' second derivatives), and
# multiplier steps that minimise the dual infeasibility: from this guess the multipliers otherwise
# jump (dual infeasibility 3e5 after one step), the Hessian they weight turns strongly indefinite
# and Ipopt regularises it for ~50 iterations. colloco's factorization is accurate to ~1e-16
# (backward error), so the iterative refinement Ipopt does by default on every step and the
# second-order corrections of rejected steps are skipped. Measured in one run of
# `colloco bench gaits --scenario scenarios/kick.yaml --hessian ...` (20 points): exact 33
# iterations, 15.5 ms; jacobian_differences (differences of the exact Jacobian) 38, 22.3 ms;
# limited_memory 45, 34 ms. At 10 / 60 points (`colloco bench kick`): exact 35 / 29 iterations,
# 9.0 / 37.6 ms.
solver:
  hessian: exact
  ipopt: {alpha_for_y: min-dual-infeas, min_refinement_steps: 0, max_soc: 0}
# Replay in MuJoCo with the muscles in the loop: the bridge integrates the calcium from the
# planned excitations and applies the muscle torques at MuJoCo's own state; PD torques are the
# reserve (reported separately from the muscle torques).
replay:
  timestep: 0.0005
  integrator: rk4
  control_rate: 2000          # references at every MuJoCo step: the kick moves 0.01 rad in 0.5 ms
  gains: {frequency: 30, damping_ratio: 1}
  muscles: in_loop
  # a size-5 football rests where the shoe ends the kick; MuJoCo follows the strike for 50 ms with
  # the leg's last torques held and reports the ball's launch speed against the shoe's speed
  ball: {striker: ankle, radius: 0.11, mass: 0.43, follow_through: 0.05}
validation:
  joint_rms_rad: {max: 0.01}
  fell: {equals: false}
  reserve_to_muscle_ratio: {max: 0.1}
  feedforward_beyond_drive_fraction: {max: 0.0}   # the drives can give the planned torques
  ball_hit: {equals: true}                         # the simulated shoe reaches the ball
render:
  speed: 0.1          # the kick lasts about 0.23 s: show it ten times slower
  snapshots: 6
  camera: {azimuth: 90, elevation: -8}
