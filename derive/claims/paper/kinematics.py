"""Sec. 2 of Chidzonga & Eitelberg, "Controlling velocity and steering for bicycle
stabilization" (printed forms: derive.references.chidzonga_eitelberg): the kinematics (1)-(6)
against the no-slip kinematics of derive.models.plant, and the tilt model (7) with the small-angle
remark under it against the mechanics derivation (derive.models.plant.tilt_equation)."""

import functools
import math

import sympy as sp

from ...references import chidzonga_eitelberg as R
from .. import Part
from .common import P, J, M, b, is_zero, l, ph, th, vr
from .ledger import adder, holds_if


def check_kinematics():
    """(1)-(6) against the constraint-based kinematics of derive.models.plant; returns dict of bools."""
    out = {}
    psi_dot = P.yaw_rate_from_constraints()
    lon, lat = P.cg_velocity()
    out["(4) steer"] = is_zero(R.eq4()["steer"] - psi_dot)
    tan_beta = lat / lon                        # direction of V relative to AB
    out["(4) cg"] = is_zero(R.eq4()["cg"].subs(R.beta, sp.atan(tan_beta)) - psi_dot)
    speed = sp.sqrt(lon**2 + lat**2)
    beta = sp.atan2(lat, lon)
    out["(5) beta"] = is_zero((R.eq5()["beta"].subs({R.v: speed, R.beta: beta}) - lat)
                              .subs(vr, sp.Symbol("w", positive=True)))
    out["(5) steer"] = is_zero(R.eq5()["steer"] - lat)
    lhs, rhs = R.eq6()
    radius = speed / psi_dot                    # v = psi' r
    out["(6)"] = is_zero((lhs.subs({R.v: speed, R.r: radius, R.beta: beta}) - rhs)
                         .subs({vr: sp.Symbol("w", positive=True),
                                ph: sp.Symbol("q", positive=True)}))
    # (1)-(3): V_r along the frame satisfies (2); the front contact b ahead moves along
    # psi + phi, i.e. satisfies (3), exactly when psi' = v_r tan(phi)/b
    e1 = R.eq1()
    vrx, vry = e1["V_r"]
    out["(2)"] = is_zero((vrx * sp.sin(R.psi) - vry * sp.cos(R.psi)))
    vfx = vrx - b * sp.sin(R.psi) * psi_dot
    vfy = vry + b * sp.cos(R.psi) * psi_dot
    out["(3)"] = is_zero(vfx * sp.sin(R.psi + ph) - vfy * sp.cos(R.psi + ph))
    # (1): V_f along psi + phi: V_f x (cos, sin)(psi + phi) = 0 with the front velocity above
    out["(1) V_f direction"] = is_zero(vfx * sp.sin(R.psi + ph) - vfy * sp.cos(R.psi + ph))
    # backward motion at the speed -0.05 m/s of Fig. 8: v_r = |V_r| rebuilds the wrong vector
    back = -R.FIG8["reference"]
    Vx, Vy = back * sp.cos(R.psi), back * sp.sin(R.psi)
    mod = sp.sqrt(sp.simplify(Vx**2 + Vy**2))
    rebuilt = [e.subs(P.v_r, mod) for e in e1["V_r"]]
    out["(1) modulus loses backward motion"] = not (is_zero(rebuilt[0] - Vx)
                                                   and is_zero(rebuilt[1] - Vy))
    return out


