"""Point sources against their known answers (docs/simulations.md, "Point sources")."""

import math
import re

import numpy as np
import pytest
from scipy import stats

from nongauss.flatsky import binned_power_spectrum, pixel_radians
from nongauss.sims.sources import (
    FREQUENCY_RANGE_GHZ,
    POPULATIONS,
    SourceCatalogue,
    draw_sources,
    jansky_per_kelvin,
    poisson_power,
    source_counts,
    source_holes,
    synthesise_sources,
)

T_CMB = 2.7255


def _table_integral(counts, moment, low, high):
    """∫ S^moment dN/dS dS by the trapezoid rule on 200,000 points in ln S of the
    log-log interpolated table: a second computation of what the module integrates in
    closed form."""
    log_s = np.linspace(math.log(low), math.log(high), 200_001)
    s = np.exp(log_s)
    return float(np.trapezoid(s ** (moment + 1) * counts.at(s), log_s))


def test_db_dt_agrees_with_astropys_thermodynamic_temperature():
    import astropy.units as u

    for frequency in (95.0, 150.0, 220.0):
        equivalency = u.thermodynamic_temperature(frequency * u.GHz, T_cmb=T_CMB * u.K)
        per_kelvin = (1 * u.K).to(u.Jy / u.sr, equivalencies=equivalency).value
        assert jansky_per_kelvin(frequency, T_CMB) == pytest.approx(per_kelvin, rel=1e-6)


def test_counts_drawn_per_flux_bin_follow_the_table():
    """A χ² of the drawn numbers per flux bin against the table's integral."""
    counts = [source_counts(name, 150.0) for name in POPULATIONS]
    solid_angle = 0.3  # sr: thousands of sources above 10 mJy
    catalogue = draw_sources(counts, 1e-3, 1.0, solid_angle, 100, np.random.default_rng(3))
    edges = np.geomspace(1e-3, 1.0, 13)
    for index, population in enumerate(counts):
        drawn = np.histogram(catalogue.flux_jy[catalogue.population == index], edges)[0]
        expected = np.array(
            [
                _table_integral(population, 0, a, b) * solid_angle
                for a, b in zip(edges[:-1], edges[1:], strict=True)
            ]
        )
        keep = expected > 20
        chi2 = np.sum((drawn[keep] - expected[keep]) ** 2 / expected[keep])
        assert stats.chi2.sf(chi2, keep.sum()) > 1e-3, (population.population, drawn, expected)


def test_the_maps_poisson_power_is_the_integral_below_the_cut():
    """Above ℓ = 5,000 the map's C_ℓ is ∫₀^cut S² dN/dS in μK², the faint part included."""
    counts = [source_counts(name, 150.0) for name in POPULATIONS]
    cut, pixel, n = 6.4e-3, 1.5, 256
    expected = sum(_table_integral(c, 2, c.flux_jy[0], cut) for c in counts)
    expected *= (1e6 / jansky_per_kelvin(150.0, T_CMB)) ** 2
    assert poisson_power(counts, cut, 150.0, T_CMB) == pytest.approx(expected, rel=1e-4)
    edges = np.array([5000.0, 7000.0])
    power, modes = 0.0, 0
    for seed in range(8):
        image, _ = synthesise_sources(
            counts, n, pixel, T_CMB, np.random.default_rng(seed), 1e-4, cut
        )
        _, cl, modes = binned_power_spectrum(image, pixel, edges)
        power += cl[0] / 8
    # a white sky's pixel averages have exactly its C_ℓ (the windows' aliases sum to 1)
    assert power == pytest.approx(expected, rel=0.03)


def test_poisson_d3000_at_150ghz_beside_spt():
    """D_3000 of radio + dusty sources below 6.4 mJy at 150 GHz: the radio term near
    SPT's (≈ 1 μK², Reichardt et al. 2021), the dusty term of Béthermin et al. (2011)
    2.3× SPT's ≈ 7 μK²; ``dusty_scale`` 0.43 brings it there (docs/simulations.md)."""

    def d3000(population, scale=1.0):
        counts = [source_counts(population, 150.0, scale)]
        return poisson_power(counts, 6.4e-3, 150.0, T_CMB) * 3000 * 3001 / (2 * math.pi)

    assert 0.8 < d3000("radio") < 1.5
    assert d3000("dusty") == pytest.approx(16.3, rel=0.02)
    assert 6.5 < d3000("dusty", 0.43) < 7.5


