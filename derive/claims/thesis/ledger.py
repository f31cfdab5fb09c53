"""Rows of the ledger of Pozza (2009), "Dinamica della bicicletta" (printed forms:
derive.references.pozza2009): the source and the test module every row names, and the way a row
prints a number."""

from .. import Claim


SOURCE = "Pozza (2009), Dinamica della bicicletta, tesi di laurea, Universita di Padova"
TESTS = "tests/test_claims_thesis.py::"


def claim(id_, where, statement, verdict, correct="", sympy_form="", test="", note="", parts=()):
    """One row of the thesis's ledger; ``test`` names a function of tests/test_claims_thesis.py;
    with ``parts`` (:class:`derive.claims.Part`) ``verdict`` may be "" (the worst part's)."""
    return Claim(id=id_, source=SOURCE, where=where, statement=statement, verdict=verdict,
                 correct=correct, sympy=sympy_form, test=TESTS + test, note=note, parts=parts)


def fmt(x, digits=6):
    """``x`` to ``digits`` significant digits, as the notes print numbers."""
    return f"{x:.{digits}g}"
