"""The ledger as a whole: every required id is present, verdicts are from the fixed list, each
row names a test that exists, and the JSON and Markdown agree."""

import ast
import json
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
DATA = json.loads((ROOT / "generated" / "claims.json").read_text())
LEDGER = DATA["claims"]
VERDICTS = tuple(v["verdict"] for v in DATA["verdicts"])

REQUIRED = (
    [f"thesis:(2.{k})" for k in range(1, 8)] + [f"thesis:(3.{k})" for k in range(1, 13)]
    + ["thesis:A." + x for x in ("M", "C", "K", "T", "F-lambda-lambda", "F-lambda-y",
                                 "F-lambda-z", "nu")]
    + ["thesis:B." + x for x in ("alpha", "beta", "gamma", "delta", "epsilon", "r4", "r2", "r0")]
    + ["thesis:C." + x for x in ("alpha", "beta", "delta", "epsilon", "delta-wheels",
                                 "epsilon-wheels")]
    + ["thesis:" + x for x in ("3.1.1-fact", "3.1.1-remark", "3.1.2-crossings",
                               "3.1.2-sign-changes", "3.2-never-stable", "3.2-delta-wheels",
                               "3.2-epsilon-positive", "1.2-l_f", "3.1.2-benchmark-interval")]
    + [f"paper:({k})" for k in range(1, 28) if k != 9] + ["paper:(9a)", "paper:(9b)"]
    + ["paper:" + x for x in ("A.a3", "A.a4", "A.matrix", "A.transfer-function", "A.z1", "A.z2",
                              "omega0", "b2", "stability-condition", "k", "crossover", "dipole",
                              "fig8-small", "fig8-large", "fig8-constant-reference",
                              "sec5-stable")]
)


def test_required_ids_present_and_unique():
    ids = [c["id"] for c in LEDGER]
    assert len(ids) == len(set(ids))
    missing = [r for r in REQUIRED if r not in ids]
    assert not missing
    assert "paper:(9)" not in ids


@pytest.mark.parametrize("claim", LEDGER, ids=lambda c: c["id"])
def test_row_is_well_formed(claim):
    assert claim["verdict"] in VERDICTS
    for key in ("id", "source", "where", "statement", "verdict", "correct", "test"):
        assert key in claim
    assert claim["statement"].strip()
    if claim["verdict"] in ("typo", "wrong"):
        assert claim["correct"].strip(), "a wrong or mistyped claim must give the correct form"


def _functions(path):
    tree = ast.parse(path.read_text())
    return {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}


def test_every_row_names_an_existing_test():
    cache = {}
    for claim in LEDGER:
        file, _, name = claim["test"].partition("::")
        name = name.split("[")[0]
        path = ROOT / file
        assert path.is_file(), claim["id"]
        funcs = cache.setdefault(file, _functions(path))
        assert name in funcs, f"{claim['id']}: {claim['test']}"


def test_markdown_lists_every_claim():
    md = (ROOT / "generated" / "CLAIMS.md").read_text()
    for claim in LEDGER:
        assert f"`{claim['id']}`" in md


def test_verdicts_have_one_source():
    """claims.json lists derive.claims' verdicts in their order, each with its meaning, and
    CLAIMS.md explains and counts the same ones."""
    from derive import claims
    assert VERDICTS == claims.VERDICTS
    assert all(v["meaning"].strip() for v in DATA["verdicts"])
    md = (ROOT / "generated" / "CLAIMS.md").read_text()
    prose = " ".join(md.split())
    for v in DATA["verdicts"]:
        assert f"**{v['verdict']}** ({v['meaning']})" in prose
        count = sum(c["verdict"] == v["verdict"] for c in LEDGER)
        assert f"| {v['verdict']} | {count} |" in md


def test_notes_print_no_round_off_digits():
    """generated/ must not depend on the CPU: a note states round-off as a bound, never its
    digits (3.2e-15 on one machine is 1.3e-15 on another), and never a rounded ``-0.000``."""
    import re
    for claim in LEDGER:
        for m in re.finditer(r"(\d\.\d+)e-(\d+)", claim["note"]):
            assert int(m.group(2)) < 11, (claim["id"], m.group(0))
        assert not re.search(r"-0\.0+(?![0-9])", claim["note"]), claim["id"]


def test_ledger_number_formats():
    from derive.claims import fixed, fixed_complex, small
    assert small(0.0, 1e-12) == "0"
    assert small(3.2e-15, 1e-12) == small(1.3e-15, 1e-12) == "< 1e-12"
    assert small(2.5e-9, 1e-12) == "2.5e-09"
    assert fixed(-0.0004, 3) == "0.000" and fixed(-0.0006, 3) == "-0.001"
    assert fixed_complex(complex(-4e-12, -3e-13)) == "0.000+0.000j"
    assert fixed_complex(complex(-4.5621, -8.2071)) == "-4.562-8.207j"


def test_worst_verdict_order():
    """The worst-verdict order is written once (derive.claims), claims.json lists the verdicts in
    it, and every multi-part row's verdict is the worst of its parts' in that order."""
    from derive.claims import SEVERITY, VERDICTS, worst
    assert SEVERITY == VERDICTS == ("wrong", "typo", "not-reproducible", "needs-assumption",
                                    "unverifiable", "notation", "holds")
    assert worst("holds", "typo", "needs-assumption") == "typo"
    assert worst("holds", "needs-assumption") == "needs-assumption"
    assert worst("typo", "wrong") == "wrong"
    assert worst("holds", "notation") == "notation"
    assert worst("notation", "unverifiable") == "unverifiable"
    with pytest.raises(ValueError, match="'misprint'"):
        worst("holds", "misprint")
    multi = [c for c in LEDGER if c["parts"]]
    assert len(multi) >= 8
    for claim in multi:
        ranks = [VERDICTS.index(p["verdict"]) for p in claim["parts"]]
        assert claim["verdict"] == VERDICTS[min(ranks)], claim["id"]
        assert all(p["what"].strip() for p in claim["parts"])


def test_claim_parts_decide_the_verdict():
    from derive.claims import Claim, Part
    parts = (Part("a", "holds"), Part("b", "notation"), Part("c", "needs-assumption"))
    row = Claim("x:1", "s", "w", "st", "", "", parts=parts)
    assert row.verdict == "needs-assumption"
    with pytest.raises(ValueError, match="not the worst"):
        Claim("x:2", "s", "w", "st", "holds", "", parts=parts)
    with pytest.raises(ValueError, match="'sloppy'"):
        Part("d", "sloppy")


def test_notation_is_explained():
    """CLAIMS.md's legend explains notation and the worst-verdict rule, in the ledger's order."""
    md = " ".join((ROOT / "generated" / "CLAIMS.md").read_text().split())
    assert "**notation** (the printed symbols deviate from the document's own definitions" in md
    assert "takes the worst of them, in the order " + ", ".join(VERDICTS) + " (worst first)" in md
