"""The whole statistics layer against a pinned summary.md (tests/data/golden_summary.md).

A synthetic study goes through study_tables, detection_study and summary_document
(tests/data/make_golden_summary.py); every number and every word of the verdicts is in
the text, so a change anywhere in the reduction, the verdicts, the detection tables or
their wording is seen. When a change is intended, rerun the maker and say so.
"""

import difflib
from pathlib import Path

DATA = Path(__file__).resolve().parent.parent / "data"


def test_the_summary_of_the_synthetic_study_is_the_pinned_one(data_module):
    got = data_module("make_golden_summary").golden_text()
    pinned = (DATA / "golden_summary.md").read_text()
    if got != pinned:
        diff = difflib.unified_diff(
            pinned.splitlines(), got.splitlines(), "pinned", "now", lineterm="", n=1
        )
        raise AssertionError("summary.md changed:\n" + "\n".join(list(diff)[:40]))
