# bad input: grid points must be an integer
model: {urdf: ../../../models/examples/slider.urdf}
phase:
  duration: {min: 0.5, max: 5.0}
  grid: {points: many}
  initial: {positions: {slide: 0.0}, velocities: {slide: 0.0}}
  final: {positions: {slide: 1.0}, velocities: {slide: 0.0}}
objective: time
