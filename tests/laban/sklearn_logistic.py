#!/usr/bin/env python3
"""Oracle of the logistic regression differential test (test_logistic.cpp): scikit-learn's
LogisticRegression on standardized features (StandardScaler: population standard deviation).

Usage: sklearn_logistic.py IN.json OUT.json

IN:  {"cases": [{"X": [[...], ...], "y": [...], "C": c, "test": [[...], ...]}, ...]}
OUT: {"sklearn": version, "cases": [{"mean": [...], "scale": [...], "coef": [...], "intercept": b,
      "decision": [...]}, ...]}

Solved to a tight tolerance (newton-cg, tol 1e-12), so the two optimizers meet at the same minimum.
Exits 77 when scikit-learn cannot be imported (the test then skips).
"""
import json
import sys

try:
    import numpy as np
    import sklearn
    from sklearn.linear_model import LogisticRegression
    from sklearn.preprocessing import StandardScaler
except ImportError as e:
    sys.stderr.write("sklearn_logistic.py: %s\n" % e)
    sys.exit(77)


def run(case):
    x = np.asarray(case["X"], dtype=np.float64)
    y = np.asarray(case["y"], dtype=np.int64)
    scaler = StandardScaler().fit(x)
    model = LogisticRegression(C=case["C"], solver="newton-cg", tol=1e-12, max_iter=100000).fit(scaler.transform(x), y)
    test = scaler.transform(np.asarray(case["test"], dtype=np.float64))
    return {
        "mean": scaler.mean_.tolist(),
        "scale": scaler.scale_.tolist(),
        "coef": model.coef_[0].tolist(),
        "intercept": float(model.intercept_[0]),
        "decision": model.decision_function(test).tolist(),
    }


def main():
    with open(sys.argv[1]) as f:
        spec = json.load(f)
    out = {"sklearn": sklearn.__version__, "cases": [run(c) for c in spec["cases"]]}
    with open(sys.argv[2], "w") as f:
        json.dump(out, f)


if __name__ == "__main__":
    main()
