"""Mixtures and Gaussian twins (paper §4.2, docs/simulations.md)."""

import math

import numpy as np
import pytest

from nongauss import simulate
from nongauss.settings import ConfigError, settings_from_config
from nongauss.sims import gaussian_twin, mix, string_map_index, string_normalisation
from nongauss.transforms import atrous


def test_mixtures_by_hand():
    cmb, ksz, cs = np.full((4, 4), 4.0), np.full((4, 4), 1.0), np.full((4, 4), 9.0)
    np.testing.assert_allclose(mix("d1", cmb, ksz), 5.0)
    alpha = 0.64
    np.testing.assert_allclose(mix("d2", cmb, strings=cs, alpha=alpha), 0.8 * 4 + 0.6 * 9)
    np.testing.assert_allclose(mix("d3", cmb, ksz, cs, alpha), 0.8 * 4 + 0.6 * 9 + 1)
    with pytest.raises(ValueError, match="needs the string map"):
        mix("d2", cmb, ksz)
    with pytest.raises(ValueError, match=r"alpha must lie in \[0, 1\]"):
        mix("d3", cmb, ksz, cs, 1.5)


def test_string_map_of_a_realisation_and_the_ensemble_factor():
    assert [string_map_index(i, 3) for i in range(7)] == [0, 1, 2, 0, 1, 2, 0]
    assert string_normalisation(np.array([1.0, 3.0]), 8.0) == pytest.approx(2.0)
    with pytest.raises(ValueError, match="at least one string map"):
        string_normalisation(np.array([]), 1.0)


def test_an_empty_string_map_counts_in_the_ensemble_factor():
    # A sparse network leaves some maps without strings: they are members of the
    # ensemble (variance 0), not a reason to stop; only an ensemble of empty maps is.
    assert string_normalisation(np.array([0.0, 4.0]), 8.0) == pytest.approx(2.0)
    with pytest.raises(ValueError, match="every string map is empty"):
        string_normalisation(np.array([0.0, 0.0]), 8.0)


def test_twin_has_the_same_periodogram_and_new_phases():
    image = simulate("ksz", 0, {"map": {"n_pixels": 128}})
    twin = gaussian_twin(image, np.random.default_rng(3))
    original = np.fft.rfft2(image)
    new = np.fft.rfft2(twin)
    np.testing.assert_allclose(
        np.abs(new), np.abs(original), rtol=1e-8, atol=1e-10 * np.abs(original).max()
    )
    assert new[0, 0] == pytest.approx(original[0, 0])
    phase_change = np.angle(new[1:, 1:] / original[1:, 1:])
    assert np.std(phase_change) > 1.5  # uniform phases have std pi/sqrt(3) = 1.81


def test_twin_of_a_non_gaussian_map_has_zero_atrous_kurtosis():
    image = simulate("ksz", 1, {"map": {"n_pixels": 256}})
    assert atrous(image)[0].coefficients.size > 0
    kurtosis = np.array(
        [
            [_kurt(b.coefficients) for b in atrous(gaussian_twin(image, np.random.default_rng(s)))]
            for s in range(10)
        ]
    )
    original = np.array([_kurt(b.coefficients) for b in atrous(image)])
    assert original[0] > 10  # the clusters themselves are strongly non-Gaussian
    mean = kurtosis.mean(axis=0)
    error = kurtosis.std(axis=0, ddof=1) / math.sqrt(len(kurtosis))
    assert np.all(np.abs(mean) < 4 * error + 0.02), (mean, error)


def _kurt(values):
    from nongauss.stats import excess_kurtosis

    return excess_kurtosis(values)


def test_alpha_outside_unit_interval_names_the_key():
    with pytest.raises(ConfigError, match=r"'alphas\[1\]'"):
        settings_from_config({"alphas": [0.82, 1.01]})


class _Draws:
    """A stand-in generator whose white-noise map is the one given, times ``scale``."""

    def __init__(self, draws: np.ndarray, scale: float = 1.0):
        self.draws, self.scale = draws, scale

    def standard_normal(self, shape):
        assert shape == self.draws.shape
        return self.scale * self.draws


def test_the_twin_is_the_maps_moduli_with_the_draws_phases():
    # rfft2(G) = |rfft2(D)|·N/|N| (N the draws' transform) and G's mean is D's; on a map
    # of odd side, and the same twin from draws 100 times fainter (phases only)
    image, draws = np.random.default_rng(12).standard_normal((2, 33, 33))
    image += 4.0
    twin = gaussian_twin(image, _Draws(draws))
    noise = np.fft.rfft2(draws)
    expected = np.abs(np.fft.rfft2(image)) * noise / np.abs(noise)
    expected[0, 0] = np.fft.rfft2(image)[0, 0]
    assert twin.shape == (33, 33)
    np.testing.assert_allclose(np.fft.rfft2(twin), expected, atol=1e-10 * np.abs(expected).max())
    np.testing.assert_allclose(
        gaussian_twin(image, _Draws(draws, 0.01)), twin, atol=1e-12 * np.abs(twin).max()
    )


def test_a_draw_with_zero_coefficients_gives_them_zero_phase():
    # draws of zeros: every coefficient is 0, and there the twin takes the map's modulus
    # as it is (phase 0), never 0/0
    image = np.random.default_rng(13).standard_normal((16, 16))
    twin = gaussian_twin(image, _Draws(np.zeros((16, 16))))
    expected = np.abs(np.fft.rfft2(image)).astype(complex)
    expected[0, 0] = np.fft.rfft2(image)[0, 0]
    np.testing.assert_allclose(
        twin, np.fft.irfft2(expected, s=(16, 16)), atol=1e-12 * np.abs(twin).max()
    )
