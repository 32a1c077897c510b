# bad input: the URDF has a planar joint, which colloco does not support
model: {urdf: ../bad_urdf/planar_joint.urdf}
phase:
  duration: 1.0
objective: effort
