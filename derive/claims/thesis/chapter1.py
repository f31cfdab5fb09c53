"""Ch. 1.2-1.3 of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): the reference point of l_f, which only App. A fixes (by derive.hand);
degrees of freedom, the tangent coordinates the constraints leave, the rolling constraints of the
rear wheel, checked on the nonlinear model of derive.models.whipple."""

import sympy as sp

from ... import hand
from ...references import pozza2009 as pz
from .checks import zero
from .ledger import claim
from .reference import B, benchmark_point, model, num, whipple


def lf_readings():
    """App. A's T_yz, T_zz and F''_lz under the two readings of ch. 1.2's l_f: measured from the
    front contact (derive.hand) and, as 'similarly' to l_t says, from the rear contact
    (l_f + c_w in derive.hand's terms). Returns {name: (front reading exact, rear reading minus
    the true value at the benchmark)} and l_f at the benchmark under both readings."""
    hp = hand._cached_parameters()
    pt = benchmark_point()
    rear = {pz.l_f: pz.l_f + pz.c_w}
    out = {}
    for name, defn, key in (("T_yz", pz.T_yz_def, pz.T_yz), ("T_zz", pz.T_zz_def, pz.T_zz),
                            ("F''_lz", pz.F_lz_def, pz.F_lz)):
        front_ok = zero(hand.to_benchmark(defn) - hp[key])
        rear_off = num(hand.to_benchmark(defn.xreplace(rear)) - hp[key], pt)
        out[name] = (front_ok, rear_off)
    lf = num(hp[pz.l_f], pt)
    return out, (lf, lf + num(hp[pz.c_w], pt))


def _lf_claim():
    """ch. 1.2: l_f 'similarly' to l_t, against the (c_w + l_f) of App. A."""
    res, (lf_front, lf_rear) = lf_readings()
    front_ok = all(ok for ok, _ in res.values())
    rear_wrong = all(abs(off) > 1e-3 for _, off in res.values())
    return claim(
        "thesis:1.2-l_f", "ch. 1.2, the parameters (fig. 1.4), and App. A",
        "\"l_t: the horizontal distance between the rear contact point and the mass centre of the "
        "system ... Similarly one defines l_f and h_f, l_r and h_r with reference to the front and "
        "rear systems alone\"; App. A writes c_w + l_f in T_yz, T_zz and F''_lz.",
        "needs-assumption" if (front_ok and rear_wrong) else ("holds" if front_ok else "wrong"),
        correct=r"\bar l_f = y_{\bar P_f} - y_{P_f}\ \text{(from the front contact, so that } "
                r"c_w + \bar l_f \text{ is the front mass centre's distance from the rear contact)}",
        test="test_chapter1_lf_reference_point",
        note="Ch. 1.2 does not say from which point l_f is measured, and 'similarly' to l_t reads "
             "as from the rear contact; App. A needs it from the front contact: with that reading "
             "T_yz, T_zz and F''_lz are exact (derive.hand, which takes this reading; l_f = "
             f"{lf_front:.5f} m at the benchmark, the front mass centre just behind the front "
             f"contact), with l_f from the rear contact ({lf_rear:.5f} m) they are off by "
             + ", ".join(f"{off:.4g}" for _, off in res.values())
             + " kg m^2 (T_yz, T_zz, F''_lz) at the benchmark. The choice decides "
             "whether App. A holds; it is not written anywhere in the thesis.")


