"""Noise and instruments against their known answers (docs/simulations.md, "Noise")."""

import numpy as np
import pytest

from nongauss.flatsky import binned_power_spectrum
from nongauss.sims.noise import (
    check_hits,
    detection_flux_cut_mjy,
    instrument_names,
    instrument_preset,
    noise_power,
    smooth_hits,
    synthesise_noise,
)


@pytest.mark.parametrize(("knee_ell", "knee_index"), [(0.0, 0.0), (1000.0, 3.5), (3000.0, 2.0)])
def test_the_spectrum_of_30_noise_maps_is_the_formula(knee_ell, knee_index):
    n, pixel, count = 256, 1.5, 30
    edges = np.array([300.0, 600.0, 1000.0, 2000.0, 4000.0, 7000.0])
    total = 0.0
    for seed in range(count):
        image = synthesise_noise(n, pixel, 10.0, np.random.default_rng(seed), knee_ell, knee_index)
        ell, cl, modes = binned_power_spectrum(image, pixel, edges)
        total = total + cl / count
    # the formula averaged over the same modes (N_ℓ varies within a band below the knee)
    from nongauss.flatsky import band_average, ell_modulus

    expected_plane = noise_power(ell_modulus((n, n), pixel, real=False), 10.0, knee_ell, knee_index)
    _, expected, _ = band_average(expected_plane, pixel, edges)
    error = np.sqrt(2 / (modes * count))  # each band's Gaussian scatter
    assert np.all(np.abs(total / expected - 1) < 0.02 + 3 * error)
    white = (10.0 * np.radians(1 / 60)) ** 2
    assert noise_power(np.array([knee_ell or 1.0]), 10.0, knee_ell, knee_index)[0] == pytest.approx(
        white * (2 if knee_ell else 1)
    )


