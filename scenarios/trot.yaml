# Quadruped trot (issue 8): whole-body, 18-dof floating base, diagonal pairs in stance.
#
# Read by colloco::legged (scenarios/builders/legged/, schema in
# include/colloco/legged/trot_scenario.hpp): a top-level `gait:` key selects it in `colloco run`
# and `colloco optimize`. The keys mirror TrotOptions of buildTrotProblem one to one:
#
#   model.urdf             URDF path, relative to this file; loaded with a floating base
#   model.feet             contact frames (the foot-sphere centres) and the sphere radius [m]
#   gait.type              "trot": one half-cycle phase optimized, the other half is its mirror
#   gait.period            full cycle T [s], fixed (half-cycle phase duration T/2)
#   gait.speed             target average forward speed [m/s]; stride D = speed * period,
#                          enforced as base_x(T/2) = base_x(0) + D/2 through the mirror linkage
#   gait.phases            the optimized half cycle: name, stance feet (holonomic point contacts,
#                          a diagonal pair), grid points
#   gait.mirror            leg pairs swapped by the left/right mirror, and the coordinates whose
#                          sign flips (position and velocity); checked against the builder's
#   constraints.friction   mu of the linearized friction pyramid |f_x|, |f_y| <= mu f_z
#   constraints.min_normal_force   f_z >= this [N]
#   constraints.clearance  swing feet z >= r + h(t), h = height sin(pi t/(T/2)) - margin (1 - sin)
#   constraints.touchdown  "zero_velocity" (no impact model): stance feet at z = r with zero
#                          velocity at the phase start; zero contact acceleration keeps them
#   constraints.velocity_limit_scale   multiplies the URDF joint velocity limits
#   objective              effort: integral of tau' W tau, W = weight * I
#   guess                  "default": standing pose at body_height, base_x linear, per-foot IK,
#                          gravity compensation split over the stance feet (least squares)
#   solver.ipopt           Ipopt options passed through (defaults of solveTrot otherwise)
#   replay                 MuJoCo replay (PD + feedforward) of the full cycle (the half cycle and
#                          its mirror); `periodic` defaults to {period: T, shift: {base_x: D}}
#   validation             issue 8's acceptance thresholds on report.json's "replay"
name: trot
description: "Whole-body quadruped trot at 0.1 m/s, 0.5 s cycle, mirror-periodic (issue 8)"
model:
  urdf: ../models/quadruped/quadruped.urdf
  floating_base: true
  feet:
    frames: [fl_foot, fr_foot, hl_foot, hr_foot]
    radius: 0.01396
gait:
  type: trot
  period: 0.5
  speed: 0.1
  phases:
    - name: trot_half
      stance: [fl_foot, hr_foot]
      grid_points: 12
  mirror:
    pairs: [[fl, fr], [hl, hr]]
    flip: [base_y, base_yaw, base_roll]
constraints:
  friction: 0.5
  min_normal_force: 0.5
  clearance: {height: 0.015, margin: 0.001}
  touchdown: zero_velocity
  velocity_limit_scale: 1.0
objective:
  type: effort
  weight: 1.0
guess:
  type: default
  body_height: 0.10
solver:
  # measured at 12 grid points (2 shared cores): tol 1e-4 / constr_viol_tol 1e-6 (solveTrot's
  # defaults) take 228 iterations, ~3.7 s CPU, objective 1.771e-3; tol 1e-3 / 1e-5 take 132,
  # objective 1.836e-3 (+3.7 %), and the replay passes with the same margins. The L-BFGS tail
  # only creeps the objective; constr_viol_tol is the binding criterion (tol alone changes nothing)
  # (those counts with MUMPS; with colloco's LDLᵀ, the default since, 188 iterations, 1.6 s)
  ipopt:
    tol: 1e-3
    constr_viol_tol: 1e-5
    mu_strategy: adaptive
    max_iter: 1000
replay:
  cycles: 11
  periodic: {period: 0.5, shift: {base_x: 0.05}}   # one cycle, advanced by the stride D
  timestep: 0.0005
  integrator: euler
  control_rate: 1000
  gains: {kp: 3.0, kd: 0.03}   # leg inertias ~5e-5 kg m^2: a 1 kHz ZOH PD is unstable above kd ~0.1
  feet: [fl_foot, fr_foot, hl_foot, hr_foot]
  foot_radius: 0.01396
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
render:
  width: 640
  height: 480
  fps: 30
  snapshots: 6
  ghost: true
  camera: {azimuth: 60, elevation: -15, distance: 0.55}
