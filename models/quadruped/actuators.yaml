# Joint drives of the ERS-210-class quadruped: one geared DC motor per joint (sources and
# estimates in README.md, "Drives").
types:
  leg_drive:
    gear: 200.0            # estimate
    rotor_inertia: 5.0e-8  # kg m^2, estimate: a 10 mm coreless motor
    peak_torque: 1.5       # N m, the URDF's effort limit
    stall_torque: 1.5      # N m, estimate
    no_load_speed: 6.0     # rad/s at the joint, estimate
joints:
  "*": leg_drive
