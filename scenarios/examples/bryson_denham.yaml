# Bryson-Denham: minimise int u^2 dt over 1 s, v from 1 to -1 m/s, position back at 0, with the
# state bound q <= l = 1/9 m. Known optimum (l <= 1/6): int u^2 dt = 4 / (9 l) = 8.
name: bryson_denham
model:
  urdf: ../../models/examples/slider.urdf
phase:
  duration: 1.0
  grid: {points: 61, scheme: hermite_simpson}
  initial:
    positions: {slide: 0.0}
    velocities: {slide: 1.0}
  final:
    positions: {slide: 0.0}
    velocities: {slide: -1.0}
  bounds:
    positions: {slide: {max: 0.1111111111111111}}   # the state bound l = 1/9 m
    controls: {slide: {min: -100, max: 100}}         # effort limit lifted: u is unconstrained
objective: effort
solver:
  ipopt: {tol: 1.0e-9}
