# The kick of scenarios/kick.yaml (fewer grid points) with explicit replay settings and
# thresholds that no replay can meet: `colloco replay` must exit 1 and say which check failed.
name: kick_strict
model:
  urdf: ../../../models/kick_leg/leg.urdf
  muscles: ../../../models/kick_leg/muscles.yaml
phase:
  name: swing
  duration: {min: 0.02, max: 1.0, guess: 0.2}
  grid: {points: 20, scheme: hermite_simpson}
  initial:
    positions: {hip: -0.35, knee: 1.6}
    velocities: {hip: 0.0, knee: 0.0}
    calcium: 0.05
  final:
    positions: {hip: 0.5, knee: 0.3}
    velocities: {hip: 0.0}
objective: time
guess:
  controls: 0.3
replay:
  timestep: 0.0005
  integrator: rk4
  control_rate: 1000
  gains: {frequency: 30, damping_ratio: 1}
  muscles: in_loop
validation:
  joint_rms_rad: {max: 1.0e-12}
  fell: {equals: false}
