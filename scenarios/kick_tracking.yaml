# Forward-dynamics tracking of a kick (Stelzer & von Stryk, Section IV-A): find the muscle
# excitations whose motion follows a measured hip and knee trajectory with least deviation plus a
# small effort,  J = weight * int sum_j (q_j - r_j(t))^2 dt + effort_weight * int u'u dt.
# The reference models/kick_leg/reference_kick.csv is SYNTHETIC (see its header).
name: kick_tracking
description: muscle excitations that reproduce a (synthetic) measured kick
model:
  urdf: ../models/kick_leg/leg.urdf
  muscles: ../models/kick_leg/muscles.yaml
phase:
  name: swing
  duration: 0.40                   # replaced by the reference's time span (tracking.duration)
  grid: {points: 41, scheme: hermite_simpson}
  initial:                         # the reference's start, at rest
    positions: {hip: -0.35, knee: 1.6}
    velocities: {hip: 0.0, knee: 0.0}
    calcium: {min: 0.0, max: 1.0}  # free: the muscles may already hold the backswing posture
objective: tracking
tracking:
  reference: ../models/kick_leg/reference_kick.csv
  duration: reference
  weight: 100.0                    # on int (q - r)^2 dt [rad^2 s]
  effort_weight: 0.01              # on int u'u dt
guess:
  controls: 0.2
solver:
  # 51 iterations; 103 with Ipopt's default multiplier step; limited-memory BFGS needs 360-440
  hessian: jacobian_differences
  ipopt: {tol: 1.0e-6, alpha_for_y: min-dual-infeas}  # tol: same RMS to 4 digits as 1e-8
