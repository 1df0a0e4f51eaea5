# A robot-model style file with its own units (read through am_tree.load).
units: {length: mm, mass: g}
arm: 100
mass: 250
angle: 180
