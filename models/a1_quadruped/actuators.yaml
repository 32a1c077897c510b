# Joint drives of the A1-class quadruped: one Unitree A1 joint motor (a planetary gear motor) at
# every joint (sources and estimates in README.md, "Drives").
types:
  a1_motor:
    gear: 9.1              # Unitree actuator SDK, queryGearRatio(MotorType::A1)
    rotor_inertia: 1.2e-4  # kg m^2, estimate: MuJoCo Menagerie's armature 0.01 / 9.1^2
    peak_torque: 33.5      # N m, the URDF's effort limit (unitree_ros)
    stall_torque: 33.5     # N m, as the peak torque
    no_load_speed: 21.0    # rad/s, the URDF's velocity limit (unitree_ros)
joints:
  "*": a1_motor
