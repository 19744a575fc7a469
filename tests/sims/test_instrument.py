"""Beam and white noise (beyond the paper): known spectra, and off means off."""

import math

import numpy as np
import pytest

from nongauss.flatsky import binned_power_spectrum
from nongauss.sims.instrument import observe


def test_off_is_the_identity():
    image = np.random.default_rng(0).standard_normal((64, 64))
    assert np.array_equal(observe(image, 1.5, 0.0, 0.0), image)


def test_beam_suppresses_power_as_a_gaussian():
    image = np.random.default_rng(1).standard_normal((256, 256))
    beamed = observe(image, 1.5, 5.0, 0.0)
    edges = np.array([1000.0, 1200.0, 3000.0, 3300.0])
    ell, before, _ = binned_power_spectrum(image, 1.5, edges)
    _, after, _ = binned_power_spectrum(beamed, 1.5, edges)
    sigma = math.radians(5.0 / 60) / math.sqrt(8 * math.log(2))
    for i in (0, 2):
        expected = math.exp(-((ell[i] * sigma) ** 2))
        assert after[i] / before[i] == pytest.approx(expected, rel=0.05)


def test_white_noise_level_in_uk_arcmin():
    observed = observe(np.zeros((400, 400)), 1.5, 0.0, 45.0, np.random.default_rng(2))
    assert observed.std() == pytest.approx(45.0 / 1.5, rel=0.01)
    # White noise of w uK arcmin has C_l = (w in uK rad)^2 at every multipole.
    edges = np.array([2000.0, 4000.0])
    _, cl, _ = binned_power_spectrum(observed, 1.5, edges)
    assert cl[0] == pytest.approx(math.radians(45.0 / 60) ** 2, rel=0.05)


def test_bad_levels_and_missing_generator_are_refused():
    with pytest.raises(ValueError, match=">= 0"):
        observe(np.zeros((8, 8)), 1.5, -1.0, 0.0)
    with pytest.raises(ValueError, match="random generator"):
        observe(np.zeros((8, 8)), 1.5, 0.0, 10.0)
