"""The simulated maps of one seed are the pinned ones (tests/data/reference_maps.npz).

A flipped sign (CMB, KSZ velocity, string step, a mixture's term) changes no kurtosis,
no power and no variance, so only pinned pixels catch it; any intended change of the
maps regenerates the file with tests/data/make_reference_maps.py."""

from __future__ import annotations

import os

import numpy as np
import pytest

NAMES = ["cmb", "lensed_cmb", "ksz", "cs", "d1", "d2", "d3"]


def _scope(fixture_name: str, config) -> str:
    # Under mutmut, per test: its coverage run then sees each map's test reach the code
    # that makes that map (made once for the module, only the first test would).
    return "function" if os.environ.get("MUTANT_UNDER_TEST") else "module"


@pytest.fixture(scope="module")
def maker(data_module):
    return data_module("make_reference_maps")


class _Maps(dict):
    """The maps, each made when first asked for (a test makes only what it needs)."""

    def __init__(self, maker, spectrum, lensing):
        super().__init__()
        self.make = lambda name: maker.reference_maps(spectrum, lensing, (name,))[name]

    def __missing__(self, name):
        self[name] = self.make(name)
        return self[name]


@pytest.fixture(scope=_scope)
def maps(maker, cmb_spectrum, lensing_spectra):
    return _Maps(maker, cmb_spectrum, lensing_spectra)


@pytest.fixture(scope="module")
def pinned(repo):
    with np.load(repo / "tests" / "data" / "reference_maps.npz") as numbers:
        return {name: numbers[name] for name in NAMES}


#: What rounding may move a map's numbers by, in units of its scale: 1e-9 (other
#: machines' FFTs and CAMB round at ~1e-12), and for the lensed CMB the NUFFT's own
#: tolerance (1e-7: another finufft build may approximate within it). A wrong sign or
#: seed moves the pixels by ~1 of the scale.
ROUNDING = {"lensed_cmb": 1e-6}


def _differences(image: np.ndarray, pinned: np.ndarray, maker, name: str) -> np.ndarray:
    """|ours − pinned| of each number in units of what rounding may move it by."""
    numbers = maker.summary(image)
    rms = np.sqrt(pinned[1] / image.size)
    scale = np.array([rms, rms**2, rms**3]) * image.size
    rounding = ROUNDING.get(name, 1e-9)
    return (
        np.abs(numbers - pinned)
        / np.concatenate([scale, np.full(numbers.size - 3, rms)])
        / rounding
    )


@pytest.mark.parametrize("name", NAMES)
def test_the_map_of_a_fixed_seed_is_the_pinned_one(name, maps, pinned, maker):
    assert _differences(maps[name], pinned[name], maker, name).max() <= 1.0


@pytest.mark.parametrize("name", NAMES)
def test_the_pinned_numbers_see_a_flipped_sign(name, maps, pinned, maker):
    # What the file is for: the map with its sign flipped (same power, same kurtosis)
    # does not pass, in its third moment and in most of its sampled pixels.
    differences = _differences(-maps[name], pinned[name], maker, name)
    assert differences[2] > 1e3 and np.mean(differences[3:] > 1.0) > 0.5
