#!/usr/bin/env python3
"""How often two darts' flights meet, as crosses of two fins rather than as discs.

A dart's flights are two fins across each other (a cross, dart.yaml body.flight_radius = half
the span). The engine cannot see a flight's roll (three markers on the dart's axis, thesis
Sect. 6.2), so a plan that took the flights as crosses would have to take the chance of meeting
over both rolls. This estimates that chance for two crosses seen along their axes, at the same
depth (the worst case: their fins overlap along the axis), with independent uniform rolls, as a
function of the distance between their centres; the disc model (model/dart_body.hpp) needs the
full span. Used for docs/benchmarks.md "Closed loop: turns".

    scripts/flight-cross-overlap.py [--radius MM] [--thickness MM] [--samples N] [--seed S]
"""

import argparse
import math
import random


def fins(cx, cy, roll, radius, thickness):
    """The two fins of a cross centred at (cx, cy), as segments widened by `thickness`/2."""
    out = []
    for k in range(2):
        a = roll + k * math.pi / 2
        dx, dy = radius * math.cos(a), radius * math.sin(a)
        out.append(((cx - dx, cy - dy), (cx + dx, cy + dy)))
    return out


def point_segment(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    t = max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / (ax * ax + ay * ay)))
    return math.hypot(p[0] - a[0] - t * ax, p[1] - a[1] - t * ay)


def segments_distance(p, q):
    """Distance between two segments in the plane (0 if they cross)."""
    def side(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    if side(q[0], q[1], p[0]) * side(q[0], q[1], p[1]) < 0 and \
            side(p[0], p[1], q[0]) * side(p[0], p[1], q[1]) < 0:
        return 0.0
    return min(point_segment(p[0], *q), point_segment(p[1], *q),
               point_segment(q[0], *p), point_segment(q[1], *p))


def chance(distance, radius, thickness, samples, rng):
    met = 0
    for _ in range(samples):
        a = fins(0.0, 0.0, rng.uniform(0, math.pi / 2), radius, thickness)
        b = fins(distance, 0.0, rng.uniform(0, math.pi / 2), radius, thickness)
        if any(segments_distance(f, g) <= thickness for f in a for g in b):
            met += 1
    return met / samples


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--radius", type=float, default=17.5, help="half the flights' span [mm]")
    ap.add_argument("--thickness", type=float, default=0.2, help="a fin's thickness [mm]")
    ap.add_argument("--samples", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=1)
    o = ap.parse_args()
    rng = random.Random(o.seed)
    print(f"two flight crosses of {2 * o.radius:g} mm span, fins {o.thickness:g} mm thick, "
          f"same depth, independent uniform rolls ({o.samples} samples each)")
    print("centre distance [mm]  chance they meet")
    one_percent = None
    d = 0.0
    while d <= 2 * o.radius + 1e-9:
        p = chance(d, o.radius, o.thickness, o.samples, rng)
        if d % 5 < 1e-9 or d >= 2 * o.radius - 5:
            print(f"{d:20.1f}  {100 * p:6.2f} %")
        if one_percent is None and p <= 0.01:
            one_percent = d
        d += 0.5
    print(f"1 % or less from {one_percent:g} mm (the disc model: {2 * o.radius:g} mm)")


if __name__ == "__main__":
    main()
