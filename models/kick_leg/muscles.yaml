# Five muscle groups of the kicking leg (see README.md for the source of every number).
# Joint coordinates: hip flexion positive, knee flexion positive (0 = straight), in radians.
# sign: +1 when the muscle drives the coordinate positive. reference: the coordinate at which the
# fibres are at their optimal length. Knee arms of rectus femoris and vasti follow
# r(q) = arm_max cos(s (q - at_max)), largest at an internal knee angle of 165 deg (q = 0.2618)
# and smallest at 45 deg (q = 2.3562).
activation: {b1: 7, b2: 7, b3: 1}
tension_length: {c1: 0.017, c2: 0.015}
muscles:
  hip_flexors:
    max_isometric_force: 2000
    optimal_fibre_length: 0.11
    max_contraction_velocity: -1.32
    force_velocity: {c3: 0.5, c4: 0.05}
    fibre_fraction: 0.5
    moment_arms:
      hip: {arm: 0.08, sign: 1, reference: 0.2}
    path:   # drawn only: origin, via point, insertion
      - {frame: pelvis, point: [0.09, 0.04, 0.12]}
      - {frame: pelvis, point: [0.09, 0.04, -0.01]}
      - {frame: thigh, point: [0.08, 0.03, -0.07]}
  glutei:
    max_isometric_force: 1500
    optimal_fibre_length: 0.11
    max_contraction_velocity: -1.32
    force_velocity: {c3: 0.5, c4: 0.05}
    fibre_fraction: 0.5
    moment_arms:
      hip: {arm: 0.08, sign: -1, reference: 0.6}
    path:   # drawn only: origin, via point, insertion
      - {frame: pelvis, point: [-0.09, 0.06, 0.09]}
      - {frame: pelvis, point: [-0.09, 0.07, -0.02]}
      - {frame: thigh, point: [-0.08, 0.05, -0.12]}
  hamstrings:
    max_isometric_force: 3000
    optimal_fibre_length: 0.10
    max_contraction_velocity: -1.2
    force_velocity: {c3: 0.5, c4: 0.05}
    fibre_fraction: 0.5
    moment_arms:
      hip: {arm: 0.08, sign: -1, reference: 0.6}
      knee: {arm: 0.05, sign: 1, reference: 0.6}
    path:   # drawn only: origin, via point, insertion
      - {frame: pelvis, point: [-0.09, 0.02, -0.02]}
      - {frame: thigh, point: [-0.085, 0.0, -0.38]}
      - {frame: shank, point: [-0.06, 0.0, -0.07]}
  rectus_femoris:
    max_isometric_force: 1200
    optimal_fibre_length: 0.08
    max_contraction_velocity: -0.96
    force_velocity: {c3: 0.5, c4: 0.05}
    fibre_fraction: 0.5
    moment_arms:
      hip: {arm: 0.08, sign: 1, reference: 0.2}
      knee: {arm_max: 0.06, arm_min: 0.04, at_max: 0.2618, at_min: 2.3562, sign: -1, reference: 0.8}
    path:   # drawn only: origin, via point, insertion
      - {frame: pelvis, point: [0.09, -0.02, 0.03]}
      - {frame: thigh, point: [0.085, 0.0, -0.41]}
      - {frame: shank, point: [0.06, 0.0, -0.07]}
  vasti:
    max_isometric_force: 6000
    optimal_fibre_length: 0.08
    max_contraction_velocity: -0.96
    force_velocity: {c3: 0.5, c4: 0.05}
    fibre_fraction: 0.5
    moment_arms:
      knee: {arm_max: 0.06, arm_min: 0.04, at_max: 0.2618, at_min: 2.3562, sign: -1, reference: 0.8}
    path:   # drawn only: origin, via point, insertion
      - {frame: thigh, point: [0.08, -0.04, -0.12]}
      - {frame: thigh, point: [0.085, -0.02, -0.41]}
      - {frame: shank, point: [0.06, -0.02, -0.07]}
# Soft joint-limit moments k1 e^{-k2 (q - lower)} - k3 e^{-k4 (upper - q)} and damping.
passive_torques:
  hip: {k1: 2.0, k2: 5.0, lower: -0.5, k3: 2.0, k4: 5.0, upper: 1.9, damping: 1.0}
  knee: {k1: 3.0, k2: 10.0, lower: 0.05, k3: 3.0, k4: 5.0, upper: 2.3, damping: 0.5}
