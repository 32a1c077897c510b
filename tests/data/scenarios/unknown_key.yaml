# bad input: 'gird' is not a key of a phase
model: {urdf: ../../../models/examples/slider.urdf}
phase:
  duration: {min: 0.5, max: 5.0}
  gird: {points: 11}
  initial: {positions: {slide: 0.0}, velocities: {slide: 0.0}}
  final: {positions: {slide: 1.0}, velocities: {slide: 0.0}}
objective: time
