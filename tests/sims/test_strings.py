"""Cosmic strings against their known answers (docs/simulations.md)."""

import math

import numpy as np
import pytest

from nongauss import simulate
from nongauss.flatsky import binned_power_spectrum
from nongauss.settings import ConfigError, settings_from_config
from nongauss.sims import gaussian_twin
from nongauss.sims.cosmo import MPC_PER_GYR_C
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
    assert slices.edges_gyr[0] * 1e3 == pytest.approx(0.374, rel=0.02)  # Myr at z = 1089
    np.testing.assert_allclose(slices.edges_gyr[1:-1] / slices.edges_gyr[:-2], 2.0)
    # Each slice's geometry is taken at its middle in ln t.
    middle = np.sqrt(slices.edges_gyr[1:] * slices.edges_gyr[:-1])
    np.testing.assert_allclose(slices.time_gyr, middle, rtol=1e-12)
    assert 14 <= slices.time_gyr.size <= 17


MAP_SOLID_ANGLE = (500 * math.radians(1.5 / 60)) ** 2


def test_expected_segment_count_is_the_models_integral(study_settings):
    # N_H ∫ Ω D² (c/H) dz / ℓ_H³ from today to last scattering, on a fine grid in
    # ln(1 + z) with D = ∫ c/H dz integrated here: independent of the slices' ln t nodes.
    from scipy.integrate import cumulative_trapezoid, simpson

    from nongauss.sims.cosmo import colossus_cosmology

    cosmology = study_settings.cosmology
    cosmo = colossus_cosmology(cosmology, interpolation=False)
    z = np.expm1(np.linspace(0.0, math.log1p(study_settings.strings.z_last_scattering), 20001))
    c_over_h = 299792.458 / cosmo.Hz(z)  # Mpc
    distance = cumulative_trapezoid(c_over_h, z, initial=0.0)
    # Age t(z) = ∫_z^∞ dz / ((1 + z) H), integrated here in ln(1 + z) up to z = 1e8.
    ln_1pz = np.linspace(math.log1p(z[-1]), math.log(1e8), 20001)
    gyr_km_s_mpc = 3.0856775814913673e19 / 3.15576e16  # 1/H in Gyr for H in km/s/Mpc
    tail = gyr_km_s_mpc * np.trapezoid(1 / cosmo.Hz(np.expm1(ln_1pz)), ln_1pz)
    ln_grid = np.log1p(z)
    inverse_h = gyr_km_s_mpc / cosmo.Hz(z)
    age = tail + (
        np.trapezoid(inverse_h, ln_grid) - cumulative_trapezoid(inverse_h, ln_grid, initial=0.0)
    )
    hubble_length = MPC_PER_GYR_C * age * (1 + z)
    density = distance**2 * c_over_h / hubble_length**3
    integral = simpson(density, x=z)
    expected = study_settings.strings.per_hubble_volume * MAP_SOLID_ANGLE * integral
    slices = string_slices(cosmology, study_settings.strings, MAP_SOLID_ANGLE)
    assert slices.mean_count.sum() == pytest.approx(expected, rel=0.01)
    assert 6_500 < expected < 7_700  # about 7,200 a 500² map at N_H = 10


def test_a_map_draws_its_expected_number_of_segments(study_settings):
    from nongauss.seeds import generator
    from nongauss.sims.strings import _draw_segments

    slices = string_slices(study_settings.cosmology, study_settings.strings, MAP_SOLID_ANGLE)
    counts = [
        _draw_segments(
            slices,
            study_settings.strings,
            500,
            math.radians(1.5 / 60),
            2.725e6,
            generator(1, "cs", i),
        )[0].size
        for i in range(5)
    ]
    expected = slices.mean_count.sum()
    assert abs(np.mean(counts) - expected) < 3 * math.sqrt(expected / len(counts))


def _tent_step_square_integral(half_width, ramp):
    """∫ clip(2w/ramp, −1, 1)² (1 − |w|/h)² dw over |w| < h: the profile's square across."""
    a = np.minimum(ramp / 2, half_width)
    h = half_width
    ramp_part = 4 / ramp**2 * (a**3 / 3 - a**4 / (2 * h) + a**5 / (5 * h**2))
    flat_part = h / 3 * (1 - a / h) ** 3
    return 2 * (ramp_part + flat_part)


def expected_string_variance(settings, n_pixels):
    """The model's pixel variance: (1/N²) Σ_slices μ E[(A/2)² · 2L · ∫g²] over orientations.

    A = 8πGμ γv T_CMB (v̂ × ŝ)_z, whose square averages to s_⊥²/2 over the velocity's
    phase; L = ½ (ℓ_H/D) s_⊥, H = ½ ℓ_H/D, both shrunk to fit the torus; a Gauss-Legendre
    average over cos θ of ŝ. Segments do not interfere on average (random signs).
    """
    strings = settings.strings
    dx = math.radians(settings.map.pixel_arcmin / 60)
    slices = string_slices(settings.cosmology, strings, (n_pixels * dx) ** 2)
    nodes, weights = np.polynomial.legendre.leggauss(400)
    cos_theta, weights = 0.5 * (nodes + 1), 0.5 * weights  # on [0, 1]
    s_perp = np.sqrt(1 - cos_theta**2)
    scale = (slices.hubble_length / slices.distance / dx)[:, None]
    half_length, half_width = 0.5 * scale * s_perp, 0.5 * scale + 0 * s_perp
    shrink = np.minimum(1.0, 0.5 * n_pixels / (half_length + half_width))
    square = (
        s_perp**2
        / 2
        * 2
        * half_length
        * shrink
        * _tent_step_square_integral(half_width * shrink, strings.ramp_pixels)
    )
    amplitude = 8 * np.pi * strings.g_mu * strings.gamma_v * settings.cosmology.t_cmb * 1e6
    per_segment = amplitude**2 / 4 * (square * weights).sum(axis=1)
    return float((slices.mean_count * per_segment).sum() / n_pixels**2)


@pytest.mark.slow
def test_pixel_variance_per_g_mu_squared_is_the_models_integral():
    settings = settings_from_config({"map": {"n_pixels": 256}}, check_map_size=False)
    variances = np.array([simulate("cs", i, settings).var() for i in range(30)])
    expected = expected_string_variance(settings, 256)
    error = variances.std(ddof=1) / math.sqrt(variances.size)
    assert error < 0.06 * expected
    assert abs(variances.mean() - expected) < 3 * error, (variances.mean(), expected, error)


def test_rms_for_g_mu_1e6(string_maps, study_settings):
    # About 69 uK for the model's 7,200 segments a 500² map.
    expected = math.sqrt(expected_string_variance(study_settings, 500))
    assert 60 < expected < 78
    assert np.mean([m.std() for m in string_maps]) == pytest.approx(expected, rel=0.15)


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
