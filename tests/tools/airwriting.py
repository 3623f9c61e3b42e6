#!/usr/bin/python3
"""Mid-air letters drawn by simulated people, as fingertip positions only (identity orientation):
the shape of public air-writing and mid-air gesture sets, for few-shot tests of smd-learn.

Each of the 26 capital letters is one stroke (retracing where a pen would lift). A person has a
letter size (0.12-0.45 m), aspect, slant, roll of the writing plane, yaw and pitch of the plane
towards the body, a peak speed (0.35-1.1 m/s), a corner rounding and a sampling rate (60, 90 or
120 Hz). Each performance wobbles the letter's vertices (3 % of its size), its size (8 %) and
speed (10 %); speed follows the two-thirds power law of human drawing (v ~ curvature^(-1/3)),
ramps up and down at the ends, and the fingertip has depth drift, 8-12 Hz tremor (0.5 mm) and
tracker noise. Rest before and after each letter: --lead seconds at most (0 = none).

    airwriting.py OUT --people N --seed S [--noise M] [--lead S] [--transform rigid|small|large]

writes OUT/<letter>/person_NN.smd.json. --transform moves every take alike: a rigid motion
(rotation of positions and orientations, and a translation), or a scale by 0.25 or 4.
"""
import json, math, os, sys
import numpy as np

def arc(cx, cy, r, a0, a1, n=12, ry=None):
    ry = r if ry is None else ry
    return [(cx + r*math.cos(a), cy + ry*math.sin(a)) for a in np.linspace(a0, a1, n)]

P = math.pi
L = {
 'A': [(0,0),(0.5,1),(1,0)],
 'B': [(0,0),(0,1)] + arc(0.0,0.75,0.6,P/2,-P/2,10,0.25)[1:] + arc(0.0,0.25,0.7,P/2,-P/2,10,0.25)[1:],
 'C': arc(0.5,0.5,0.5,0.3*P,1.75*P,16),
 'D': [(0,0),(0,1)] + arc(0,0.5,0.9,P/2,-P/2,14,0.5)[1:],
 'E': [(1,1),(0,1),(0,0.5),(0.7,0.5),(0,0.5),(0,0),(1,0)],
 'F': [(1,1),(0,1),(0,0.5),(0.7,0.5),(0,0.5),(0,0)],
 'G': arc(0.5,0.5,0.5,0.3*P,2.0*P,16) + [(0.5,0.5)],
 'H': [(0,1),(0,0),(0,0.5),(1,0.5),(1,1),(1,0)],
 'I': [(0.5,1),(0.5,0)],
 'J': [(1,1),(1,0.35)] + arc(0.6,0.35,0.4,0,-P,10,0.35)[1:],
 'K': [(0,1),(0,0),(0,0.5),(1,1),(0,0.5),(1,0)],
 'L': [(0,1),(0,0),(0.8,0)],
 'M': [(0,0),(0,1),(0.5,0.4),(1,1),(1,0)],
 'N': [(0,0),(0,1),(1,0),(1,1)],
 'O': arc(0.5,0.5,0.5,P/2,P/2+2*P,20),
 'P': [(0,0),(0,1)] + arc(0,0.75,0.7,P/2,-P/2,10,0.25)[1:],
 'Q': arc(0.5,0.5,0.5,P/2,P/2+2*P,20) + [(0.6,0.4),(1.05,-0.05)],
 'R': [(0,0),(0,1)] + arc(0,0.75,0.7,P/2,-P/2,10,0.25)[1:] + [(0.8,0)],
 'S': arc(0.5,0.75,0.45,0.1*P,1.5*P,10,0.25) + arc(0.5,0.25,0.45,P/2,-P*0.9,10,0.25)[1:],
 'T': [(0,1),(1,1),(0.5,1),(0.5,0)],
 'U': [(0,1),(0,0.4)] + arc(0.5,0.4,0.5,P,2*P,10,0.4)[1:] + [(1,1)],
 'V': [(0,1),(0.5,0),(1,1)],
 'W': [(0,1),(0.25,0),(0.5,0.6),(0.75,0),(1,1)],
 'X': [(0,1),(1,0),(1,1),(0,0)],
 'Y': [(0,1),(0.5,0.5),(1,1),(0.5,0.5),(0.5,0)],
 'Z': [(0,1),(1,1),(0,0),(1,0)],
}

def resample_poly(pts, step):
    pts = np.asarray(pts, float)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    n = max(2, int(s[-1] / step) + 1)
    u = np.linspace(0, s[-1], n)
    return np.stack([np.interp(u, s, pts[:, k]) for k in range(pts.shape[1])], 1)

def smooth(pts, w):
    if w < 1: return pts
    out = pts.copy()
    for _ in range(w):
        out[1:-1] = 0.25*out[:-2] + 0.5*out[1:-1] + 0.25*out[2:]
    return out

def rot(axis, a):
    axis = np.asarray(axis, float); axis /= np.linalg.norm(axis)
    K = np.array([[0,-axis[2],axis[1]],[axis[2],0,-axis[0]],[-axis[1],axis[0],0]])
    return np.eye(3) + math.sin(a)*K + (1-math.cos(a))*K@K

