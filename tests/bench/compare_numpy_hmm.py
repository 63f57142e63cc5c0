#!/usr/bin/python3
"""Baum-Welch of this project (core/hmm.cpp) against the same algorithm written in numpy.

Both sides run the k-bins start and a fixed number of Baum-Welch iterations (tol 0) on the same
data: log-domain emissions through the Cholesky factor, shifted per sample before exp, Rabiner's
scaled forward pass (with the same log-domain rescue of a step whose reachable states all
underflow), a backward pass normalised by its largest entry, the gamma / xi sums over all
sequences and the centred, regularised covariances. numpy is used as one would: every sum over
samples is one vectorised expression; only the forward and backward recursions loop over time,
because each step needs the previous one.

Prints both wall times (best of several runs), their ratio (target: C++ >= 5x faster) and the
largest differences of the fitted parameters. Exit status 1 when the parameters disagree.

    tests/bench/compare_numpy_hmm.py [--driver build/release/tests/bench/hmm_compare_driver]
                                     [--demos 4 --samples 3000 --dim 8 --states 5 --iterations 15]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

TINY_SCALE = 1e-280
MAX_EXPONENT = 700.0
EMPTY_STATE = 1e-10


def make_demos(count, T, D, seed):
    """smooth multi-channel strokes, a different time warp per demo, plus noise"""
    rng = np.random.default_rng(seed)
    demos = []
    for m in range(count):
        u = (np.arange(T) / (T - 1)) ** (0.85 + 0.1 * m)
        d = np.arange(D)
        s = np.sin(3.0 * u[:, None] + 0.7 * d) + 0.3 * np.cos(7.0 * u[:, None] * (d + 1))
        demos.append(s + rng.normal(0.0, 0.02, size=(T, D)))
    return demos


def allowed(topology, i, j, max_jump=1):
    return topology == "ergodic" or (i <= j <= i + max(1, max_jump))


def kbins(seqs, K, reg, topology):
    D = seqs[0].shape[1]
    X = np.vstack(seqs)
    bins = np.concatenate([(np.arange(len(s)) * K) // len(s) for s in seqs])
    counts = np.bincount(bins, minlength=K).astype(float)
    means = np.stack([X[bins == k].mean(axis=0) for k in range(K)])
    covs = []
    for k in range(K):
        Xc = X[bins == k] - means[k]
        covs.append(Xc.T @ Xc / counts[k] + reg * np.eye(D))
    bin_length = max(2.0, len(X) / len(seqs) / K)
    A = np.zeros((K, K))
    for i in range(K):
        moves = [j for j in range(K) if j != i and allowed(topology, i, j)]
        if not moves:
            A[i, i] = 1.0
            continue
        A[i, i] = 1.0 - 1.0 / bin_length
        A[i, moves] = 1.0 / bin_length / len(moves)
    if topology == "ergodic":
        pi = np.full(K, 1.0 / K)
    else:
        pi = np.zeros(K)
        pi[0] = 1.0
    return pi, A, means, covs


def log_emissions(X, means, covs):
    """log N(x_n | mu_k, S_k), (N, K)"""
    N, D = X.shape
    out = np.empty((N, len(means)))
    for k, (mu, S) in enumerate(zip(means, covs)):
        L = np.linalg.cholesky(S)
        Z = np.linalg.solve(L, (X - mu).T)  # the whitening, one solve for all samples
        out[:, k] = -0.5 * (D * np.log(2.0 * np.pi) + 2.0 * np.log(np.diag(L)).sum() + (Z * Z).sum(axis=0))
    return out


def forward(A, pi, log_b):
    T, K = log_b.shape
    shift = log_b.max(axis=1)
    b = np.exp(log_b - shift[:, None])
    alpha = np.empty((T, K))
    c = np.empty(T)
    for t in range(T):
        pred = pi if t == 0 else alpha[t - 1] @ A
        u = pred * b[t]
        s = u.sum()
        if not s > TINY_SCALE:
            reach = pred > 0.0
            best = np.max(np.log(pred[reach]) + log_b[t, reach])
            b[t] = np.where(reach, np.exp(np.minimum(log_b[t] - best, MAX_EXPONENT)), 0.0)
            u = pred * b[t]
            s = u.sum()
            shift[t] = best
        alpha[t] = u / s
        c[t] = s
    return alpha, b, c, float(np.sum(np.log(c) + shift))


def backward(A, b, alpha, c):
    T, K = alpha.shape
    gamma = np.empty((T, K))
    w = np.empty((T, K))
    beta = np.ones(K)
    for t in range(T - 1, -1, -1):
        z = alpha[t] @ beta
        gamma[t] = alpha[t] * beta / z
        if t == 0:
            w[t] = 0.0
            break
        w[t] = b[t] * beta / (c[t] * z)
        nxt = A @ w[t]
        beta = nxt / nxt.max()
    return gamma, w


def baum_welch(seqs, K, iterations, reg, topology):
    pi, A, means, covs = kbins(seqs, K, reg, topology)
    X = np.vstack(seqs)
    starts = np.cumsum([0] + [len(s) for s in seqs])[:-1]
    history = []

    def e_step(posteriors):
        log_b = log_emissions(X, means, covs)
        alphas, gammas, ws, total = [], [], [], 0.0
        for o, s in zip(starts, seqs):
            alpha, b, c, ll = forward(A, pi, log_b[o:o + len(s)])
            total += ll
            if posteriors:
                gamma, w = backward(A, b, alpha, c)
                alphas.append(alpha)
                gammas.append(gamma)
                ws.append(w)
        if not posteriors:
            return total, None, None, None
        return total, np.vstack(alphas), np.vstack(gammas), np.vstack(ws)

    for _ in range(iterations):
        ll, alpha, gamma, w = e_step(True)
        history.append(ll)
        pi = gamma[starts].sum(axis=0)
        pi = pi / pi.sum()
        # w is 0 at each sequence's first sample: one product covers every sequence
        xi = (alpha[:-1].T @ w[1:]) * A
        rows = xi.sum(axis=1)
        keep = rows > 0.0
        A = A.copy()
        A[keep] = xi[keep] / rows[keep, None]
        occupancy = gamma.sum(axis=0)
        for k in range(K):
            if not occupancy[k] > EMPTY_STATE:
                continue
            mu = X.T @ gamma[:, k] / occupancy[k]
            Xc = X - mu
            S = (Xc * gamma[:, k, None]).T @ Xc / occupancy[k]
            S = 0.5 * (S + S.T) + reg * np.eye(X.shape[1])
            means[k] = mu
            covs[k] = S
    ll, _, _, _ = e_step(False)
    history.append(ll)
    return {"initial": pi, "transition": A, "means": means, "covariances": np.array(covs),
            "loglik": ll, "history": np.array(history)}


def default_driver():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    for preset in ("release", "dev"):
        path = os.path.join(root, "build", preset, "tests", "bench", "hmm_compare_driver")
        if os.path.exists(path):
            return path
    return None


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--driver", default=default_driver(), help="path of hmm_compare_driver (release build)")
    p.add_argument("--demos", type=int, default=4)
    p.add_argument("--samples", type=int, default=3000)
    p.add_argument("--dim", type=int, default=8)
    p.add_argument("--states", type=int, default=5)
    p.add_argument("--iterations", type=int, default=15)
    p.add_argument("--topology", choices=["left-right", "ergodic"], default="left-right")
    p.add_argument("--repeats", type=int, default=3, help="runs per side; the best time counts")
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()
    if not args.driver or not os.path.exists(args.driver):
        sys.exit("no hmm_compare_driver found: build it (cmake --preset release && "
                 "cmake --build build/release --target hmm_compare_driver) or pass --driver")

    seqs = make_demos(args.demos, args.samples, args.dim, args.seed)
    reg = 1e-6
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        f.write(f"{len(seqs)} {args.dim}\n")
        for s in seqs:
            f.write(f"{len(s)}\n")
            np.savetxt(f, s, fmt="%.17g")
        path = f.name
    try:
        run = subprocess.run([args.driver, path, str(args.states), str(args.iterations), args.topology,
                              str(max(5, args.repeats))], capture_output=True, text=True, check=False)
    finally:
        os.unlink(path)
    if run.returncode != 0:
        sys.exit(f"hmm_compare_driver failed ({run.returncode}): {run.stderr.strip()}")
    ours = json.loads(run.stdout)

    best = float("inf")
    for _ in range(args.repeats):
        start = time.perf_counter()
        ref = baum_welch(seqs, args.states, args.iterations, reg, args.topology)
        best = min(best, time.perf_counter() - start)

    def diff(key):
        return float(np.max(np.abs(np.asarray(ours[key]) - np.asarray(ref[key]))))

    ratio = best / ours["seconds"]
    print(f"Baum-Welch: {args.demos} x {args.samples} samples, D={args.dim}, K={args.states}, "
          f"{args.iterations} iterations, {args.topology} (k-bins start included)")
    print(f"  numpy     {best * 1e3:10.1f} ms")
    print(f"  C++       {ours['seconds'] * 1e3:10.1f} ms")
    print(f"  ratio     {ratio:10.1f} x   (target >= 5x: {'met' if ratio >= 5 else 'NOT met'})")
    rel_ll = abs(ours["loglik"] - ref["loglik"]) / abs(ref["loglik"])
    rel_hist = float(np.max(np.abs(np.asarray(ours["history"]) - ref["history"]) / np.abs(ref["history"])))
    print("  largest differences (C++ - numpy):")
    print(f"    log-likelihood   {rel_ll:.2e} relative ({ours['loglik']:.10g} vs {ref['loglik']:.10g})")
    print(f"    history          {rel_hist:.2e} relative, over {len(ref['history'])} values")
    worst = 0.0
    for key in ("initial", "transition", "means", "covariances"):
        d = diff(key)
        scale = float(np.max(np.abs(ref[key])))
        worst = max(worst, d / scale)
        print(f"    {key:16s} {d:.2e} absolute ({d / scale:.2e} of the largest entry)")
    agree = worst < 1e-6 and rel_ll < 1e-9
    print(f"  parameters {'agree' if agree else 'DISAGREE'}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
