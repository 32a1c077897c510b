# bad input: not valid YAML (unclosed flow map)
model: {urdf: ../../../models/examples/slider.urdf
phase:
  duration: 1.0
objective: effort
