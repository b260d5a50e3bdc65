#!/usr/bin/env python3
"""Plot true and predicted trajectories of removed angles from missing_data's
trajectories_qN.csv (long format: set,column,name,frame,true,<method>...).

usage: plot_missing_data.py TRAJECTORIES.csv OUT.png [TITLE]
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
import numpy as np

# Two removed angles per missing set: the leg's hip and knee flexion, a shoulder and the thorax.
WANTED = {"leg": ["rfemur.rx", "rtibia.rx"], "body": ["rhumerus.rz", "thorax.rx"]}
STYLE = {"true": dict(color="k", lw=2.0, label="true"),
         "nn": dict(color="tab:orange", lw=1.2, ls="--", label="nearest neighbour"),
         "gplvm_authors": dict(color="tab:red", lw=1.4, label="GP-LVM (authors' procedure)"),
         "gplvm_per-frame": dict(color="tab:blue", lw=1.0, label="GP-LVM (per-frame)"),
         "gplvm_sequence": dict(color="tab:green", lw=1.0, label="GP-LVM (sequence variant)")}


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    path, png = argv[1], argv[2]
    title = argv[3] if len(argv) > 3 else path
    with open(path) as f:
        reader = csv.DictReader(f)
        methods = [c for c in reader.fieldnames if c not in ("set", "column", "name", "frame")]
        rows = list(reader)
    series = {}
    for r in rows:
        series.setdefault((r["set"], r["name"]), []).append(r)
    panels = []
    for s, names in WANTED.items():
        present = [n for n in names if (s, n) in series]
        if not present:  # another layout: the set's first two columns
            present = [n for (ss, n) in series if ss == s][:2]
        panels += [(s, n) for n in present]
    if not panels:
        sys.exit(f"{path}: no trajectories")
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.6 * len(panels)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, key in zip(axes, panels):
        rs = series[key]
        frame = np.array([int(r["frame"]) for r in rs])
        for m in methods:
            v = np.array([float(r[m]) if r[m] != "" else np.nan for r in rs])
            base = m.split("-k")[0]
            style = dict(STYLE.get(base, dict(lw=1, label=m)))
            if base != m:
                style["label"] += f" ({m.split('-')[-1]} starts)"
            ax.plot(frame, np.degrees(v), **style)
        first_missing = frame[~np.isnan(np.array([float(r[methods[-1]]) if r[methods[-1]] != "" else np.nan for r in rs]))]
        if first_missing.size:
            ax.axvspan(first_missing.min() - 0.5, frame.max() + 0.5, color="0.92", zorder=0)
        ax.set_ylabel(f"{key[1]} (deg)")
        ax.set_title(f"{key[0]} removed: {key[1]}", fontsize=9)
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("test frame (shaded: columns removed)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main(sys.argv)
