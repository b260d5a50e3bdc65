"""Time GPy on the Table 1 workload shape (N x D data, q = 3, M = 100 inducing inputs
tied to frames round(linspace(1, N, M)), RBF + bias + white, beta = 1e3) and compare with
tclvm's bench_fitc.

GPy's FITC inference handles one output column only (it raises NotImplementedError for
more), so the FITC number here is the sum of D single-column FITC objective+gradient
evaluations sharing X, Z and the kernel: exactly the multi-output FITC objective, since
the columns are independent given the parameters. GPy's multi-output sparse GP-LVM
(SparseGPLVM, VarDTC inference) is timed too, for reference.

Input: a .npy (N x D, already normalised) or nothing (a generated stand-in of 2613 x 59).
"""
import argparse
import statistics
import sys
import time

import numpy as np
import GPy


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


def kernel(q):
    return GPy.kern.RBF(q, variance=1.0, lengthscale=1.0) + GPy.kern.Bias(q, 1.0) + GPy.kern.White(q, np.exp(-2))


def median_time(f, reps):
    f()
    ts = []
    for _ in range(reps):
        a = time.perf_counter()
        f()
        ts.append(time.perf_counter() - a)
    return statistics.median(ts)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", help="N x D .npy, normalised")
    p.add_argument("--reps", type=int, default=5)
    p.add_argument("--tclvm-ms", type=float, help="tclvm's ms per evaluation, for the ratio")
    a = p.parse_args()
    Y = np.load(a.data) if a.data else stand_in()
    N, D = Y.shape
    q, M = 3, 100
    X = pca(Y, q)
    idx = np.round(np.linspace(1, N, M)).astype(int) - 1
    Z = X[idx].copy()
    print(f"GPy {GPy.__version__}, numpy {np.__version__}; N = {N}, D = {D}, q = {q}, M = {M}")

    # FITC: one SparseGP per output column (GPy's FITC takes one column).
    lik = GPy.likelihoods.Gaussian(variance=1e-3)
    k = kernel(q)
    models = [GPy.core.SparseGP(X, Y[:, [d]], Z, k.copy(), lik.copy(),
                                inference_method=GPy.inference.latent_function_inference.FITC())
              for d in range(D)]

    def fitc_eval():
        # What one GP-LVM step needs from each column: the FITC inference with the
        # gradients for Z and the hyperparameters (parameters_changed), then the latent
        # gradient dL/dX from the same dL/dK_fu and dL/d diag K_ff (a SparseGP's X is data,
        # so GPy does not compute it unasked).
        total = 0.0
        for m in models:
            m.parameters_changed()
            g = m.grad_dict
            dX = m.kern.gradients_X(g["dL_dKnm"], m.X, m.Z) + m.kern.gradients_X_diag(g["dL_dKdiag"], m.X)
            total += m.objective_function() + 0.0 * dX[0, 0]
        return total

    fitc_s = median_time(fitc_eval, a.reps)
    print(f"GPy FITC (sum of {D} single-column models): {1e3 * fitc_s:9.1f} ms per objective+gradient")
    print(f"  objective at the start: {fitc_eval():.4f}")

    m = GPy.models.SparseGPLVM(Y, q, X=X.copy(), kernel=kernel(q), num_inducing=M)
    m.Z[:] = Z
    m.likelihood.variance = 1e-3

    def vardtc_eval():
        m.parameters_changed()  # inference and every gradient, X included (X is a parameter here)
        return m.objective_function()

    vardtc_s = median_time(vardtc_eval, a.reps)
    print(f"GPy SparseGPLVM (VarDTC, all {D} columns at once): {1e3 * vardtc_s:9.1f} ms per objective+gradient")
    if a.tclvm_ms:
        print(f"ratio GPy FITC / tclvm: {1e3 * fitc_s / a.tclvm_ms:.1f}x;  GPy VarDTC / tclvm: {1e3 * vardtc_s / a.tclvm_ms:.1f}x")


if __name__ == "__main__":
    sys.exit(main())
