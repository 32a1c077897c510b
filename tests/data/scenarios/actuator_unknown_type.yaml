# bad input: the joints name a drive type that types does not define
model:
  urdf: ../../../models/kick_leg/leg.urdf
  actuators:
    types: {servo: {gear: 100}}
    joints: {"*": servo2}
phase:
  duration: 0.5
  grid: {points: 5}
objective: effort
