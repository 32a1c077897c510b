# bad input: min > max
model: {urdf: ../../../models/examples/slider.urdf}
phase:
  duration: {min: 0.5, max: 5.0}
  initial: {positions: {slide: 0.0}, velocities: {slide: 0.0}}
  final: {positions: {slide: {min: 2.0, max: 1.0}}, velocities: {slide: 0.0}}
objective: time
