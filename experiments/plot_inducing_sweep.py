#!/usr/bin/env python3
"""Plot inducing_sweep.csv: missing-data error (leg, body; each reconstruction) and
training time / time per evaluation against the number of inducing points M.

usage: plot_inducing_sweep.py inducing_sweep.csv OUT.png
Needs numpy and matplotlib (Debian: /usr/bin/python3). Uses the last row of each
(split, M, reconstruction)."""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
import numpy_python  # noqa: E402  re-runs this script under a python3 that has numpy and matplotlib
numpy_python.require("numpy", "matplotlib")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    rows = {}
    with open(argv[1]) as f:
        for r in csv.DictReader(f):
            rows[(r["split"], int(r["inducing"]), r["reconstruction"])] = r
    fig, (ax, at) = plt.subplots(1, 2, figsize=(11, 4))
    for split, ls in (("test", "-"), ("validation", ":")):
        for recon, marker in (("authors", "^"), ("per-frame", "o"), ("sequence", "s")):
            Ms = sorted(M for (s, M, rc) in rows if s == split and rc == recon)
            if not Ms:
                continue
            for part, color in (("leg", "tab:red"), ("body", "tab:blue")):
                ys = [float(rows[(split, M, recon)][part + "_rms_deg"]) for M in Ms]
                ax.plot(Ms, ys, ls=ls, marker=marker, color=color, label=f"{part}, {recon} ({split})")
    ax.set_xscale("log")
    ax.set_xlabel("inducing points M")
    ax.set_ylabel("RMS error (degrees)")
    ax.legend(fontsize=7)
    ax.set_title("missing-data error")
    Ms = sorted({M for (s, M, rc) in rows if s == "test"})
    if Ms:
        # every reconstruction row of an M carries the same model's times: take any
        timing = {M: r for (s, M, rc), r in rows.items() if s == "test"}
        tr = [float(timing[M]["train_seconds"]) for M in Ms]
        pe = [float(timing[M]["seconds_per_evaluation"]) for M in Ms]
        at.plot(Ms, tr, marker="o", color="k", label="training (s)")
        at.set_xscale("log")
        at.set_yscale("log")
        at.set_xlabel("inducing points M")
        at.set_ylabel("training time (s)")
        a2 = at.twinx()
        a2.plot(Ms, pe, marker="s", ls="--", color="tab:green", label="per evaluation (s)")
        a2.set_yscale("log")
        a2.set_ylabel("seconds per evaluation", color="tab:green")
        at.set_title("time")
        at.legend(loc="upper left", fontsize=8)
        a2.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)


if __name__ == "__main__":
    main(argv=sys.argv)
