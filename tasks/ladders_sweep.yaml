# An example sweep (tasks/README.md, "Sweep files"): the ladder and the
# modified ladder, the GA and the complete search, 25 seeds each: 100 runs.
#   ./amplan --sweep tasks/ladders_sweep.yaml --out ladders       # the cores of this machine
#   mpirun -n 8 --hostfile hosts ./amplan --sweep tasks/ladders_sweep.yaml --out ladders
# bfs takes no seed (it is deterministic): its 25 runs measure the spread of
# its time, and its other figures are the same on every seed.
sweep: ladders
robot: libra
jobs: 1
tasks: [ladder.yaml, modified_ladder.yaml]
seeds: {from: 1, to: 25}
planners: [ga, bfs]
