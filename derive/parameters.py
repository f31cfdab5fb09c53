"""The 26 parameters of the benchmark bicycle, Meijaard, Papadopoulos, Ruina & Schwab (2007),
Table 1, with BicycleParameters' names.

Axes are SAE (x forward, y right, z down) with the origin at the rear contact point of the
upright bicycle, so the z of a mass centre above the ground is negative. Inertia components are
tensor components about the body's mass centre in those axes (I_xz = -int x z dm).
"""

import sympy as sp

#: Benchmark parameter names, in the order every kernel takes them.
NAMES = (
    "w", "c", "lam", "g",
    "rR", "mR", "IRxx", "IRyy",
    "xB", "zB", "mB", "IBxx", "IByy", "IBzz", "IBxz",
    "xH", "zH", "mH", "IHxx", "IHyy", "IHzz", "IHxz",
    "rF", "mF", "IFxx", "IFyy",
)

#: What each parameter is, with its unit (used in generated docstrings and error messages).
DESCRIPTIONS = {
    "w": ("wheelbase", "m"),
    "c": ("trail", "m"),
    "lam": ("steer axis tilt from vertical", "rad"),
    "g": ("gravitational acceleration", "m/s^2"),
    "rR": ("rear wheel radius", "m"),
    "mR": ("rear wheel mass", "kg"),
    "IRxx": ("rear wheel inertia about a diameter", "kg m^2"),
    "IRyy": ("rear wheel spin inertia", "kg m^2"),
    "xB": ("rear frame mass centre x", "m"),
    "zB": ("rear frame mass centre z (negative above ground)", "m"),
    "mB": ("rear frame (with rider) mass", "kg"),
    "IBxx": ("rear frame inertia Ixx", "kg m^2"),
    "IByy": ("rear frame inertia Iyy", "kg m^2"),
    "IBzz": ("rear frame inertia Izz", "kg m^2"),
    "IBxz": ("rear frame inertia Ixz (tensor component)", "kg m^2"),
    "xH": ("front frame mass centre x", "m"),
    "zH": ("front frame mass centre z (negative above ground)", "m"),
    "mH": ("front frame (fork and handlebar) mass", "kg"),
    "IHxx": ("front frame inertia Ixx", "kg m^2"),
    "IHyy": ("front frame inertia Iyy", "kg m^2"),
    "IHzz": ("front frame inertia Izz", "kg m^2"),
    "IHxz": ("front frame inertia Ixz (tensor component)", "kg m^2"),
    "rF": ("front wheel radius", "m"),
    "mF": ("front wheel mass", "kg"),
    "IFxx": ("front wheel inertia about a diameter", "kg m^2"),
    "IFyy": ("front wheel spin inertia", "kg m^2"),
}

SYMBOLS = tuple(sp.Symbol(name, real=True) for name in NAMES)
BY_NAME = dict(zip(NAMES, SYMBOLS))

#: Speed v along the ground, m/s (a separate argument of the kernels, not a parameter).
v = sp.Symbol("v", real=True)


def benchmark_values():
    """The benchmark parameter set of Meijaard et al. (2007), Table 1, as exact SymPy numbers
    (decimal strings as printed; lam = pi/10)."""
    values = {
        "w": "1.02", "c": "0.08", "lam": sp.pi / 10, "g": "9.81",
        "rR": "0.3", "mR": "2", "IRxx": "0.0603", "IRyy": "0.12",
        "xB": "0.3", "zB": "-0.9", "mB": "85", "IBxx": "9.2", "IByy": "11",
        "IBzz": "2.8", "IBxz": "2.4",
        "xH": "0.9", "zH": "-0.7", "mH": "4", "IHxx": "0.05892", "IHyy": "0.06",
        "IHzz": "0.00708", "IHxz": "-0.00756",
        "rF": "0.35", "mF": "3", "IFxx": "0.1405", "IFyy": "0.28",
    }
    return {BY_NAME[k]: (val if isinstance(val, sp.Expr) else sp.Rational(val))
            for k, val in values.items()}
