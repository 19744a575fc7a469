"""CMB synthesis against its known answers (docs/simulations.md)."""

import numpy as np
import pytest

from nongauss import simulate
from nongauss.flatsky import binned_power_spectrum, ell_modulus
from nongauss.seeds import generator
from nongauss.sims import expected_pixel_variance, synthesise_cmb
from nongauss.sims.cmb import pixel_averaged_cmb_power

N_MAPS = 24
N_PIXELS = 256
PIXEL_ARCMIN = 1.5


@pytest.fixture(scope="module")
def cmb_maps(cmb_spectrum):
    return np.stack(
        [
            synthesise_cmb(cmb_spectrum, N_PIXELS, PIXEL_ARCMIN, generator(1, "cmb", i))
            for i in range(N_MAPS)
        ]
    )


def test_spectrum_is_the_wmap1_model(cmb_spectrum, study_settings):
    assert cmb_spectrum.sigma8 == pytest.approx(0.9, rel=1e-3)
    assert cmb_spectrum.scalar_amplitude == pytest.approx(2.567e-9, rel=0.01)
    # The 500x500, 1.5' map of pixel averages: 10459 uK^2 (10495 sampled at pixel centres).
    variance = expected_pixel_variance(cmb_spectrum, 500, 1.5)
    assert variance == pytest.approx(10459, abs=20)


def test_camb_run_here_is_the_cached_spectrum_of_a_fresh_process(cmb_spectrum, study_settings):
    # The cache holds what a fresh process computed; CAMB run in this one (after other
    # runs: its Fortran state) agrees to ~1e-11. A changed CAMB setting moves far more.
    from nongauss.sims.spectrum import run_camb

    here = run_camb(study_settings.cosmology)
    np.testing.assert_allclose(here.cl_tt, cmb_spectrum.cl_tt, rtol=1e-9, atol=0)
    np.testing.assert_array_equal(here.ell, cmb_spectrum.ell)
    assert here.scalar_amplitude == pytest.approx(cmb_spectrum.scalar_amplitude, rel=1e-12)
    assert here.sigma8 == pytest.approx(cmb_spectrum.sigma8, rel=1e-9)
    assert not here.cl_tt.flags.writeable and not here.ell.flags.writeable
    assert len(here.cl_tt) == study_settings.cosmology.lmax + 1


def test_pixel_averaged_variance_equals_averaging_a_finer_sky(cmb_spectrum):
    # Independent method: the sky sampled on a grid 4x finer, then averaged over 4x4
    # blocks (a real-space pixel average), has variance Σ C(|k|) |D(k)|² over the fine
    # grid's modes, D the block average's transfer. It must equal the Fourier-space
    # pixel window with its aliases to the precision of a 4x4 box (0.02 %; without the
    # window it is 0.36 % off).
    n, sub = 250, 4
    fine_dx = np.radians(1.5 / 60) / sub
    k = 2 * np.pi * np.fft.fftfreq(n * sub, fine_dx)
    box = np.abs(np.exp(1j * np.outer(k, np.arange(sub)) * fine_dx).mean(axis=1)) ** 2
    cl = cmb_spectrum.at(np.hypot(k[:, None], k[None, :]))
    cl[0, 0] = 0.0
    block_averaged = (cl * box[:, None] * box[None, :]).sum() / (n * sub * fine_dx) ** 2
    assert expected_pixel_variance(cmb_spectrum, n, 1.5) == pytest.approx(block_averaged, rel=5e-4)


def test_mean_pixel_variance_within_three_standard_errors(cmb_maps, cmb_spectrum):
    variances = cmb_maps.var(axis=(1, 2))
    expected = expected_pixel_variance(cmb_spectrum, N_PIXELS, PIXEL_ARCMIN)
    standard_error = variances.std(ddof=1) / np.sqrt(N_MAPS)
    assert abs(variances.mean() - expected) < 3 * standard_error


def test_band_averaged_spectrum_matches_input_within_cosmic_variance(cmb_maps, cmb_spectrum):
    edges = np.geomspace(100, 7200, 16)
    measured = np.mean([binned_power_spectrum(m, PIXEL_ARCMIN, edges)[1] for m in cmb_maps], axis=0)
    ell = ell_modulus((N_PIXELS, N_PIXELS), PIXEL_ARCMIN, real=False).ravel()
    index = np.digitize(ell, edges) - 1
    inside = (index >= 0) & (index < len(edges) - 1)
    # Maps of pixel averages: the input spectrum times the pixel window (and aliases).
    input_cl = pixel_averaged_cmb_power(
        cmb_spectrum, (N_PIXELS, N_PIXELS), PIXEL_ARCMIN, real=False
    ).ravel()
    expected = np.bincount(index[inside], input_cl[inside], len(edges) - 1)
    n_modes = np.bincount(index[inside], minlength=len(edges) - 1)
    expected /= n_modes
    # A real map has n_modes/2 independent complex modes per bin, each |T_k|^2 exponential.
    sigma = expected / np.sqrt(n_modes / 2 * N_MAPS)
    pulls = (measured - expected) / sigma
    assert np.all(np.abs(pulls) < 4), pulls
    assert np.mean(pulls**2) < 2.5


def test_simulate_is_deterministic_and_differs_between_realisations(cmb_spectrum):
    config = {"map": {"n_pixels": 128}}
    first = simulate("cmb", 3, config, spectrum=cmb_spectrum)
    assert np.array_equal(first, simulate("cmb", 3, config, spectrum=cmb_spectrum))
    assert not np.allclose(first, simulate("cmb", 4, config, spectrum=cmb_spectrum))
    assert first.shape == (128, 128)
    assert first.dtype == np.float64
    assert abs(first.mean()) < 1e-9  # the l = 0 mode is zero


def test_unknown_component_is_refused(cmb_spectrum):
    with pytest.raises(ValueError, match="component must be one of"):
        simulate("dust", 0, spectrum=cmb_spectrum)


def test_camb_runs_once_per_cosmology_and_its_spectrum_stays_intact(cmb_spectrum, study_settings):
    # simulate("cmb", i) without a spectrum used to run CAMB (seconds) for every map.
    from nongauss.sims import compute_cmb_spectrum

    # (the same object twice, not the fixture's: under bench/mutation.sh that one is read
    # from a file kept between runs)
    computed = compute_cmb_spectrum(study_settings.cosmology)
    assert compute_cmb_spectrum(study_settings.cosmology) is computed
    # CAMB's result moves by ~1e-11 after other CAMB runs in the same process (its
    # Fortran state), as under bench/mutation.sh, where other cosmologies come first
    np.testing.assert_allclose(computed.cl_tt, cmb_spectrum.cl_tt, rtol=1e-10, atol=0)
    with pytest.raises(ValueError, match="read-only"):
        computed.cl_tt[100] = 0.0  # shared by every later caller
    # without a spectrum, simulate takes the one computed once (the same object)
    first = simulate("cmb", 5, {"map": {"n_pixels": 64}}, spectrum=computed)
    np.testing.assert_array_equal(simulate("cmb", 5, {"map": {"n_pixels": 64}}), first)
