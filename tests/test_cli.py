"""The command line: outputs agree with the kernels, figures are written, mistakes give one
line and exit status 2."""

import json
import random

import numpy as np
import pytest

from bicycles import random_bicycle, stack
from bikegen import cli
from bikegen import whipple


def run(capsys, *argv):
    rc = cli.main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_boundaries_command(capsys):
    rc, out, _ = run(capsys, "boundaries", "--bike", "benchmark")
    assert rc == 0
    b = whipple.boundaries(whipple.benchmark_parameters())
    assert f"{b['weave'][0]:.6f}" in out and f"{b['capsize'][0]:.6f}" in out
    assert "stable for        4.292383 < v < 6.024262 m/s" in out


def test_eig_csv_crosses_zero_at_the_boundaries(capsys, tmp_path):
    """The weave columns' real part changes sign between the grid speeds around the weave
    speed, and the capsize column around the capsize speed."""
    csv, png = tmp_path / "eig.csv", tmp_path / "eig.png"
    rc, out, _ = run(capsys, "eig", "--speeds", "0:10:1001", "--csv", str(csv), "--plot", str(png))
    assert rc == 0 and png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    header = csv.read_text().splitlines()[0].split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    v = data[:, 0]
    b = whipple.boundaries(whipple.benchmark_parameters())
    for mode, speed in (("weave", b["weave"][0]), ("capsize", b["capsize"][0])):
        col = [k for k, h in enumerate(header) if h.startswith(mode) and h.endswith("_re")][0]
        re = data[:, col]
        crossings = v[1:][np.sign(re[1:]) != np.sign(re[:-1])]
        assert np.min(np.abs(crossings - speed)) <= 0.01 + 1e-12, mode


def test_stable_width_matches_the_intervals():
    """The vectorized width of the map equals the sum of boundaries()['stable'] lengths."""
    rng = random.Random(4)
    designs = [random_bicycle(rng) for _ in range(200)]
    coef = whipple.coefficients(stack(designs))
    width = whipple.stable_width(coef, 10.0)
    for k, p in enumerate(designs):
        want = sum(max(0.0, min(hi, 10.0) - lo) for lo, hi in whipple.boundaries(p)["stable"]
                   if lo < 10.0)
        assert width[k] == pytest.approx(want, abs=1e-9), k


def test_map_command(capsys, tmp_path):
    png, csv = tmp_path / "map.png", tmp_path / "map.csv"
    rc, out, err = run(capsys, "map", "--vary", "c=0.0:0.16:9", "--vary", "lam=0.1:0.5:9",
                       "--csv", str(csv), "--plot", str(png))
    assert rc == 0 and png.stat().st_size > 10_000
    width = np.loadtxt(csv, delimiter=",")
    assert width.shape == (9, 9)
    # the benchmark itself (c = 0.08, lam near pi/10 is not on the grid): compare a grid point
    p = whipple.benchmark_parameters()
    p.update(c=0.08, lam=0.3)
    lo, hi = whipple.boundaries(p)["stable"][0]
    assert width[4, 4] == pytest.approx(min(hi, 10) - lo, abs=1e-9)
    assert "designs: 81/81" in err


def test_simulate_command(capsys, tmp_path):
    csv = tmp_path / "sim.csv"
    rc, out, _ = run(capsys, "simulate", "--speed", "5", "--duration", "2", "--csv", str(csv))
    assert rc == 0
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape == (201, 17) and np.isfinite(data).all()
    assert "final roll" in out


def test_claims_command(capsys):
    from bikegen import generated
    import pathlib
    rc, out, _ = run(capsys, "claims")
    assert rc == 0
    claims = json.loads((pathlib.Path(generated.__file__).parent / "claims.json").read_text())["claims"]
    n_paper = sum(c["id"].startswith("paper:") for c in claims)
    line = [ln for ln in out.splitlines() if ln.startswith("paper")][0]
    assert int(line.split()[-1]) == n_paper


@pytest.mark.parametrize("argv,words", [
    (["boundaries", "--bike", "nosuchbike"], "unknown bicycle 'nosuchbike'"),
    (["eig", "--speeds", "0:10"], "bad --speeds '0:10'"),
    (["eig", "--speeds", "0:10:0"], "count must be at least 1"),
    (["map", "--vary", "c=0:1:3"], "exactly two --vary"),
    (["map", "--vary", "zz=0:1:3", "--vary", "c=0:1:3"], "unknown parameter 'zz'"),
    (["simulate", "--duration", "-1"], "--duration must be positive"),
])
def test_user_mistakes_are_one_line(capsys, argv, words):
    rc, out, err = run(capsys, *argv)
    assert rc == 2
    assert words in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_bad_parameter_file_is_one_line(capsys, tmp_path):
    f = tmp_path / "bike.txt"
    f.write_text("w = 1.0\n")
    rc, out, err = run(capsys, "boundaries", "--bike", str(f))
    assert rc == 2 and "missing parameter(s)" in err and "Traceback" not in err


def test_eig_vectors_are_mode_shapes(capsys, tmp_path):
    """--vectors: each (roll, steer) shape x with its eigenvalue s satisfies
    (M s^2 + v C1 s + g K0 + v^2 K2) x = 0 (relative residual 1e-9)."""
    csv = tmp_path / "eig.csv"
    rc, _, _ = run(capsys, "eig", "--speeds", "0.5:9.5:7", "--vectors", "--csv", str(csv))
    assert rc == 0
    header = csv.read_text().splitlines()[0].split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    p = whipple.benchmark_parameters()
    M, C1, K0, K2 = whipple.canonical(p)
    col = {h: k for k, h in enumerate(header)}
    for row in data:
        v = row[0]
        for k in range(4):
            name = [h for h in header if h.endswith(f"_{k}_re") and h.count("_") == 2][0]
            s = row[col[name]] + 1j * row[col[name[:-2] + "im"]]
            base = name[:-3]
            x = np.array([row[col[f"{base}_roll_re"]] + 1j * row[col[f"{base}_roll_im"]],
                          row[col[f"{base}_steer_re"]] + 1j * row[col[f"{base}_steer_im"]]])
            Q = M * s**2 + v * C1 * s + p["g"] * K0 + v**2 * K2
            scale = np.abs(M).max() * abs(s)**2 + np.abs(C1).max() * v * abs(s) \
                + np.abs(p["g"] * K0 + v**2 * K2).max()
            assert np.abs(Q @ x).max() <= 1e-9 * scale * np.abs(x).max()


def test_eigenvalue_figure_curves_cross_zero_at_the_boundaries(tmp_path):
    """The plotted weave real-part curve crosses zero at the closed-form weave speed and the
    capsize curve at the capsize speed (read back from the figure's line data)."""
    from bikegen import plots
    p = whipple.benchmark_parameters()
    speeds = np.linspace(0, 10, 1001)
    b = whipple.boundaries(p)
    fig = plots.eigenvalues_vs_speed(speeds, whipple.eigenvalues(p, speeds), b,
                                     path=tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 10_000
    ax = fig.axes[0]
    found = {}
    for line in ax.get_lines():
        label, (x, y) = line.get_label(), line.get_data()
        if label in ("weave", "capsize") and line.get_linestyle() == "-":
            y = np.asarray(y, dtype=float)
            cross = np.asarray(x)[1:][np.sign(y[1:]) != np.sign(y[:-1])]
            found[label] = cross
    assert np.min(np.abs(found["weave"] - b["weave"][0])) <= 0.01
    assert np.min(np.abs(found["capsize"] - b["capsize"][0])) <= 0.01
