"""Ch. 3.1 of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): the Routh-Hurwitz and Lienard-Chipart criteria and (3.6)-(3.12), the
"Fatto" and the remark of 3.1.1, the speed dependence of the coefficients and the stability
boundaries of 3.1.2; symbolic, on seeded random quartics (derive.claims.thesis.quartics) and on
derive.charpoly's coefficients."""

import functools

import numpy as np
import sympy as sp

from ... import charpoly
from .checks import generic_matrix, zero
from .. import Part
from .ledger import claim, fmt
from .quartics import fact_conditions, hurwitz_minors, lienard_chipart, random_quartics
from .reference import B, benchmark_point, made, num, ours, v


@functools.lru_cache(maxsize=None)
def _quartic_facts():
    rows = random_quartics()
    stable = [bool(np.all(r.real < 0)) for _, r in rows]
    facts = {"count": len(rows), "stable": sum(stable)}
    for variant in (1, 2, 3, 4):
        facts[f"lc{variant}"] = all(lienard_chipart(a, variant) == s for (a, _), s in zip(rows, stable))
    facts["hurwitz"] = all((all(x > 0 for x in hurwitz_minors(a))) == s
                           for (a, _), s in zip(rows, stable))
    facts["fact"] = all(fact_conditions(a) == s for (a, _), s in zip(rows, stable))
    facts["gamma"] = all(a[2] > 0 for (a, _), s in zip(rows, stable) if s)
    facts["positive"] = all(all(x > 0 for x in a) for (a, _), s in zip(rows, stable) if s)
    return facts


