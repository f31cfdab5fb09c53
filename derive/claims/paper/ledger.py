"""Rows of the ledger of Chidzonga & Eitelberg, "Controlling velocity and steering for bicycle
stabilization" (printed forms: derive.references.chidzonga_eitelberg): the source and the test
module every row names."""

from .. import Claim


SOURCE = "Chidzonga & Eitelberg, Controlling velocity and steering for bicycle stabilization"
T = "tests/test_claims_paper.py::"


def claim(id_, where, statement, verdict, correct="", sympy_="", test="", note="", parts=()):
    """One row of the paper's ledger; ``test`` names a function of tests/test_claims_paper.py;
    with ``parts`` (:class:`derive.claims.Part`) ``verdict`` may be "" (the worst part's)."""
    return Claim(id=id_, source=SOURCE, where=where, statement=statement, verdict=verdict,
                 correct=correct, sympy=sympy_, test=T + test, note=note, parts=parts)


def adder(rows):
    """``add(id_, where, statement, verdict, ...)``: append :func:`claim` (same arguments) to
    ``rows``."""
    def add(*args, **kwargs):
        rows.append(claim(*args, **kwargs))
    return add


def holds_if(ok, bad="wrong"):
    """The verdict of a check that either holds or is ``bad``."""
    return "holds" if ok else bad
