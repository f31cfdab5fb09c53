"""Parameter sensitivities (bikegen/sensitivity.py, generated/whipple_sensitivity.py and
bikegen_whipple_sensitivity.c): the AD + implicit-differentiation gradients of the boundary
speeds and eigenvalues against central finite differences of the closed-form kernels (benchmark,
every shipped measured bicycle, random designs) and against SymPy differentiation of the
benchmark's published closed form; C against numpy; broadcasting; the ranked table, the CLI and
bad input."""

import random
import warnings

import numpy as np
import pytest

from bicycles import random_bicycle, stack
from bikegen import bicycles, cli
from bikegen import whipple

BACKENDS = ["numpy"] + (["c"] if whipple.backend() == "c" else [])
NAMES = whipple.PARAMETERS

# measured bicycles break the triangle inequality of principal moments by 1-3 % (a warning)
pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality:UserWarning")

#: Central differences use h_j = STEP * max(|p_j|, 1e-3) (per parameter, in its own unit) and
#: h_j / 2; a component is "well-conditioned" when the two estimates agree to COND relative.
STEP = 1e-4
COND = 1e-7
#: Agreement required: |E_ad - E_fd| <= RTOL * max(|E_ad|, FLOOR) on the elasticity scale
#: E = g_j * max(|p_j|, 1e-3) / v (dimensionless), i.e. 1e-6 relative for every gradient whose
#: elasticity exceeds 1e-3, 1e-9 absolute (in E) for the smaller ones.
RTOL = 1e-6
FLOOR = 1e-3


def _loadable():
    """Shipped bicycles whipple accepts (the two-mass skate 'tms' has zero wheel radii, which
    the validation refuses)."""
    out = {}
    for name in bicycles.names():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            p = bicycles.load(name)
            try:
                whipple.parameters(p)
            except ValueError:
                continue
        out[name] = p
    return out


MEASURED = _loadable()


def _speeds(p):
    b = whipple.boundaries(p)
    return np.concatenate([b["weave"].ravel(), b["capsize"].ravel()])    # (3,)


def _fd(fn, p, j, h):
    up, dn = dict(p), dict(p)
    up[NAMES[j]] += h
    dn[NAMES[j]] -= h
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # triangle-inequality warnings of measured data
        return (fn(up) - fn(dn)) / (2 * h)


def _check_boundaries_against_fd(p, label):
    """Compare the three boundary gradients with finite differences; return the number of
    well-conditioned components compared and the largest error (elasticity scale)."""
    s = whipple.sensitivities(p)
    ad = np.concatenate([s["weave"], s["capsize"]], axis=0)            # (3, 26)
    v0 = _speeds(p)
    compared, total, worst = 0, 0, 0.0
    for j, name in enumerate(NAMES):
        scale = max(abs(p[name]), 1e-3)
        h = STEP * scale
        d1 = _fd(_speeds, p, j, h)
        d2 = _fd(_speeds, p, j, h / 2)
        for r in range(3):
            if not np.isfinite(v0[r]):
                assert np.isnan(ad[r, j]), f"{label}: gradient of a missing speed is not NaN"
                continue
            total += 1
            e_ad, e1, e2 = (x * scale / v0[r] for x in (ad[r, j], d1[r], d2[r]))
            if not (np.isfinite(e1) and np.isfinite(e2)):
                continue
            if abs(e1 - e2) > COND * max(abs(e2), FLOOR):
                continue                                         # FD not trustworthy here
            compared += 1
            err = abs(e_ad - e2) / max(abs(e_ad), FLOOR)
            worst = max(worst, err)
            assert err <= RTOL, (f"{label}: d speed[{r}] / d {name}: AD {ad[r, j]!r}, FD "
                                 f"{d2[r]!r} (relative error {err:.2e})")
    return compared, total, worst


def test_boundary_gradients_match_finite_differences_on_the_benchmark():
    compared, total, worst = _check_boundaries_against_fd(whipple.benchmark_parameters(),
                                                          "benchmark")
    # weave and capsize speeds exist, 2 x 26 gradients; nearly all must be compared
    assert total == 52 and compared >= 50, (compared, total)
    assert worst < RTOL


def test_measured_bicycles_are_available():
    assert {"browser", "crescendo", "fisher", "pista", "rigid", "silver"} <= set(MEASURED)