def _section31():
    """ch. 3.1 and 3.1.1."""
    qf = _quartic_facts()
    out = []
    nq = f"{qf['count']} seeded random quartics ({qf['stable']} stable), roots by construction"
    lin, coef = ours()
    pt = benchmark_point()
    a0b = num(coef["a0"], pt)
    out.append(claim(
        "thesis:(3.6)", "ch. 3.1, eq. (3.6)",
        r"f(\lambda) \equiv a_0\lambda^n + a_1\lambda^{n-1} + \dots + a_{n-1}\lambda + a_n,\ a_0 > 0",
        "holds" if a0b > 0 else "wrong", test="test_section31_definitions",
        note=f"A definition; the bicycle's polynomial (3.5) has this form with a_0 = alpha = det M = "
             f"{fmt(a0b)} kg^2 m^4 > 0 at the benchmark."))
    a = sp.symbols("a0:5")
    H4 = sp.Matrix([[a[1], a[3], 0, 0], [a[0], a[2], a[4], 0], [0, a[1], a[3], 0], [0, a[0], a[2], a[4]]])
    minors = [H4[:k, :k].det() for k in range(1, 5)]
    ours_minors = hurwitz_minors(a)
    hm_ok = all(sp.expand(x - y) == 0 for x, y in zip(minors, ours_minors)) and \
        sp.expand(minors[1] - sp.Matrix([[a[1], a[3]], [a[0], a[2]]]).det()) == 0
    out.append(claim(
        "thesis:3.1-hurwitz-determinants", "ch. 3.1, Hurwitz determinants",
        r"\Delta_1 = a_1,\ \Delta_2 = \begin{vmatrix} a_1 & a_3 \\ a_0 & a_2 \end{vmatrix},\ \dots,"
        r"\ \Delta_p = |a_1\, a_3\, a_5 \dots;\ a_0\, a_2\, a_4 \dots;\ 0\, a_1\, a_3 \dots;\ \dots\ a_p|,"
        r"\ a_j = 0 \text{ for } j > n",
        "holds" if hm_ok else "wrong", test="test_section31_definitions",
        note="For n = 4 the leading minors of the printed Hurwitz matrix are a1, a1 a2 - a0 a3, "
             "a3 (a1 a2 - a0 a3) - a1^2 a4 and a4 Delta_3 (symbolic)."))
    out.append(claim(
        "thesis:3.1-routh-hurwitz", "ch. 3.1, Routh-Hurwitz conditions",
        "The roots of (3.6) have negative real part if and only if Delta_1 > 0, ..., Delta_n > 0.",
        "holds" if qf["hurwitz"] else "wrong", test="test_section31_quartic_criteria",
        note=f"A theorem (Gantmacher); checked for n = 4 on {nq}: agreement in every case."))
    out.append(claim(
        "thesis:3.1-positive-coefficients", "ch. 3.1",
        "Positivity of all coefficients of (3.6) is a necessary but not sufficient condition for "
        "stability.",
        "holds" if qf["positive"] else "wrong", test="test_section31_quartic_criteria",
        note=f"Necessary: every stable one of {nq} has positive coefficients. Not sufficient: "
             "s^4 + s^3 + s^2 + s + 1 has the roots exp(+-2 pi i/5), exp(+-4 pi i/5), two with real "
             "part cos(72 deg) > 0."))
    lc = all(qf[f"lc{k}"] for k in (1, 2, 3, 4))
    out.append(claim(
        "thesis:3.1-lienard-chipart", "ch. 3.1, Lienard-Chipart conditions",
        "The roots of (3.6) have negative real part iff one of the equivalent conditions holds: "
        "1. a_n, a_{n-2}, ... > 0 and Delta_1, Delta_3, ... > 0; 2. a_n, a_{n-2}, ... > 0 and "
        "Delta_2, Delta_4, ... > 0; 3. a_n, a_{n-1}, a_{n-3}, ... > 0 and Delta_1, Delta_3, ... > 0; "
        "4. a_n, a_{n-1}, a_{n-3}, ... > 0 and Delta_2, Delta_4, ... > 0.",
        "holds" if lc else "wrong", test="test_section31_quartic_criteria",
        note=f"For n = 4 (a0 > 0), all four variants agree with the roots on {nq} "
             "(and the property test of the test module, with hypothesis)."))
    alpha_b = a0b
    out.append(claim(
        "thesis:(3.7)", "ch. 3.1.1, eq. (3.7)", r"\alpha = \det M > 0 \text{ because } M "
        r"\text{ is positive definite}",
        "holds" if alpha_b > 0 else "wrong", test="test_section31_definitions",
        note=f"det M = {fmt(alpha_b)} at the benchmark; M positive definite on random bicycles "
             "(test); a positive definite matrix has a positive determinant."))
    for eq, cond, txt in (("(3.8)", "epsilon", r"\epsilon > 0"), ("(3.9)", "delta", r"\delta > 0"),
                          ("(3.10)", "beta", r"\beta > 0")):
        out.append(claim(
            f"thesis:{eq}", f"ch. 3.1.1, eq. {eq}",
            txt + " (one of the conditions of Lienard-Chipart, variant 4, for the bicycle: "
            r"a_4 = \epsilon, a_3 = \delta, a_1 = \beta)",
            "holds" if qf["lc4"] else "wrong", test="test_section31_quartic_criteria",
            note=f"Variant 4 for n = 4 is a4, a3, a1 > 0 and Delta_2, Delta_4 > 0; it agrees with the "
                 f"roots on {nq}."))
    D1, D2, D3, D4 = hurwitz_minors(a)
    d2_ok = sp.expand(D2 - (a[1] * a[2] - a[0] * a[3])) == 0 and sp.expand(minors[1] - D2) == 0
    out.append(claim(
        "thesis:(3.11)", "ch. 3.1.1, eq. (3.11)", r"\Delta_2 = \beta\gamma - \alpha\delta > 0",
        "holds" if (d2_ok and qf["lc4"]) else "wrong", test="test_section31_definitions",
        note="Delta_2 of the Hurwitz matrix with a0..a4 = alpha..epsilon (symbolic)."))
    d4_ok = (sp.expand(minors[3] - a[4] * (a[3] * (a[1] * a[2] - a[0] * a[3]) - a[1]**2 * a[4])) == 0
             and sp.expand(D3 - (a[3] * D2 - a[1]**2 * a[4])) == 0)
    out.append(claim(
        "thesis:(3.12)", "ch. 3.1.1, eq. (3.12) and the line before",
        r"\Delta_4 = \epsilon(\delta(\beta\gamma - \alpha\delta) - \beta^2\epsilon) > 0; with (3.8) "
        r"it may be replaced by \tilde\Delta_4 := \delta(\beta\gamma - \alpha\delta) - \beta^2\epsilon "
        r"= \delta\Delta_2 - \beta^2\epsilon > 0",
        "holds" if (d4_ok and qf["lc4"]) else "wrong", test="test_section31_definitions",
        note="Delta_4 = epsilon Delta_3 (symbolic, the 4 x 4 Hurwitz matrix), so given epsilon > 0, "
             "Delta_4 > 0 iff tilde Delta_4 = Delta_3 > 0."))
    fact_identity = sp.expand(D3 - (a[3] * D2 - a[1]**2 * a[4])) == 0
    out.append(claim(
        "thesis:3.1.1-fact", "ch. 3.1.1, \"Fatto\" and its proof",
        "Fact. The stability conditions are equivalent to beta, delta, epsilon, tilde Delta_4 > 0. "
        "Proof: if beta, delta, epsilon, tilde Delta_4 > 0, then Delta_2 = (1/delta)(delta Delta_2) "
        "= (1/delta)(tilde Delta_4 + beta^2 epsilon) > 0.",
        "holds" if (fact_identity and qf["fact"]) else "wrong", test="test_section31_fact_and_remark",
        note=f"The proof's identity delta Delta_2 = tilde Delta_4 + beta^2 epsilon is exact "
             f"(symbolic); the equivalence with the roots holds on {nq}."))
    out.append(claim(
        "thesis:3.1.1-remark", "ch. 3.1.1, \"Osservazione\"",
        "Remark. If the stability conditions (3.8)-(3.12) hold, then gamma > 0, which is therefore a "
        "necessary condition for stability.",
        "holds" if qf["gamma"] else "wrong", test="test_section31_fact_and_remark",
        note=f"beta gamma = Delta_2 + alpha delta > 0 with alpha, beta, delta > 0; every stable one of "
             f"{nq} has gamma > 0."))
    return out


