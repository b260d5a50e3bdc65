#!/usr/bin/env python3
"""Render a BVH motion (as `tclvm export` writes it) as a skeleton animation.

    python3 tools/animate_bvh.py motion.bvh --gif walk.gif --strip walk.png [--every 4]

--gif writes an animated GIF (side and front views), --strip a PNG filmstrip of every
Nth frame, side view, spread along the walking direction: a picture that shows a gait at
a glance. Needs numpy and matplotlib only (Debian: python3-numpy python3-matplotlib).
"""
import argparse
import sys

import numpy_python  # re-runs this script under a python3 that has numpy and matplotlib
numpy_python.require("numpy", "matplotlib")

import numpy as np


class BvhError(Exception):
    pass


def parse_bvh(path):
    """Joints (name, parent, offset, channels) and the frames x channels matrix."""
    with open(path) as f:
        tokens = [(n + 1, t) for n, line in enumerate(f) for t in line.split()]
    pos = 0

    def take(expected=None):
        nonlocal pos
        if pos >= len(tokens):
            raise BvhError(f"{path}: unexpected end of file" + (f", expected {expected}" if expected else ""))
        line, tok = tokens[pos]
        pos += 1
        if expected is not None and tok != expected:
            raise BvhError(f"{path}:{line}: expected {expected}, got {tok}")
        return tok

    joints = []  # (name, parent, offset, channels)
    take("HIERARCHY")

    def joint(parent, is_end):
        name = take() if not is_end else joints[parent][0] + "_end"
        take("{")
        take("OFFSET")
        offset = np.array([float(take()) for _ in range(3)])
        channels = []
        if not is_end:
            take("CHANNELS")
            channels = [take() for _ in range(int(take()))]
        index = len(joints)
        joints.append((name, parent, offset, channels))
        while True:
            tok = take()
            if tok == "}":
                return
            if tok == "JOINT":
                joint(index, False)
            elif tok == "End":
                take("Site")
                joint(index, True)
            else:
                raise BvhError(f"{path}:{tokens[pos - 1][0]}: expected JOINT, End or }}, got {tok}")

    take("ROOT")
    joint(-1, False)
    take("MOTION")
    take("Frames:")
    frames = int(take())
    take("Frame")
    take("Time:")
    frame_time = float(take())
    n = sum(len(j[3]) for j in joints)
    values = [float(t) for _, t in tokens[pos:]]
    if len(values) != frames * n:
        raise BvhError(f"{path}: {frames} frames of {n} channels need {frames * n} values, found {len(values)}")
    return joints, np.array(values).reshape(frames, n), frame_time


def rotation(axis, degrees):
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    if axis == "X":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def joint_positions(joints, motion):
    """frames x joints x 3 world positions (BVH: R = R_parent * R_ch1 * R_ch2 * R_ch3)."""
    T = motion.shape[0]
    P = np.zeros((T, len(joints), 3))
    for t in range(T):
        col = 0
        R = [None] * len(joints)
        for j, (_, parent, offset, channels) in enumerate(joints):
            local = np.eye(3)
            translation = np.zeros(3)
            for ch in channels:
                v = motion[t, col]
                col += 1
                if ch.endswith("position"):
                    translation["XYZ".index(ch[0])] = v
                else:
                    local = local @ rotation(ch[0], v)
            if parent < 0:
                P[t, j] = offset + translation
                R[j] = local
            else:
                P[t, j] = P[t, parent] + R[parent] @ offset
                R[j] = R[parent] @ local
    return P


def draw(ax, P, joints, x_axis, y_axis, color="k"):
    for j, (_, parent, _, _) in enumerate(joints):
        if parent >= 0:
            ax.plot([P[parent, x_axis], P[j, x_axis]], [P[parent, y_axis], P[j, y_axis]], color=color, lw=1.5)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("bvh")
    p.add_argument("--gif", help="animated GIF to write")
    p.add_argument("--strip", help="PNG filmstrip to write")
    p.add_argument("--every", type=int, default=4, help="filmstrip: every Nth frame (default 4)")
    p.add_argument("--title", default=None)
    a = p.parse_args(argv)
    if not a.gif and not a.strip:
        p.error("give --gif and/or --strip")
    if a.every < 1:
        p.error("--every must be >= 1")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        joints, motion, frame_time = parse_bvh(a.bvh)
    except (BvhError, ValueError, OSError) as e:
        print(f"animate_bvh: {e}", file=sys.stderr)
        return 1
    P = joint_positions(joints, motion)
    title = a.title or a.bvh
    # Walking direction: the root's net horizontal displacement (CMU: Y is up).
    d = P[-1, 0, [0, 2]] - P[0, 0, [0, 2]]
    forward = 2 if abs(d[1]) >= abs(d[0]) else 0
    side = 0 if forward == 2 else 2
    # Mirror so that the walk goes left to right.
    if d[1 if forward == 2 else 0] < 0:
        P[:, :, forward] *= -1
        P[:, :, side] *= -1
    lo, hi = P.reshape(-1, 3).min(0), P.reshape(-1, 3).max(0)
    if a.strip:
        fig, ax = plt.subplots(figsize=(12, 3))
        frames = range(0, P.shape[0], a.every)
        for k, t in enumerate(frames):
            draw(ax, P[t], joints, forward, 1, plt.cm.viridis(k / max(1, len(frames) - 1)))
        ax.set_aspect("equal")
        ax.set_title(f"{title}: every {a.every}th of {P.shape[0]} frames ({1 / frame_time:.0f} fps), side view")
        ax.set_xlabel("forward")
        ax.set_ylabel("up")
        fig.tight_layout()
        fig.savefig(a.strip, dpi=100)
        plt.close(fig)
        print(f"wrote {a.strip}")
    if a.gif:
        from matplotlib.animation import FuncAnimation, PillowWriter
        fig, (s, f) = plt.subplots(1, 2, figsize=(8, 4))

        def frame(t):
            for ax, (x, name) in ((s, (forward, "side")), (f, (side, "front"))):
                ax.clear()
                c = P[t, 0, x]
                draw(ax, P[t], joints, x, 1)
                span = max(hi[1] - lo[1], 1e-9)
                ax.set_xlim(c - 0.6 * span, c + 0.6 * span)
                ax.set_ylim(lo[1] - 0.05 * span, hi[1] + 0.05 * span)
                ax.set_aspect("equal")
                ax.set_title(f"{name}, frame {t + 1}/{P.shape[0]}")
            return []

        anim = FuncAnimation(fig, frame, frames=P.shape[0])
        anim.save(a.gif, writer=PillowWriter(fps=max(1, round(1 / frame_time))))
        plt.close(fig)
        print(f"wrote {a.gif}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
