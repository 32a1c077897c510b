# bad input: a rolling contact sphere without a radius
model:
  urdf: ../../../models/quadruped/quadruped.urdf
  floating_base: true
  contacts:
    fl_foot: {type: point, radius: 0.0, rolling: true}
phases:
  - {name: stance, duration: 0.25, grid: {points: 5}, contacts: [fl_foot]}
objective: effort
