#!/usr/bin/env python3
"""Two-prop scenes performing the thesis's Kiss and Slap/Slapped (§6.5), and what recognition finds.

For each interaction and each variant — `close` (the props walk up to each other and perform their
parts together, facing; with or without a pause before, at 60, 90 or 120 Hz), `far` (the same, metres apart), `turned` (close, but turned away from each
other), `apart` (close and facing, the parts performed seconds apart) — `--scenes` random scenes
(placement, heading of the pair, distances, durations) are written as smd-script/1, performed with
`smd-synth --human --seed N` and read by `smd-recognize` with the default library. Prints one line
per interaction and variant and a JSON summary; exits 1 when a close variant finds fewer than
`--min-found` of its interactions with the right tracks in role order, or any other variant finds
one.
    interaction_scenes.py TOOLS_DIR SCRATCH_DIR [--scenes 10] [--min-found 0.9] [--seed 1]
"""
import argparse
import json
import math
import os
import random
import re
import subprocess
import sys


def walk_to(p, target, duration):
    return {"action": "Walk", "duration": duration, "target": [target[0], 1.0, target[1]]}


def scene(interaction, variant, rng):
    """A script: track 0 performs role 0, track 1 role 1; returns (script, expected tracks or None)."""
    names = ("knight", "witch") if interaction == "Kiss" else ("colombine", "pierrot")
    theta = rng.uniform(0, 2 * math.pi)  # heading of the pair's axis
    centre = (rng.uniform(-2, 2), rng.uniform(-2, 2))
    axis = (math.sin(theta), math.cos(theta))
    if interaction == "Kiss":
        gap = rng.uniform(0.35, 0.6) if variant != "far" else rng.uniform(4.5, 7.0)
    else:
        gap = rng.uniform(0.6, 1.0) if variant != "far" else rng.uniform(4.5, 7.0)
    approach = rng.uniform(0.5, 0.9)  # each walks this far toward the other first
    ends = [(centre[0] - axis[0] * gap / 2, centre[1] - axis[1] * gap / 2),
            (centre[0] + axis[0] * gap / 2, centre[1] + axis[1] * gap / 2)]
    starts = [(ends[0][0] - axis[0] * approach, ends[0][1] - axis[1] * approach),
              (ends[1][0] + axis[0] * approach, ends[1][1] + axis[1] * approach)]
    rate = rng.choice([60, 90, 120])   # devices differ
    # A still moment between the approach and the part, or none. Not for `other`: an action begun
    # straight out of a walk is misread by the Matcher itself (the walk's last strokes join it).
    pause = rng.random() < 0.5 or variant == "other"
    settle = 0.3 if pause else 0.0
    lead = rng.uniform(0.4, 0.8)
    walk = [rng.uniform(1.3, 1.7), rng.uniform(1.3, 1.7)]
    arrive = lead + max(walk) + settle  # both are ready then
    role_time = round(rng.uniform(0.6, 0.8), 3) if interaction == "Kiss" else 0.6
    jitter = rng.uniform(-0.1, 0.1)  # the second starts its part a little before or after the first
    delay = rng.uniform(2.5, 4.0)    # variant "apart": seconds between the parts
    tracks = []
    for k in range(2):
        other = 1 - k
        face = math.atan2(ends[other][0] - ends[k][0], ends[other][1] - ends[k][1])
        if variant == "turned":
            # They stand where they would have walked to, turned away from each other.
            start = {"p": [ends[k][0], 1.0, ends[k][1]], "yaw": face + math.pi + rng.uniform(-0.5, 0.5)}
            actions = [{"action": "Idle", "duration": round(arrive, 3)}]
        else:
            start = {"p": [starts[k][0], 1.0, starts[k][1]], "yaw": face}
            actions = [{"action": "Idle", "duration": round(arrive - walk[k] - settle, 3)},
                       walk_to(starts[k], ends[k], round(walk[k], 3)),
                       {"action": "Idle", "duration": settle}]
        part = {"interaction": interaction, "role": k, "duration": role_time}
        if variant == "other" and (k == 0 or interaction == "Kiss"):
            # Close and facing, but an action whose gesture begins like the part (Stop, Punch).
            part = {"action": rng.choice(["Stop", "Punch"]), "duration": 1.0}
        if k == 0:
            actions += [{"action": "Idle", "duration": (0.2 if pause else 0.0) + max(0.0, -jitter)}, part,
                        {"action": "Idle", "duration": round(1.0 + (delay if variant == "apart" else 0.0), 3)}]
        elif variant == "apart" and interaction == "Slap":
            # Pierrot is busy (Greet) while Colombine slaps, and stands still seconds later.
            actions += [{"action": "Greet", "duration": 1.0}, {"action": "Idle", "duration": round(delay, 3)},
                        part, {"action": "Idle", "duration": 1.0}]
        else:
            wait = (0.2 if pause else 0.0) + max(0.0, jitter) + (delay if variant == "apart" else 0.0)
            actions += [{"action": "Idle", "duration": round(wait, 3)}, part, {"action": "Idle", "duration": 1.0}]
        # Idles too short to hold a still token are left out (the part follows the walk directly).
        actions = [a for a in actions if not (a.get("action") == "Idle" and a["duration"] < 0.12)]
        merged = []
        for a in actions:  # consecutive Idles are one (they share their still runs)
            if merged and a.get("action") == "Idle" and merged[-1].get("action") == "Idle":
                merged[-1]["duration"] += a["duration"]
            else:
                merged.append(dict(a))
        for a in merged:
            a["duration"] = round(a["duration"], 3)
        actions = merged
        tracks.append({"id": names[k], "start": start, "actions": actions})
    script = {"format": "smd-script/1", "rate_hz": rate, "tracks": tracks}
    return script, (list(names) if variant == "close" else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tools")
    ap.add_argument("scratch")
    ap.add_argument("--scenes", type=int, default=10)
    ap.add_argument("--min-found", type=float, default=0.9)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    os.makedirs(args.scratch, exist_ok=True)
    summary = {}
    failed = False
    for interaction in ("Kiss", "Slap"):
        for variant in ("close", "far", "turned", "apart", "other"):
            found = right = 0
            misses = []
            for n in range(args.scenes):
                script, expected = scene(interaction, variant, rng)
                base = os.path.join(args.scratch, f"{interaction}-{variant}-{n}")
                for _ in range(12):
                    with open(base + ".script.json", "w") as f:
                        json.dump(script, f)
                    synth = subprocess.run([os.path.join(args.tools, "smd-synth"), "--human", "--seed", str(n + 1),
                                            base + ".script.json", "-o", base + ".smd.json"],
                                           capture_output=True, text=True)
                    # A still stretch next to a still part must fill whole runs: nudge it and retry.
                    m = re.search(r"track (\d+), action (\d+) .*cannot be filled exactly", synth.stderr)
                    if synth.returncode == 0 or not m:
                        break
                    script["tracks"][int(m.group(1)) - 1]["actions"][int(m.group(2)) - 1]["duration"] += 0.011
                if synth.returncode != 0:
                    print(f"smd-synth failed on {base}.script.json: {synth.stderr}", file=sys.stderr)
                    return 2
                rec = subprocess.run([os.path.join(args.tools, "smd-recognize"), base + ".smd.json",
                                      "-o", base + ".actions.json"], capture_output=True, text=True)
                if rec.returncode != 0:
                    print(f"smd-recognize failed on {base}.smd.json: {rec.stderr}", file=sys.stderr)
                    return 2
                with open(base + ".actions.json") as f:
                    occurrences = [o for o in json.load(f).get("interactions", []) if o["interaction"] == interaction]
                found += bool(occurrences)
                ok = expected is not None and any(o["tracks"] == expected for o in occurrences)
                right += ok
                if (expected is not None and not ok) or (expected is None and occurrences):
                    misses.append(os.path.basename(base))
            rate = (right if variant == "close" else found) / args.scenes
            summary[f"{interaction}/{variant}"] = rate
            what = "found with the right tracks" if variant == "close" else "found (should be none)"
            print(f"{interaction:5} {variant:7} {rate:.2f} {what}" + (f"  misses: {' '.join(misses)}" if misses else ""))
            if (variant == "close" and rate < args.min_found) or (variant != "close" and found > 0):
                failed = True
    print(json.dumps(summary))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
