# a solver failure: three iterations are not enough (exit 3, last iterate saved)
model: {urdf: ../../../models/examples/slider.urdf}
phase:
  duration: {min: 0.5, max: 5.0, guess: 1.0}
  grid: {points: 21}
  initial: {positions: {slide: 0.0}, velocities: {slide: 0.0}}
  final: {positions: {slide: 1.0}, velocities: {slide: 0.0}}
objective: time
solver:
  ipopt: {max_iter: 3}