def test_the_counts_move_with_frequency_by_their_spectral_index():
    radio_143, radio_150 = source_counts("radio", 143.0), source_counts("radio", 150.0)
    dusty_143, dusty_150 = source_counts("dusty", 143.0), source_counts("dusty", 150.0)
    assert radio_150.flux_jy[0] / radio_143.flux_jy[0] == pytest.approx((150 / 143) ** -0.5)
    assert dusty_150.flux_jy[0] / dusty_143.flux_jy[0] == pytest.approx((150 / 143) ** 3.5)
    # the number of sources is conserved: N(>S) at the moved fluxes
    low, high = radio_143.flux_jy[10], radio_143.flux_jy[60]
    ratio = (150 / 143) ** -0.5
    n_143 = _table_integral(radio_143, 0, low, high)
    n_150 = _table_integral(radio_150, 0, low * ratio, high * ratio)
    assert n_150 == pytest.approx(n_143, rel=1e-6)


def test_each_source_lands_in_the_pixel_that_holds_it_with_its_flux():
    counts = [source_counts("radio", 150.0)]
    image, catalogue = synthesise_sources(
        counts, 64, 1.5, T_CMB, np.random.default_rng(1), 0.5, 10.0
    )
    omega = pixel_radians(1.5) ** 2
    to_uk = 1e6 / (jansky_per_kelvin(150.0, T_CMB) * omega)
    faint = image.copy()
    rows, cols = np.floor(catalogue.x).astype(int), np.floor(catalogue.y).astype(int)
    np.add.at(faint, (rows, cols), -catalogue.flux_jy * to_uk)
    # what is left is the faint sources' white noise alone
    assert abs(faint.mean()) < 5 * faint.std() / 64


