#!/usr/bin/python3
"""EM of this project against scikit-learn's GaussianMixture on the same data from the same start.

    tests/bench/compare_sklearn.py [--em-compare PATH] [--iterations N] [--repeats R]

For each case (the paper's 5 demos x 40 samples, D=4, K=7; the thesis' 4 demos x 3000 samples,
D=9, K=5) it synthesises demonstrations, writes the data CSV and an initial mixture (equal time
bins) as JSON, runs scikit-learn's GaussianMixture(covariance_type='full', reg_covar=reg, tol=0,
max_iter=N) from that start (weights_init, means_init, precisions_init) and this project's
em_compare (tests/bench/em_compare.cpp, built with `cmake --preset release`) with the same
iteration count, and prints the best-of-R wall time of each, their ratio, and the largest
relative difference of every fitted parameter: max |ours - sklearn| / max |sklearn| over each
component's weight, mean and covariance, and of the total log-likelihood. Times are CPU times
of this process (other load on a shared machine inflates wall times, unevenly); wall times are
printed too.

Run it with Debian's python3 (python3-sklearn 1.2.1, python3-numpy). Exit status 1 when the
parameters differ by more than 1e-9 relative.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import warnings

try:
    import numpy as np
    from scipy import linalg
    from sklearn import __version__ as sklearn_version
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.mixture import GaussianMixture
except ImportError as e:  # the script is useless without them; say which package to install
    sys.exit(f"compare_sklearn: {e}; install python3-sklearn and python3-numpy (Debian), run with /usr/bin/python3")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REG = 1e-6
AGREEMENT = 1e-9


def gesture_demos(rng, demos, samples, channels):
    """Demonstrations of one multi-stroke gesture: piecewise-smooth strokes between waypoints,
    each demo with its own timing jitter, amplitude scaling and sensor noise."""
    waypoints = rng.normal(0.0, 0.05, size=(7, channels))
    rows = []
    for m in range(demos):
        t = np.linspace(0.0, 1.0, samples)
        warp = np.clip(t + 0.03 * np.sin(2 * np.pi * t) * rng.normal(), 0.0, 1.0)
        seg = np.minimum((warp * (len(waypoints) - 1)).astype(int), len(waypoints) - 2)
        u = warp * (len(waypoints) - 1) - seg
        s = u * u * u * (10 - 15 * u + 6 * u * u)  # minimum-jerk between waypoints
        path = waypoints[seg] + (waypoints[seg + 1] - waypoints[seg]) * s[:, None]
        path *= 1.0 + 0.05 * rng.normal()
        path += rng.normal(0.0, 0.002, size=path.shape)
        rows.append(np.column_stack([t * (samples - 1) * 0.025, path]))
    return np.vstack(rows)


def time_bin_start(X, k):
    """Equal bins of column 0: counts, means and covariances (+ reg) of each bin."""
    t = X[:, 0]
    edges = np.linspace(t.min(), t.max(), k + 1)
    labels = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, k - 1)
    weights, means, covs = [], [], []
    for c in range(k):
        part = X[labels == c]
        mu = part.mean(axis=0)
        diff = part - mu
        weights.append(len(part) / len(X))
        means.append(mu)
        covs.append(diff.T @ diff / len(part) + REG * np.eye(X.shape[1]))
    return np.array(weights), np.array(means), np.array(covs)


def precisions(covs):
    # the inverse through the Cholesky factor (what scikit-learn wants as its start)
    eye = np.eye(covs.shape[1])
    return np.array([linalg.cho_solve(linalg.cho_factor(c, lower=True), eye) for c in covs])


def run_sklearn(X, start, iterations, repeats):
    """The fitted model, its total log-likelihood, and the best wall and CPU time of a fit."""
    weights, means, covs = start
    best_wall = best_cpu = float("inf")
    for _ in range(repeats):
        gm = GaussianMixture(len(weights), covariance_type="full", reg_covar=REG, tol=0.0, max_iter=iterations,
                             weights_init=weights, means_init=means, precisions_init=precisions(covs),
                             init_params="random_from_data", random_state=0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            w0, c0 = time.perf_counter(), time.process_time()
            gm.fit(X)
            best_cpu = min(best_cpu, time.process_time() - c0)
            best_wall = min(best_wall, time.perf_counter() - w0)
    loglik = gm.score(X) * len(X)
    return gm, loglik, best_wall, best_cpu


def run_ours(binary, X, start, iterations, repeats, workdir, name):
    weights, means, covs = start
    data_path = os.path.join(workdir, name + ".csv")
    init_path = os.path.join(workdir, name + "_init.json")
    header = ",".join(["t"] + [f"c{i}" for i in range(1, X.shape[1])])
    np.savetxt(data_path, X, delimiter=",", header=header, comments="", fmt="%.17g")
    with open(init_path, "w") as f:
        json.dump({"weights": weights.tolist(), "means": means.tolist(), "covariances": covs.tolist()}, f)
    out = subprocess.run([binary, data_path, init_path, "--max-iter", str(iterations), "--tol", "0", "--reg",
                          repr(REG), "--repeats", str(repeats)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def relative(ours, ref):
    ours, ref = np.asarray(ours, dtype=float), np.asarray(ref, dtype=float)
    return float(np.max(np.abs(ours - ref)) / max(np.max(np.abs(ref)), 1e-300))


def compare(name, X, k, binary, iterations, repeats, workdir):
    start = time_bin_start(X, k)
    gm, sk_loglik, sk_wall, sk_cpu = run_sklearn(X, start, iterations, repeats)
    ours = run_ours(binary, X, start, iterations, repeats, workdir, name)
    n, d = X.shape
    diffs = {
        "weights": max(relative(ours["weights"][c], gm.weights_[c]) for c in range(k)),
        "means": max(relative(ours["means"][c], gm.means_[c]) for c in range(k)),
        "covariances": max(relative(ours["covariances"][c], gm.covariances_[c]) for c in range(k)),
        "loglik": relative(ours["loglik"], sk_loglik),
        "last E-step mean loglik": relative(ours["history"][-1], gm.lower_bound_),
    }
    ours_cpu = max(ours["cpu_seconds_best"], 1e-9)
    ratio = sk_cpu / ours_cpu
    madds = n * k * d * d * iterations
    print(f"\n{name}: N={n} D={d} K={k}, {iterations} iterations from the same start, best of {repeats}")
    print(f"  scikit-learn {sklearn_version}: {sk_cpu * 1e3:9.3f} ms CPU, {sk_wall * 1e3:9.3f} ms wall "
          f"({sk_cpu / iterations * 1e6:8.1f} us/iter)")
    print(f"  this project ({ours['instruction_set']}): {ours_cpu * 1e3:9.3f} ms CPU, "
          f"{ours['seconds_best'] * 1e3:9.3f} ms wall ({ours_cpu / iterations * 1e6:8.1f} us/iter, "
          f"{madds / ours_cpu / 1e9:.1f} G multiply-adds/s counting N*K*D^2 per iteration)")
    print(f"  speed-up: {ratio:.1f}x (CPU time), {sk_wall / ours['seconds_best']:.1f}x (wall)")
    worst = 0.0
    for key, value in diffs.items():
        print(f"  max relative difference, {key:24s} {value:.2e}")
        worst = max(worst, value)
    ok = worst <= AGREEMENT
    print(f"  agreement to {AGREEMENT:g}: {'yes' if ok else 'NO'}")
    return ok, ratio


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--em-compare", default=os.path.join(ROOT, "build", "release", "tests", "bench", "em_compare"),
                        help="the em_compare executable (default: the release build's)")
    parser.add_argument("--iterations", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    if not os.access(args.em_compare, os.X_OK):
        sys.exit(f"compare_sklearn: {args.em_compare} not found; build it: cmake --preset release && "
                 "cmake --build build/release --target em_compare")

    rng = np.random.default_rng(20130709)
    cases = [
        ("paper 5x40", gesture_demos(rng, 5, 40, 3), 7, max(args.repeats, 20)),
        ("thesis 4x3000", gesture_demos(rng, 4, 3000, 8), 5, args.repeats),
    ]
    all_ok = True
    with tempfile.TemporaryDirectory() as workdir:
        for name, X, k, repeats in cases:
            ok, _ = compare(name.replace(" ", "_"), X, k, args.em_compare, args.iterations, repeats, workdir)
            all_ok = all_ok and ok
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
