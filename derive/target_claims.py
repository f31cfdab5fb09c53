"""Code-generation target: the claims ledger, generated/CLAIMS.md and generated/claims.json."""

from . import claims as _claims
from .progress import step

SOURCES = ["derive/claims/"]


def files():
    with step("claims ledger"):
        rows = _claims.collect()
    counts = {v: sum(1 for c in rows if c.verdict == v) for v in _claims.VERDICTS}
    data = {"claims": [c.as_json() for c in rows], "verdicts": _claims.verdict_table()}
    return {
        "CLAIMS.md": ("claims/CLAIMS.md.j2", {"claims": rows, "counts": counts,
                                              "verdicts": _claims.verdict_table()}),
        "claims.json": ("claims/claims.json.j2", {"data": data}),
    }
