"""The mixtures' and the instrument's rules at their edges, each refusal named whole:
D1-D3 against their definitions at α = 0 and 1, the string normalisation's inputs, and
the beam and noise of `observe` against their own pieces (small values included)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from nongauss.sims.instrument import observe
from nongauss.sims.mixtures import mix, string_normalisation
from nongauss.sims.noise import synthesise_noise


def _maps(seed: int = 0, shape: tuple[int, int] = (32, 32)) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.standard_normal(shape) for _ in range(3)]


@pytest.mark.parametrize("alpha", [0.0, 0.3, 1.0])
def test_the_mixtures_are_their_definitions_at_every_alpha_the_range_allows(alpha):
    cmb, ksz, strings = _maps()
    np.testing.assert_array_equal(mix("d1", cmb, ksz), cmb + ksz)
    d2 = math.sqrt(alpha) * cmb + math.sqrt(1 - alpha) * strings
    np.testing.assert_array_equal(mix("d2", cmb, strings=strings, alpha=alpha), d2)
    np.testing.assert_array_equal(mix("d3", cmb, ksz, strings, alpha), d2 + ksz)
    integer = mix("d2", cmb.astype(np.float32), strings=strings, alpha=alpha)
    assert integer.dtype == np.float64


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (("d1",), "d1 needs the ksz map"),
        (("d4", "ksz"), "mixture must be 'd1', 'd2' or 'd3', got 'd4'"),
        (("d2", None, "strings", None), "d2 needs the string map and alpha"),
        (("d2", None, None, 0.5), "d2 needs the string map and alpha"),
        (("d3", None, "strings", 1.5), "alpha must lie in [0, 1], got 1.5"),
        (("d3", None, "strings", -0.1), "alpha must lie in [0, 1], got -0.1"),
        (("d3", None, "strings", 0.5), "d3 needs the ksz map"),
    ],
)
def test_a_mixture_missing_a_map_or_out_of_range_is_refused_in_words(arguments, message):
    cmb, ksz, strings = _maps()
    named = {"ksz": ksz, "strings": strings}
    mixture, *rest = arguments
    values = [named.get(v, v) if isinstance(v, str) else v for v in rest]
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        mix(mixture, cmb, *values)


def test_the_string_factor_takes_the_ensembles_mean_variance_and_refuses_bad_ones():
    # an empty map (variance 0) counts in the mean like any other
    assert string_normalisation(np.array([1.0, 3.0, 0.0, 4.0]), 8.0) == pytest.approx(2.0)
    assert string_normalisation([2, 2], 8) == pytest.approx(2.0)  # integers read as numbers
    for variances, message in (
        ([], "string normalisation needs at least one string map"),
        ([1.0, -1.0], "string map variances must be finite and >= 0, got [ 1. -1.]"),
        ([1.0, np.nan], "string map variances must be finite and >= 0, got [ 1. nan]"),
        ([0.0, 0.0], "every string map is empty (variance 0): nothing to normalise"),
    ):
        with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
            string_normalisation(np.array(variances), 1.0)


def test_observing_is_the_beams_transfer_then_the_noise_of_the_same_generator():
    (image, *_) = _maps(1, (33, 33))  # odd: the inverse FFT needs the map's own shape
    pixel = 1.5
    for beam in (0.5, 4.0):  # below one arcminute too
        seen = observe(image, pixel, beam, 0.0)
        ell = 2 * np.pi * np.hypot(*np.meshgrid(np.fft.fftfreq(33), np.fft.fftfreq(33)))
        ell /= math.radians(pixel / 60)
        sigma = math.radians(beam / 60) / math.sqrt(8 * math.log(2))
        expected = np.fft.ifft2(np.fft.fft2(image) * np.exp(-0.5 * (ell * sigma) ** 2)).real
        np.testing.assert_allclose(seen, expected, atol=1e-12)
    hits = np.linspace(0.5, 1.5, 33 * 33).reshape(33, 33)
    for noise in (0.5, 20.0):  # below one μK·arcmin too
        seen = observe(image, pixel, 0.0, noise, np.random.default_rng(3), 300.0, 2.5, hits)
        drawn = synthesise_noise(33, pixel, noise, np.random.default_rng(3), 300.0, 2.5, hits)
        np.testing.assert_array_equal(seen, image + drawn)
    np.testing.assert_array_equal(observe(image, pixel, 0.0, 0.0), image)
    white = observe(image, pixel, 0.0, 20.0, np.random.default_rng(4))  # no knee by default
    drawn = synthesise_noise(33, pixel, 20.0, np.random.default_rng(4), 0.0, 0.0, None)
    np.testing.assert_array_equal(white, image + drawn)


def test_noise_without_a_generator_or_on_a_rectangle_is_refused_in_words():
    (image, *_) = _maps(2, (32, 48))
    with pytest.raises(ValueError, match="^noise needs a random generator \\(rng\\)$"):
        observe(image[:, :32], 1.5, 0.0, 5.0)
    with pytest.raises(ValueError, match=re.escape("noise needs a square map, got (32, 48)")):
        observe(image, 1.5, 0.0, 5.0, np.random.default_rng(0))
    with pytest.raises(ValueError, match=re.escape("noise needs a square map, got (48, 32)")):
        observe(image.T, 1.5, 0.0, 5.0, np.random.default_rng(0))


def test_the_study_factor_is_the_ensembles_or_one_and_names_the_key_to_change():
    from nongauss.sims.mixtures import study_string_factor

    variances = np.array([1.0, 3.0])
    assert study_string_factor(variances, 8.0, "cmb_variance", 10) == pytest.approx(2.0)
    assert study_string_factor(variances, 8.0, "g_mu", 10) == 1.0
    message = (
        "every string map is empty (variance 0): nothing to normalise; "
        "strings.per_hubble_volume = 0.5 draws no string on these maps: raise it, or set "
        "strings.normalisation: g_mu"
    )
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        study_string_factor(np.zeros(3), 8.0, "cmb_variance", 0.5)
    assert study_string_factor(np.zeros(3), 8.0, "g_mu", 0.5) == 1.0  # the maps as drawn


def test_the_string_tension_of_a_mixture_is_its_strings_share_of_the_normalised_maps():
    from nongauss.sims.mixtures import string_tension

    # Gμ = √(1 − α)·factor·g_mu: α = 0.82 with a factor of 0.5 of maps made at 10⁻⁶
    assert string_tension(0.82, 0.5, 1e-6) == pytest.approx(math.sqrt(0.18) * 0.5e-6)
    np.testing.assert_allclose(
        string_tension(np.array([1.0, 0.75, 0.0]), 2.0, 3e-7), [0.0, 3e-7, 6e-7], rtol=1e-12
    )
    for factor, g_mu in ((0.0, 1e-6), (1.0, 0.0), (-1.0, 1e-6), (np.nan, 1e-6)):
        message = f"factor and g_mu must be > 0, got {factor!r} and {g_mu!r}"
        with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
            string_tension(0.5, factor, g_mu)


def test_the_study_observes_with_its_presets_beam_noise_knee_and_depth_map():
    from nongauss.settings import settings_from_config
    from nongauss.sims.instrument import observe_study
    from nongauss.sims.noise import instrument_preset, smooth_hits

    settings = settings_from_config(
        {"map": {"n_pixels": 64}, "instrument": {"preset": "act_dr6", "hits": "smooth"}},
        check_map_size=False,
    )
    preset = instrument_preset("act_dr6")
    (image, *_) = _maps(5, (64, 64))
    seen = observe_study(image, settings, np.random.default_rng(8))
    expected = observe(
        image, 1.5, preset.beam_fwhm_arcmin, preset.noise_uk_arcmin, np.random.default_rng(8),
        preset.knee_ell, preset.knee_index, smooth_hits(64),
    )  # fmt: skip
    assert preset.knee_ell > 0 and preset.beam_fwhm_arcmin > 0  # each piece is exercised
    np.testing.assert_array_equal(seen, expected)


def test_the_study_source_cut_is_its_own_then_its_presets_then_none():
    from nongauss.settings import settings_from_config
    from nongauss.sims.instrument import source_flux_cut_mjy
    from nongauss.sims.noise import instrument_preset

    def cut(config):
        return source_flux_cut_mjy(settings_from_config(config, check_map_size=False))

    assert cut({"sources": {"flux_cut_mjy": 7.0}, "instrument": {"preset": "act_dr6"}}) == 7.0
    assert cut({"instrument": {"preset": "act_dr6"}}) == instrument_preset("act_dr6").flux_cut_mjy
    assert cut({}) is None


def test_the_study_sources_are_drawn_at_the_presets_frequency_with_holes_of_its_beams():
    from nongauss.settings import settings_from_config
    from nongauss.sims.instrument import synthesise_study_sources
    from nongauss.sims.noise import instrument_preset
    from nongauss.sims.sources import synthesise_source_sky

    # a cut of 2 mJy: a few bright sources on a 1.6° map, each in a hole of half the
    # preset's beam (7.3′ at 143 GHz)
    config = {
        "map": {"n_pixels": 64},
        "instrument": {"preset": "planck_143"},
        "sources": {
            "enabled": True, "flux_min_mjy": 0.5, "hole_radius_beams": 0.5, "flux_cut_mjy": 2.0,
        },
    }  # fmt: skip
    settings = settings_from_config(config, check_map_size=False)
    preset = instrument_preset("planck_143")
    assert preset.frequency_ghz != 150.0
    for below_cut_only in (False, True):
        rng = np.random.default_rng(3)
        image, observed = (
            synthesise_study_sources(settings, rng, True)
            if below_cut_only
            else synthesise_study_sources(settings, rng)  # the default: every source
        )
        expected_image, expected_observed = synthesise_source_sky(
            settings.sources, preset.frequency_ghz, 2.0, 0.5 * preset.beam_fwhm_arcmin, 64,
            1.5, settings.cosmology.t_cmb, np.random.default_rng(3), below_cut_only,
        )  # fmt: skip
        np.testing.assert_array_equal(image, expected_image)
        if below_cut_only:
            assert observed is None and expected_observed is None
        else:
            np.testing.assert_array_equal(observed, expected_observed)
            # holes of a few pixels' radius (3.65′ / 1.5′), not of a fraction of one
            assert 20 < (~observed).sum() < 0.5 * observed.size


def test_the_study_tsz_is_taken_at_the_instruments_frequency():
    from nongauss.settings import settings_from_config
    from nongauss.sims.instrument import synthesise_study_tsz
    from nongauss.sims.ksz import tsz_spectral_factor

    def tsz(instrument):
        config = {"map": {"n_pixels": 64}, "tsz": {"residual": 0.1}, "instrument": instrument}
        settings = settings_from_config(config, check_map_size=False)
        return synthesise_study_tsz(settings, np.random.default_rng(6)), settings

    at_150, settings = tsz({})
    at_143, _ = tsz({"preset": "planck_143"})
    ratio = tsz_spectral_factor(143.0, settings.cosmology.t_cmb) / tsz_spectral_factor(
        150.0, settings.cosmology.t_cmb
    )
    assert at_150.min() < 0 and ratio != pytest.approx(1.0, abs=1e-3)
    np.testing.assert_allclose(at_143, ratio * at_150, rtol=1e-12)


def test_an_image_observed_by_nothing_is_itself_in_float64():
    image = np.arange(16).reshape(4, 4)
    observed = observe(image, 1.5, 0.0, 0.0)
    assert observed.dtype == np.float64
    np.testing.assert_array_equal(observed, image)
