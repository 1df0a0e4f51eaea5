#!/usr/bin/env python3
"""Best-first search over single-leg re-grips on the kinematic sketch: from a stance,
a sequence of re-grips (with the body moves between them) that brings the body
within 0.5 in of a target point. Blind to torque, power and stability; it
minimises nothing but its own heuristic (the body's and the held pegs' distance
to the target, plus half a point per re-grip).

    regrip_search.py X,Y,THETA L1,L2,L3 GX,GY [MAX_EXPANSIONS]

prints the module list (one re-grip per line, then the final body moves).
"""
import heapq, math, sys
import sketch as sk


def search(pose, legs, goal, limit):
    def h(p, l):
        return math.hypot(p[0] - goal[0], p[1] - goal[1]) + sum(abs(sk.P[v][0] - goal[0]) for v in l.values()) / 6
    key = lambda p, l: (tuple(sorted(l.items())), sk.component(l, p)[0])
    seen = {key(pose, legs): None}; heap = [(h(pose, legs), 0, 0, pose, legs)]; n = tie = 0
    while heap and n < limit:
        _, g, _, p, l = heapq.heappop(heap); n += 1
        fin = sk.body_path(p, l, goal)
        if fin is not None:
            out = [fin]; k = key(p, l)
            while seen[k]:
                k, mods = seen[k]; out.append(mods)
            return out[::-1]
        for leg, old, pid, p2, l2, mods in sk.moves(p, l):
            k2 = key(p2, l2)
            if k2 not in seen:
                seen[k2] = (key(p, l), mods); tie += 1
                heapq.heappush(heap, (h(p2, l2) + 0.5 * (g + 1), g + 1, tie, p2, l2))
        print('expanded', n, file=sys.stderr, flush=True)
    return None


if __name__ == '__main__':
    pose = tuple(int(v) for v in sys.argv[1].split(','))
    legs = dict(zip((1, 2, 3), (int(v) for v in sys.argv[2].split(','))))
    goal = tuple(float(v) for v in sys.argv[3].split(','))
    r = search(pose, legs, goal, int(sys.argv[4]) if len(sys.argv) > 4 else 400)
    if r is None:
        sys.exit('no sequence of re-grips found')
    for mods in r:
        print(' '.join(mods))
