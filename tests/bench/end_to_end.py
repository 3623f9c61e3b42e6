#!/usr/bin/env python3
"""End to end beside Python (docs/reading.md, "Speed"): smd-recognize on a 550,000-sample take
against Python's json.load of the same file, side by side in one run, best of N each, with
smd-recognize's peak memory. The take is the one tests/bench/bench_io.cpp reads (90 Hz rows of
6 decimals, 47 MB), written to a temporary folder and removed afterwards.

    end_to_end.py SMD_RECOGNIZE [RUNS]
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time


def quat_from_euler_zyx(z, y, x):
    cz, sz = math.cos(z / 2), math.sin(z / 2)
    cy, sy = math.cos(y / 2), math.sin(y / 2)
    cx, sx = math.cos(x / 2), math.sin(x / 2)
    return (cz * cy * cx + sz * sy * sx, cz * cy * sx - sz * sy * cx,
            cz * sy * cx + sz * cy * sx, sz * cy * cx - cz * sy * sx)


def write_take(path, n=550000):
    rows = []
    for i in range(n):
        t = i / 90.0
        q = quat_from_euler_zyx(0.1 * t, 0.2 * math.sin(t), 0.3 * math.cos(0.7 * t))
        rows.append("[%.4f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f]" %
                    (t, math.sin(t), 1.0 + 0.1 * math.cos(3 * t), 0.2 * math.sin(0.1 * t), *q))
    with open(path, "w") as out:
        out.write('{"format": "smd-take/1", "rate_hz": 90, "units": "m", "tracks": [{"id": "hero", "samples": [\n')
        out.write(",\n".join(rows))
        out.write("\n]}]}\n")


def best(runs, action):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        action()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--write":
        write_take(sys.argv[2])
        return
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    recognize = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    with tempfile.TemporaryDirectory(prefix="smd-end-to-end-") as folder:
        take = os.path.join(folder, "large.smd.json")
        # Written by a child process, so that this one stays small: smd-recognize, forked from it,
        # starts with its pages.
        subprocess.run([sys.executable, __file__, "--write", take], check=True)
        size_mb = os.path.getsize(take) / 1e6

        peaks = []

        def run_recognize():
            child = subprocess.Popen([recognize, take, "-o", os.devnull])
            _, status, usage = os.wait4(child.pid, 0)
            child.returncode = os.waitstatus_to_exitcode(status)
            if child.returncode != 0:
                sys.exit("smd-recognize failed (exit %d)" % child.returncode)
            peaks.append(usage.ru_maxrss / 1024.0)

        def run_json_load():
            with open(take) as f:
                json.load(f)

        ours = best(runs, run_recognize)
        peak_mb = max(peaks)
        python = best(runs, run_json_load)
    print("take: 550,000 samples, %.1f MB (best of %d runs each)" % (size_mb, runs))
    print("%-40s %8.3f s   peak %.0f MB" % ("smd-recognize (read, recognize, write)", ours, peak_mb))
    print("%-40s %8.3f s" % ("Python json.load of the same file", python))
    print("%-40s %8.2f   (the bar: at most 0.20)" % ("ratio", ours / python))


if __name__ == "__main__":
    main()
