"""Cosmic strings against the spec's known answers (simulations.md §3)."""

import numpy as np
import pytest

from nongauss.flatsky import binned_power_spectrum
from nongauss.settings import ConfigError, settings_from_config
from nongauss.sims import gaussian_twin, simulate
from nongauss.sims.strings import _paint_batch, string_slices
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


def _one_segment_map(n_pixels, centre, along, half_length, half_width, copies=1):
    image = np.zeros((n_pixels, n_pixels))
    reach = int(np.ceil(half_length + half_width)) + 1
    _paint_batch(
        image,
        np.repeat([centre], copies, axis=0),
        np.repeat([along], copies, axis=0),
        np.full(copies, half_length),
        np.full(copies, half_width),
        np.full(copies, 2.0),  # step height A = 2: values run from -1 to 1
        reach,
        1.0,
    )
    return image


def test_a_segment_is_the_tent_step_of_the_model():
    # A segment along the columns through pixel row 20.5 (between rows 20 and 21):
    # u runs along the columns, w = row offset; ½A·step(w)·(1 - |w|/H) for |u| ≤ L.
    image = _one_segment_map(64, (20.5, 32.0), (0.0, 1.0), half_length=10.0, half_width=8.0)
    rows = np.arange(64) - 20.5
    expected_column = np.clip(2 * rows, -1, 1) * np.clip(1 - np.abs(rows) / 8.0, 0, None)
    np.testing.assert_allclose(image[:, 32], -expected_column, atol=1e-6)
    assert np.all(image[:, 32 + 11] == 0) and np.all(image[:, 32 - 11] == 0)  # |u| > L
    assert np.abs(image).sum() > 0


def test_overlapping_stamps_of_one_batch_add_up():
    # Stamps of one batch that cover the same pixels must add (an indexed `+=` would
    # keep only one of them).
    once = _one_segment_map(48, (10.3, 40.7), (0.6, 0.8), 9.0, 12.0)
    thrice = _one_segment_map(48, (10.3, 40.7), (0.6, 0.8), 9.0, 12.0, copies=3)
    np.testing.assert_allclose(thrice, 3 * once, rtol=1e-6, atol=1e-9)
    # ... and wrap around the torus: the stamp crosses the right edge (col 40.7 + 12).
    assert np.abs(once[:, :5]).sum() > 0


def test_a_network_too_sparse_for_the_map_paints_an_empty_map():
    # strings.per_hubble_volume is only bounded below by 0: few enough strings and a
    # map gets none (np.split of no segment used to fail on an empty maximum).
    config = {"map": {"n_pixels": 128}, "strings": {"per_hubble_volume": 1.0e-6}}
    image = simulate("cs", 0, config)
    assert image.shape == (128, 128) and image.dtype == np.float64
    assert not image.any()
