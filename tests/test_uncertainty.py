"""Uncertainty propagation (bikegen/uncertainty.py): linear propagation against finite-difference
gradients, Monte Carlo against cases with a known answer (v proportional to sqrt(g); the
rejection rate of a truncated normal), reproducibility with a fixed seed, the agreement and
disagreement reports on a measured bicycle, the validity mask against whipple.parameters, and
throughput."""

import math
import warnings

import numpy as np
import pytest

from bikegen import bicycles, uncertainty
from bikegen import whipple

NAMES = whipple.PARAMETERS

# measured bicycles break the triangle inequality of principal moments by 1-3 % (a warning)
pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality:UserWarning")


@pytest.fixture(scope="module")
def browser():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return whipple.load_parameters(bicycles.path("browser"), uncertainties=True)


def _speeds(p):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        b = whipple.boundaries(p)
    return np.array([b["weave"][0], b["capsize"][0]])


def test_linear_propagation_equals_finite_difference_propagation(browser):
    """sigma = sqrt(sum (dv/dp_k u_k)^2) with central-difference gradients (h = 1e-5 |p|):
    the AD-based standard deviations agree to 1e-6 relative."""
    values, unc = browser
    lin = uncertainty.linear(values, unc)
    grads = np.empty((2, len(NAMES)))
    for j, n in enumerate(NAMES):
        h = 1e-5 * max(abs(values[n]), 1e-3)
        grads[:, j] = (_speeds(dict(values, **{n: values[n] + h}))
                       - _speeds(dict(values, **{n: values[n] - h}))) / (2 * h)
    u = np.array([unc[n] for n in NAMES])
    sig = np.sqrt(((grads * u) ** 2).sum(axis=1))
    np.testing.assert_allclose([lin["weave"]["std"], lin["capsize"]["std"]], sig, rtol=1e-6)
    np.testing.assert_allclose(lin["width"]["std"],
                               math.sqrt((((grads[1] - grads[0]) * u) ** 2).sum()), rtol=1e-6)
    shares = [s for _, s in lin["weave"]["contributions"]]
    assert abs(sum(shares) - 1) < 1e-12 and shares == sorted(shares, reverse=True)


def test_monte_carlo_matches_the_exact_distribution_when_only_g_is_uncertain():
    """Speeds scale as sqrt(g) exactly, so with g ~ N(9.81, 1) the weave speed is
    v0 sqrt(g / 9.81): its mean (Gauss-Hermite quadrature, 60 nodes) and 97.5 % quantile
    (v0 sqrt(1 + 1.96 / 9.81)) must match the Monte Carlo to 4 standard errors."""
    p = whipple.benchmark_parameters()
    unc = {n: 0.0 for n in NAMES}
    unc["g"] = 1.0
    n = 200_000
    mc = uncertainty.monte_carlo(p, unc, n=n, seed=3)
    v0 = _speeds(p)
    x, w = np.polynomial.hermite_e.hermegauss(60)
    w = w / w.sum()
    for q, speed in (("weave", v0[0]), ("capsize", v0[1])):
        vals = speed * np.sqrt(np.maximum(1 + x / 9.81, 0))
        mean = (w * vals).sum()
        std = math.sqrt((w * (vals - mean) ** 2).sum())
        assert abs(mc[q]["mean"] - mean) < 4 * std / math.sqrt(n), (q, mc[q]["mean"], mean)
        assert abs(mc[q]["std"] - std) < 4 * std / math.sqrt(2 * n), (q, mc[q]["std"], std)
        q975 = speed * math.sqrt(1 + 1.959963984540054 / 9.81)
        # quantile standard error: sqrt(p (1 - p) / n) / density, density of v at q975
        dens = 1 / (std * math.sqrt(2 * math.pi)) * math.exp(-1.959963984540054 ** 2 / 2)
        assert abs(mc[q]["quantiles"][2] - q975) < 4 * math.sqrt(0.025 * 0.975 / n) / dens
    assert mc["rejected"] == 0 and mc["range_confirmed"] == 1.0


