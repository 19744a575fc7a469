"""The lensed CMB against its known answers (docs/simulations.md, "Lensed CMB")."""

from dataclasses import replace

import numpy as np
import pytest

from nongauss.flatsky import band_average, pixel_averaged_power, pixel_radians
from nongauss.sims.lensing import (
    lens_band_limited,
    rms_deflection_arcmin,
    synthesise_lensed_cmb,
)


def _band_limited_field(n, rng):
    """A random real field on an n² grid with no power at the Nyquist index."""
    modes = np.fft.rfft2(rng.standard_normal((n, n)))
    index_0 = np.fft.fftfreq(n) * n
    inside = (np.abs(index_0) < n // 2)[:, None] & (np.arange(n // 2 + 1) < n // 2)[None, :]
    modes = modes * inside
    return modes, np.fft.irfft2(modes, s=(n, n))


def test_a_constant_deflection_shifts_a_single_mode_by_its_phase():
    n = 64
    x = np.arange(n)
    for k0, k1, d0, d1 in [(3, 5, 0.37, -1.21), (-7, 2, 2.6, 0.05), (0, 31, -0.5, 0.5)]:
        phase = 2 * np.pi * (k0 * x[:, None] + k1 * x[None, :]) / n
        mode = np.cos(phase)
        expected = np.cos(phase + 2 * np.pi * (k0 * d0 + k1 * d1) / n)
        shift_0, shift_1 = np.full((n, n), d0), np.full((n, n), d1)
        lensed = lens_band_limited(np.fft.rfft2(mode), shift_0, shift_1, 1.0)
        np.testing.assert_allclose(lensed, expected, atol=1e-6)


def test_a_varying_deflection_samples_the_field_at_the_displaced_points():
    # the exact Fourier sum of a band-limited field at arbitrary points, by hand
    n, rng = 24, np.random.default_rng(4)
    modes, _ = _band_limited_field(n, rng)
    d0, d1 = rng.uniform(-3, 3, (n, n)), rng.uniform(-3, 3, (n, n))
    lensed = lens_band_limited(modes, d0, d1, 1.0)
    full = np.fft.fft2(np.fft.irfft2(modes, s=(n, n)))
    k = np.fft.fftfreq(n) * n
    points_0 = (np.arange(n)[:, None] + d0).ravel()
    points_1 = (np.arange(n)[None, :] + d1).ravel()
    phases = np.exp(
        2j * np.pi * (points_0[:, None, None] * k[None, :, None] + points_1[:, None, None] * k) / n
    )
    by_hand = (phases * full[None]).sum(axis=(1, 2)).real / n**2
    np.testing.assert_allclose(lensed.ravel(), by_hand, atol=1e-6 * np.abs(by_hand).max())


def test_no_potential_gives_back_the_unlensed_map(lensing_spectra):
    flat = replace(
        lensing_spectra,
        cl_pp=np.zeros_like(lensing_spectra.cl_pp),
        cl_tp=np.zeros_like(lensing_spectra.cl_tp),
    )
    lensed = synthesise_lensed_cmb(flat, 128, 1.5, np.random.default_rng(9), lensed=True)
    unlensed = synthesise_lensed_cmb(flat, 128, 1.5, np.random.default_rng(9), lensed=False)
    assert np.abs(lensed - unlensed).max() < 1e-6 * unlensed.std()


def test_the_potential_has_lcdms_rms_deflection(lensing_spectra):
    # ≈ 2.5 arcmin (Lewis & Challinor 2006, section 3): the potential's units are right
    assert 2.3 < rms_deflection_arcmin(lensing_spectra) < 2.9


def test_the_unlensed_draw_has_the_pixel_averaged_unlensed_spectrum(lensing_spectra):
    n, pixel = 128, 1.5
    dx = pixel_radians(pixel)
    power = np.zeros((n, n))
    for seed in range(40):
        image = synthesise_lensed_cmb(lensing_spectra, n, pixel, np.random.default_rng(seed), False)
        power += np.abs(np.fft.fft2(image)) ** 2 * dx**2 / n**2 / 40
    edges = np.array([1000, 3000, 6000])
    expected = pixel_averaged_power(
        lambda ell: lensing_spectra.at("cl_tt_unlensed", ell), (n, n), pixel, real=False
    )
    _, measured, modes = band_average(power, pixel, edges)
    _, model, _ = band_average(expected, pixel, edges)
    tolerance = 3 * np.sqrt(2 / (modes * 40))
    assert np.all(np.abs(measured / model - 1) < tolerance)


@pytest.mark.slow
def test_lensed_spectrum_of_32_maps_equals_cambs(lensing_spectra):
    """Band powers of 32 lensed 500² maps against CAMB's lensed C_ℓ with the pixel
    window: 1 % to ℓ = 3,000 and 3 % to 6,000, beside 3σ of the maps' own scatter;
    and the lensing's own signature (lensed/unlensed of the same draws) to its scatter."""
    n, pixel, count = 500, 1.5, 32
    dx = pixel_radians(pixel)
    edges = np.array([500, 1000, 1500, 2000, 2500, 3000, 4000, 5000, 6000])
    lensed_bands, ratios = [], []
    for seed in range(count):
        maps = [
            synthesise_lensed_cmb(lensing_spectra, n, pixel, np.random.default_rng([7, seed]), on)
            for on in (True, False)
        ]
        bands = [
            band_average(np.abs(np.fft.fft2(m)) ** 2 * dx**2 / n**2, pixel, edges)[1] for m in maps
        ]
        lensed_bands.append(bands[0])
        ratios.append(bands[0] / bands[1])
    lensed_bands, ratios = np.array(lensed_bands), np.array(ratios)

    def model(name):
        power = pixel_averaged_power(
            lambda ell: lensing_spectra.at(name, ell), (n, n), pixel, real=False
        )
        return band_average(power, pixel, edges)[1]

    expected = model("cl_tt_lensed")
    ell = 0.5 * (edges[1:] + edges[:-1])
    error = lensed_bands.std(axis=0, ddof=1) / np.sqrt(count) / expected
    allowed = np.where(ell <= 3000, 0.01, 0.03) + 3 * error
    deviation = np.abs(lensed_bands.mean(axis=0) / expected - 1)
    assert np.all(deviation < allowed), np.c_[ell, deviation, allowed]
    signature = expected / model("cl_tt_unlensed")
    ratio_error = ratios.std(axis=0, ddof=1) / np.sqrt(count)
    low = ell < 5000  # above, the unlensed damping tail is too faint for a ratio
    assert np.all(np.abs(ratios.mean(axis=0) - signature)[low] < 0.003 + 3 * ratio_error[low])
    # and lensing is seen: the ratio departs from 1 by more than its error somewhere
    assert np.any(np.abs(signature[low] - 1) > 5 * ratio_error[low])


def test_the_band_limit_keeps_the_modes_within_it_and_is_checked():
    # two modes: index (2, 3) within a band limit of 4, (6, -1) beyond it along axis 0
    n = 32
    x = np.arange(n)
    low = np.cos(2 * np.pi * (2 * x[:, None] + 3 * x[None, :]) / n)
    high = np.sin(2 * np.pi * (6 * x[:, None] - 1 * x[None, :]) / n)
    shift_0, shift_1 = np.full((n, n), 0.4), np.full((n, n), -0.7)
    modes = np.fft.rfft2(low + high)
    moved_low = np.cos(2 * np.pi * (2 * (x[:, None] + 0.4) + 3 * (x[None, :] - 0.7)) / n)
    moved_high = np.sin(2 * np.pi * (6 * (x[:, None] + 0.4) - 1 * (x[None, :] - 0.7)) / n)
    for limit, expected in ((4, moved_low), (6, moved_low + moved_high), (15, None)):
        lensed = lens_band_limited(modes, shift_0, shift_1, 1.0, band_limit=limit)
        expected = moved_low + moved_high if expected is None else expected
        np.testing.assert_allclose(lensed, expected, atol=1e-6)
    # the same along axis 1: (1, 6) is beyond a band limit of 5
    across = np.cos(2 * np.pi * (1 * x[:, None] + 6 * x[None, :]) / n)
    lensed = lens_band_limited(np.fft.rfft2(across), shift_0, shift_1, 1.0, band_limit=5)
    assert np.abs(lensed).max() < 1e-6
    for limit in (-1, 16):
        with pytest.raises(ValueError, match=rf"^band_limit must lie in \[0, 15\], got {limit}$"):
            lens_band_limited(modes, shift_0, shift_1, 1.0, band_limit=limit)
    # a band limit of 0 keeps the mean alone, wherever the points move
    constant = lens_band_limited(np.fft.rfft2(low + high + 2.5), shift_0, shift_1, 1.0, 0)
    np.testing.assert_allclose(constant, 2.5, atol=1e-6)
    # on a grid of odd side the range is [0, n // 2 − 1] too (no Nyquist index)
    odd = np.fft.rfft2(np.ones((33, 33)))
    with pytest.raises(ValueError, match=r"^band_limit must lie in \[0, 15\], got 16$"):
        lens_band_limited(odd, np.zeros((33, 33)), np.zeros((33, 33)), 1.0, band_limit=16)


def test_the_deflection_is_in_radians_on_a_grid_of_any_spacing():
    # a shift of 0.4 grid steps along axis 0 is 0.4·fine_dx radians
    n, fine_dx = 32, 2.2e-4
    x = np.arange(n)
    mode = np.cos(2 * np.pi * (3 * x[:, None] + 5 * x[None, :]) / n)
    shift_0, shift_1 = np.full((n, n), 0.4 * fine_dx), np.full((n, n), -1.3 * fine_dx)
    lensed = lens_band_limited(np.fft.rfft2(mode), shift_0, shift_1, fine_dx)
    expected = np.cos(2 * np.pi * (3 * (x[:, None] + 0.4) + 5 * (x[None, :] - 1.3)) / n)
    np.testing.assert_allclose(lensed, expected, atol=1e-6)


def test_the_rms_deflection_is_the_sum_over_multipoles_by_hand(lensing_spectra):
    # one multipole: (2ℓ + 1)/4π · ℓ(ℓ + 1) · C_ℓ^φφ, in arcmin
    ell = lensing_spectra.ell
    for single in (2, 700):
        cl_pp = np.where(ell == single, 3e-9, 0.0)
        variance = (2 * single + 1) / (4 * np.pi) * single * (single + 1) * 3e-9
        expected = np.degrees(np.sqrt(variance)) * 60
        assert rms_deflection_arcmin(replace(lensing_spectra, cl_pp=cl_pp)) == pytest.approx(
            expected, rel=1e-12
        )
