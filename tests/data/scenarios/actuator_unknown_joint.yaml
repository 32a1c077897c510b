# bad input: a drive for a joint the kick leg does not have
model:
  urdf: ../../../models/kick_leg/leg.urdf
  actuators:
    types: {servo: {gear: 100, rotor_inertia: 1.0e-6}}
    joints: {hip: servo, elbow: servo}
phase:
  duration: 0.5
  grid: {points: 5}
objective: effort
