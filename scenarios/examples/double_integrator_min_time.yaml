# Minimum-time double integrator: a 1 kg slider with |u| <= 1 N (the URDF's effort limit) moves
# from rest at 0 to rest at 1 m. Bang-bang optimum: t* = 2 sqrt(d / a) = 2 s.
name: double_integrator_min_time
model:
  urdf: ../../models/examples/slider.urdf
phase:
  duration: {min: 0.5, max: 5.0, guess: 1.5}
  grid: {points: 41, scheme: hermite_simpson}
  initial:
    positions: {slide: 0.0}
    velocities: {slide: 0.0}
  final:
    positions: {slide: 1.0}
    velocities: {slide: 0.0}
objective: time
solver:
  ipopt: {tol: 1.0e-9}
