# Named model "reconstruction" (--param libra.model=reconstruction): the first
# reconstruction of LIBRA, the default until the geometry study chose
# "premises" (robots/libra/README.md, "Named models"). Its layouts are
# tasks/reconstruction/*.yaml (the ladder's columns 20 in apart).
# robots/libra/README.md, "Every number", gives each number's source
# (paper / reconstructed / assumed) and why.
#
# Frames and angles (robots/libra/README.md, "Conventions"): the world is a vertical pegboard,
# x to the right, y up, gravity along -y. The body frame has its origin at the
# body's centroid. For leg i with hip direction phi_i:
#   q1 = angle(link 1) - (body theta + phi_i)     (0: link 1 points radially out)
#   q2 = angle(link 2) - angle(link 1)            (0: the leg is straight)
# counter-clockwise positive, wrapped to (-180, 180].
units: {length: m, angle: deg, torque: N*m, mass: kg, force: N}

gravity: 9.81             # m/s^2, along -y (no unit conversion: always SI)
total_weight: 40          # N, the whole robot (paper); the body gets what the links leave

body:
  circumradius: 0.10      # m, centroid to each hip (equilateral triangle, hips at its vertices)

links:                    # the same two links on every leg
  radius: 0.01            # m, each link is a capsule of this radius around its axis
  link1: {length: 0.16, mass: 0.25, com: 0.5}   # hip to knee; com = fraction of the length from the hip
  link2: {length: 0.16, mass: 0.25, com: 0.5}   # knee to foot; com = fraction from the knee

peg:
  radius: 0.00635         # m (0.25 in); a grasping foot sits at the peg's centre

actuators:                # one motor + gearbox type per joint, the same on every leg
  hip:
    torque_limit: 21.18       # N*m at the joint: 3000 oz-in saturation (paper)
    torque_constant: 0.03     # N*m/A, motor (reconstructed)
    gear_ratio: 200           # joint torque / motor torque (reconstructed)
    winding_resistance: 2.0   # ohm (reconstructed)
  knee:
    torque_limit: 21.18
    torque_constant: 0.03
    gear_ratio: 200
    winding_resistance: 2.0

# Legs 1, 2, 3 in this order. The knee bends to one side only ("knee_bend":
# ccw means q2 > 0, cw means q2 < 0); knee_range is written in the q2
# convention and must lie on that side. Legs 1 and 2 are mirror images about
# the body's vertical axis (so their bend sides are opposite and their
# ranges mirrored); leg 3 sits on the axis, where no one-sided knee can be
# symmetric, so its side is a free choice (ccw).
legs:
  - hip_direction: 150    # deg, upper left, body frame
    hip_range: [-55, 55]  # q1, 110 deg centred on the outward radial direction
    knee_bend: cw
    knee_range: [-120, -10]   # q2: 10..120 deg of bend, clockwise
    stowed: [0, -120]     # (q1, q2) a free leg tucks to
  - hip_direction: 30     # upper right
    hip_range: [-55, 55]
    knee_bend: ccw
    knee_range: [10, 120]
    stowed: [0, 120]
  - hip_direction: 270    # bottom
    hip_range: [-55, 55]
    knee_bend: ccw
    knee_range: [10, 120]
    stowed: [0, 120]
