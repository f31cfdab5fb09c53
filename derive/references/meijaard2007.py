"""The benchmark's closed-form linearized matrices, transcribed.

Meijaard, Papadopoulos, Ruina & Schwab (2007), Proc. R. Soc. A 463:1955-1982, Appendix A
(eqs. A1-A24 there), as restated in ``shared/reference/meijaard2007_closed_form.md``. Used only
as the independent reference that ``derive.linearize`` must reproduce exactly.
"""

import sympy as sp

from ..models import whipple as par


def closed_form():
    """Return dict 'M', 'C1', 'K0', 'K2' (2 x 2 SymPy matrices) of the benchmark's Appendix A."""
    p = par.BY_NAME
    w, c, lam = p["w"], p["c"], p["lam"]
    rR, rF = p["rR"], p["rF"]
    mR, mB, mH, mF = p["mR"], p["mB"], p["mH"], p["mF"]
    xB, zB, xH, zH = p["xB"], p["zB"], p["xH"], p["zH"]
    IRxx, IRyy, IFxx, IFyy = p["IRxx"], p["IRyy"], p["IFxx"], p["IFyy"]
    IRzz, IFzz = IRxx, IFxx        # axisymmetric wheels
    IBxx, IBzz, IBxz = p["IBxx"], p["IBzz"], p["IBxz"]
    IHxx, IHzz, IHxz = p["IHxx"], p["IHzz"], p["IHxz"]
    sl, cl = sp.sin(lam), sp.cos(lam)

    # whole bicycle about the rear contact point (A1-A6)
    mT = mR + mB + mH + mF
    xT = (xB * mB + xH * mH + w * mF) / mT
    zT = (-rR * mR + zB * mB + zH * mH - rF * mF) / mT
    ITxx = IRxx + IBxx + IHxx + IFxx + mR * rR**2 + mB * zB**2 + mH * zH**2 + mF * rF**2
    ITxz = IBxz + IHxz - mB * xB * zB - mH * xH * zH + mF * w * rF
    ITzz = IRzz + IBzz + IHzz + IFzz + mB * xB**2 + mH * xH**2 + mF * w**2
    # front assembly about its mass centre (A7-A12)
    mA = mH + mF
    xA = (xH * mH + w * mF) / mA
    zA = (zH * mH - rF * mF) / mA
    IAxx = IHxx + IFxx + mH * (zH - zA)**2 + mF * (rF + zA)**2
    IAxz = IHxz - mH * (xH - xA) * (zH - zA) + mF * (w - xA) * (rF + zA)
    IAzz = IHzz + IFzz + mH * (xH - xA)**2 + mF * (w - xA)**2
    # steer axis (A13-A16)
    uA = (xA - w - c) * cl - zA * sl
    IAll = mA * uA**2 + IAxx * sl**2 + 2 * IAxz * sl * cl + IAzz * cl**2
    IAlx = -mA * uA * zA + IAxx * sl + IAxz * cl
    IAlz = mA * uA * xA + IAxz * sl + IAzz * cl
    mu = c / w * cl
    SR, SF = IRyy / rR, IFyy / rF
    ST = SR + SF
    SA = mA * uA + mu * mT * xT

    M = sp.Matrix([[ITxx, IAlx + mu * ITxz], [IAlx + mu * ITxz, IAll + 2 * mu * IAlz + mu**2 * ITzz]])
    K0 = sp.Matrix([[mT * zT, -SA], [-SA, -SA * sl]])
    K2 = sp.Matrix([[0, (ST - mT * zT) * cl / w], [0, (SA + SF * sl) * cl / w]])
    C1 = sp.Matrix([[0, mu * ST + SF * cl + ITxz * cl / w - mu * mT * zT],
                    [-(mu * ST + SF * cl), IAlz * cl / w + mu * (SA + ITzz * cl / w)]])
    return {"M": M, "C1": C1, "K0": K0, "K2": K2}