def claims():
    """The claims of ch. 1.2 and 1.3, in ledger order."""
    m = model()
    q, u = m.q, m.u
    out = [_lf_claim()]
    # degrees of freedom
    A = m.constraint_matrix
    q_e = {qi: 0 for qi in q}
    q_e[q[4]] = B["lam"]
    rank = A.xreplace(q_e).applyfunc(sp.trigsimp).rank()
    n_config = len(q) - 1          # one holonomic constraint (front contact on the ground)
    n_speeds = len(u) - rank
    n_nonholonomic = rank - 1      # one row is the time derivative of the holonomic constraint
    ok = (4 * 6 - 3 * 5 == 9) and (n_config == 7 == 9 - 2) and (n_nonholonomic == 4) and \
        (2 * n_config == 14) and (14 - n_nonholonomic == 10) and (n_speeds == 3)
    out.append(claim(
        "thesis:1.3-dof", "ch. 1.3",
        "Four rigid bodies hinged by three joints have 4 x 6 - 3 x 5 = 9 degrees of freedom; the two "
        "contacts (holonomic) leave a configuration manifold of dim. 7 and a phase space of dim. 14; "
        "the 4 nonholonomic constraints (two per contact) leave dim. 14 - 4 = 10, the velocities lying "
        "in a 3-dimensional subspace.",
        "holds" if ok else "wrong",
        test="test_chapter1_dof",
        note=f"derive.models.whipple: {len(q)} coordinates with 1 holonomic constraint -> {n_config}; "
             f"{len(u)} speeds, constraint matrix of rank {rank} at the upright configuration (one row "
             f"is d/dt of the holonomic constraint) -> {n_nonholonomic} nonholonomic constraints and "
             f"{n_speeds} independent speeds."))
    # which velocities the constraints determine
    dep = list(whipple.DEPENDENT)
    A_e = A.xreplace(q_e).applyfunc(sp.trigsimp)
    dep_solvable = A_e.extract(list(range(5)), dep).rank() == 5
    # roll rate u4 appears in no contact constraint at the upright configuration
    roll_column_zero = A_e[:, 3].is_zero_matrix
    verdict = "typo" if (dep_solvable and roll_column_zero) else "holds"
    out.append(claim(
        "thesis:1.3-tangent-coordinates", "ch. 1.3, end",
        "\"these four equations for the nonholonomic constraints allow expressing chi_r', psi', "
        "phi_r' as functions of X_r', Y_r', theta_r' and phi_f'. As coordinates on the tangent "
        "spaces one therefore uses chi_r', psi', phi_r'.\"",
        verdict,
        correct=r"\dot X_r,\ \dot Y_r,\ \dot\theta_r,\ \dot\phi_f \text{ as functions of } "
                r"\dot\chi_r,\ \dot\psi,\ \dot\phi_r",
        test="test_chapter1_tangent_coordinates",
        note="The direction is reversed: the constraints determine the contact-point, yaw and front "
             "wheel rates from roll, steer and rear wheel rates (in derive.models.whipple the 5 x 5 block of "
             "the dependent speeds u1 u2 u3 u5 u8 is invertible at the upright configuration), while "
             "the roll rate enters no contact constraint there (its column of A vanishes), so roll, "
             "steer and rear wheel rates cannot be functions of the others. The conclusion (chi', "
             "psi', phi_r' as tangent coordinates) is right."))
    # rolling constraints of the rear wheel (exact) -- mapping: Y = q1, X = q2, theta = -q3,
    # phi_r = -(q5 + q6) (spin measured from the contact radius, positive when advancing)
    rows = (A * sp.Matrix(u))[:2, :]
    sol = sp.solve(list(rows), [u[0], u[1]], dict=True)[0]
    a_r = B["rR"]
    theta = -q[2]
    phid = -(u[4] + u[5])
    ydot, xdot = sol[u[0]], sol[u[1]]
    rear_ok = (sp.simplify(ydot - a_r * phid * sp.cos(theta)) == 0
               and sp.simplify(xdot + a_r * phid * sp.sin(theta)) == 0)
    out.append(claim(
        "thesis:1.3-rolling-rear", "ch. 1.3, rolling constraints, rear wheel",
        r"\dot Y_r = a_r \dot\phi_r \cos\theta_r,\ \dot X_r = -a_r \dot\phi_r \sin\theta_r",
        "holds" if rear_ok else "wrong",
        test="test_chapter1_rolling_rear",
        note="Exact, on the nonlinear model: solving derive.models.whipple's rear-contact constraints for the "
             "contact-point rates gives them with Y = q1 (forward), X = q2, theta_r = -q3 and "
             "phi_r = -(q5 + q6), the wheel's angle from the contact radius (the thesis: 'between a "
             "radius and the vertical'), for every lean, steer and heading. The front pair is the "
             "same relation for the front wheel's plane; it is not checked separately."))
    return out
