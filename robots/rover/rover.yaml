# The sampling rover: every number of the model, read by the robot plugin at
# load time (robots/rover/rover_model.c). README.md beside this file says
# where each number comes from and why.
#
# Frames: the world is a vertical cut through the terrain, x forward, y up,
# gravity along -y. The body frame has its origin at the midpoint of the two
# wheel centres and its x axis from the rear wheel centre to the front one.
# Arm angles: q1 = angle(link 1) - body theta, q2 = angle(link 2) - angle(link 1),
# counter-clockwise positive.
units: {length: m, angle: deg, torque: N*m, mass: kg, force: N}

gravity: 3.71                 # m/s^2 (Mars), along -y; always SI

chassis: {length: 0.70, height: 0.20, clearance: 0.06, mass: 22}
wheels: {radius: 0.12, base: 0.50, mass: 1.5}    # two wheels, base = centre to centre

arm:
  shoulder: [0.32, 0.30]      # body frame: the front top corner of the chassis
  radius: 0.02                # each link is a capsule of this radius
  link1: {length: 0.45, mass: 2.0, com: 0.5, range: [-100, 175], torque_limit: 14}
  link2: {length: 0.40, mass: 1.2, com: 0.5, range: [-170, -5], torque_limit: 8}
  stowed: [172, -165]         # (q1, q2): folded over the chassis
  motor: {torque_constant: 0.05, gear_ratio: 100, winding_resistance: 1.0}

stability:
  tip_margin: 0.03            # m: the centre of mass stays this far inside the wheel contacts

power:                        # W, m/s, plain numbers (no unit conversion)
  limit: 40                   # the most the power system delivers
  idle: 8                     # avionics, always drawn
  drive_speed: 0.2            # m/s while driving a step
  drive_efficiency: 0.5       # wheel power / electrical power
  rolling_resistance: 0.06    # rolling force / normal force
  gripper: 6                  # drawn while the gripper closes on a sample
