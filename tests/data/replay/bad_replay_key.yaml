# A replay map with an unknown key: a clear error naming the file, line and key, exit 2.
name: bad_replay_key
model:
  urdf: ../../../models/kick_leg/leg.urdf
  muscles: ../../../models/kick_leg/muscles.yaml
phase:
  duration: {min: 0.02, max: 1.0, guess: 0.2}
  grid: {points: 10}
  initial:
    positions: {hip: -0.35, knee: 1.6}
    velocities: {hip: 0.0, knee: 0.0}
    calcium: 0.05
  final:
    positions: {hip: 0.5, knee: 0.3}
objective: time
replay:
  control_rat: 1000
