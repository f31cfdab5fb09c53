"""Characteristic polynomial and stability conditions of the linearized bicycle.

Pozza (2009), "Dinamica della bicicletta", Padova, ch. 3: the bilinear operator ``*`` on 2 x 2
matrices (sec. 3, before eq. 3.5), a * b = a11 b22 + a22 b11 - a12 b21 - a21 b12, with
det a = (a * a) / 2, gives

    det(M s^2 + C s + K) = alpha s^4 + beta s^3 + gamma s^2 + delta s + epsilon      (3.5)

    alpha = det M, beta = M * C, gamma = M * K + det C, delta = C * K, epsilon = det K.

With C = v C1 and K = g K0 + v^2 K2 (Meijaard et al. 2007, eq. 2.1) the coefficients are
polynomials in v (ch. 3.1.2, App. B):

    a0 = det M,  b1 = M*C1,  c0 = g M*K0,  c2 = M*K2 + det C1,
    d1 = g C1*K0,  d3 = C1*K2,  e0 = g^2 det K0,  e2 = g K0*K2   (e4 = det K2 = 0: K2's first
    column vanishes).

Lienard-Chipart (ch. 3.1.1, condition 4 for n = 4): all roots have negative real part iff
a4 > 0, a3 > 0, a1 > 0 and Delta3 = a3 (a1 a2 - a0 a3) - a1^2 a4 > 0 (the thesis's
tilde-Delta_4, eq. 3.12), and Delta3 = v^2 (r4 v^4 + r2 v^2 + r0) (App. B).
"""

from .models import whipple as par

#: Names of the per-design coefficients, in the order the kernels store them.
COEFFICIENTS = ("a0", "b1", "c0", "c2", "d1", "d3", "e0", "e2", "r0", "r2", "r4")


def star(a, b):
    """The bilinear operator * of Pozza (2009) ch. 3 on 2 x 2 matrices."""
    return a[0, 0] * b[1, 1] + a[1, 1] * b[0, 0] - a[0, 1] * b[1, 0] - a[1, 0] * b[0, 1]


def det2(a):
    """Determinant of a 2 x 2 matrix (SymPy or CasADi)."""
    return a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]


def thesis_coefficients(M, C, K):
    """(alpha, beta, gamma, delta, epsilon) of eq. (3.5) for matrices M, C, K."""
    return (det2(M), star(M, C), star(M, K) + det2(C), star(C, K), det2(K))


def speed_coefficients(M, C1, K0, K2, g=par.BY_NAME["g"]):
    """The speed-independent coefficients (a0, b1, c0, c2, d1, d3, e0, e2) of App. B."""
    a0 = det2(M)
    b1 = star(M, C1)
    c0 = g * star(M, K0)
    c2 = star(M, K2) + det2(C1)
    d1 = g * star(C1, K0)
    d3 = star(C1, K2)
    e0 = g**2 * det2(K0)
    e2 = g * star(K0, K2)
    return a0, b1, c0, c2, d1, d3, e0, e2


def hurwitz_coefficients(a0, b1, c0, c2, d1, d3, e0, e2):
    """(r0, r2, r4) with Delta3 = v^2 (r4 v^4 + r2 v^2 + r0) (App. B)."""
    r4 = b1 * c2 * d3 - a0 * d3**2
    r2 = b1 * c0 * d3 + b1 * c2 * d1 - 2 * a0 * d1 * d3 - e2 * b1**2
    r0 = b1 * c0 * d1 - a0 * d1**2 - e0 * b1**2
    return r0, r2, r4


def polynomial_in_s(coeffs, v=par.v):
    """[a0, a1, a2, a3, a4] at speed v from the speed coefficients."""
    a0, b1, c0, c2, d1, d3, e0, e2 = coeffs[:8]
    return [a0, b1 * v, c0 + c2 * v**2, d1 * v + d3 * v**3, e0 + e2 * v**2]


def hurwitz_delta3(a):
    """Delta3 = a3 (a1 a2 - a0 a3) - a1^2 a4 of a0 s^4 + ... + a4."""
    a0, a1, a2, a3, a4 = a
    return a3 * (a1 * a2 - a0 * a3) - a1**2 * a4