@functools.lru_cache(maxsize=None)
def _speed_facts():
    """Speed structure of our coefficients and numbers at the benchmark."""
    lin, coef = ours()
    # K2's first column vanishes (exact), so for M, C1, K0 generic and K2 = [[0, h12], [0, h22]]
    # the polynomial has the printed powers of v (symbolic identity, generic entries)
    k2_col = zero(lin["K2"][0, 0]) and zero(lin["K2"][1, 0])
    Mg, C1g, K0g = generic_matrix("m"), generic_matrix("c"), generic_matrix("k")
    K2g = sp.Matrix([[0, sp.Symbol("h12")], [0, sp.Symbol("h22")]])
    g_, s_ = sp.symbols("g s")
    direct = sp.expand((Mg * s_**2 + v * C1g * s_ + g_ * K0g + v**2 * K2g).det())
    sc = charpoly.speed_coefficients(Mg, C1g, K0g, K2g, g=g_)
    polys = charpoly.polynomial_in_s(sc)
    generic = sp.expand(direct - sum(a * s_**(4 - k) for k, a in enumerate(polys))) == 0
    r0, r2, r4 = charpoly.hurwitz_coefficients(*sc)
    syms = sp.symbols("A0 B1 C0 C2 D1 D3 E0 E2")
    ps = charpoly.polynomial_in_s(syms)
    R0, R2, R4 = charpoly.hurwitz_coefficients(*syms)
    d3_ok = sp.expand(charpoly.hurwitz_delta3(ps) - v**2 * (R4 * v**4 + R2 * v**2 + R0)) == 0
    pt = benchmark_point()
    nums = {k: num(e, pt) for k, e in coef.items()}
    return (k2_col and generic), d3_ok, nums