def test_a_depth_map_scales_the_local_variance_as_one_over_hits():
    n, pixel = 200, 1.5
    hits = np.ones((n, n))
    hits[:, n // 2 :] = 4.0  # the right half seen four times as often
    variance = np.zeros((n, n))
    for seed in range(20):
        variance += synthesise_noise(n, pixel, 15.0, np.random.default_rng(seed), hits=hits) ** 2
    left, right = variance[:, : n // 2].mean(), variance[:, n // 2 :].mean()
    assert left / right == pytest.approx(4.0, rel=0.03)
    # the level given is that of the mean depth (2.5 hits): σ² ∝ mean/hits
    sigma2 = (15.0 / pixel) ** 2
    assert left / 20 == pytest.approx(sigma2 * 2.5, rel=0.03)


def test_the_smooth_depth_map_is_deepest_at_the_centre_and_never_empty():
    hits = smooth_hits(101)
    assert hits[50, 50] == pytest.approx(1.0)
    assert hits.min() == pytest.approx(0.1)
    check_hits(hits, (101, 101))


@pytest.mark.parametrize(
    ("hits", "message"),
    [
        (np.ones((10, 12)), r"^hits: a depth map of shape \(10, 10\) expected, got \(10, 12\)$"),
        (np.zeros((10, 10)), r"^hits: .* 100 pixels <= 0 \(no hits\): mask them instead$"),
        (np.full((10, 10), np.nan), "^hits: the depth map has NaN or infinite pixels$"),
    ],
)
def test_a_bad_depth_map_is_refused_in_one_line(hits, message):
    with pytest.raises(ValueError, match=message):
        check_hits(hits, (10, 10))


def test_a_bad_depth_file_is_refused_before_any_work(tmp_path):
    from nongauss.settings import ConfigError, settings_from_config

    path = tmp_path / "hits.npy"
    np.save(path, np.zeros((64, 64)))
    with pytest.raises(ConfigError, match="'instrument.hits'.*4096 pixels <= 0"):
        settings_from_config({"map": {"n_pixels": 64}, "instrument": {"hits": str(path)}}, False)
    np.save(path, np.ones((32, 32)))
    with pytest.raises(ConfigError, match=r"shape \(64, 64\) expected, got \(32, 32\)"):
        settings_from_config({"map": {"n_pixels": 64}, "instrument": {"hits": str(path)}}, False)


def test_every_preset_cites_its_source_and_is_a_plausible_150ghz_instrument():
    assert instrument_names() == ["planck_143", "act_dr6", "spt3g", "so_lat", "cmb_s4"]
    for name in instrument_names():
        preset = instrument_preset(name)
        assert "20" in preset.reference and len(preset.reference) > 80  # a year, a sentence
        assert 1.0 <= preset.beam_fwhm_arcmin <= 7.5
        assert 0 < preset.noise_uk_arcmin <= 40
        assert 140 <= preset.frequency_ghz <= 150


def test_an_unknown_instrument_is_refused_with_the_known_ones():
    with pytest.raises(ValueError, match=r"unknown instrument 'bicep'.*'so_lat'"):
        instrument_preset("bicep")


def test_the_computed_flux_cuts_of_the_presets_are_the_matched_filters(lensing_spectra):
    """SO and CMB-S4's cuts are our 5σ matched-filter thresholds with confusion; Planck's
    published 90 % completeness (177 mJy) lies near its 5σ threshold."""
    from nongauss.sims.sources import POPULATIONS, source_counts

    spectra = lensing_spectra

    def cut(name):
        preset = instrument_preset(name)
        counts = [source_counts(p, preset.frequency_ghz) for p in POPULATIONS]
        return detection_flux_cut_mjy(preset, lambda ell: spectra.at("cl_tt_lensed", ell), counts)

    for name in ("so_lat", "cmb_s4"):
        assert instrument_preset(name).flux_cut_mjy == pytest.approx(cut(name), rel=0.03)
    assert cut("planck_143") == pytest.approx(177, rel=0.15)


def test_the_depth_map_of_a_section_is_none_the_smooth_pattern_or_its_file(tmp_path):
    from nongauss.sims.noise import hits_of

    assert hits_of({}, 16) is None
    assert hits_of({"hits": "uniform"}, 16) is None
    np.testing.assert_array_equal(hits_of({"hits": "smooth"}, 16), smooth_hits(16))
    depth = np.arange(1, 257, dtype=np.int32).reshape(16, 16)
    path = tmp_path / "depth.npy"
    np.save(path, depth)
    read = hits_of({"hits": str(path)}, 16)
    assert read.dtype == np.float64
    np.testing.assert_array_equal(read, depth)
    with pytest.raises(ValueError, match=rf"^{path}: a depth map of shape \(8, 8\) expected"):
        hits_of({"hits": str(path)}, 8)


def test_a_depth_map_with_a_few_bad_pixels_is_refused_by_count_and_name():
    hits = np.ones((6, 6))
    hits[0, :3] = 0.0
    hits[5, 5] = -1.0
    with pytest.raises(ValueError, match=r"^depth: the depth map has 4 pixels <= 0 \(no hits\)"):
        check_hits(hits, (6, 6), "depth")
    hits = np.ones((6, 6))
    hits[2, 2] = np.inf
    with pytest.raises(ValueError, match="^depth: the depth map has NaN or infinite pixels"):
        check_hits(hits, (6, 6), "depth")
    # exactly the checked array: float64, the same values
    good = np.full((6, 6), 3, dtype=np.int16)
    checked = check_hits(good, (6, 6))
    assert checked.dtype == np.float64 and np.all(checked == 3)


def _instrument(beam, noise, knee_ell=0.0, knee_index=0.0, frequency=150.0):
    from nongauss.sims.noise import Instrument

    return Instrument("toy", "a toy", "", beam, noise, knee_ell, knee_index, None, None, frequency)


def test_the_matched_filter_threshold_is_its_sum_in_closed_form():
    # No beam, white noise N and no sky: Σ_{ℓ=2}^{L} ℓ/(2πN) = (L(L + 1)/2 − 1)/(2πN).
    from nongauss.sims.noise import point_source_threshold_mjy
    from nongauss.sims.sources import jansky_per_kelvin

    noise = (10.0 * np.radians(1 / 60)) ** 2
    for lmax, significance, frequency in ((1000, 3.0, 150.0), (4000, 5.0, 95.0)):
        information = (lmax * (lmax + 1) / 2 - 1) / (2 * np.pi * noise)
        expected = significance * 1e-6 / np.sqrt(information)
        expected *= jansky_per_kelvin(frequency, 2.7255) * 1e3
        toy = _instrument(0.0, 10.0, frequency=frequency)
        got = point_source_threshold_mjy(
            toy, lambda ell: 0 * ell, significance=significance, lmax=lmax
        )
        assert got == pytest.approx(expected, rel=1e-12)
    # A Gaussian beam of σ_b: Σ ℓ e^(−ℓ²σ_b²) → 1/(2σ_b²) (to ~σ_b², 10⁻⁷); a flat sky
    # power C adds to N/B² under the sum: C = N, no beam, halves the information.
    sigma = np.radians(2.0 / 60) / np.sqrt(8 * np.log(2))
    information = 1 / (2 * sigma**2) / (2 * np.pi * noise)
    expected = 5e-6 / np.sqrt(information) * jansky_per_kelvin(150.0, 2.7255) * 1e3
    beamed = point_source_threshold_mjy(_instrument(2.0, 10.0), lambda ell: 0 * ell, lmax=60_000)
    assert beamed == pytest.approx(expected, rel=1e-5)
    flat = point_source_threshold_mjy(_instrument(0.0, 10.0), lambda ell: 0 * ell + noise)
    half = point_source_threshold_mjy(_instrument(0.0, 10.0), lambda ell: 0 * ell)
    assert flat == pytest.approx(np.sqrt(2) * half, rel=1e-12)
    # the atmosphere's 1/f adds to N: a knee raises the threshold
    knee = point_source_threshold_mjy(_instrument(0.0, 10.0, 3000.0, 3.5), lambda ell: 0 * ell)
    assert knee > half
    confused = point_source_threshold_mjy(
        _instrument(0.0, 10.0), lambda ell: 0 * ell, confusion_power=noise
    )
    assert confused == pytest.approx(flat, rel=1e-12)


def test_the_detection_cut_is_the_fixed_point_of_its_own_confusion():
    from nongauss.sims.noise import point_source_threshold_mjy
    from nongauss.sims.sources import POPULATIONS, poisson_power, source_counts

    toy = _instrument(1.4, 15.0)
    sky = lambda ell: 1e3 / (1 + (ell / 300.0) ** 2)  # noqa: E731
    assert detection_flux_cut_mjy(toy, sky, []) == pytest.approx(
        point_source_threshold_mjy(toy, sky), rel=1e-12
    )
    counts = [source_counts(p, 150.0) for p in POPULATIONS]
    cut = detection_flux_cut_mjy(toy, sky, counts, significance=4.0)
    confusion = poisson_power(counts, cut * 1e-3, 150.0, 2.7255)
    again = point_source_threshold_mjy(toy, sky, significance=4.0, confusion_power=confusion)
    assert confusion > 0 and again == pytest.approx(cut, rel=2e-4)
    assert cut > point_source_threshold_mjy(toy, sky, significance=4.0)


def test_the_noise_power_is_white_without_a_knee_and_an_index_and_at_ell_0():
    from nongauss.sims.noise import noise_power

    ell = np.array([0.0, 50.0, 3000.0])
    white = (7.0 * np.radians(1 / 60)) ** 2
    for knee_ell, knee_index in ((0.0, 0.0), (1000.0, 0.0), (0.0, 2.0)):
        np.testing.assert_array_equal(noise_power(ell, 7.0, knee_ell, knee_index), white)
    # a knee and an index below 1 still colour it; ℓ = 0 keeps the white level
    expected = white * (1 + np.array([0.0, (0.5 / 50) ** 0.5, (0.5 / 3000) ** 0.5]))
    np.testing.assert_allclose(noise_power(ell, 7.0, 0.5, 0.5), expected, rtol=1e-12)


def test_the_atmosphere_colours_the_same_white_draws_by_its_power_law():
    # one seed with and without the 1/f: the ratio of the two maps' Fourier moduli is
    # sqrt(1 + (ℓ_knee/ℓ)^α) at every mode (1 at ℓ = 0); a knee without an index, or
    # an index without a knee, draws the white map itself, bit for bit
    n, pixel = 33, 1.5
    white = synthesise_noise(n, pixel, 10.0, np.random.default_rng(3))
    frequencies = 2 * np.pi / np.radians(pixel / 60)
    ell = np.hypot(
        frequencies * np.fft.fftfreq(n)[:, None], frequencies * np.fft.rfftfreq(n)[None, :]
    )
    for knee_ell, knee_index in ((0.5, 0.5), (2000.0, 3.5)):
        coloured = synthesise_noise(n, pixel, 10.0, np.random.default_rng(3), knee_ell, knee_index)
        ratio = np.abs(np.fft.rfft2(coloured)) / np.abs(np.fft.rfft2(white))
        atmosphere = np.where(ell > 0, (knee_ell / np.where(ell > 0, ell, 1.0)) ** knee_index, 0)
        np.testing.assert_allclose(ratio, np.sqrt(1 + atmosphere), rtol=1e-9)
    for knee_ell, knee_index in ((2000.0, 0.0), (0.0, 2.0)):
        again = synthesise_noise(n, pixel, 10.0, np.random.default_rng(3), knee_ell, knee_index)
        np.testing.assert_array_equal(again, white)


def test_a_cut_dominated_by_confusion_is_its_fixed_point_after_several_steps():
    # a faint sky and a deep survey: the sources below the cut dominate its noise, and
    # the first step moves the cut by 39 %, the next ones by 0.7 % and less
    from nongauss.sims.noise import point_source_threshold_mjy
    from nongauss.sims.sources import POPULATIONS, poisson_power, source_counts

    deep = _instrument(5.0, 0.5)
    sky = lambda ell: np.full_like(ell, 1e-5)  # noqa: E731
    counts = [source_counts(p, 150.0) for p in POPULATIONS]
    cut = detection_flux_cut_mjy(deep, sky, counts, significance=4.0)
    confusion = poisson_power(counts, cut * 1e-3, 150.0, 2.7255)
    again = point_source_threshold_mjy(deep, sky, significance=4.0, confusion_power=confusion)
    assert again == pytest.approx(cut, rel=2e-4)
    assert cut > 1.3 * point_source_threshold_mjy(deep, sky, significance=4.0)


def test_an_instrument_given_by_its_keys_is_the_custom_one_of_those_keys():
    from nongauss.sims.noise import Instrument, instrument_of

    keys = {"beam_fwhm_arcmin": 1.4, "noise_uk_arcmin": 6, "knee_ell": 2000, "knee_index": 3.5}
    title = "the config's beam and noise"
    assert instrument_of({**keys, "frequency_ghz": 90}) == Instrument(
        "custom", title, "", 1.4, 6.0, 2000.0, 3.5, None, None, 90.0
    )
    assert instrument_of({}) == Instrument(
        "custom", title, "", 0.0, 0.0, 0.0, 0.0, None, None, 150.0
    )
    assert instrument_of({"preset": None, **keys}).beam_fwhm_arcmin == 1.4


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("noise_uk_arcmin", -1.0, r"^instrument 'toy': noise_uk_arcmin must be >= 0$"),
        ("knee_index", float("nan"), r"^instrument 'toy': knee_index must be >= 0$"),
        ("area_deg2", 0.0, r"^instrument 'toy': area_deg2 must be > 0 or None$"),
        ("flux_cut_mjy", -5.0, r"^instrument 'toy': flux_cut_mjy must be > 0 or None$"),
    ],
)
def test_an_instrument_out_of_range_is_refused_by_name_and_key(field, value, message):
    import dataclasses

    with pytest.raises(ValueError, match=message):
        dataclasses.replace(_instrument(1.4, 6.0), **{field: value})


def test_an_instrument_takes_a_survey_below_a_square_degree_and_a_cut_below_1_mjy():
    import dataclasses

    small = dataclasses.replace(_instrument(1.4, 6.0), area_deg2=0.5, flux_cut_mjy=0.3)
    assert (small.area_deg2, small.flux_cut_mjy) == (0.5, 0.3)
