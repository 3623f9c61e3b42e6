#!/usr/bin/env python3
"""Baum-Welch against hmmlearn on one data set and one set of initial parameters, side by side.

The data are issue 20's shape: 240 sequences x 512 frames x 16 features from a random
left-to-right model of 6 states (means U(-2, 2) times --spread, unit variances, leaving each
state with probability 6/512 per frame); the initial parameters are those of an equal-length
segmentation (what `smd-laban fit-hmm` starts from without --init). Both are written once, as
fit-hmm data and an smd-hmm/1 model (docs/formats.md), then

- hmmlearn's GaussianHMM(covariance_type="diag", init_params="", params="stmc", n_iter=K,
  tol=-inf, covars_prior=0, implementation="scaling" where it has that option) is fitted from
  those parameters in memory, timed around fit();
- tests/bench/fit_hmm_timed reads the same two files and times our fit alone (the reading is
  reported apart), with --threads E-step threads (default 0: every hardware thread) and with one.

The runs of the two sides alternate, --repeat times, and the best of each is kept. Prints both
times per iteration, the ratios, the two log-likelihood histories side by side with
their largest difference, and the largest relative difference of the fitted means and variances.
Without hmmlearn it prints "SKIP: hmmlearn not importable" and exits 0.

Usage: hmmlearn_compare.py [--bin BUILD/tests/bench/fit_hmm_timed] [--iterations 10]
                           [--spread 1] [--threads 0] [--repeat 5] [--keep DIR]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
    from hmmlearn import hmm
except ImportError:
    print("SKIP: hmmlearn not importable")
    sys.exit(0)

SEQUENCES, FRAMES, FEATURES, STATES = 240, 512, 16, 6
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def make_data(spread, seed=1):
    rng = np.random.default_rng(seed)
    means = spread * rng.uniform(-2.0, 2.0, size=(STATES, FEATURES))
    sequences = []
    for _ in range(SEQUENCES):
        leave = rng.uniform(size=FRAMES) < STATES / FRAMES
        state = np.minimum(np.cumsum(leave), STATES - 1)
        sequences.append(means[state] + rng.standard_normal((FRAMES, FEATURES)))
    return sequences


def equal_segmentation_model(sequences, min_var=1e-6):
    """The left-to-right initial model of an equal-length segmentation (hmm.hpp's initialize)."""
    n = STATES
    counts = np.zeros(n)
    sums = np.zeros((n, FEATURES))
    trans = np.zeros((n, n))
    labels = []
    for x in sequences:
        t = np.arange(len(x))
        lab = t * n // len(x)
        labels.append(lab)
        np.add.at(counts, lab, 1.0)
        np.add.at(sums, lab, x)
        np.add.at(trans, (lab[:-1], lab[1:]), 1.0)
    means = sums / counts[:, None]
    squares = np.zeros((n, FEATURES))
    for x, lab in zip(sequences, labels):
        np.add.at(squares, lab, (x - means[lab]) ** 2)
    variances = np.maximum(squares / counts[:, None], min_var)
    rows = trans.sum(axis=1)
    for i in range(n):
        if rows[i] == 0:
            trans[i, i] = 1.0
            rows[i] = 1.0
    trans /= rows[:, None]
    start = np.zeros(n)
    start[0] = 1.0
    return start, trans, means, variances


def write_inputs(folder, sequences, start, trans, means, variances):
    data_path = os.path.join(folder, "data.json")
    model_path = os.path.join(folder, "init.hmm.json")
    with open(data_path, "w") as f:
        json.dump({"sequences": [x.tolist() for x in sequences]}, f)
    with open(model_path, "w") as f:
        json.dump({"format": "smd-hmm/1", "covariance": "diag", "start": start.tolist(),
                   "trans": trans.tolist(), "means": means.tolist(), "vars": variances.tolist()}, f)
    return data_path, model_path


def fit_hmmlearn(sequences, start, trans, means, variances, iterations):
    kwargs = dict(n_components=STATES, covariance_type="diag", init_params="", params="stmc",
                  n_iter=iterations, tol=-np.inf, covars_prior=0.0)
    try:
        model = hmm.GaussianHMM(implementation="scaling", **kwargs)
    except TypeError:  # hmmlearn before 0.3 has only its log-space implementation
        model = hmm.GaussianHMM(**kwargs)
    model.startprob_ = start.copy()
    model.transmat_ = trans.copy()
    model.means_ = means.copy()
    model.covars_ = variances.copy()
    x = np.concatenate(sequences)
    lengths = [len(s) for s in sequences]
    t0 = time.perf_counter()
    model.fit(x, lengths)
    seconds = time.perf_counter() - t0
    return seconds, list(model.monitor_.history), model.means_, np.asarray(model._covars_)


def fit_ours(binary, data_path, model_path, iterations, threads):
    out = subprocess.run([binary, data_path, model_path, str(iterations), str(threads)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def default_binary():
    for build in (os.environ.get("SMD_BUILD_DIR"), os.path.join(ROOT, "build-bench"),
                  os.path.join(ROOT, "build")):
        if build:
            path = os.path.join(build, "tests", "bench", "fit_hmm_timed")
            if os.path.exists(path):
                return path
    return None


def relative_difference(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bin", default=default_binary(), help="fit_hmm_timed executable")
    parser.add_argument("--iterations", type=int, default=10)
    parser.add_argument("--spread", type=float, default=1.0, help="scale of the state means")
    parser.add_argument("--threads", type=int, default=0, help="our E-step threads (0: all)")
    parser.add_argument("--repeat", type=int, default=5, help="runs of each side; the best is kept")
    parser.add_argument("--keep", help="folder to write the data and initial model into (kept)")
    args = parser.parse_args()
    if not args.bin or not os.path.exists(args.bin):
        print("error: fit_hmm_timed not found (build the bench targets, or pass --bin)", file=sys.stderr)
        return 2

    sequences = make_data(args.spread)
    start, trans, means, variances = equal_segmentation_model(sequences)
    folder = args.keep or tempfile.mkdtemp(prefix="hmmlearn_compare.")
    os.makedirs(folder, exist_ok=True)
    data_path, model_path = write_inputs(folder, sequences, start, trans, means, variances)
    k = args.iterations

    # The runs alternate, so that a change in the machine's load meets both sides alike.
    theirs, runs = None, {}
    for _ in range(args.repeat):
        run = fit_hmmlearn(sequences, start, trans, means, variances, k)
        if theirs is None or run[0] < theirs[0]:
            theirs = run
        for threads in sorted({args.threads, 1}):
            run = fit_ours(args.bin, data_path, model_path, k, threads)
            if threads not in runs or run["fit_ms"] < runs[threads]["fit_ms"]:
                runs[threads] = run
    ours = runs[args.threads]

    import hmmlearn
    print(f"data: {SEQUENCES} sequences x {FRAMES} frames x {FEATURES} features, {STATES} left-to-right "
          f"states, diagonal, spread {args.spread:g}, {k} iterations; best of {args.repeat} runs each")
    theirs_ms = 1e3 * theirs[0] / k
    print(f"hmmlearn {hmmlearn.__version__}: {theirs_ms:.2f} ms per iteration (fit() {1e3 * theirs[0]:.1f} ms)")
    for threads, run in sorted(runs.items()):
        # Our fit runs k + 1 E-steps (the last scores the returned model) and k M-steps.
        per_iteration = run["fit_ms"] / (k + 1)
        label = f"{threads} thread" + ("s" if threads != 1 else "") if threads else "all threads"
        print(f"ours, {label}: {per_iteration:.2f} ms per iteration (fit {run['fit_ms']:.1f} ms for {k + 1} "
              f"E-steps and {k} M-steps; reading the JSON {run['read_ms']:.0f} ms apart), "
              f"{theirs_ms / per_iteration:.1f}x faster")
    history = ours["log_likelihood_history"][:k]
    print("iteration  hmmlearn log-likelihood   ours                      difference")
    worst = 0.0
    for i, (a, b) in enumerate(zip(theirs[1], history)):
        worst = max(worst, abs(a - b))
        print(f"{i:9d}  {a:24.10f}  {b:24.10f}  {b - a:10.3g}")
    print(f"largest log-likelihood difference {worst:.3g} "
          f"(relative {worst / max(abs(h) for h in history):.3g})")
    means_ours = np.asarray(ours["means"]).reshape(STATES, FEATURES)
    vars_ours = np.asarray(ours["vars"]).reshape(STATES, FEATURES)
    print(f"fitted parameters, largest relative difference: means {relative_difference(means_ours, theirs[2]):.3g}, "
          f"variances {relative_difference(vars_ours, theirs[3]):.3g}")
    if not args.keep:
        for path in (data_path, model_path):
            os.remove(path)
        os.rmdir(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
