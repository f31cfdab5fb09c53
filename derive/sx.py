"""SymPy expressions to CasADi SX.

A recursive translation with a memo on SymPy nodes, so that a subexpression shared in SymPy is
one node in CasADi's graph. Rationals become the nearest double; integer powers become repeated
products through CasADi's ``constpow`` (CasADi's own simplifications then apply). Args of Add
and Mul are taken in SymPy's canonical order, which does not depend on hashing, so the graph,
and the code printed from it, is the same in every run.
"""

import casadi as ca
import sympy as sp


class SXTranslator:
    """Translate SymPy expressions in the given symbols to SX expressions in ``sx_inputs``."""

    _UNARY = {
        sp.sin: ca.sin, sp.cos: ca.cos, sp.tan: ca.tan, sp.exp: ca.exp, sp.log: ca.log,
        sp.Abs: ca.fabs, sp.asin: ca.asin, sp.acos: ca.acos, sp.atan: ca.atan,
    }

    def __init__(self, symbols, sx_inputs):
        self.memo = {sym: sx_inputs[i] for i, sym in enumerate(symbols)}

    def __call__(self, expr):
        expr = sp.sympify(expr)
        hit = self.memo.get(expr)
        if hit is not None:
            return hit
        out = self._translate(expr)
        self.memo[expr] = out
        return out

    def _translate(self, e):
        if e.is_Integer or e.is_Rational or e.is_Float:
            return ca.SX(float(e))
        if e in (sp.pi, sp.E):
            return ca.SX(float(e))
        if e.is_Symbol:
            raise KeyError(f"symbol {e} is not an input of the function being generated")
        if e.is_Add:
            args = [self(a) for a in e.args]
            acc = args[0]
            for a in args[1:]:
                acc = acc + a
            return acc
        if e.is_Mul:
            coeff, rest = e.as_coeff_Mul()
            if coeff == -1:
                return -self(rest)
            args = [self(a) for a in e.args]
            acc = args[0]
            for a in args[1:]:
                acc = acc * a
            return acc
        if e.is_Pow:
            base, ex = e.args
            b = self(base)
            if ex == sp.Rational(1, 2):
                return ca.sqrt(b)
            if ex == -sp.Rational(1, 2):
                return 1 / ca.sqrt(b)
            if ex.is_Integer:
                n = int(ex)
                if n == -1:
                    return 1 / b
                if n == 2:
                    return b * b
                if n < 0:
                    return 1 / ca.constpow(b, -n)
                return ca.constpow(b, n)
            return ca.power(b, self(ex))
        if isinstance(e, sp.atan2):
            return ca.atan2(self(e.args[0]), self(e.args[1]))
        for fn, cafn in self._UNARY.items():
            if isinstance(e, fn):
                return cafn(self(e.args[0]))
        raise NotImplementedError(f"cannot translate {type(e).__name__}: {e}")


def function(name, inputs, outputs, input_names=None, output_names=None):
    """A CasADi Function from lists of (symbols, ) inputs and SymPy output expression lists.

    ``inputs``: list of sequences of SymPy symbols, one dense vector input each.
    ``outputs``: list of sequences of SymPy expressions, one dense vector output each.
    """
    sx_in = [ca.SX.sym(f"in{i}", len(syms)) for i, syms in enumerate(inputs)]
    flat_syms = [s for syms in inputs for s in syms]
    flat_sx = [sx[k] for sx, syms in zip(sx_in, inputs) for k in range(len(syms))]
    tr = SXTranslator(flat_syms, flat_sx)
    sx_out = [ca.densify(ca.vertcat(*[tr(e) for e in exprs])) for exprs in outputs]
    return ca.Function(name, sx_in, sx_out,
                       input_names or [f"i{i}" for i in range(len(inputs))],
                       output_names or [f"o{i}" for i in range(len(outputs))])
