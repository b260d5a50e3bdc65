"""Your own BVH files: train a GP-LVM with a GPDM per activity on them, simulate new motion
from the dynamics and write it on their skeleton.

    /usr/bin/python3 examples/bvh_motion.py --activity walk a.bvh b.bvh --activity run c.bvh [--out out/bvh]

Every file is one trial; all must share one hierarchy (the same joints and channels). The
pose vector of a frame is tclvm train --data *.bvh's (Bvh.pose(), lib/mocap/bvh_pose.h): its
channels as written (rotations in degrees, unwrapped along the trial so that 179 -> -179 is
a step of 2 degrees), except the root's horizontal position (BVH's Y is up), which becomes
its step from the previous frame: a walk's position grows without bound, its steps repeat.
Model.simulate runs the first activity's dynamics from its first trial's first frame, and
Bvh.with_poses sums the steps back into the first file's hierarchy, which any BVH tool opens.
The model file keeps that hierarchy (train(bvh=...)), so `tclvm simulate --model
out/bvh/bvh_model.tclvm --from walk --bvh out.bvh` writes on it too. Without files it writes BVHs of the
embedded generated gait (tclvm.write_pose_bvh: the CMU-35 topology) and uses those.
"""
import argparse
import os
import sys
import tempfile
import time

from example_setup import import_tclvm  # noqa: E402

tclvm = import_tclvm("bvh_motion.py")
import numpy as np  # noqa: E402

a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
a.add_argument("--activity", nargs="+", action="append", metavar=("LABEL", "FILE"), default=[],
               help="an activity label and its BVH files (repeat per activity)")
a.add_argument("--iterations", type=int, default=300, help="L-BFGS iterations")
a.add_argument("--steps", type=int, default=200, help="frames to simulate")
a.add_argument("--out", default="out/bvh", help="folder for the model and the simulated BVH")
args = a.parse_args()


def generated_files(folder):
    """Two walks and a run of the embedded generated gait as BVH files (no files given)."""
    d = tclvm.generated_gait()
    starts = np.concatenate([[0], np.cumsum(d["lengths"])])
    picked, files = {"walk": 0, "run": 0}, []
    for i, act in enumerate(d["activities"]):
        if picked.get(act, 2) < (2 if act == "walk" else 1):
            picked[act] += 1
            path = os.path.join(folder, "%s_%d.bvh" % (act, picked[act]))
            tclvm.write_pose_bvh(path, d["Y"][starts[i]:starts[i + 1]])
            files.append((act, path))
    return files


files = [(group[0], path) for group in args.activity for path in group[1:]]
tmp = None
if not files:
    tmp = tempfile.TemporaryDirectory()
    files = generated_files(tmp.name)
    print("no files given: %d BVHs of the embedded generated gait" % len(files))
motions = [(act, tclvm.read_bvh(path), path) for act, path in files]
first = motions[0][1]
for act, b, path in motions:
    if b.channel_names != first.channel_names:
        sys.exit("bvh_motion.py: %s has another hierarchy than %s (its channels differ)" % (path, motions[0][2]))
    if b.frames.shape[0] < 3:
        sys.exit("bvh_motion.py: %s has %d frames; a trial needs 3 or more" % (path, b.frames.shape[0]))
horizontal = first.root_steps  # the root's Xposition, Zposition columns
poses = [b.pose() for _, b, _ in motions]
Y = np.vstack(poses)
lengths = [len(p) for p in poses]
labels = [act for act, _, _ in motions]
counts = ", ".join("%s %d" % (act, labels.count(act)) for act in dict.fromkeys(labels))
print("read %d BVH files: %d nodes, %d channels, %d frames (%s)" % (len(motions), len(first.node_names),
                                                                   first.channel_count, Y.shape[0], counts))

os.makedirs(args.out, exist_ok=True)
t0 = time.time()
m = tclvm.train(Y, lengths=lengths, activities=labels, q=3, M=min(100, Y.shape[0]), dynamics="gp",
                iterations=args.iterations, seed=1, out=os.path.join(args.out, "bvh_model.tclvm"), bvh=first)
print("trained %d iterations in %.1f s: objective %.2f" % (m.training["iterations"], time.time() - t0,
                                                          m.training["objective"]))

activity = labels[0]
sim = m.simulate(activity, steps=args.steps, x0=m.X[0])
out = first.with_poses(sim["poses"])
path = os.path.join(args.out, "sim_%s.bvh" % activity)
out.write(path)


def pace(b):
    """The root's straight-line travel per second over the whole motion."""
    return np.linalg.norm(b.frames[-1, horizontal] - b.frames[0, horizontal]) / ((b.frames.shape[0] - 1) * b.frame_time)


trained_pace = np.mean([pace(b) for act, b, _ in motions if act == activity])
print("simulated %d frames of %s: the root goes %.3g units a second (its training trials: %.3g)" % (
    out.frames.shape[0], activity, pace(out), trained_pace))
print("wrote %s (%s) and %s" % (path, repr(tclvm.read_bvh(path)), os.path.join(args.out, "bvh_model.tclvm")))
