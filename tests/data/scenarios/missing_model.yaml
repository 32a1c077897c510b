# bad input: the URDF does not exist
model: {urdf: ../../../models/examples/no_such_robot.urdf}
phase:
  duration: 1.0
objective: effort