def test_bright_sources_are_cut_out_and_faint_ones_are_not():
    counts = [source_counts(name, 150.0) for name in POPULATIONS]
    _, catalogue = synthesise_sources(counts, 200, 1.5, T_CMB, np.random.default_rng(2), 1e-3, 10.0)
    observed = source_holes(catalogue, 5e-3, 2.8, 200, 1.5)
    rows, cols = np.floor(catalogue.x).astype(int), np.floor(catalogue.y).astype(int)
    bright = catalogue.flux_jy >= 5e-3
    assert bright.sum() > 10
    assert not observed[rows[bright], cols[bright]].any()
    assert observed.mean() > 0.9


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: source_counts("quasars"), "source population 'quasars'"),
        (lambda: source_counts("radio", 40.0), "frequency_ghz = 40.0"),
        (lambda: source_counts("dusty", 150.0, 0.0), "scale must be > 0"),
    ],
)
def test_bad_source_input_is_refused_in_one_line(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_a_flux_cut_below_the_faintest_drawn_source_is_refused():
    from nongauss.settings import ConfigError, settings_from_config

    with pytest.raises(ConfigError, match=r"sources.flux_cut_mjy \(0.05\) must be above"):
        settings_from_config({"sources": {"enabled": True, "flux_cut_mjy": 0.05}})


def test_the_source_sky_is_its_counts_map_and_holes_drawn_by_hand():
    """synthesise_source_sky against the same draw made step by step: the section's
    two scales on their own populations, its faintest flux, every source up to
    FLUX_MAX_JY, and the holes of the sources at or above the cut."""
    from nongauss.parameters import SourceParameters
    from nongauss.sims.sources import FLUX_MAX_JY, synthesise_source_sky

    parameters = SourceParameters(
        enabled=True, flux_cut_mjy=5.0, flux_min_mjy=0.5, radio_scale=2.0, dusty_scale=0.3
    )
    n, pixel = 96, 1.5
    image, observed = synthesise_source_sky(
        parameters, 150.0, 5.0, 3.0, n, pixel, T_CMB, np.random.default_rng(7)
    )
    counts = [source_counts("radio", 150.0, 2.0), source_counts("dusty", 150.0, 0.3)]
    by_hand, catalogue = synthesise_sources(
        counts, n, pixel, T_CMB, np.random.default_rng(7), 5e-4, FLUX_MAX_JY
    )
    np.testing.assert_array_equal(image, by_hand)
    np.testing.assert_array_equal(observed, source_holes(catalogue, 5e-3, 3.0, n, pixel))
    assert (catalogue.flux_jy >= 5e-3).sum() > 0 and not observed.all()


def test_a_source_sky_without_a_cut_or_below_it_has_no_holes():
    from nongauss.parameters import SourceParameters
    from nongauss.sims.sources import synthesise_source_sky

    parameters = SourceParameters(enabled=True, flux_min_mjy=0.5)
    counts = [source_counts(name, 150.0) for name in POPULATIONS]
    n, pixel = 96, 1.5
    uncut, no_mask = synthesise_source_sky(
        parameters, 150.0, None, 3.0, n, pixel, T_CMB, np.random.default_rng(4)
    )
    assert no_mask is None
    by_hand, _ = synthesise_sources(counts, n, pixel, T_CMB, np.random.default_rng(4), 5e-4, 10.0)
    np.testing.assert_array_equal(uncut, by_hand)
    # below the cut only: the sources up to the cut, and no holes
    below, no_holes = synthesise_source_sky(
        parameters, 150.0, 5.0, 3.0, n, pixel, T_CMB, np.random.default_rng(4), below_cut_only=True
    )
    assert no_holes is None
    by_hand, catalogue = synthesise_sources(
        counts, n, pixel, T_CMB, np.random.default_rng(4), 5e-4, 5e-3
    )
    np.testing.assert_array_equal(below, by_hand)
    assert catalogue.flux_jy.max() < 5e-3


def _power_law_counts(slope, low=1e-3, high=1.0, points=5):
    """dN/dS = 100·(S/low)^−slope per Jy per sr on [low, high]: a table of one power law."""
    from nongauss.sims.sources import SourceCounts

    flux = np.geomspace(low, high, points)
    return SourceCounts("radio", 150.0, flux, 100.0 * (flux / low) ** -slope)


@pytest.mark.parametrize("slope", [1.0, 2.0, 2.5])
def test_a_power_law_table_draws_and_integrates_as_its_closed_form(slope):
    # slope 1 (∫ S^0 dN/dS at the exponent 0: the logarithms) and 2 (the S² moment's)
    # take the exact branches of the power integrals
    from nongauss.sims.sources import flux_moment

    counts = _power_law_counts(slope)
    low, high = 1e-3, 1.0

    def closed_form(moment, a, b):
        e = moment + 1 - slope
        if e == 0:
            return 100.0 * low**slope * np.log(b / a)
        return 100.0 * low**slope * (b**e - a**e) / e

    for moment in (0, 1, 2):
        for a, b in ((low, high), (2e-3, 0.3), (1e-4, 5.0)):  # the last beyond the table
            expected = closed_form(moment, max(a, low), min(b, high))
            got = flux_moment(counts, moment, a, b)
            assert got == pytest.approx(expected, rel=1e-10), (moment, a, b)
    # the drawn fluxes: their CDF is N(<S)/N, (S^e − low^e)/(high^e − low^e) or logs
    catalogue = draw_sources([counts], low, high, 200.0, 64, np.random.default_rng(5))
    e = 1 - slope
    if e == 0:
        u = np.log(catalogue.flux_jy / low) / np.log(high / low)
    else:
        u = (catalogue.flux_jy**e - low**e) / (high**e - low**e)
    expected_number = closed_form(0, low, high) * 200.0
    assert abs(u.size - expected_number) < 4 * np.sqrt(expected_number)
    assert stats.kstest(u, "uniform").pvalue > 1e-3
    assert catalogue.flux_jy.min() >= low and catalogue.flux_jy.max() < high
    assert np.all(catalogue.population == 0)
    assert (catalogue.x.min() >= 0) and (catalogue.x.max() < 64) and (catalogue.y.max() < 64)
    assert stats.kstest(np.concatenate([catalogue.x, catalogue.y]) / 64, "uniform").pvalue > 1e-3


@pytest.mark.parametrize("slope", [0.5, 1.0, 2.5])
def test_the_fluxes_of_one_power_law_over_three_decades_follow_its_cdf(slope):
    # one table segment from 1 mJy to 1 Jy, ~2,000 sources: the drawn fluxes' CDF is
    # (S^e − low^e)/(high^e − low^e), e = 1 − slope (0.5, and −1.5), or the logarithms'
    # at e = 0; a uniform or a log-uniform draw in its place is far off over 3 decades
    from nongauss.sims.sources import flux_moment

    low, high = 1e-3, 1.0
    counts = _power_law_counts(slope, low, high, points=2)
    solid_angle = 2000.0 / flux_moment(counts, 0, low, high)
    catalogue = draw_sources([counts], low, high, solid_angle, 64, np.random.default_rng(9))
    e = 1 - slope
    if e == 0:
        u = np.log(catalogue.flux_jy / low) / np.log(high / low)
    else:
        u = (catalogue.flux_jy**e - low**e) / (high**e - low**e)
    assert abs(u.size - 2000) < 4 * np.sqrt(2000)
    assert stats.kstest(u, "uniform").pvalue > 1e-3


def test_no_populations_draw_an_empty_catalogue():
    catalogue = draw_sources([], 1e-3, 1.0, 1.0, 64, np.random.default_rng(0))
    assert catalogue.flux_jy.size == catalogue.x.size == catalogue.population.size == 0
    assert catalogue.population.dtype == np.int8


def test_the_counts_default_to_150_ghz_and_take_their_ranges_ends():
    np.testing.assert_array_equal(
        source_counts("radio").flux_jy, source_counts("radio", 150.0).flux_jy
    )
    for frequency in FREQUENCY_RANGE_GHZ:
        assert source_counts("dusty", frequency).frequency_ghz == frequency


def test_a_hole_of_three_pixels_radius_is_the_29_pixels_within_it():
    # a bright source on pixel (20, 30)'s centre (pixel i spans [i, i + 1)), 4.5′ holes on
    # 1.5′ pixels: the pixels whose centres lie within 3 of it, 29 of them (by rows from
    # −3 to 3: 1, 5, 5, 7, 5, 5, 1); the faint source makes no hole
    catalogue = SourceCatalogue(
        np.array([2.0, 0.001]), np.array([20.5, 5.0]), np.array([30.5, 5.0]), np.zeros(2, np.int8)
    )
    observed = source_holes(catalogue, 1.0, 4.5, 64, 1.5)
    rows, cols = np.nonzero(~observed)
    assert rows.size == 29
    assert np.all((rows - 20) ** 2 + (cols - 30) ** 2 <= 9)


def test_the_default_flux_range_is_from_0_1_mjy_to_10_jy():
    counts = [source_counts(p, 150.0) for p in POPULATIONS]
    default = synthesise_sources(counts, 32, 1.5, 2.7255, np.random.default_rng(4))
    explicit = synthesise_sources(counts, 32, 1.5, 2.7255, np.random.default_rng(4), 1e-4, 10.0)
    np.testing.assert_array_equal(default[0], explicit[0])


def test_the_counts_are_zero_outside_their_table_and_the_table_at_its_points():
    counts = source_counts("dusty", 150.0)
    np.testing.assert_allclose(counts.at(counts.flux_jy), counts.dn_ds, rtol=1e-12)
    outside = counts.at(np.array([counts.flux_jy[0] / 2, counts.flux_jy[-1] * 2]))
    np.testing.assert_array_equal(outside, [0.0, 0.0])
    # the dusty population's index is 1, and a hole's radius is at least one pixel
    catalogue = draw_sources([counts], 0.05, 1.0, 0.05, 32, np.random.default_rng(1))
    assert catalogue.flux_jy.size > 0 and np.all(catalogue.population == 1)
    bright = type(catalogue)(np.array([1.0]), np.array([10.5]), np.array([20.5]), np.array([0]))
    holes = ~source_holes(bright, 0.5, 0.1, 32, 1.5)
    assert holes.sum() == 5 and holes[10, 20]  # a disc of one pixel: the pixel, 4 neighbours
    assert source_holes(bright, 2.0, 0.1, 32, 1.5).all()  # below the cut: none
    assert (~source_holes(bright, 1.0, 4.5, 32, 1.5)).sum() > 1  # at the cut: cut out


def test_the_fluxes_must_run_from_above_zero_to_above_the_minimum_and_share_a_frequency():
    counts = [source_counts("radio", 150.0)]
    rng = np.random.default_rng(0)
    for low, high in ((0.0, 1.0), (1.0, 1.0), (2.0, 1.0)):
        message = f"0 < min < max, got {low!r} and {high!r}"
        with pytest.raises(ValueError, match=re.escape(message)):
            synthesise_sources(counts, 16, 1.5, T_CMB, rng, low, high)
    mixed = [source_counts("radio", 150.0), source_counts("dusty", 143.0)]
    with pytest.raises(ValueError, match=r"different frequencies: \[143\.0, 150\.0\]"):
        synthesise_sources(mixed, 16, 1.5, T_CMB, rng)
