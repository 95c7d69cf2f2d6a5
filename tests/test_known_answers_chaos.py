"""Known answers of the chaos flag (wmrcore.mce.chaos): synthetic trials whose cost the
start nudge moves by a known relative amount, flagged at the stated threshold — and the
threshold the code applies is the one the Reproducibility chapter states.

A threshold raised from 1e-6 to 1e-3 would let trials that another CPU moves by up to
0.1 % go unflagged; the check (:mod:`wmrcore.pipeline.compare`) holds the other trials of
a flagged table to the same number.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from wmrcore.mce import chaos

CHAPTER = Path(__file__).resolve().parents[1] / "book" / "reproducibility.md"

#: Relative cost change the nudge causes, per synthetic trial.
MOVES = np.array([1e-5, 1e-8, 0.0, 2e-6, 5e-7, -1e-5, -1e-8])
#: At the chapter's 1e-6: flagged above it, not below.
EXPECTED = np.array([True, False, False, True, False, True, False])


@pytest.fixture
def nudged(monkeypatch):
    """``evaluate`` replaced: the costs at ``x0 + δ`` are the base costs times
    ``1 + MOVES``, at ``x0 − δ`` the base costs (so only one sign moves them); records
    the start poses it was called with."""
    base = np.linspace(1.0, 4.0, MOVES.size)
    calls: list[list[float]] = []

    def fake(controller, gains, *, x0, progress, **sim):
        calls.append(list(x0))
        assert len(gains) == base.size and progress is False
        return base * (1.0 + MOVES) if x0[0] > 0 else base.copy()

    monkeypatch.setattr(chaos, "evaluate", fake)
    return base, calls


def test_flagged_above_the_threshold_and_not_below(nudged):
    base, calls = nudged
    flags = chaos.chaotic_trials("C1", np.ones((base.size, 3)), base, x0=(0.0, 0.0, 0.0))
    np.testing.assert_array_equal(flags, EXPECTED)
    # both signs of the nudge, by the stated 1e-12 m in x and y, ψ untouched
    assert calls == [[1e-12, 1e-12, 0.0], [-1e-12, -1e-12, 0.0]]


def test_the_default_threshold_is_one_in_a_million(nudged):
    base, _ = nudged
    assert chaos.THRESHOLD == 1e-6
    assert chaos.PERTURBATION == 1e-12
    # a stricter explicit threshold flags the 1e-8 trial too; a looser one neither
    strict = chaos.chaotic_trials("C1", np.ones((base.size, 3)), base, threshold=1e-9)
    loose = chaos.chaotic_trials("C1", np.ones((base.size, 3)), base, threshold=1e-4)
    np.testing.assert_array_equal(strict, MOVES != 0)
    assert not loose.any()


def test_non_finite_cost_is_chaotic(monkeypatch):
    # a trial whose own cost is not finite, or whose nudged cost is infinite
    monkeypatch.setattr(chaos, "evaluate",
                        lambda c, g, *, x0, progress, **s: np.array([1.0, 1.0, np.inf]))
    flags = chaos.chaotic_trials("C1", np.ones((3, 3)), np.array([1.0, np.nan, 1.0]))
    np.testing.assert_array_equal(flags, [False, True, True])


def test_nan_nudged_cost_is_chaotic(monkeypatch):
    # a nudged cost that is NaN (a run that blew up) flags its trial, as the docstring says
    monkeypatch.setattr(chaos, "evaluate",
                        lambda c, g, *, x0, progress, **s: np.array([1.0, np.nan]))
    flags = chaos.chaotic_trials("C1", np.ones((2, 3)), np.array([1.0, 1.0]))
    np.testing.assert_array_equal(flags, [False, True])


def test_the_chapter_states_the_codes_threshold():
    # the definition: "… by $10^{-12}$ m … changes its cost … by more than $10^{-6}$
    # relative"
    text = " ".join(CHAPTER.read_text(encoding="utf-8").split())
    m = re.search(r"chaotic\*\* when moving the robot's start position by "
                  r"\$10\^\{(-?\d+)\}\$ m .*? by more than \$10\^\{(-?\d+)\}\$ relative", text)
    assert m, "the chapter's definition of a chaotic trial is missing"
    assert 10.0 ** int(m.group(1)) == chaos.PERTURBATION
    assert 10.0 ** int(m.group(2)) == chaos.THRESHOLD
    # the check's table: the other trials of a flagged table within the same number
    row = re.search(r"within \$10\^\{(-?\d+)\}\$ relative, the chaos test's own threshold",
                    text)
    assert row and 10.0 ** int(row.group(1)) == chaos.THRESHOLD


def test_the_books_sentence_prints_the_threshold():
    text = chaos.chaos_markdown({"C1": np.array([True, False, False])})
    assert f"by more than {chaos.THRESHOLD:g} relative" in text
    assert "1e-06" in text and "1e-12 m" in text
