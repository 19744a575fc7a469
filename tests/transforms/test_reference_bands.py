"""Every band of every transform against numbers pinned in tests/data (a change is seen).

The reference is tests/data/reference_bands.npz, written by
tests/data/make_reference_bands.py: per band its size, sum, sum of squares and first
eight coefficients for a fixed 256² map (noise, a line, a blob). The tolerance covers
float32 kernels on another CPU (≈1e-6 relative), not a change of algorithm.
"""

import os
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).resolve().parent.parent / "data"


def _scope(fixture_name: str, config) -> str:
    # Under mutmut, per test: its coverage run then sees every pinned band's test reach
    # the code that computes the bands (computed once, only the first test would).
    return "function" if os.environ.get("MUTANT_UNDER_TEST") else "module"


@pytest.fixture(scope=_scope)
def numbers(data_module):
    return data_module("make_reference_bands").reference_numbers()


REFERENCE = dict(np.load(DATA / "reference_bands.npz"))


def test_every_band_is_in_the_reference_and_no_other(numbers):
    assert sorted(numbers) == sorted(REFERENCE)


@pytest.mark.parametrize("key", sorted(REFERENCE))
def test_band_numbers_are_the_pinned_ones(numbers, key):
    got, pinned = numbers[key], REFERENCE[key]
    assert got[0] == pinned[0]  # the border rule keeps the same coefficients
    scale = np.sqrt(pinned[2] / pinned[0])  # the band's rms
    np.testing.assert_allclose(got[2], pinned[2], rtol=1e-5)
    np.testing.assert_allclose(got[1], pinned[1], atol=1e-5 * scale * pinned[0] ** 0.5)
    np.testing.assert_allclose(got[3:], pinned[3:], atol=1e-5 * scale)
