"""The Python integration driver of the nonlinear analysis (``bikegen.nonlinear``): used for
callable torques and for the numpy backend, and a mirror, statement for statement, of the C
integrator (bg_wnl_simulate).

Dormand & Prince (1980) 5(4) with the error norm and step control of Hairer, Norsett & Wanner
(1993), Sec. II.4 (starting step, facmax 10, facmin 0.2, safety 0.9), steps ending exactly on
the output times; or classical RK4 with each output interval cut into ceil(interval / dt)
equal steps. :func:`options` checks the integrator's arguments once for both.
"""

import math

import numpy as np

from . import params as _params

_EPS = np.finfo(float).eps

def _array(name, x):
    return _params._as_real_array(name, x)


def _positive(name, value, allow_inf=False):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a number, got {value!r}") from None
    if math.isnan(x) or x <= 0 or (math.isinf(x) and not allow_inf):
        raise ValueError(f"{name}: must be positive{'' if allow_inf else ' and finite'}, "
                         f"got {value!r}")
    return x


def options(t, method, rtol, atol, max_step, first_step, dt, max_steps, methods):
    """Checked output times (float64, strictly increasing) and the integrator's options
    (method code, rtol, atol, max_step or dt, first_step, max_steps) in the C kernel's order;
    ``methods``: name -> code (the spec's ``methods``)."""
    t = np.ascontiguousarray(_array("t", t))
    if t.ndim != 1 or t.size < 1:
        raise ValueError(f"t: expected a 1-d array of output times, got shape {t.shape}")
    if t.size > 1 and not (np.diff(t) > 0).all():
        k = int(np.argmax(~(np.diff(t) > 0)))
        raise ValueError(f"t: output times must be strictly increasing (t[{k}] = {t[k]!r}, "
                         f"t[{k + 1}] = {t[k + 1]!r})")
    if method not in methods:
        raise ValueError(f"method: expected one of {sorted(methods)}, got {method!r}")
    if method == "rk4":
        if dt is None:
            raise ValueError("dt: the fixed step is required for method='rk4'")
        step = _positive("dt", dt)
        rtol_, atol_, first = 1.0, 1.0, 0.0
    else:
        if dt is not None:
            raise ValueError("dt: only for method='rk4' (use max_step / first_step)")
        rtol_ = _positive("rtol", rtol)
        atol_ = _positive("atol", atol)
        step = _positive("max_step", max_step, allow_inf=True)
        first = 0.0 if first_step is None else _positive("first_step", first_step)
    if isinstance(max_steps, bool) or int(max_steps) != max_steps or max_steps < 1:
        raise ValueError(f"max_steps: must be a positive integer, got {max_steps!r}")
    return t, (methods[method], rtol_, atol_, step, first, int(max_steps))


_DP_A = (
    (),
    (0.2,),
    (3.0 / 40.0, 9.0 / 40.0),
    (44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0),
    (19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0),
    (9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0),
    (35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0),
)
_DP_E = (71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
         22.0 / 525.0, -1.0 / 40.0)


def _norm(e, y0, y1, rtol, atol):
    sc = atol + rtol * np.maximum(np.abs(y0), np.abs(y1))
    return math.sqrt(float(np.mean((e / sc) ** 2)))


