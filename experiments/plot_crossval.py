#!/usr/bin/env python3
"""Plot crossval.csv: per held-out trial, each GP-LVM reconstruction's RMS error against
nearest neighbour's (leg and upper body); below the diagonal the model wins.

usage: plot_crossval.py CROSSVAL.csv OUT.png
Needs numpy and matplotlib (Debian: /usr/bin/python3)."""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
import numpy_python  # noqa: E402  re-runs this script under a python3 that has numpy and matplotlib
numpy_python.require("numpy", "matplotlib")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

# oracle-latent (crossval --diagnostics) is a diagnostic, the error floor of the mapping;
# a variant is NAME plus suffixes (gplvm_method.cpp's variant_suffix: -s learned output
# scales, -x training starts, -w the metric's weights; -kK per-frame starts) and has NAME's colour.
COLOURS = {"authors": "tab:red", "per-frame": "tab:blue", "sequence": "tab:green", "oracle-latent": "0.55"}


def colour(label):
    return next((c for name, c in COLOURS.items() if label == name or label.startswith(name + "-")), "k")


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    with open(argv[1]) as f:
        rows = list(csv.DictReader(f))
    nn = {r["test_sequence"]: r for r in rows if r["method"] == "nn"}
    methods = sorted({r["reconstruction"] for r in rows if r["method"] == "gplvm"})
    if not nn or not methods:
        sys.exit(f"{argv[1]}: no nearest-neighbour and GP-LVM rows")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.8))
    for ax, col, title in zip(axes, ("leg_rms_deg", "body_rms_deg"), ("right leg", "upper body")):
        hi = 0
        for m in methods:
            for act, marker in (("walk", "o"), ("run", "^")):
                pts = [(float(nn[r["test_sequence"]][col]), float(r[col])) for r in rows
                       if r["method"] == "gplvm" and r["reconstruction"] == m and r["activity"] == act and r["test_sequence"] in nn]
                if not pts:
                    continue
                x, y = zip(*pts)
                hi = max(hi, max(x), max(y))
                ax.scatter(x, y, marker=marker, color=colour(m), alpha=0.75, label=f"{m} ({act}s)")
        ax.plot([0, hi * 1.05], [0, hi * 1.05], color="0.5", lw=1)
        ax.set_xlabel("nearest neighbour RMS error (deg)")
        ax.set_ylabel("GP-LVM RMS error (deg)")
        ax.set_title(f"{title} removed from the last third", fontsize=10)
        ax.set_xlim(0, hi * 1.05)
        ax.set_ylim(0, hi * 1.05)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"every trial held out ({len(nn)} trials): below the line the model beats nearest neighbour", fontsize=10)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)


if __name__ == "__main__":
    main(sys.argv)