def _section312():
    """ch. 3.1.2."""
    out = []
    structure, d3_ok, nums = _speed_facts()
    out.append(claim(
        "thesis:3.1.2-speed-polynomials", "ch. 3.1.2",
        r"\epsilon = e_0 + e_2V^2,\ \delta = d_1V + d_3V^3,\ \beta = b_1V,\ "
        r"\tilde\Delta_4 = V^2(r_4V^4 + r_2V^2 + r_0), with e_0 .. r_0 independent of V",
        "holds" if (structure and d3_ok) else "wrong", test="test_section312_speed_structure",
        note="Exact: K2 of derive.linearize has a vanishing first column, and for such K2 (other "
             "entries generic) det(M s^2 + v C1 s + g K0 + v^2 K2) has exactly these powers of v (no "
             "v^4 in epsilon: det K2 = 0) and Delta_3 factors as printed (symbolic)."))
    lin, coef = ours()
    pt = benchmark_point()
    K0 = lin["K0"]
    sym = zero(K0[0, 1] - K0[1, 0])
    k11 = num(K0[0, 0], pt)
    Mn = np.array(lin["M"].xreplace(pt).evalf(30), float)
    Kn = np.array((B["g"] * K0).xreplace(pt).evalf(30), float)
    s2 = np.linalg.eigvals(-np.linalg.solve(Mn, Kn))          # s^2 at v = 0
    ev0 = np.concatenate([np.sqrt(s2.astype(complex)), -np.sqrt(s2.astype(complex))])
    out.append(claim(
        "thesis:3.1.2-unstable-at-rest", "ch. 3.1.2",
        "\"Physically we know that a bicycle is unstable at zero speed.\"",
        "holds" if (sym and k11 < 0 and ev0.real.max() > 0) else "wrong",
        test="test_section312_unstable_at_rest",
        note=f"At v = 0, K = g K0 is symmetric (exact) with K0[0,0] = m_T z_T < 0 for a mass centre "
             f"above the ground ({fmt(k11)} kg m at the benchmark), so K is not positive "
             f"semidefinite and M s^2 + K has a real root s > 0 (benchmark: largest real part "
             f"{fmt(ev0.real.max())} 1/s)."))
    # crossing conditions, exact for a quartic with the root i w
    w, p2, q2, al = sp.symbols("w p q alpha", positive=True)
    s = sp.Symbol("s")
    quartic = sp.Poly(sp.expand(al * (s**2 + w**2) * (s**2 + p2 * s + q2)), s).all_coeffs()
    cross_ok = sp.expand(charpoly.hurwitz_delta3(quartic)) == 0
    re_im = sp.expand((al * s**4 + sp.Symbol("b") * s**3 + sp.Symbol("g") * s**2 + sp.Symbol("d") * s
                       + sp.Symbol("e")).xreplace({s: sp.I * w}))
    al_, b_, g_, d_, e_ = al, sp.Symbol("b"), sp.Symbol("g"), sp.Symbol("d"), sp.Symbol("e")
    printed_sub = sp.expand(al_ * w**4 - sp.I * b_ * w**3 - g_ * w**2 + sp.I * d_ * w + e_)
    sub_ok = sp.expand(re_im - printed_sub) == 0
    out.append(claim(
        "thesis:3.1.2-crossings", "ch. 3.1.2, items 1 and 2 and the text after",
        "A stable system can become unstable in two ways: 1. a negative real root becomes positive, "
        "passing through zero, which happens when epsilon = 0 (substitute lambda = 0 in (3.5)); 2. the "
        "negative real part of a pair of complex conjugate roots becomes positive, the roots passing "
        "through the imaginary axis, which happens when tilde Delta_4 = 0 (substituting lambda = i w "
        "gives alpha w^4 - i beta w^3 - gamma w^2 + i delta w + epsilon = 0, hence gamma delta beta = "
        "alpha delta^2 + epsilon beta^2). Leaving the stable region along a curve happens where "
        "tilde Delta_4 = 0 and/or epsilon = 0; entering it where one of them is zero and the other >= 0.",
        "", test="test_section312_crossings", parts=(
            Part("item 1: a real root through 0 needs epsilon = 0", "holds",
                 "lambda = 0 in (3.5) leaves epsilon"),
            Part("item 2: a pair through the imaginary axis needs tilde Delta_4 = 0",
                 "holds" if (cross_ok and sub_ok) else "wrong",
                 "exact: (3.5) at lambda = i w is as printed, and every quartic alpha (s^2 + w^2)"
                 "(s^2 + p s + q) has tilde Delta_4 = 0 identically"),
            Part("leaving and entering the stable region", "holds" if cross_ok else "wrong",
                 "necessary conditions, from items 1 and 2; the printed 'una, fra tilde Delta_4 = 0 "
                 "e epsilon, e nulla' is read as 'one of tilde Delta_4 and epsilon is zero'")),
        note="The thesis states and proves necessary conditions only; the converse, which a reader "
             "may take from 'this happens when tilde Delta_4 = 0', fails: the proof gives w^2 = "
             "delta/beta, so a root of tilde Delta_4 is a crossing of the imaginary axis only where "
             "delta/beta > 0 (a1 a3 > 0 in the notation of (3.6)). Where delta/beta < 0, tilde "
             "Delta_4 = 0 means that the even part alpha s^4 + gamma s^2 + epsilon and the odd "
             "part s (beta s^2 + delta) of (3.5) vanish together at the real s = +-a, a^2 = "
             "-delta/beta: a pair of real roots +-a, not a crossing. " + _crossing_counterexample() + " The kernels therefore "
             "take a root of r4 V^4 + r2 V^2 + r0 as a weave speed only where a1 a3 > 0 "
             "(bikegen.linear, generated/c/bikegen_whipple.h); on bicycles these closed-form "
             "boundaries (and the roots of epsilon) match an eigenvalue scan (test)."))
    roots_eps = -nums["e0"] / nums["e2"]
    xs = np.roots([nums["r4"], nums["r2"], nums["r0"]])
    weave = sorted(float(np.sqrt(x.real)) for x in xs if abs(x.imag) < 1e-12 and x.real > 0)
    out.append(claim(
        "thesis:3.1.2-sign-changes", "ch. 3.1.2, last paragraph",
        "As V grows, epsilon can change sign once, tilde Delta_4 twice, so as a function of speed there "
        "are at most four different regions of stability/instability.",
        "holds" if structure and d3_ok else "wrong", test="test_section312_sign_changes",
        note="For V > 0 (V in R_+, ch. 2.1): epsilon = e0 + e2 V^2 has at most one positive root; "
             "tilde Delta_4 / V^2 is quadratic in V^2 (r4 V^4 + r2 V^2 + r0), at most two; stability "
             "can change only there (thesis:3.1.2-crossings; a sign change of delta = V(d1 + d3 V^2) "
             "alone cannot bound the stable set: at delta = 0, tilde Delta_4 = -beta^2 epsilon), so at "
             "most three boundary speeds and four regions. Counting both signs of V would double them. "
             f"Benchmark: epsilon = 0 at V = {np.sqrt(roots_eps):.4f} m/s (capsize), tilde Delta_4 = 0 "
             f"at V = {', '.join(f'{x:.4f}' for x in weave)} m/s (weave)."))
    out.append(_benchmark_interval(nums))
    return out


