"""Claims of Pozza (2009), "Dinamica della bicicletta", checked against bikegen's derivation.

Every verdict is computed here: the printed expression (derive.references.pozza2009, in Hand's
parameters) is mapped to the benchmark parameters by derive.hand (derived from frames) and
compared with derive.linearize / derive.charpoly exactly (derive.identities.canonical);
statements about polynomials are checked symbolically for generic coefficients and numerically
on seeded random quartics; statements about the nonlinear model on derive.models.whipple (symbolically)
and on a numerical linearization of its reduced equations at the benchmark.

One module per part of the thesis, each with ``claims()``:

  chapter1     ch. 1.3: degrees of freedom, tangent coordinates, rolling constraints
  chapter2     ch. 2.1-2.2: the reduced equations (2.1)-(2.7) on the nonlinear model
  chapter3     ch. 3: change of variables, first-order system, the * operator, (3.1)-(3.5)
  section31    ch. 3.1-3.1.2: Routh-Hurwitz, Lienard-Chipart, (3.6)-(3.12), speed dependence
  appendix_a   App. A: M, C, K and the inertia parameters
  appendix_b   App. B: the coefficients alpha .. epsilon and r4, r2, r0
  appendix_c   App. C: the primitive bicycle, and ch. 3.2 which rests on it

and the shared ones: reference (our derivation at the benchmark, the primitive bicycle), checks
(exact zero tests), numeric (numerical linearization of the nonlinear reduced equations),
quartics (Hurwitz minors, Lienard-Chipart variants, random quartics), ledger (the rows).
"""

from . import appendix_a, appendix_b, appendix_c, chapter1, chapter2, chapter3, section31
from .ledger import SOURCE

__all__ = ["SOURCE", "PARTS", "claims"]

#: The parts of the thesis, in ledger order.
PARTS = (chapter1, chapter2, chapter3, section31, appendix_a, appendix_b, appendix_c)

_RESULT = {}


def claims():
    """All claims of the thesis, in ledger order."""
    if "rows" not in _RESULT:
        rows = []
        for part in PARTS:
            rows.extend(part.claims())
        _RESULT["rows"] = rows
    return list(_RESULT["rows"])