def integrate(f, y0, t, method, rtol, atol, max_step, first_step, max_steps, qs, us, stats, *,
              rk4, pitch, error):
    """Integrate y' = f(t, y) (f returns (y', q, u)) and write q, u at the times t into the
    (nt, n_q) arrays qs, us; see the module docstring and bg_wnl_simulate in the C header.
    ``stats`` (a dict) counts rows, accepted, rejected and evaluations as it goes; ``rk4`` is
    the method code of RK4, ``pitch`` the index in y of the coordinate the holonomic constraint
    fixes (the Newton start carried in y), ``error`` the exception for a failed integration."""
    nt = t.size
    y = np.array(y0, dtype=np.float64)

    def rhs(tc, yy):
        stats["evaluations"] += 1
        return f(tc, yy)

    def output(i, tc):
        _, q, u = rhs(tc, y)
        y[pitch] = q[pitch]
        qs[i], us[i] = q, u
        stats["rows"] = i + 1

    output(0, t[0])
    attempts = 0
    if method == rk4:
        for i in range(1, nt):
            span = t[i] - t[i - 1]
            count = math.ceil(span / max_step - 1e-9)
            if count > max_steps - attempts:
                raise error("simulate: the integrator needed more than max_steps steps "
                                  f"(integrated up to t = {float(t[i - 1])!r})")
            nsub = max(int(count), 1)
            h = span / nsub
            tc = t[i - 1]
            for sub in range(nsub):
                attempts += 1
                k1 = rhs(tc, y)[0]
                k2 = rhs(tc + 0.5 * h, y + 0.5 * h * k1)[0]
                k3 = rhs(tc + 0.5 * h, y + 0.5 * h * k2)[0]
                k4 = rhs(tc + h, y + h * k3)[0]
                y = y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
                tc = t[i - 1] + (sub + 1) * h
                stats["accepted"] += 1
            output(i, t[i])
        return
    k = [None] * 7
    k[0] = rhs(t[0], y)[0]
    h = 0.0
    if nt > 1:
        tspan = t[-1] - t[0]
        if first_step > 0:
            h = first_step
        else:
            sc = atol + rtol * np.abs(y)
            d0 = math.sqrt(float(np.mean((y / sc) ** 2)))
            d1 = math.sqrt(float(np.mean((k[0] / sc) ** 2)))
            h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
            h0 = min(h0, tspan)
            f1 = rhs(t[0] + h0, y + h0 * k[0])[0]
            d2 = math.sqrt(float(np.mean(((f1 - k[0]) / sc) ** 2))) / h0
            big = max(d1, d2)
            h1 = max(1e-6, h0 * 1e-3) if big <= 1e-15 else (0.01 / big) ** 0.2
            h = min(100.0 * h0, h1)
        h = min(h, max_step)
    tc = t[0]
    last_rejected = False
    for i in range(1, nt):
        while tc < t[i]:
            attempts += 1
            if attempts > max_steps:
                raise error("simulate: the integrator needed more than max_steps steps "
                                  f"(integrated up to t = {float(tc)!r})")
            hs = h
            hits = tc + 1.0001 * hs >= t[i]
            if hits:
                hs = t[i] - tc
            tn = t[i] if hits else tc + hs
            if not (hs > 16.0 * _EPS * abs(tc)) or not hs > 0:
                raise error(f"simulate: the step size fell below the resolution of t "
                                  f"(at t = {tc!r})")
            for s in range(1, 7):
                acc = sum(a * k[m] for m, a in enumerate(_DP_A[s]))
                ys = y + hs * acc
                k[s] = rhs(tc + [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0][s] * hs, ys)[0]
            ynew = ys
            err = hs * sum(e * k[m] for m, e in enumerate(_DP_E))
            en = _norm(err, y, ynew, rtol, atol)
            if not math.isfinite(en):
                raise error(f"simulate: the error estimate is not finite (at t = {float(tc)!r})")
            fac = 0.9 * en ** -0.2 if en > 0 else 10.0
            fac = min(max(fac, 0.2), 10.0)
            if en <= 1.0:
                if last_rejected:
                    fac = min(fac, 1.0)
                y = ynew.copy()
                k[0] = k[6]
                tc = tn
                stats["accepted"] += 1
                last_rejected = False
                h = max(hs * fac, h) if (hits and hs < h) else hs * fac
            else:
                stats["rejected"] += 1
                last_rejected = True
                h = hs * fac
            h = min(h, max_step)
        output(i, t[i])


# -- figure ---------------------------------------------------------------------------------------
