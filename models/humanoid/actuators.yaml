# Joint drives of the OP3-class humanoid: a ROBOTIS Dynamixel XM430-W350 servo at every joint
# (sources and estimates in README.md, "Drives").
types:
  xm430_w350:
    gear: 353.5            # ROBOTIS e-Manual, XM430-W350
    rotor_inertia: 9.0e-8  # kg m^2, estimate: a 17 mm coreless motor (not published)
    peak_torque: 4.1       # N m, stall torque at 12 V (e-Manual)
    stall_torque: 4.1      # N m at 12 V (e-Manual)
    no_load_speed: 4.82    # rad/s: 46 rev/min at 12 V (e-Manual)
joints:
  "*": xm430_w350
