# Named model "premises", the default (--param libra.model=premises, or no
# libra.model at all): the geometry study's choice by its rule
# (robots/libra/README.md, "The geometry study"). Of the sampled geometries
# that climb the plain ladder without rotation with a periodic gait and can be
# posed on every layout, it is the one nearest the first reconstruction
# (sample 99 of `make geometry-study`). Its layouts are tasks/*.yaml (the
# ladder's columns 22 in apart, rows every 6 in). robots/libra/README.md,
# "Every number", gives each number's source; "(was X)" below is the first
# reconstruction's value (models/reconstruction.yaml).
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
  circumradius: 0.095     # m, centroid to each hip (was 0.10)

links:                    # the same two links on every leg
  radius: 0.0064          # m, each link a capsule of this radius (was 0.01)
  link1: {length: 0.194, mass: 0.29, com: 0.5}   # hip to knee (was 0.16 m, 0.25 kg)
  link2: {length: 0.126, mass: 0.29, com: 0.5}   # knee to foot (was 0.16 m, 0.25 kg); 0.32 m in all, the paper's "32 cm limb"

peg:
  radius: 0.0112014       # m (0.441 in; was 0.25 in); a grasping foot sits at the peg's centre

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

# Legs 1, 2, 3 in this order; knee sides as the first reconstruction's
# (robots/libra/README.md, "Knee sides").
legs:
  - hip_direction: 145    # deg, upper left, body frame (was 150)
    hip_range: [-54, 56]  # q1, 110 deg, 1 deg off the outward radial direction (was [-55, 55])
    knee_bend: cw
    knee_range: [-120, -10]   # q2: 10..120 deg of bend, clockwise
    stowed: [0, -118]     # (q1, q2) a free leg tucks to (was [0, -120])
  - hip_direction: 35     # upper right (was 30)
    hip_range: [-56, 54]  # leg 1's mirror image
    knee_bend: ccw
    knee_range: [10, 120]
    stowed: [0, 118]
  - hip_direction: 270    # bottom
    hip_range: [-55, 55]
    knee_bend: ccw
    knee_range: [10, 120]
    stowed: [0, 118]
