"""The bench's report: ratios against the group's reference, goals judged from the medians,
the markdown written to bench/results.md. (The timings themselves are never asserted.)"""

import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench import run  # noqa: E402


def _table():
    t = run.Table()
    t.add("sweep", "numpy", "per point", (2.4e-6, 2.3e-6, 2.6e-6), 1)
    t.add("sweep", "ours", "per point", (60e-9, 56e-9, 70e-9), 1, goal=("ratio", 30))
    t.add("sweep", "slow", "per point", (1.2e-6, 1.2e-6, 1.2e-6), 1, goal=("ratio", 30))
    t.add("calls", "one call", "per call", (3.9e-3, 3.9e-3, 4e-3), 200, goal=("time", 20e-6))
    t.add("calls", "on the line", "per call", (20e-6,) * 3, 1, goal=("time", 20e-6))
    t.add("calls", "too slow", "per call", (30e-6, 30e-6, 30e-6), 1, goal=("time", 20e-6))
    t.add("calls", "own reference", "per call", (10e-6,) * 3, 1, ref=40e-6)
    t.add("calls", "threads", "per call", (10e-6,) * 3, 1, goal=("best-ratio", 1.8, 1.79))
    t.add("calls", "host", "per call", (10e-6,) * 3, 1, goal=("best-ratio", 1.8, 1.85, 1.9))
    t.add("clients", "all fast", "per request", (0.1, 0.05, 0.9), 1, ref=0, goal=("max-time", 1.0))
    t.add("clients", "one slow", "per request", (0.1, 0.05, 1.2), 1, ref=0, goal=("max-time", 1.0))
    return t


def test_ratios_and_goals():
    cells = {r["name"]: (ratio, goal) for r, ratio, goal in _table()._cells()}
    assert cells["numpy"] == ("1.00x", "")
    assert cells["ours"] == ("40.0x", ">= 30x: met")
    assert cells["slow"] == ("2.00x", ">= 30x: MISSED")
    assert cells["one call"] == ("1.00x", "< 20 us: met")          # 3.9 ms / 200 calls
    assert cells["on the line"][1] == "< 20 us: MISSED"            # the goal is strict
    assert cells["too slow"][1] == "< 20 us: MISSED"
    assert cells["own reference"][0] == "4.00x"
    assert cells["threads"][1] == ">= 1.8x on the best times (1.79x): MISSED"
    assert cells["host"][1] == (">= 1.8x on the best times (1.85x; the host's own ceiling in "
                                "this run 1.90x): met")
    assert cells["all fast"] == ("", "all < 1 s: met")             # the median is not judged
    assert cells["one slow"] == ("", "all < 1 s: MISSED")


def test_markdown_and_results_file(tmp_path, capsys):
    t = _table()
    t.note("a note")
    t.line("memory: fine")
    path = tmp_path / "results.md"
    run.write_results(t, path, ["today, a machine"])
    text = path.read_text()
    assert "| **sweep** | | | | | |" in text
    assert "| ours [per point] | 60 ns | 56 ns | 70 ns | 40.0x | >= 30x: met |" in text
    assert "- a note" in text and "- memory: fine" in text and "- today, a machine" in text
    assert [p.name for p in tmp_path.iterdir()] == ["results.md"]        # no temporary left
    assert "(a note)" in capsys.readouterr().out


def test_a_latency_goal_with_answers_counted_needs_every_answer_right():
    """("max-time", limit, n_bad): met only when the slowest is under the limit and no answer
    was wrong, refused or missing."""
    assert run._goal_text(("max-time", 1.0, 0), None, 0.1, 0.5) == "all < 1 s and correct: met"
    text = run._goal_text(("max-time", 1.0, 3), None, 0.1, 0.5)
    assert text.startswith("all < 1 s and correct: MISSED") and "3 wrong" in text
    assert "MISSED" in run._goal_text(("max-time", 1.0, 0), None, 0.1, 1.5)
    assert run._goal_text(("max-time", 1.0), None, 0.1, 0.5) == "all < 1 s: met"