@functools.lru_cache(maxsize=None)
def tilt_check():
    """(7) against the mechanics derivation: the dropped term and its size."""
    res = P.tilt_equation()
    Iyy, Izz = res["symbols"]["Iyy"], res["symbols"]["Izz"]
    yaw = vr * sp.tan(ph) / b
    expected = (M * l**2 + Iyy - Izz) / J * yaw**2 * sp.sin(th) * sp.cos(th)
    dropped_is_lean_offset = is_zero(res["dropped"] - expected)
    # eq. (7) as printed equals derive.models.plant.paper_tilt_rhs once the derivative is expanded
    e7 = R.eq7()
    phd, vrd = res["phi_d"], res["v_r_d"]
    e7 = e7.doit().subs({R.phi_t.diff(R.t): phd, R.v_r_t.diff(R.t): vrd}).subs(
        {R.theta_t: th, R.phi_t: ph, R.v_r_t: vr})
    printed_equals_model = is_zero(e7 - res["eq7"])
    # the dropped term is third order: it vanishes with its second derivatives at 0
    d = res["dropped"].subs({Iyy: 0, Izz: 0})
    small = sp.Symbol("epsilon")
    order = sp.series(d.subs({th: small * th, ph: small * ph}), small, 0, 3).removeO()
    third_order = sp.simplify(order) == 0
    # relative size at the Fig. 8 operating point (v_r = 0.4 m/s, phi = pi/4, theta = 0.1)
    pt = {th: 0.1, ph: math.pi / 4, vr: 0.4, phd: 0, vrd: 0, Iyy: 0, Izz: 0}
    nom = P.nominal_values()
    ratio = float((res["dropped"] / res["with_constraint"]).subs(nom).subs(pt))
    return {"dropped_is_lean_offset": dropped_is_lean_offset,
            "printed_equals_model": printed_equals_model, "third_order": third_order,
            "ratio_at_fig8": ratio, "dropped": res["dropped"]}


def small_angle_check():
    """The remark under (7): s_theta ~ 1 is false at small theta (s_theta ~ theta is meant)."""
    (sin_th, one), (cos_th, one2), (tan_ph, phi_) = R.SMALL_ANGLE_REMARK
    return {"s_theta~1": sp.limit(sin_th - one, th, 0) == 0,
            "s_theta~theta": sp.limit((sin_th - th) / th, th, 0) == 0,
            "c_theta~1": sp.limit(cos_th - one2, th, 0) == 0,
            "t_phi~phi": sp.limit((tan_ph - phi_) / ph, ph, 0) == 0}


