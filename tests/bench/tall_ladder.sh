#!/bin/sh
# Write tasks/ladder.yaml made K times taller to stdout: the same two columns
# 22 in apart, rows every 6 in from y = 0 to 48*K in (2*(8K+1) pegs, ids 1..,
# odd left, even right, bottom up), the same start, the goal 24*K in above it
# (K times the ladder's climb). tasks/ladder_k2.yaml, _k4 and _k8 are its
# output for K = 2, 4, 8 (tasks/README.md); the planner comparison of
# `make bench` (tests/bench/planners.sh) plans them.
set -eu
k=${1:?usage: tall_ladder.sh K}
rows=$((8 * k + 1))
goal=$((7 + 24 * k))
cat <<HEAD
# tasks/ladder.yaml made $k times taller, written by tests/bench/tall_ladder.sh $k:
# $rows rows of two pegs, the goal $((24 * k)) in above the start.
task: ladder_k$k
description: Climb a two-column ladder of pegs $k times as tall
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
HEAD
i=0
while [ "$i" -lt "$rows" ]; do
    y=$((6 * i))
    echo "    - {id: $((2 * i + 1)), at: [-11, $y]}"
    echo "    - {id: $((2 * i + 2)), at: [11, $y]}"
    i=$((i + 1))
done
cat <<TAIL
start:
  body: {at: [0, 7], theta: 0}
  legs: {1: 7, 2: 8, 3: 2}
goal:
  body: {at: [0, $goal], tolerance: 1}
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 3000
planner: {name: ga, seed: 1}
fitness: {name: weighted}
TAIL
