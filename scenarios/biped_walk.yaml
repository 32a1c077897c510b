# Biped walk of an adult-size (32 kg, 1.32 m, Unitree G1-class) robot with its URDF as written:
# whole body, 18-dof floating base, single support with instantaneous transfer, flat soles.
#
# One step is optimized (left_sole in stance, a 6-D flat contact); the mirror linkage makes the
# next step its left/right mirror image, advanced by the step length 0.15 m. The URDF's roll and
# yaw axes are not mirrored; the mirror's signs come from the kinematics, and its tolerance
# admits the head frame's 0.3 mm offset from the mid-plane. The swing sole lands flat and at rest
# exactly when the stance sole lifts off; its four corners clear the floor by a sine profile.
# Speed: 0.15 m per 0.5 s step = 0.3 m/s. Optimizing both steps with a periodic linkage instead
# (no mirror) also passes, with twice the replay's orientation margin, but solves 14 times slower.
#
# Why the settings are what they are:
# - torsional_friction 0: the plan gets no yaw moment from the sole. With 0.01 m (3 N·m at full
#   load) or 0.002 m (on a 12-point grid) the replay's base yaw drifts by 0.1–0.25 rad within a
#   cycle and it falls; without it the trunk's yaw (free within ±0.2 rad) balances the swing leg.
# - grid 20 points per step: on 12 points the replay's feedback is 2–3 times the feedforward and
#   it falls after 2–3 s for all but isolated gain choices; on 20 the plan is close enough to
#   MuJoCo's dynamics that the feedback is about half the feedforward.
# - bounds: the effort optimum otherwise rolls the trunk to its bounds and swings the knee to
#   1.7 rad; the trunk's roll and pitch stay within ±0.05 rad, knees 0.2–1.2 rad, hip roll and yaw
#   within ±0.3 rad, the pelvis 0.65–0.78 m above the floor (legs straight at zero: 0.79 m).
# - objective velocity 3e-3 and Ipopt tol 1e-6: the replay is joint tracking without balance
#   feedback, so its trunk-orientation error amplifies plan differences far below the solver's
#   tolerance. With the velocity term (all rates, the base's angular rates included) at 3e-3 Ipopt
#   finds the same optimum (objective 357.864) from every perturbation below; at 1e-3 two close
#   optima (357.56 and 357.19) compete and round-off decides between them. tol 1e-6 pins the plan
#   down within the optimum, so the replays of perturbed solves stay close. Across 15
#   perturbations of the guess (1e-10) and of single masses and inertias (1e-12 relative) the
#   replay's orientation RMS stays within 0.019–0.035 rad (limit 0.05); with 1e-3 and tol 1e-4 it
#   spans 0.018–0.041, with 1e-2 or 3e-4 it exceeds 0.05 for some perturbations.
# - cop_margin 0.025: the centre of pressure stays 5 mm either side of the sole's centre line
#   (sole 0.06 m wide), leaving the sole's width to the replay's feedback.
# - replay gains per joint: stance joints must be stiffer than gravity's m g h ≈ 240 N·m/rad, so
#   hips and knees kp 800 (1000 falls); hip yaw is kept soft (kp 800 there falls);
#   the feet are light (ankle-roll inertia ~3e-4 kg·m²), so ankle kd stays small for a stable
#   2 kHz sampled PD, and ankle-roll kp 200 falls. The margin in the gains is narrow: this is
#   joint tracking without any balance feedback on an adult-size robot.
name: biped_walk
description: "Adult-size biped walk at 0.3 m/s, 0.5 s steps, single support, mirror-periodic"
model:
  urdf: ../models/biped/biped.urdf
  floating_base: true
  contacts:                          # sole centres, on the sole surface
    left_sole: {type: flat, size: [0.18, 0.06]}
    right_sole: {type: flat, size: [0.18, 0.06]}
bounds:
  positions:
    base_z: {min: 0.65, max: 0.78}
    base_yaw: {min: -0.2, max: 0.2}
    base_pitch: {min: -0.05, max: 0.05}
    base_roll: {min: -0.05, max: 0.05}
    left_hip_roll: {min: -0.3, max: 0.3}
    right_hip_roll: {min: -0.3, max: 0.3}
    left_hip_yaw: {min: -0.3, max: 0.3}
    right_hip_yaw: {min: -0.3, max: 0.3}
    left_knee: {min: 0.2, max: 1.2}
    right_knee: {min: 0.2, max: 1.2}
constraints:
  friction: 0.5                      # linearized pyramid, below the floor's mu = 1
  min_normal_force: 5.0
  cop_margin: 0.025
  torsional_friction: 0.0
  clearance: {height: 0.04, margin: 0.002}
  lateral_separation: {frames: [left_sole, right_sole], min: 0.15}   # soles 0.06 m wide
  touchdown: zero_velocity
phases:
  - name: step_left_stance
    duration: 0.5
    grid: {points: 20}
    contacts: [left_sole]
    initial: {positions: {base_x: 0.0}}
linkages:
  - {type: mirror, shift: {base_x: 0.15}}
objective: {effort: 1.0, velocity: 3.0e-3}
guess:
  base_height: 0.74
  sway: 0.03
  pose: {left_hip_pitch: -0.3, right_hip_pitch: -0.3, left_knee: 0.6, right_knee: 0.6,
         left_ankle_pitch: -0.3, right_ankle_pitch: -0.3, left_hip_roll: 0.0, right_hip_roll: 0.0}
solver:
  ipopt:
    tol: 1e-6
    constr_viol_tol: 1e-6
    mu_strategy: adaptive
    max_iter: 1000
replay:
  cycles: 6                                          # 12 steps
  timestep: 0.0005
  integrator: euler
  control_rate: 2000
  gains:
    kp: {left_hip_pitch: 800, left_hip_roll: 800, left_hip_yaw: 300, left_knee: 800,
         left_ankle_pitch: 400, left_ankle_roll: 300,
         right_hip_pitch: 800, right_hip_roll: 800, right_hip_yaw: 300, right_knee: 800,
         right_ankle_pitch: 400, right_ankle_roll: 300}
    kd: {left_hip_pitch: 8, left_hip_roll: 8, left_hip_yaw: 2, left_knee: 8,
         left_ankle_pitch: 2, left_ankle_roll: 0.25,
         right_hip_pitch: 8, right_hip_roll: 8, right_hip_yaw: 2, right_knee: 8,
         right_ankle_pitch: 2, right_ankle_roll: 0.25}
  fall_height: 0.4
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
  camera: {azimuth: 60, elevation: -10}   # distance: framed automatically