@pytest.mark.parametrize("name", sorted(set(MEASURED) - {"benchmark"}))
def test_boundary_gradients_match_finite_differences_on_measured_bicycles(name):
    p = MEASURED[name]
    compared, total, _ = _check_boundaries_against_fd(p, name)
    assert compared >= 0.9 * total, (compared, total)


def test_boundary_gradients_match_finite_differences_on_random_designs():
    rng = random.Random(99)
    compared = total = 0
    for k in range(12):
        c, t, _ = _check_boundaries_against_fd(random_bicycle(rng), f"random {k}")
        compared, total = compared + c, total + t
    assert total >= 12 * 26 and compared >= 0.9 * total, (compared, total)


def test_eigenvalue_gradients_match_finite_differences():
    """ds/dp against central differences of whipple.eigenvalues at speeds away from the
    points where eigenvalues merge, on the benchmark and two measured bicycles; tolerance
    1e-6 relative to max(|ds/dp| p, 1e-3 |s|) (an elasticity-like scale)."""
    speeds = np.array([0.7, 2.5, 5.0, 8.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bikes = [whipple.benchmark_parameters(), bicycles.load("browser"), bicycles.load("pista")]
    compared = candidates = 0
    for p in bikes:
        eig = whipple.eigenvalues(p, speeds)
        ad = whipple.eigenvalue_sensitivities(p, speeds)           # (4, 4, 26)
        assert ad.shape == (len(speeds), 4, 26)
        sep = np.abs(eig[:, :, None] - eig[:, None, :]) + np.eye(4) * 1e9
        ok_speed = sep.min(axis=(1, 2)) > 1e-2 * np.abs(eig).max(axis=1)
        for j, name in enumerate(NAMES):
            scale = max(abs(p[name]), 1e-3)
            h = STEP * scale
            d1 = _fd(lambda q: whipple.eigenvalues(q, speeds), p, j, h)
            d2 = _fd(lambda q: whipple.eigenvalues(q, speeds), p, j, h / 2)
            for i in np.flatnonzero(ok_speed):
                for k in range(4):
                    candidates += 1
                    ref = FLOOR * abs(eig[i, k])
                    if abs(d1[i, k] - d2[i, k]) * scale > COND * max(abs(d2[i, k]) * scale, ref):
                        continue
                    compared += 1
                    err = abs(ad[i, k, j] - d2[i, k]) * scale / max(abs(ad[i, k, j]) * scale, ref)
                    assert err <= RTOL, (name, speeds[i], k, ad[i, k, j], d2[i, k])
    assert candidates >= 3 * 26 * 4 * 2 and compared >= 0.9 * candidates, (compared, candidates)


def test_gradients_match_sympy_differentiation_of_the_published_closed_form():
    """Meijaard et al. (2007) App. A closed form (derive/references, an independent
    transcription) -> Pozza's coefficients -> capsize v_c = sqrt(-e0 / e2) and weave
    v_w^2 = root of r4 x^2 + r2 x + r0, differentiated by SymPy in c, lam, mB, zB, IFyy and g
    and evaluated at the benchmark in 40-digit arithmetic: the AD gradients agree to 1e-10 relative."""
    sp = pytest.importorskip("sympy")
    from derive import charpoly
    from derive.models import whipple as parameters
    from derive.references import meijaard2007
    mats = meijaard2007.closed_form()
    values = parameters.benchmark_values()
    s = whipple.sensitivities(whipple.benchmark_parameters())
    vw0 = s["weave_speed"][0]
    for name in ("c", "lam", "mB", "zB", "IFyy", "g"):
        x = parameters.BY_NAME[name]
        others = {k: sp.Float(val.evalf(40), 40) for k, val in values.items() if k != x}
        m = {k: mat.subs(others) for k, mat in mats.items()}
        coef = charpoly.speed_coefficients(m["M"], m["C1"], m["K0"], m["K2"],
                                           g=others.get(parameters.BY_NAME["g"], x))
        r0, r2, r4 = charpoly.hurwitz_coefficients(*coef)
        e0, e2 = coef[6], coef[7]
        vc = sp.sqrt(-e0 / e2)
        disc = sp.sqrt(r2**2 - 4 * r4 * r0)
        roots = [sp.sqrt((-r2 + sgn * disc) / (2 * r4)) for sgn in (1, -1)]
        at = {x: sp.Float(values[x].evalf(40), 40)}
        vw = min(roots, key=lambda e: abs(complex(e.subs(at).evalf(30)) - vw0))
        j = NAMES.index(name)
        dvc = float(sp.diff(vc, x).subs(at).evalf(30))
        dvw = float(sp.re(sp.diff(vw, x).subs(at).evalf(30)))
        np.testing.assert_allclose(s["capsize"][0, j], dvc, rtol=1e-10, err_msg=name)
        np.testing.assert_allclose(s["weave"][0, j], dvw, rtol=1e-10, err_msg=name)


@pytest.fixture(scope="module")
def designs():
    rng = random.Random(7)
    return stack([random_bicycle(rng) for _ in range(60)], (-1, 1))


def test_c_and_numpy_agree(designs):
    if "c" not in BACKENDS:
        pytest.skip("no C backend")
    np.testing.assert_allclose(whipple.coefficient_jacobian(designs, backend="c"),
                               whipple.coefficient_jacobian(designs, backend="numpy"),
                               rtol=1e-12, atol=1e-9)
    a = whipple.sensitivities(designs, backend="c")
    b = whipple.sensitivities(designs, backend="numpy")
    for key in ("weave", "capsize", "weave_elasticity", "capsize_elasticity"):
        scale = np.nanmax(np.abs(a[key]))
        np.testing.assert_allclose(a[key], b[key], rtol=1e-10, atol=1e-12 * scale, err_msg=key)
    v = np.linspace(0.5, 10, 7)[None, :]
    ea = whipple.eigenvalue_sensitivities(designs, v, backend="c")
    eb = whipple.eigenvalue_sensitivities(designs, v, backend="numpy")
    fin = np.isfinite(ea) & (np.abs(ea) < 1e6)
    assert fin.mean() > 0.99
    np.testing.assert_allclose(ea[fin], eb[fin], rtol=1e-8, atol=1e-10 * np.abs(ea[fin]).max())


@pytest.mark.parametrize("backend", BACKENDS)
def test_broadcasting_equals_one_design_at_a_time(designs, backend):
    v = np.array([[1.0, 4.0, 7.5]])
    sub = {k: a[:4] for k, a in designs.items()}
    s = whipple.sensitivities(sub, backend=backend)
    e = whipple.eigenvalue_sensitivities(sub, v, backend=backend)
    assert s["weave"].shape == (4, 1, 2, 26) and s["capsize"].shape == (4, 1, 1, 26)
    assert e.shape == (4, 3, 4, 26)
    for i in range(4):
        one = {k: float(a[i, 0]) for k, a in sub.items()}
        s1 = whipple.sensitivities(one, backend=backend)
        np.testing.assert_array_equal(s["weave"][i, 0], s1["weave"])
        np.testing.assert_array_equal(s["capsize"][i, 0], s1["capsize"])
        np.testing.assert_array_equal(e[i], whipple.eigenvalue_sensitivities(one, v[0],
                                                                             backend=backend))
    # speeds transposed against designs: the general (non-grid) layout solves every point from
    # scratch while the grid warm-starts along the speeds, so the eigenvalues (and with them
    # the gradients) agree to rounding, not bit for bit
    et = whipple.eigenvalue_sensitivities({k: a.T for k, a in sub.items()}, v.T, backend=backend)
    scale = np.abs(e).max()
    np.testing.assert_allclose(et.transpose(1, 0, 2, 3), e, rtol=1e-10, atol=1e-12 * scale)


def test_missing_speed_gives_nan_gradient():
    p = whipple.benchmark_parameters()
    s = whipple.sensitivities(p)
    assert np.isnan(s["weave_speed"][1])                      # the benchmark has one weave speed
    assert np.isnan(s["weave"][1]).all() and np.isfinite(s["weave"][0]).all()
    assert np.isfinite(s["capsize"]).all()


def test_elasticity_convention_for_zero_and_negative_parameters():
    p = whipple.benchmark_parameters()
    s = whipple.sensitivities(p)
    j = NAMES.index("zB")                                     # negative: mass centre height
    assert p["zB"] < 0
    np.testing.assert_allclose(s["weave_elasticity"][0, j],
                               p["zB"] * s["weave"][0, j] / s["weave_speed"][0], rtol=1e-15)
    # scaling zB by (1 + eps) raises the rider; the speed moves by E eps (checked by FD)
    eps = 1e-6
    q = dict(p, zB=p["zB"] * (1 + eps))
    moved = (whipple.boundaries(q)["weave"][0] / s["weave_speed"][0] - 1) / eps
    np.testing.assert_allclose(moved, s["weave_elasticity"][0, j], rtol=1e-4)
    q = dict(p, IBxz=0.0)
    s0 = whipple.sensitivities(q)
    k = NAMES.index("IBxz")
    assert s0["weave"][0, k] != 0 and s0["weave_elasticity"][0, k] == 0.0


def test_table_is_ranked_and_consistent():
    p = whipple.benchmark_parameters()
    rows = whipple.sensitivity_table(p)
    s = whipple.sensitivities(p)
    assert [r[0] for r in rows] != list(NAMES) and sorted(r[0] for r in rows) == sorted(NAMES)
    mags = [abs(r[2]) for r in rows]
    assert mags == sorted(mags, reverse=True)
    for name, dw, ew, dc, ec in rows:
        j = NAMES.index(name)
        assert (dw, ew, dc, ec) == (s["weave"][0, j], s["weave_elasticity"][0, j],
                                    s["capsize"][0, j], s["capsize_elasticity"][0, j])
    caps = whipple.sensitivity_table(p, by="capsize")
    assert [abs(r[4]) for r in caps] == sorted((abs(r[4]) for r in caps), reverse=True)
    with pytest.raises(ValueError, match="by must be"):
        whipple.sensitivity_table(p, by="speed")
    with pytest.raises(ValueError, match="one design"):
        whipple.sensitivity_table({k: np.full(3, v) for k, v in p.items()})


def test_cli_prints_the_ranked_table(capsys):
    assert cli.main(["sensitivity", "--bike", "benchmark", "--top", "5"]) == 0
    out = capsys.readouterr().out.splitlines()
    top = whipple.sensitivity_table(whipple.benchmark_parameters())[:5]
    assert any(line.startswith(top[0][0] + " ") for line in out)
    assert len([line for line in out if line.split() and line.split()[0] in NAMES]) == 5
    assert cli.main(["sensitivity", "--bike", "no-such-bike"]) == 2


def test_bad_input_names_the_parameter():
    p = whipple.benchmark_parameters()
    with pytest.raises(ValueError, match="'mB'"):
        whipple.sensitivities(dict(p, mB=-1.0))
    with pytest.raises(ValueError, match="'lam'"):
        whipple.eigenvalue_sensitivities(dict(p, lam=2.0), 3.0)
    with pytest.raises(ValueError, match="missing parameter"):
        whipple.sensitivities({k: v for k, v in p.items() if k != "c"})


def test_elasticities_obey_dimensional_analysis():
    """Euler's theorem on homogeneous functions, an exact check independent of any reference
    code: speeds scale as sqrt(g L), so E_g = 1/2; scaling every length by k and every inertia
    by k^2 scales the speeds by sqrt(k), so sum(E_length) + 2 sum(E_inertia) = 1/2; scaling every
    mass and inertia by k leaves them unchanged, so sum(E_mass) + sum(E_inertia) = 0. To 1e-12
    on the benchmark, the measured bicycles and random designs, for weave and capsize."""
    lengths = [NAMES.index(n) for n in ("w", "c", "rR", "xB", "zB", "xH", "zH", "rF")]
    masses = [NAMES.index(n) for n in ("mR", "mB", "mH", "mF")]
    inertias = [j for j, n in enumerate(NAMES) if n.startswith("I")]
    rng = random.Random(5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bikes = list(MEASURED.values()) + [random_bicycle(rng) for _ in range(40)]
    p = stack(bikes)
    s = whipple.sensitivities(p)
    for key in ("weave_elasticity", "capsize_elasticity"):
        E = s[key][:, 0, :]
        ok = np.isfinite(E).all(axis=1)
        assert ok.sum() >= 30
        E = E[ok]
        np.testing.assert_allclose(E[:, NAMES.index("g")], 0.5, rtol=0, atol=1e-12)
        np.testing.assert_allclose(E[:, lengths].sum(1) + 2 * E[:, inertias].sum(1), 0.5,
                                   rtol=0, atol=1e-11)
        np.testing.assert_allclose(E[:, masses].sum(1) + E[:, inertias].sum(1), 0.0,
                                   rtol=0, atol=1e-11)