def claims():
    """The claims of Sec. 2.3-2.4, in ledger order."""
    C = []
    add = adder(C)

    kin = check_kinematics()
    add("paper:(1)", "Sec. 2.3, eq. (1)",
        "V_f = i v_f cos(psi+phi) + j v_f sin(psi+phi), V = i v cos(psi+beta) + j v sin(psi+beta),"
        " V_r = i v_r cos psi + j v_r sin psi, with v_f = |V_f|, v = |V|, v_r = |V_r|",
        "", r"v_r = \mathbf{V}_r \cdot (\cos\psi\,\mathbf{i} + \sin\psi\,\mathbf{j})"
        r"\ \text{(signed; likewise } v_f, v)",
        "Eq(v_r, V_rx*cos(psi) + V_ry*sin(psi))", "test_kinematics",
        "A misprint, not a definition the paper leaves open: the paper itself fixes the sign, by "
        "running at negative speeds (Fig. 8: the reference switched between +0.05 and -0.05 m/s; "
        "Sec. 5: 'when v_r < 0') and by equations that hold only with the signed speed ((4): psi' "
        "= v_r tan(phi)/b reverses with the motion; (16): the zeros -v_re/a change side).",
        parts=(Part("the vector forms, with signed speeds",
                    holds_if(kin["(1) V_f direction"]),
                    "checked with the no-slip kinematics of derive.models.plant"),
               Part("v_r = |V_r| (likewise v_f = |V_f|, v = |V|)",
                    "typo" if kin["(1) modulus loses backward motion"] else "holds",
                    "the modulus drops the direction of travel: at v_r = -0.05 m/s (Fig. 8) "
                    "|V_r| >= 0 rebuilds the forward vector in V_r = i v_r cos psi + j v_r sin psi; "
                    "a changed sign, the intent (the signed speed along the heading) clear")))
    add("paper:(2)", "Sec. 2.3, eq. (2)", "x_r' sin psi - y_r' cos psi = 0",
        holds_if(kin["(2)"]), test="test_kinematics",
        note="Satisfied by rear-contact motion along the frame (symbolic).")
    add("paper:(3)", "Sec. 2.3, eq. (3)", "x_f' sin(psi+phi) - y_f' cos(psi+phi) = 0",
        holds_if(kin["(3)"]), test="test_kinematics",
        note="Satisfied by the front contact b ahead when psi' = v_r tan(phi)/b (symbolic).")
    add("paper:(4)", "Sec. 2.3, eq. (4)", "psi' = (v_r/b) tan phi, psi' = (v_r/a) tan beta",
        holds_if(kin["(4) steer"] and kin["(4) cg"]), test="test_kinematics",
        note="psi' solved from constraints (2), (3) by SymPy; beta from the CG velocity "
             "(v_r, a psi') in the frame.")
    add("paper:(5)", "Sec. 2.4, eq. (5)", "v_perp = v sin beta or v_perp = (a/b) v_r tan phi",
        holds_if(kin["(5) beta"] and kin["(5) steer"]), test="test_kinematics",
        note="Lateral CG velocity a psi' (symbolic).")
    add("paper:(6)", "Sec. 2.4, eq. (6)", "M v^2 / r cos beta = M v_r^2 / b tan phi",
        holds_if(kin["(6)"]), test="test_kinematics",
        note="With v = psi' r (r the CG's radius of curvature) and v cos beta = v_r (symbolic).")

    tc = tilt_check()
    ok7 = tc["printed_equals_model"] and tc["dropped_is_lean_offset"] and tc["third_order"]
    add("paper:(7)", "Sec. 2.4, eq. (7)",
        "theta'' = (M g l / J) s_theta + (M l / J) (v_r^2/b t_phi + (a/b) d(v_r t_phi)/dt) c_theta",
        "needs-assumption" if ok7 else "wrong",
        r"J\ddot\theta = Mgl s_\theta + Ml\Big(\frac{v_r^2}{b}t_\varphi + \frac{a}{b}"
        r"\frac{d(v_r t_\varphi)}{dt}\Big)c_\theta + (Ml^2 + I_{yy} - I_{zz})\frac{v_r^2"
        r"t_\varphi^2}{b^2}s_\theta c_\theta,\ J = I_{xx} + Ml^2",
        "J*theta_dd = M*g*l*sin(theta) + M*l*(v_r**2*tan(phi)/b + a/b*d_u3)*cos(theta)"
        " + (M*l**2 + Iyy - Izz)*(v_r*tan(phi)/b)**2*sin(theta)*cos(theta)",
        "test_tilt_model",
        "Derived with sympy.physics.mechanics (angular momentum about the ground line, "
        "derive.models.plant.tilt_equation): (7) is the exact equation without the centrifugal moment "
        "(M l^2 + Iyy - Izz) psi'^2 s c / J of the lean offset l sin(theta) of the CG, a "
        "third-order term in the small angles of assumption (i) (" +
        f"{100 * abs(tc['ratio_at_fig8']):.2f} % of theta'' at theta = 0.1, phi = pi/4, "
        "v_r = 0.4 m/s). J multiplies consistently, but must be the moment of inertia about the "
        "ground (tilt) line, J = Ixx + M l^2 (not about the CG, and not 'about the z-axis' as "
        "Sec. 2.2 says); the point-mass pendulum of Fig. 3 has J = M l^2. Signs: theta > 0 "
        "leans right, phi > 0 steers left, so that phi and theta have opposite signs in a "
        "steady turn as stated under (10). The kernels implement (7) as printed.")
    sa = small_angle_check()
    add("paper:small-angle", "Sec. 2.4, under eq. (7)",
        "For nearly rectilinear motion s_theta ~ 1, c_theta ~ 1 and t_phi ~ phi",
        "typo" if (not sa["s_theta~1"] and sa["s_theta~theta"] and sa["c_theta~1"]
                   and sa["t_phi~phi"]) else "wrong",
        r"s_\theta \approx \theta,\ c_\theta \approx 1,\ t_\varphi \approx \varphi",
        "sin(theta) ~ theta", "test_tilt_model",
        "sin(theta) -> 0, not 1, as theta -> 0; the approximations of (25) use s_theta ~ theta.")
    return C
