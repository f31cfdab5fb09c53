"""Ch. 1.3 of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): degrees of freedom, the tangent coordinates the constraints leave,
the rolling constraints of the rear wheel; checked on the nonlinear model of derive.models.whipple."""

import sympy as sp

from .ledger import claim
from .reference import B, model, whipple


def claims():
    """The claims of ch. 1.3, in ledger order."""
    m = model()
    q, u = m.q, m.u
    out = []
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
