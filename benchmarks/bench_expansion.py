"""Benchmark: numeric expansion coefficients from the lambdified SymPy derivation.

Baseline (measured in the same run): substituting the numbers into the
SymPy expressions with ``expr.subs(...)``, the plain way to evaluate a
symbolic result.  Also times a full local manifold expansion and a
heteroclinic orbit for the airfoil snake at pitch 5 deg.

    PYTHONPATH=. GLIDELIB_DATA=../shared/data python benchmarks/bench_expansion.py
"""

import time

import numpy as np

import glidelib as gl
from glidelib import expansion as gx


def best_of(fn, repeat=5, number=20):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return min(times)


def main():
    curves = gl.load_glider("airfoil snake").curves
    pitch = np.deg2rad(5.0)
    saddle = next(e for e in gl.equilibria(curves, pitch) if e.kind == "saddle")

    t0 = time.perf_counter()
    derived = gx.symbolic_polar_expansion(3)
    gl.polar_expansion(curves, saddle)
    gl.manifold_expansion(curves, saddle)
    first = time.perf_counter() - t0
    print(f"first call (SymPy derivation + lambdify, cached afterwards): {first:.2f} s")

    s = gx.expansion_symbols()
    cl = [float(curves.cl(saddle.alpha, n)) for n in range(4)]
    cd = [float(curves.cd(saddle.alpha, n)) for n in range(4)]
    subs = {s["v"]: saddle.v, **dict(zip(s["CL"], cl)), **dict(zip(s["CD"], cd))}

    def baseline():
        return [float(e.subs(subs)) for e in derived.values()]

    def lambdified():
        return gl.polar_expansion(curves, saddle)

    ref = dict(zip(derived, baseline()))
    got = lambdified().coefficients
    assert max(abs(got[k] - v) for k, v in ref.items()) < 1e-12

    t_base = best_of(baseline, number=3)
    t_fast = best_of(lambdified)
    print(f"expansion coefficients: SymPy subs {1e3 * t_base:.2f} ms, lambdified {1e3 * t_fast:.3f} ms, "
          f"ratio {t_base / t_fast:.0f}x")
    t_man = best_of(lambda: gl.manifold_expansion(curves, saddle))
    print(f"manifold_expansion (all coefficients a, b, c1, ...): {1e3 * t_man:.3f} ms")
    t_orbit = best_of(lambda: gl.terminal_velocity_manifold(curves, pitch), repeat=3, number=1)
    print(f"terminal_velocity_manifold at 5 deg (heteroclinic + continuation): {t_orbit:.3f} s")


if __name__ == "__main__":
    main()
