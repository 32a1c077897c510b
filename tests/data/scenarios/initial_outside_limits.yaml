# bad input: the slider's position limits are [-10, 10] m
model: {urdf: ../../../models/examples/slider.urdf}
phase:
  duration: {min: 0.5, max: 5.0}
  initial: {positions: {slide: 12.0}, velocities: {slide: 0.0}}
  final: {positions: {slide: 1.0}, velocities: {slide: 0.0}}
objective: time
