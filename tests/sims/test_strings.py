"""Cosmic strings against the spec's known answers (simulations.md §3)."""

import numpy as np
import pytest

from nongauss.flatsky import binned_power_spectrum
from nongauss.settings import ConfigError, settings_from_config
from nongauss.sims import gaussian_twin, simulate
from nongauss.sims.strings import string_slices
from nongauss.stats import excess_kurtosis, moments


def gradient_kurtosis(image):
    """Excess kurtosis of |grad T| (central differences on the torus)."""
    d0 = (np.roll(image, -1, 0) - np.roll(image, 1, 0)) / 2
    d1 = (np.roll(image, -1, 1) - np.roll(image, 1, 1)) / 2
    return excess_kurtosis(np.hypot(d0, d1))


@pytest.fixture(scope="module")
def string_maps(study_settings):
    return [simulate("cs", i, study_settings) for i in range(2)]


def test_slices_double_in_time_from_last_scattering(study_settings):
    slices = string_slices(study_settings.cosmology, study_settings.strings, 0.01)
    assert slices.time_gyr[0] * 1e3 == pytest.approx(0.374, rel=0.02)  # Myr at z = 1089
    np.testing.assert_allclose(slices.time_gyr[1:] / slices.time_gyr[:-1], 2.0)
    assert 14 <= slices.time_gyr.size <= 17


def test_rms_for_g_mu_1e6(string_maps):
    assert 60 < np.mean([m.std() for m in string_maps]) < 85  # spec: about 71 uK


def test_pixel_histogram_is_nearly_gaussian_but_the_edges_are_not(string_maps, study_settings):
    for image in string_maps:
        skewness, kurtosis = moments(image)
        assert abs(skewness) < 0.3
        assert abs(kurtosis) < 0.3
        assert gradient_kurtosis(image) > 0.9  # spec: about 1.5
        twin = gaussian_twin(image, np.random.default_rng(0))
        assert gradient_kurtosis(twin) == pytest.approx(0.245, abs=0.1)


def test_spectral_slope_between_2000_and_6000(string_maps):
    edges = np.geomspace(2000, 6000, 9)
    slopes = []
    for image in string_maps:
        ell, cl, _ = binned_power_spectrum(image, 1.5, edges)
        slopes.append(np.polyfit(np.log(ell), np.log(ell * (ell + 1) * cl), 1)[0])
    assert -1.05 < np.mean(slopes) < -0.7  # spec: -0.86 (Nambu-Goto maps: -0.89)


def test_amplitude_is_linear_in_g_mu():
    config = {"map": {"n_pixels": 128}}
    base = simulate("cs", 1, config)
    double = simulate("cs", 1, config | {"strings": {"g_mu": 2e-6}})
    np.testing.assert_allclose(double, 2 * base, rtol=1e-12, atol=1e-9)


def test_same_seed_same_bytes_and_realisations_differ():
    config = {"map": {"n_pixels": 128}}
    first = simulate("cs", 0, config)
    assert first.tobytes() == simulate("cs", 0, config).tobytes()
    assert not np.array_equal(first, simulate("cs", 1, config))


@pytest.mark.parametrize(
    ("section", "key"),
    [
        ({"per_hubble_volume": 0}, "strings.per_hubble_volume"),
        ({"per_hubble_volume": -1}, "strings.per_hubble_volume"),
        ({"speed": 1.0}, "strings.speed"),
        ({"n_maps": 0}, "strings.n_maps"),
        ({"normalisation": "unit"}, "strings.normalisation"),
    ],
)
def test_bad_string_config_names_the_key(section, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        settings_from_config({"strings": section})
