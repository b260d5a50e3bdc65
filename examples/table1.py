"""Table 1 of the paper (missing data) from Python, and GPy's SparseGPLVM beside it.

    /usr/bin/python3 examples/table1.py [--data ../shared/data/cmu35] [--iterations 1000] [--gpy 1.13.2 | --no-gpy]

tclvm trains the published model, the missing_data driver's (tclvm.published_table1: FITC,
M inducing points tied to frames, MLP back-constraint, a FITC GPDM per activity on
differences, the authors' objective without latent prior or hyperpriors;
../shared/docs/missing-data-protocol.md) and reconstructs the right leg and, separately, the upper body of the test trial, with the
authors' procedure and with each frame alone. GPy trains its SparseGPLVM (no dynamics, no
back-constraint: what GPy's GP-LVM offers) on the same normalised rows for the same number
of objective evaluations and reconstructs each frame with its own infer_newX
(examples/gpy_sparse_gplvm.py, in a GPy venv that scripts/gpy_env.sh makes on first use).
Times are process CPU seconds (both single-threaded), the fair measure on a shared machine.
Without --data (or $TCLVM_DATA) it runs on the embedded generated gait.
"""
import argparse
import os
import subprocess
import tempfile
import time

from example_setup import ROOT as root, import_tclvm  # noqa: E402

tclvm = import_tclvm("table1.py")
import numpy as np  # noqa: E402

a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
a.add_argument("--data", default="", help="CMU subject-35 folder (default $TCLVM_DATA, else the generated gait)")
a.add_argument("--iterations", type=int, default=1000, help="objective evaluations of each training (1000)")
a.add_argument("-q", type=int, default=3)
a.add_argument("-M", type=int, default=100)
a.add_argument("--gpy", default="1.13.2", help="GPy version to compare with (1.13.2)")
a.add_argument("--no-gpy", action="store_true", help="tclvm only")
args = a.parse_args()

# --- the experiment ----------------------------------------------------------------------
p = tclvm.missing_data_protocol(args.data)
t = p.training
cpu = time.process_time()
m = tclvm.train(t["Y"], lengths=t["lengths"], activities=t["activities"], **tclvm.published_table1(args.q, args.M),
                iterations=args.iterations, seed=1,
                progress=lambda s: s.iteration % 100 or print(f"  tclvm iteration {s.iteration}: {s.objective:.1f}"))
train_cpu = time.process_time() - cpu
rows = []
for procedure in ("authors", "per-frame"):
    cpu = time.process_time()
    filled = {s: m.reconstruct(p.with_missing(s), procedure=procedure) for s in p.missing_sets}
    errors = {s: p.rms_degrees(s, f[0]) for s, f in filled.items()}
    dynamics = "/".join(sorted({f[2] for f in filled.values()})) or "-"  # per-frame uses none
    rows.append((f"tclvm, {procedure}", errors, train_cpu, time.process_time() - cpu, dynamics))
# ------------------------------------------------------------------------------------------


def gpy_rows():
    """GPy's SparseGPLVM on the rows tclvm's model normalised, in its venv at its best."""
    normalise = lambda y: (y - m.bias) * m.scale  # the training statistics the model holds
    with tempfile.TemporaryDirectory() as tmp:
        inp, out = os.path.join(tmp, "in.npz"), os.path.join(tmp, "out.npz")
        np.savez(inp, Y=normalise(t["Y"]), q=args.q, M=args.M, iterations=args.iterations,
                 **{"test_" + s: normalise(p.with_missing(s)) for s in p.missing_sets})
        r = subprocess.run(["bash", os.path.join(root, "scripts", "gpy_env.sh"), args.gpy,
                            os.path.join(root, "examples", "gpy_sparse_gplvm.py"), inp, out])
        if r.returncode != 0:
            print(f"GPy {args.gpy}: failed (exit {r.returncode}; see above)")
            return []
        res = dict(np.load(out))
    errors = {s: p.rms_degrees(s, res[s] / m.scale + m.bias) for s in p.missing_sets}
    recon_cpu = sum(float(res[s + "_cpu_seconds"]) for s in p.missing_sets)
    return [(f"GPy {res['gpy_version']} SparseGPLVM, infer_newX", errors, float(res["train_cpu_seconds"]), recon_cpu, "-")]


if not args.no_gpy:
    rows += gpy_rows()
print(f"\n{p.source}; values removed from row {p.missing_from + 1} on; "
      f"q = {args.q}, M = {args.M}, {args.iterations} objective evaluations each")
print(f"tclvm device: {m.device_choice}")  # what device='auto' timed, so a row can be reproduced
print(f"{'model, reconstruction':40s} {'dyn':>5s} {'leg':>6s} {'body':>6s} {'train CPU s':>12s} {'recon CPU s':>12s}")
for name, e, tr, rc, dyn in rows:
    print(f"{name:40s} {dyn:>5s} {e['leg']:6.2f} {e['body']:6.2f} {tr:12.1f} {rc:12.1f}")
gpy = [r for r in rows if r[0].startswith("GPy")]
if gpy:
    print(f"training CPU time, GPy / tclvm: {gpy[0][2] / train_cpu:.2f}")
