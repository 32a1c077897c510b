# bad input: a gear ratio must be > 0, and a torque-speed line needs both of its ends
model:
  urdf: ../../../models/kick_leg/leg.urdf
  actuators:
    types: {servo: {gear: -3, stall_torque: 2}}
    joints: {"*": servo}
phase:
  duration: 0.5
  grid: {points: 5}
objective: effort