def perform(letter, rng, person):
    size, aspect, slant, roll, yaw, pitch, vmax, sm, rate = person
    pts = np.asarray(L[letter], float) - 0.5
    pts[:, 0] *= aspect
    pts[:, 0] += slant * pts[:, 1]
    # per-performance wobble of each vertex
    pts = pts + rng.normal(0, 0.03, pts.shape)
    s = size * (1 + rng.normal(0, 0.08))
    pts3 = np.c_[pts * s, np.zeros(len(pts))]
    path = resample_poly(pts3, 0.002)
    path = smooth(path, sm)
    # curvature for the 2/3 power law
    d1 = np.gradient(path, axis=0); d2 = np.gradient(d1, axis=0)
    ds = np.linalg.norm(d1, axis=1) + 1e-12
    kappa = np.linalg.norm(np.cross(d1, d2), axis=1) / ds**3
    kappa = np.convolve(kappa, np.ones(9)/9, 'same')
    v = vmax * (1 + rng.normal(0, 0.1)) * np.clip((1.0/size / (kappa + 1e-9))**(1/3) * 0.6, 0.12, 1.0)
    # ramp at start and end
    n = len(path)
    ramp = np.minimum(1, np.minimum(np.arange(n), np.arange(n)[::-1]) / max(1, 0.08*n)) ** 0.7
    v = np.maximum(v * np.maximum(ramp, 0.05), 0.02)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    t = np.concatenate([[0], np.cumsum(seg / (0.5*(v[1:]+v[:-1])))])
    dur = t[-1]
    # depth wobble, plane orientation, placement
    R = rot([0,1,0], yaw + rng.normal(0, 0.05)) @ rot([1,0,0], pitch) @ rot([0,0,1], roll + rng.normal(0, 0.05))
    lead, tail = rng.uniform(min(0.2, LEAD), LEAD), rng.uniform(min(0.2, LEAD), LEAD)
    ts = np.arange(0, lead + dur + tail, 1.0 / rate)
    tt = np.clip(ts - lead, 0, dur)
    p = np.stack([np.interp(tt, t, path[:, k]) for k in range(3)], 1)
    p[:, 2] += 0.02 * s / 0.3 * np.sin(2*P*tt/dur*rng.uniform(0.5, 1.5) + rng.uniform(0, 6))
    p = p @ R.T + np.array([0.1, 1.3, 0.4]) + rng.normal(0, 0.02, 3)
    f = rng.uniform(8, 12)
    p += 0.0005 * np.stack([np.sin(2*P*f*ts + rng.uniform(0, 6)) for _ in range(3)], 1)
    p += rng.normal(0, NOISE, p.shape)
    q = np.tile([1.0, 0.0, 0.0, 0.0], (len(ts), 1))
    return ts, p, q

def quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b.T
    return np.stack([w1*w2 - x1*x2 - y1*y2 - z1*z2, w1*x2 + x1*w2 + y1*z2 - z1*y2,
                     w1*y2 - x1*z2 + y1*w2 + z1*x2, w1*z2 + x1*y2 - y1*x2 + z1*w2], 1)

def take(ts, p, q, rate):
    rows = [[round(float(t), 6)] + [round(float(c), 6) for c in pos] + [round(float(c), 7) for c in rot]
            for t, pos, rot in zip(ts, p, q)]
    return {"format": "smd-take/1", "rate_hz": float(rate), "units": "m", "device": "synthetic-airwriting",
            "tracks": [{"id": "finger", "samples": rows}]}

def main():
    global NOISE, LEAD
    import argparse
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--people", type=int, default=14)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--noise", type=float, default=0.0015, help="tracker noise, m per sample")
    ap.add_argument("--lead", type=float, default=0.05, help="longest rest before and after, s")
    ap.add_argument("--transform", choices=["none", "rigid", "small", "large"], default="none")
    a = ap.parse_args()
    NOISE, LEAD = a.noise, a.lead
    rng = np.random.default_rng(a.seed)
    persons = []
    for i in range(a.people):
        persons.append((rng.uniform(0.12, 0.45), rng.uniform(0.75, 1.25), rng.uniform(-0.25, 0.25),
                        rng.normal(0, 0.15), rng.normal(0, 0.35), rng.normal(0, 0.2),
                        rng.uniform(0.35, 1.1), int(rng.integers(2, 30)), float(rng.choice([60, 90, 120]))))
    axis = np.array([0.3, -0.8, 0.5]) / np.linalg.norm([0.3, -0.8, 0.5])
    angle = 2.1
    R = rot(axis, angle)
    qR = np.array([math.cos(angle / 2), *(math.sin(angle / 2) * axis)])
    for letter in L:
        os.makedirs(os.path.join(a.out, letter), exist_ok=True)
        for i, person in enumerate(persons):
            ts, p, q = perform(letter, rng, person)
            if a.transform == "rigid":
                p, q = p @ R.T + np.array([2.0, -1.0, 0.5]), quat_mul(qR, q)
            elif a.transform in ("small", "large"):
                p = p * (0.25 if a.transform == "small" else 4.0)
            with open(os.path.join(a.out, letter, "person_%02d.smd.json" % i), "w") as fh:
                json.dump(take(ts, p, q, person[-1]), fh)

NOISE, LEAD = 0.0015, 0.05
main()
