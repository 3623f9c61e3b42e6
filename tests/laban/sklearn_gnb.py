#!/usr/bin/env python3
"""Oracle of the naive Bayes differential test (test_naive_bayes.cpp): scikit-learn's GaussianNB.

Usage: sklearn_gnb.py IN.json OUT.json

IN:  {"cases": [{"X": [[...], ...], "y": [...], "test": [[...], ...],
                 "prior": "uniform" | "empirical", "var_smoothing": v}, ...]}
OUT: {"sklearn": version, "cases": [{"classes": [...], "theta": [[...]], "var": [[...]],
      "epsilon": e, "class_prior": [...], "predict": [...], "log_proba": [[...]],
      "joint": [[...]]}, ...]}

All cases go in one run: importing scikit-learn takes most of the time. The uniform prior (thesis
eq. 4.11) is passed as `priors`; the empirical one is GaussianNB's default. The joint
log-likelihood is predict_joint_log_proba where this scikit-learn has it, else the private
_joint_log_likelihood. Exits 77 when scikit-learn cannot be imported (the test then skips).
"""
import json
import sys

try:
    import numpy as np
    import sklearn
    from sklearn.naive_bayes import GaussianNB
except ImportError as e:
    sys.stderr.write("sklearn_gnb.py: %s\n" % e)
    sys.exit(77)


def run(case):
    x = np.asarray(case["X"], dtype=np.float64)
    y = np.asarray(case["y"], dtype=np.int64)
    test = np.asarray(case["test"], dtype=np.float64)
    k = len(np.unique(y))
    priors = np.full(k, 1.0 / k) if case["prior"] == "uniform" else None
    model = GaussianNB(priors=priors, var_smoothing=case["var_smoothing"]).fit(x, y)
    if hasattr(model, "predict_joint_log_proba"):
        joint = model.predict_joint_log_proba(test)
    else:
        joint = model._joint_log_likelihood(test)
    return {
        "classes": [int(c) for c in model.classes_],
        "theta": model.theta_.tolist(),
        "var": model.var_.tolist(),
        "epsilon": float(model.epsilon_),
        "class_prior": model.class_prior_.tolist(),
        "predict": [int(c) for c in model.predict(test)],
        "log_proba": model.predict_log_proba(test).tolist(),
        "joint": np.asarray(joint).tolist(),
    }


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: sklearn_gnb.py IN.json OUT.json\n")
        return 2
    with open(argv[1]) as f:
        spec = json.load(f)
    out = {"sklearn": sklearn.__version__, "cases": [run(case) for case in spec["cases"]]}
    with open(argv[2], "w") as f:
        json.dump(out, f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