def test_rejection_of_invalid_samples_is_the_truncated_normal():
    """mB = 85 +/- 60 kg: P(mB <= 0) = Phi(-85 / 60) = 7.83 %; the rejected fraction matches to
    4 standard errors and every accepted sample passes whipple.parameters."""
    p = whipple.benchmark_parameters()
    unc = {n: 0.0 for n in NAMES}
    unc["mB"] = 60.0
    mc = uncertainty.monte_carlo(p, unc, n=100_000, seed=11)
    prob = 0.5 * math.erfc(85 / 60 / math.sqrt(2))
    se = math.sqrt(prob * (1 - prob) / mc["drawn"])
    assert abs(mc["rejected"] / mc["drawn"] - prob) < 4 * se
    assert mc["n"] == 100_000


def test_valid_mask_agrees_with_whipple_parameters():
    rng = np.random.default_rng(0)
    base = np.array([whipple.benchmark_parameters()[n] for n in NAMES])
    table = base * (1 + rng.normal(0, 0.1, (400, len(NAMES))))
    mask = uncertainty.valid_mask(table, NAMES)
    assert 50 < mask.sum() < 350                          # both kinds occur
    for row, ok in zip(table, mask):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                whipple.parameters(dict(zip(NAMES, row)))
                accepted = True
            except ValueError:
                accepted = False
        assert accepted == ok, dict(zip(NAMES, row))


def test_measured_bicycle_is_reproducible_and_reports_both(browser):
    values, unc = browser
    a = uncertainty.propagate(values, unc, n=100_000, seed=42)
    b = uncertainty.propagate(values, unc, n=100_000, seed=42)
    c = uncertainty.propagate(values, unc, n=100_000, seed=43)
    for q in uncertainty.QUANTITIES:
        for key in ("mean", "std", "quantiles", "missing"):
            assert a["monte_carlo"][q][key] == b["monte_carlo"][q][key]
        assert a["monte_carlo"][q]["mean"] != c["monte_carlo"][q]["mean"]
    assert a["disagreements"] == b["disagreements"]
    # the Browser's measured uncertainties are small: linear and MC standard deviations agree
    # to 3 % (Monte Carlo standard error 0.2 %), means to 0.1 standard deviations
    for q in ("weave", "capsize"):
        lin, mc = a["linear"][q], a["monte_carlo"][q]
        assert abs(mc["std"] - lin["std"]) < 0.03 * mc["std"], q
        assert abs(mc["mean"] - lin["mean"]) < 0.1 * mc["std"], q
    nom = a["nominal"]
    assert nom["stable"] == [(nom["weave"], nom["capsize"])]
    assert 4.19 < nom["weave"] < 4.20 and 4.35 < nom["capsize"] < 4.36
    # its stable range is only 0.15 m/s wide: some samples lose it (weave above capsize)
    assert 0 < a["monte_carlo"]["width"]["missing"] < 0.02
    assert any(n.startswith("width: missing") for n in a["disagreements"])
    assert not any("standard deviations differ" in n for n in a["disagreements"])


def test_large_uncertainties_are_flagged():
    """Ten per cent on every nonzero parameter of the benchmark: far outside the linear regime;
    the report says where the two estimates disagree."""
    p = whipple.benchmark_parameters()
    unc = {n: 0.1 * abs(v) for n, v in p.items()}
    r = uncertainty.propagate(p, unc, n=50_000, seed=0)
    notes = " | ".join(r["disagreements"])
    assert "missing in" in notes
    assert r["monte_carlo"]["rejected"] > 0
    mc, lin = r["monte_carlo"]["capsize"], r["linear"]["capsize"]
    rel = abs(mc["std"] - lin["std"]) / mc["std"]
    assert (rel > 0.2) == ("capsize: standard deviations differ" in notes)


def test_a_million_samples_in_seconds(browser):
    values, unc = browser
    mc = uncertainty.monte_carlo(values, unc, n=10**6, seed=0)
    assert mc["n"] == 10**6
    assert mc["seconds"] < 30, mc["seconds"]


def test_bad_input_names_the_parameter(browser):
    values, unc = browser
    with pytest.raises(ValueError, match="'mB'.*negative"):
        uncertainty.propagate(values, dict(unc, mB=-0.1), n=1000)
    with pytest.raises(ValueError, match="missing parameter.*c"):
        uncertainty.linear(values, {k: v for k, v in unc.items() if k != "c"})
    with pytest.raises(ValueError, match="'w'"):
        uncertainty.monte_carlo(dict(values, w=-1.0), unc, n=1000)
    with pytest.raises(ValueError, match="n must be"):
        uncertainty.monte_carlo(values, unc, n=1)
