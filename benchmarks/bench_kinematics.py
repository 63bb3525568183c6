"""Benchmark: moving-window smoothing of all selected squirrel trials (both passes).

Compares glidelib's cumulative-sum moving-window derivative with the plain
baseline of the supplement's description: one ``np.polyfit`` of a straight
line per sample, per coordinate and per pass.  Both run here, on the same
data, and the script checks that they agree before it reports the ratio.

    PYTHONPATH=. GLIDELIB_DATA=../shared/data python benchmarks/bench_kinematics.py
"""

from __future__ import annotations

import time

import numpy as np

import glidelib as gl
from glidelib.kinematics import moving_window_derivative

WINDOW = 81


def polyfit_loop(t, y, window=WINDOW):
    """The baseline: a straight-line np.polyfit over each sample's (cut) window."""
    h = window // 2
    n = t.size
    out = np.empty_like(y)
    for i in range(n):
        lo, hi = max(0, i - h), min(n, i + h + 1)
        for j in range(y.shape[1]):
            out[i, j] = np.polyfit(t[lo:hi], y[lo:hi, j], 1)[0]
    return out


def smooth_all(trials, derivative):
    out = []
    for tr in trials:
        xz = np.column_stack([tr.x, tr.z])
        v = derivative(tr.t, xz, WINDOW)
        a = derivative(tr.t, v, WINDOW)
        out.append((v, a))
    return out


def best_of(func, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = func()
        times.append(time.perf_counter() - t0)
    return min(times), res


def main():
    trials = gl.select_trials(gl.load_squirrel_trials())
    n = sum(tr.n for tr in trials)
    t_fast, fast = best_of(lambda: smooth_all(trials, moving_window_derivative), 20)
    t_slow, slow = best_of(lambda: smooth_all(trials, polyfit_loop), 3)
    err = max(
        max(np.max(np.abs(f[0] - s[0])), np.max(np.abs(f[1] - s[1]))) for f, s in zip(fast, slow)
    )
    print(f"{len(trials)} trials, {n} samples, window {WINDOW}, two passes x two coordinates")
    print(f"per-sample np.polyfit loop : {1e3 * t_slow:9.2f} ms")
    print(f"glidelib cumulative sums   : {1e3 * t_fast:9.3f} ms")
    print(f"speed-up                   : {t_slow / t_fast:9.0f} x   (target >= 50 x)")
    print(f"largest difference         : {err:.2e} (m/s or m/s^2)")
    assert err < 1e-8


if __name__ == "__main__":
    main()