def eigenvalues_at(point, speeds):
    """The eigenvalues (..., 4) of M q'' + V C1 q' + (g K0 + V^2 K2) q = 0 at ``point`` for each
    of ``speeds``, from derive.linearize's matrices (numpy)."""
    lin, _ = ours()
    M, C1, K0, K2 = (np.array(lin[k].xreplace(point).evalf(30), dtype=float)
                     for k in ("M", "C1", "K0", "K2"))
    g = float(point[B["g"]])
    V = np.asarray(speeds, dtype=float)[..., None, None]
    Minv = np.linalg.inv(M)
    top = np.broadcast_to(np.hstack([np.zeros((2, 2)), np.eye(2)]), V.shape[:-2] + (2, 4))
    bottom = np.concatenate([-Minv @ (g * K0 + V**2 * K2), -Minv @ (V * C1)], axis=-1)
    return np.linalg.eigvals(np.concatenate([top, bottom], axis=-2))


@functools.lru_cache(maxsize=None)
def crossing_counterexample():
    """The benchmark with trail c = -0.01 m: the positive roots V of tilde Delta_4 / V^2, delta/beta
    and the eigenvalues there (all real), as plain numbers."""
    _, coef = ours()
    pt = made({B["c"]: -sp.Rational(1, 100)})
    n = {k: num(e, pt) for k, e in coef.items()}
    xs = np.roots([n["r4"], n["r2"], n["r0"]])
    roots = sorted(float(np.sqrt(x.real)) for x in xs if abs(x.imag) < 1e-12 and x.real > 0)
    out = []
    for V, ev in zip(roots, eigenvalues_at(pt, roots)):
        ratio = (n["d1"] * V + n["d3"] * V**3) / (n["b1"] * V)
        out.append({"V": V, "delta/beta": ratio, "eigenvalues": np.sort(ev.real)[::-1].tolist(),
                    "max |imag|": float(np.abs(ev.imag).max())})
    return tuple(out)


