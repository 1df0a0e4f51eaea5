units: {mass: stone}
mass: 1
