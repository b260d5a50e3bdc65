"""GPy on the Table 1 workload (N x D data, q = 3, M = 100 inducing inputs at frames
round(linspace(1, N, M)), RBF + bias + white, noise variance 1e-3), timed the way an
optimiser sees it, with its gradients checked; run by scripts/bench_gpy.sh.

Two models, both GPy.models.SparseGPLVM (X, Z, kernel and noise are parameters):
  fitc    inference_method = FITC, all D columns in one model (tclvm's model).
  vardtc  GPy's default variational DTC (a different approximation), for reference.

Each evaluation is the optimiser's own call, model._objective_grads(x), at a parameter
vector x not seen before (x0 plus a 1e-7 perturbation), so none of GPy's kernel caches
hit; time.process_time per call is reported beside wall time (the machine may be shared).

Gradient check: central differences of model._objective in the optimiser's coordinates
for one latent coordinate, one inducing coordinate, each kernel hyperparameter and the
noise, at D = all columns and D = 1; printed as analytic / finite difference.

Input: a .npy (N x D, already normalised) or nothing (a generated stand-in of 2613 x 59:
the time per evaluation depends on the shape only).
"""
import argparse
import statistics
import sys
import time
import warnings

import numpy as np

warnings.filterwarnings("ignore")  # GPy's and paramz's deprecation chatter
import GPy  # noqa: E402


def stand_in(N=2613, D=59, seed=1):
    rng = np.random.default_rng(seed)
    W = rng.standard_normal((4, D))
    t = 0.2 * np.arange(N)
    Z = np.stack([np.cos(t), np.sin(t), np.cos(2 * t), 0.01 * (np.arange(N) % 100)], 1)
    Y = np.sin(Z @ W) + 0.05 * rng.standard_normal((N, D))
    return (Y - Y.mean(0)) / Y.std(0, ddof=1)


def pca(Y, q):
    Yc = Y - Y.mean(0)
    w, v = np.linalg.eigh(Yc.T @ Yc)
    X = Yc @ v[:, ::-1][:, :q]
    return X / X.std(0, ddof=1)


def build(kind, Y, X, Z):
    q = X.shape[1]
    k = GPy.kern.RBF(q, variance=1.0, lengthscale=1.0) + GPy.kern.Bias(q, 1.0) + GPy.kern.White(q, np.exp(-2))
    m = GPy.models.SparseGPLVM(Y, q, X=X.copy(), kernel=k, num_inducing=Z.shape[0])
    m.Z[:] = Z
    m.likelihood.variance = 1e-3
    if kind == "fitc":
        m.inference_method = GPy.inference.latent_function_inference.FITC()
    m.parameters_changed()
    return m


def timed(m, reps, rng):
    """Median wall and mean process CPU seconds of the optimiser's objective+gradient call."""
    x0 = m.optimizer_array.copy()
    calls = [x0 + 1e-7 * rng.standard_normal(x0.shape) for _ in range(reps + 1)]
    m._objective_grads(calls[0])  # warm-up (imports, first allocations)
    wall, cpu = [], []
    for x in calls[1:]:
        w, c = time.perf_counter(), time.process_time()
        m._objective_grads(x)
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    m.optimizer_array = x0
    return statistics.median(wall), statistics.fmean(cpu)


def gradient_ratios(m, h=1e-5):
    """(name, analytic / central difference) for a latent and an inducing coordinate, each
    kernel hyperparameter and the noise, in the optimiser's (transformed) coordinates."""
    x0 = m.optimizer_array.copy()
    names = m.parameter_names_flat(include_fixed=False)
    _, g = m._objective_grads(x0)
    g = g.copy()
    picks = [0, next(i for i, n in enumerate(names) if "inducing" in n)]
    picks += [i for i, n in enumerate(names) if "latent" not in n and "inducing" not in n]
    out = []
    for i in picks:
        e = np.zeros_like(x0)
        e[i] = h
        fd = (m._objective(x0 + e) - m._objective(x0 - e)) / (2 * h)
        out.append((names[i], g[i] / fd if fd != 0 else float("nan")))
    m.optimizer_array = x0
    return out


def label_of(name):
    """'sparse_gp.latent space' -> X, 'sparse_gp.inducing inputs' -> Z, else kernel part.name."""
    if "latent" in name:
        return "X"
    if "inducing" in name:
        return "Z"
    return ".".join(name.split(".")[-2:])


def objective_is_column_sum(kind, Y, X, Z, m):
    """Whether the D-column objective equals the sum of D one-column models' (it must:
    the columns are independent given the parameters)."""
    total = sum(build(kind, Y[:, [d]], X, Z).objective_function() for d in range(Y.shape[1]))
    return abs(m.objective_function() - total) <= 1e-8 * abs(total)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", help="N x D .npy, normalised")
    p.add_argument("--reps", type=int, default=20)
    p.add_argument("--tclvm", action="append", default=[], metavar="LABEL=WALL_MS,CPU_MS",
                   help="a tclvm device's ms per evaluation (bench_fitc's), for the ratios; repeatable")
    a = p.parse_args()
    tclvm_rows = []
    for text in a.tclvm:
        label, _, times = text.rpartition("=")
        try:
            wall_ms, cpu_ms = (float(v) for v in times.split(","))
        except ValueError:
            p.error(f"--tclvm {text!r}: expected LABEL=WALL_MS,CPU_MS")
        tclvm_rows.append((label, wall_ms, cpu_ms))
    Y = np.load(a.data) if a.data else stand_in()
    N, D = Y.shape
    q, M = 3, 100
    X = pca(Y, q)
    Z = X[np.round(np.linspace(1, N, M)).astype(int) - 1].copy()
    rng = np.random.default_rng(0)
    print(f"GPy {GPy.__version__}, numpy {np.__version__}; N = {N}, D = {D}, q = {q}, M = {M}")
    for kind, label in (("fitc", "FITC"), ("vardtc", "VarDTC")):
        try:
            m = build(kind, Y, X, Z)
            m._objective_grads(m.optimizer_array.copy())
        except Exception as e:  # GPy 1.13's FITC refuses D > 1 with a shape error
            msg = str(e).split("\n")[0][:120]
            print(f"  {label:6s} D = {D}: GPy fails: {type(e).__name__}: {msg}")
            continue
        wall, cpu = timed(m, a.reps, rng)
        print(f"  {label:6s} D = {D}: {1e3 * wall:8.1f} ms wall (median of {a.reps}), {1e3 * cpu:8.1f} ms process CPU"
              f" per objective+gradient")
        for name, tclvm_wall, tclvm_cpu in tclvm_rows:
            print(f"    GPy / tclvm {name}: {1e3 * wall / tclvm_wall:.2f}x wall, {1e3 * cpu / tclvm_cpu:.2f}x process CPU")
        same = objective_is_column_sum(kind, Y, X, Z, m)
        print(f"    objective {m.objective_function():.4f} "
              f"{'equals' if same else 'DIFFERS from'} the sum of {D} one-column models'")
        for d, mm in ((D, m), (1, build(kind, Y[:, :1], X, Z))):
            r = gradient_ratios(mm)
            worst = max(abs(v - 1) for _, v in r)
            cells = ", ".join(f"{label_of(n)} {v:.3f}" for n, v in r)
            verdict = "correct" if worst < 1e-3 else "WRONG"
            print(f"    gradient / finite difference, D = {d:2d}: {verdict} (worst {worst:.1e}): {cells}")


if __name__ == "__main__":
    sys.exit(main())
