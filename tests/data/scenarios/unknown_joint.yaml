# bad input: the slider has no joint 'elbow'
model: {urdf: ../../../models/examples/slider.urdf}
phase:
  duration: {min: 0.5, max: 5.0}
  initial: {positions: {elbow: 0.0}, velocities: {slide: 0.0}}
  final: {positions: {slide: 1.0}, velocities: {slide: 0.0}}
objective: time
