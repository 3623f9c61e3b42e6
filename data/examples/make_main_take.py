#!/usr/bin/env python3
"""Writes main.smd.json, the bundled default doodle: one prop played for about 7 s at 90 Hz.

The story: the character stands still, walks forward with the side-to-side sway of a hand-held
figurine, jumps forward, lands, turns a quarter to its left, walks again and stops. Positions are in
metres (world +Y up), the prop frame is +X left, +Y up, +Z front (DESIGN section 3). A little
deterministic noise stands in for the tracker's jitter. Only the standard library is used, so the
file can be regenerated anywhere: python3 make_main_take.py > main.smd.json
"""
import json
import math
import random

RATE = 90.0
rng = random.Random(20191)


def quat_y(angle):
    """Unit quaternion (w, x, y, z) of a rotation by `angle` about +Y."""
    return (math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0)


def smoothstep(u):
    u = min(max(u, 0.0), 1.0)
    return u * u * (3 - 2 * u)


# Phases: (name, duration in s). Each phase function maps local time to (dx_forward, dy, dx_side, yaw).
PHASES = [("still", 0.6), ("walk", 2.4), ("jump", 0.8), ("still", 0.5), ("turn", 0.8),
          ("walk", 1.8), ("still", 0.6)]


def main():
    rows = []
    pos = [0.0, 1.0, 0.0]   # x, y, z in the world
    yaw = 0.0               # heading: prop +Z is world +Z when yaw = 0
    t = 0.0
    step = 1.0 / RATE
    for name, duration in PHASES:
        n = int(round(duration * RATE))
        start = list(pos)
        start_yaw = yaw
        for k in range(n):
            u = (k + 1) / n
            forward, up, side, turn = 0.0, 0.0, 0.0, 0.0
            if name == "walk":
                forward = 0.12 * duration * u             # 12 cm/s on the table
                side = 0.015 * math.sin(2 * math.pi * 1.6 * duration * u)  # sway, 1.6 steps/s
            elif name == "jump":
                forward = 0.18 * smoothstep(u)
                up = 0.12 * 4 * u * (1 - u)                # parabola, 12 cm high
            elif name == "turn":
                turn = (math.pi / 2) * smoothstep(u)
            heading = start_yaw + turn
            fx, fz = math.sin(start_yaw), math.cos(start_yaw)   # prop front in the world
            lx, lz = math.cos(start_yaw), -math.sin(start_yaw)  # prop left in the world
            pos = [start[0] + forward * fx + side * lx,
                   start[1] + up,
                   start[2] + forward * fz + side * lz]
            yaw = heading
            noise = [rng.gauss(0.0, 0.0004) for _ in range(3)]
            q = quat_y(yaw + rng.gauss(0.0, 0.002))
            rows.append([round(t, 6)] + [round(p + e, 6) for p, e in zip(pos, noise)] +
                        [round(c, 6) for c in q])
            t += step
    take = {"format": "smd-take/1", "rate_hz": RATE, "units": "m", "device": "synthetic",
            "tracks": [{"id": "hero", "character": "mannequin", "samples": rows}]}
    head = json.dumps({k: v for k, v in take.items() if k != "tracks"})[:-1]
    lines = [head + ', "tracks": [', '  {"id": "hero", "character": "mannequin", "samples": [']
    lines += ["    " + json.dumps(r) + ("," if i + 1 < len(rows) else "") for i, r in enumerate(rows)]
    lines += ["  ]}", "]}"]
    print("\n".join(lines))


if __name__ == "__main__":
    main()
