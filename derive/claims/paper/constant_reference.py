"""The Sec. 4 rocking loop of Chidzonga & Eitelberg (Fig. 6, as numerics.loops wires it) under a
constant speed reference r: its steady motions derived symbolically on derive.models.plant, the
bound on r below which there is none, and their stability on the model's linearization; the
bound is confirmed by simulation in derive.claims.paper.simulations.

The two integrators of G_2theta (22) and G_v (24) act through the one speed-motor voltage
v_m2 = k_v (r - v_r + omega_cv xi_v) - k (theta + omega_c xi_theta), so the closed loop depends
on them only through sigma = k_v omega_cv xi_v - k omega_c xi_theta: a steady motion needs
sigma' = 0, not xi_theta' = theta = 0 and xi_v' = r - v_r = 0 separately."""

import functools
import math

import numpy as np
import sympy as sp

from numerics import loops

from .common import P, c1, c2, is_zero, ph, th, thd, vr


r_ref, k_, wc, kv, wcv, phi_e, v_s = sp.symbols("r k omega_c k_v omega_cv phi_e v_s", real=True)
xi_th, xi_v = sp.symbols("xi_theta xi_v", real=True)


def closed_loop():
    """The closed loop's right-hand side, states (theta, theta', phi, v_r, xi_theta, xi_v)."""
    f = P.state_model()
    u2 = kv * (r_ref - vr + wcv * xi_v) - k_ * (th + wc * xi_th)
    sub = {P.v_m1: phi_e / c1, P.v_m2: u2}
    return [e.xreplace(sub) for e in f] + [th, r_ref - vr]


@functools.lru_cache(maxsize=None)
def steady_motions():
    """Symbolic facts: only sigma matters, no steady motion with theta = 0 unless r = 0, the
    steady tilt theta_s(v_s), r(v_s), and the small-angle bound on r (exact expressions)."""
    F = closed_loop()
    # f depends on (xi_theta, xi_v) only through sigma: k omega_c df/dxi_v + k_v omega_cv df/dxi_th = 0
    only_sigma = all(is_zero(k_ * wc * sp.diff(e, xi_v) + kv * wcv * sp.diff(e, xi_th))
                     for e in F[:4])
    # a steady motion: theta' = 0, phi = phi_e, v_r = v_s, with v_m2 = v_s / c2 (f4 = 0)
    theta_s = P.equilibrium_tilt(phi_e, v_s)
    steady = {th: theta_s, thd: 0, ph: phi_e, vr: v_s}
    f_plant = [e.xreplace({P.v_m1: phi_e / c1, P.v_m2: v_s / c2}).xreplace(steady)
               for e in P.state_model()]
    plant_steady = all(is_zero(e) for e in f_plant)
    # with theta = 0 (xi_theta' = 0 on its own) the tilt equation leaves only v_s = 0
    upright = P.state_model()[1].xreplace({P.v_m1: phi_e / c1, P.v_m2: v_s / c2}).xreplace(
        {th: 0, thd: 0, ph: phi_e, vr: v_s})
    upright_speeds = sp.solve(sp.simplify(upright / sp.tan(phi_e)), v_s)
    # sigma' = k_v omega_cv (r - v_s) - k omega_c theta_s = 0
    r_of_v = sp.solve(kv * wcv * (r_ref - v_s) - k_ * wc * theta_s, r_ref)[0]
    # the design's k_v = -1/(3 c2), omega_cv = 6, omega_c = 3, small angles: r = v_s + K v_s^2
    design = {kv: -1 / (3 * c2), wcv: 6, wc: 3}
    r_design = sp.simplify(r_of_v.xreplace(design))
    K = sp.simplify(sp.diff(sp.series(r_design, v_s, 0, 3).removeO(), v_s, 2) / 2)
    disc = sp.discriminant(K * v_s**2 + v_s - r_ref, v_s)          # 1 + 4 K r
    bound = sp.solve(disc, r_ref)[0]
    return {"only sigma": only_sigma, "plant steady": plant_steady,
            "upright speeds": upright_speeds, "theta_s": theta_s, "r(v_s)": r_design,
            "K": K, "bound": sp.simplify(bound)}


def numbers(p=None, k=loops.SEC4["k"], phi=loops.FIG8["phi_e"]):
    """The bound at the nominal values (small-angle and exact fold of r(v_s)), and the steady
    motion at r = -0.05 m/s: (v_s, theta_s) of both steady motions, with the largest real part
    of the closed-loop poles of each (the integrator pair's structural s = 0 left out)."""
    facts = steady_motions()
    p = dict(P.NOMINAL if p is None else p)
    val = {P.BY_NAME[n]: p[n] for n in P.NAMES}
    val.update({k_: k, phi_e: phi})
    bound = float(facts["bound"].xreplace(val))
    r_num = sp.lambdify(v_s, facts["r(v_s)"].xreplace(val), "math")
    dr = sp.lambdify(v_s, sp.diff(facts["r(v_s)"], v_s).xreplace(val), "math")
    v_fold = float(sp.nsolve(sp.diff(facts["r(v_s)"], v_s).xreplace(val), v_s, -0.2))
    fold = r_num(v_fold)
    assert dr(v_fold - 0.01) < 0 < dr(v_fold + 0.01)      # a minimum of r(v_s)

    from .simulations import _params, _sym_jacobians
    jac = _sym_jacobians()

    def margin(v):
        poles = loops.rocking_closed_loop(_params(**p), jac, [s.name for s in P.STATE],
                                          v_re=v, phi_e=phi, k=k).poles()
        poles = np.delete(poles, np.argmin(np.abs(poles)))    # s = 0: the integrators' difference
        return float(np.max(poles.real))

    th_s = sp.lambdify(v_s, facts["theta_s"].xreplace(val), "math")
    r0 = -0.05
    roots = sorted(float(sp.nsolve(facts["r(v_s)"].xreplace(val) - r0, v_s, x0))
                   for x0 in (-0.06, -0.5))
    at = [{"v_s": v, "theta_s": th_s(v), "margin": margin(v)} for v in roots]
    return {"bound": bound, "fold": fold, "v_fold": v_fold, "r": r0, "steady": at,
            "theta_s at fold": th_s(v_fold)}


def tilt_of_speed(v, p=None, phi=loops.FIG8["phi_e"]):
    """theta_s = -atan(v^2 tan(phi_e)/(b g)) of a steady motion at speed v (floats)."""
    p = dict(P.NOMINAL if p is None else p)
    return -math.atan(v**2 * math.tan(phi) / (p["b"] * p["g"]))
