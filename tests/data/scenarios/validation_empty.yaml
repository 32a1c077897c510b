# bad input: a validation that lists no checks would always pass
model:
  urdf: ../../../models/kick_leg/leg.urdf
phase:
  duration: 0.5
  grid: {points: 5}
objective: effort
validation: {}