def _crossing_counterexample():
    parts = []
    for r in crossing_counterexample():
        ev = r["eigenvalues"]
        parts.append(f"at V = {r['V']:.3f} m/s delta/beta = {r['delta/beta']:.4g} s^-2 and the "
                     f"eigenvalues are {', '.join(f'{x:.3f}' for x in ev)} 1/s (all real)")
    return ("Example: the benchmark with trail c = -0.01 m has tilde Delta_4 = 0 at V = "
            + ", ".join(f"{r['V']:.3f}" for r in crossing_counterexample()) + " m/s, where "
            + "; ".join(parts) + ".")


def benchmark_interval(nums=None):
    """The benchmark's stable speeds from the closed forms of ch. 3.1.2: (weave, capsize), the
    weave speed the root of r4 x^2 + r2 x + r0 (x = V^2) with delta/beta > 0, the capsize speed
    the root of epsilon; and the stable interval of an eigenvalue scan (lo, hi, step)."""
    if nums is None:
        pt = benchmark_point()
        nums = {k: num(e, pt) for k, e in ours()[1].items()}
    xs = np.roots([nums["r4"], nums["r2"], nums["r0"]])
    weave = [float(np.sqrt(x.real)) for x in xs if abs(x.imag) < 1e-12 and x.real > 0
             and (nums["d1"] + nums["d3"] * x.real) / nums["b1"] > 0]
    capsize = float(np.sqrt(-nums["e0"] / nums["e2"]))
    speeds = np.linspace(0.0, 10.0, 10001)[1:]
    stable = eigenvalues_at(benchmark_point(), speeds).real.max(axis=-1) < 0
    return weave, capsize, (float(speeds[stable].min()), float(speeds[stable].max()),
                            float(speeds[1] - speeds[0]), bool(np.all(np.diff(
                                np.flatnonzero(stable)) == 1)))


def _benchmark_interval(nums):
    weave, capsize, (lo, hi, step, connected) = benchmark_interval(nums)
    ok = (len(weave) == 1 and weave[0] < capsize and connected
          and abs(lo - weave[0]) <= step and abs(hi - capsize) <= step)
    return claim(
        "thesis:3.1.2-benchmark-interval", "ch. 3.1.2, applied to the benchmark of [3]",
        "Leaving or entering the stable region happens where tilde Delta_4 = 0 or epsilon = 0, so "
        "as a function of speed the stable set is bounded by their roots (applied to the benchmark "
        "bicycle of [3], whose coefficients App. B gives).",
        "holds" if ok else "wrong",
        correct=rf"{weave[0]:.4f} < V < {capsize:.4f}\ \text{{m/s}}" if weave else "",
        test="test_section312_benchmark_interval",
        note=f"On derive.charpoly's coefficients at the benchmark: tilde Delta_4 = 0 with "
             f"delta/beta > 0 (a crossing) at the weave speed V = {weave[0]:.4f} m/s, epsilon = 0 "
             f"at the capsize speed V = {capsize:.4f} m/s; the benchmark is stable for "
             f"{weave[0]:.4f} < V < {capsize:.4f} m/s and for no other V in (0, 10] m/s: an "
             f"eigenvalue scan of M, C1, K0, K2 (derive.linearize, numpy, step {step:g} m/s) is "
             f"stable on one interval, from {lo:.3f} to {hi:.3f} m/s. The test compares both ends "
             f"with the published 4.2924, 6.0243 m/s (Meijaard et al. 2007).")


def claims():
    """The claims of ch. 3.1 (with 3.1.1 and 3.1.2), in ledger order."""
    return _section31() + _section312()
