"""Degree-6 polynomial roots in C (csrc/bg_polyroots.c) beside numpy: a speed sweep of random
3-DOF models M q'' + v C1 q' + (g K0 + v^2 K2) q, their characteristic polynomials
det(M s^2 + v C1 s + g K0 + v^2 K2) (coefficients built before timing), solved cold
(bg_poly_roots_many), warm-started along the sweep (bg_poly_roots_sweep), and by
numpy.linalg.eigvals of the companion matrices and of the 6 x 6 state matrices (batched,
prebuilt). Per polynomial; ratios against the state-matrix eigvals."""

import numpy as np


def _problems(n_models, n_speeds, rng):
    """Coefficients (n_models * n_speeds, 7) along each model's 0..10 m/s sweep, and the state
    matrices (same rows, 6, 6)."""
    from test_polyroots import mechanical, second_order_determinant, state_matrix
    v = np.linspace(0.0, 10.0, n_speeds)[:, None, None]
    coefficients, states = [], []
    for _ in range(n_models):
        M, C1, K0, K2 = mechanical(rng, 3)
        C, K = v * C1, 9.81 * K0 + v * v * K2
        coefficients.append(second_order_determinant(M, C, K))
        states.extend(state_matrix(M, Ck, Kk) for Ck, Kk in zip(C, K))
    return np.concatenate(coefficients), np.array(states)


def run(table, quick):
    from bench.run import timeit          # bench/run.py has put tests/ on sys.path
    import polyroots_c
    if polyroots_c._FNS is None:
        table.note("polynomial roots: the compiled kernels are not available; group skipped")
        return
    n_models, n_speeds = (20, 100) if quick else (100, 1000)
    a, states = _problems(n_models, n_speeds, np.random.default_rng(0))
    n = a.shape[0]
    companion = np.zeros((n, 6, 6))
    companion[:, 0, :] = -a[:, 1:] / a[:, :1]
    companion[:, np.arange(1, 6), np.arange(5)] = 1.0
    group = f"degree-6 roots, {n_models} 3-DOF models x {n_speeds} speeds, 1 thread"
    ref = timeit(lambda: np.linalg.eigvals(states), repeat=3)
    table.add(group, "numpy.linalg.eigvals, prebuilt (N,6,6) state matrices", "per point", ref,
              n)
    table.add(group, "numpy.linalg.eigvals, prebuilt (N,6,6) companion matrices", "per point",
              timeit(lambda: np.linalg.eigvals(companion), repeat=3), n)
    table.add(group, "bg_poly_roots_many (cold: QR, Aberth, compensated Newton)", "per point",
              timeit(lambda: polyroots_c.roots(a), repeat=5), n)
    table.add(group, "bg_poly_roots_sweep (warm-started along each sweep)", "per point",
              timeit(lambda: polyroots_c.sweep(a), repeat=5), n, goal=("ratio", 20))
    cold, _ = polyroots_c.roots(a)
    warm, _, n_warm = polyroots_c.sweep(a)
    eig = np.sort(np.linalg.eigvals(states), axis=-1)
    table.note(f"polynomial roots: warm starts accepted on {n_warm / n:.1%} of the points; "
               f"sweep vs cold max relative difference "
               f"{(np.abs(warm - cold) / np.abs(cold)).max():.1e}; cold vs state-matrix eigvals "
               f"median relative difference {np.median(np.abs(eig - cold) / np.abs(cold)):.1e}")
