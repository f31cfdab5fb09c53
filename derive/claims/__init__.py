"""The claims ledger: every printed equation or reported result of the source documents, with a
verdict computed by checking it against the project's own derivations.

Each checking package (``derive.claims.<document>``: one module per part of the document, and
shared helpers) exposes ``claims()`` returning a list of :class:`Claim`;
``derive.target_claims`` renders them into ``generated/CLAIMS.md`` (for people) and
``generated/claims.json`` (for machines). A claim's verdict must come out of a check run here,
and ``test`` names the test that re-checks it.

Verdicts are one word each; :data:`VERDICT_TABLE` is their one source (word, meaning), written
worst first, and the ledger renders it into ``generated/CLAIMS.md`` and ``generated/claims.json``
(key ``"verdicts"``, in that order), from where ``bikegen claims`` and the tests read it. Choosing
one: a printed symbol that deviates from the document's own definitions while the evident reading
keeps the value is notation; a slip that changes the value (a factor, a sign or direction, the
meaning of a subscript) but whose intent is clear is a typo; false as printed is wrong;
not-reproducible is for reported results (numbers, simulation outcomes); a needs-assumption note
says which choice decides it. A row with several parts (:class:`Part`) lists each part's verdict
and takes the worst of them (:func:`worst`).
"""

import dataclasses
import importlib


@dataclasses.dataclass(frozen=True)
class Verdict:
    """One verdict word of the ledger."""

    word: str
    meaning: str                  # as generated/CLAIMS.md and generated/claims.json print it


#: The verdicts with their meanings, worst first (the order of :func:`worst`): the one place
#: they are written.
VERDICT_TABLE = (
    Verdict("wrong", "false as printed"),
    Verdict("typo", "a slip that changes the value but whose intent is clear"),
    Verdict("not-reproducible", "a reported result our computation does not reproduce"),
    Verdict("needs-assumption", "depends on a choice the document leaves open"),
    Verdict("unverifiable", "depends on material we do not have"),
    Verdict("notation", "the printed symbols deviate from the document's own definitions, and "
                        "under the evident reading the value is unchanged"),
    Verdict("holds", "right as printed"),
)

VERDICTS = tuple(v.word for v in VERDICT_TABLE)

#: Worst first: a row with several parts takes the first of its parts' verdicts in this order.
SEVERITY = VERDICTS


def worst(*verdicts):
    """The worst of ``verdicts`` (by :data:`SEVERITY`), e.g. of a claim's parts."""
    for v in verdicts:
        if v not in SEVERITY:
            raise ValueError(f"verdict {v!r} is not one of {SEVERITY}")
    return min(verdicts, key=SEVERITY.index)


def verdict_table():
    """:data:`VERDICT_TABLE` as plain data, for the templates: [{"verdict", "meaning"}], worst
    first."""
    return [{"verdict": v.word, "meaning": v.meaning} for v in VERDICT_TABLE]


@dataclasses.dataclass(frozen=True)
class Part:
    """One part of a multi-part claim (a term, a form of a chain, an inequality) and its
    verdict; the claim's verdict is the worst of its parts'."""

    what: str        # the part, e.g. "c2, the last term"
    verdict: str     # one of VERDICTS
    why: str = ""    # the part's reason, with its numbers

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"part {self.what!r}: verdict {self.verdict!r} is not one of "
                             f"{VERDICTS}")


#: Checking packages, in ledger order.
DOCUMENTS = ("derive.claims.paper", "derive.claims.thesis")

#: Checking packages that need none of the Whipple derivation (the paper's plant is its own
#: model): :func:`prefetch` can run them in another process while the derivation runs here.
INDEPENDENT = ("derive.claims.paper",)

_PENDING = {}


@dataclasses.dataclass
class Claim:
    """One row of the ledger. With ``parts`` the verdict is the worst of the parts' verdicts
    (``verdict`` may then be left empty; if given it must agree)."""

    id: str          # e.g. "thesis:A.M", "paper:(7)"
    source: str      # the document, e.g. "Pozza (2009), Dinamica della bicicletta"
    where: str       # where it is printed, e.g. "App. A, matrix M"
    statement: str   # the printed statement (translated where needed), quoted
    verdict: str     # one of VERDICTS
    correct: str     # LaTeX of the correct form ("" when it holds as printed)
    sympy: str = ""  # SymPy form of the correct expression, where it is one
    test: str = ""   # test node id, e.g. "tests/test_claims_thesis.py::test_mass_matrix"
    note: str = ""   # how it was checked, the numbers, the assumption chosen
    parts: tuple = ()   # Part, ...: the parts of a multi-part claim, each with its verdict

    def __post_init__(self):
        self.parts = tuple(self.parts)
        if self.parts:
            rule = worst(*(p.verdict for p in self.parts))
            if self.verdict and self.verdict != rule:
                raise ValueError(f"claim {self.id}: verdict {self.verdict!r} is not the worst of "
                                 f"its parts' ({rule!r})")
            self.verdict = rule
        if self.verdict not in VERDICTS:
            raise ValueError(f"claim {self.id}: verdict {self.verdict!r} is not one of {VERDICTS}")

    def as_json(self):
        return dataclasses.asdict(self)


def small(x, floor):
    """A non-negative error ``x`` as the ledger prints it: ``0`` when exactly zero, ``< floor``
    when below ``floor`` (round-off, whose digits differ between CPUs and BLAS builds and would
    make ``generated/`` depend on the machine), else two significant digits."""
    x = float(x)
    if x == 0.0:
        return "0"
    if x < floor:
        return f"< {floor:.0e}"
    return f"{x:.1e}"


def fixed(x, digits):
    """``x`` to ``digits`` decimals, with no ``-0.000`` (the sign of a rounded zero is
    round-off)."""
    text = f"{float(x):.{digits}f}"
    return text.lstrip("-") if float(text) == 0.0 else text


def fixed_complex(z, digits=3):
    """A complex number as ``re+imj`` with :func:`fixed` parts."""
    im = fixed(z.imag, digits)
    return f"{fixed(z.real, digits)}{'' if im.startswith('-') else '+'}{im}j"


def document_claims(name):
    """The claims of one checking module (runs in a worker process under :func:`prefetch`)."""
    return importlib.import_module(name).claims()


def prefetch(executor):
    """Start the :data:`INDEPENDENT` documents on ``executor`` (a process pool);
    :func:`collect` then takes their results instead of computing them. Claims are plain
    data, and each document's checks are deterministic, so the ledger is the same bytes."""
    for name in INDEPENDENT:
        if name not in _PENDING:
            _PENDING[name] = executor.submit(document_claims, name)


def forget_prefetched():
    """Drop results :func:`prefetch` started that :func:`collect` has not taken (after a
    derivation stopped early), so that no later collect() in this process uses them."""
    _PENDING.clear()


def collect():
    """All claims of all documents, in ledger order; ids must be unique."""
    out = []
    for name in DOCUMENTS:
        pending = _PENDING.pop(name, None)
        out.extend(pending.result() if pending is not None else document_claims(name))
    ids = [c.id for c in out]
    dupes = sorted({i for i in ids if ids.count(i) > 1})
    if dupes:
        raise ValueError(f"duplicate claim ids: {dupes}")
    return out
