"""Sky maps cut into flat patches (issue 20): HEALPix and CAR geometry, and a Gaussian
CAMB sky at nside 1024 with a galactic cut through the command line."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

healpy = pytest.importorskip("healpy")

from nongauss import sky  # noqa: E402
from nongauss.cli import main  # noqa: E402

NSIDE = 1024


def _z_of(lon: np.ndarray, lat: np.ndarray) -> np.ndarray:
    """A smooth function on the sphere: sin(lat) + cos(lon)·cos(lat)/2."""
    lon, lat = np.radians(lon), np.radians(lat)
    return np.sin(lat) + 0.5 * np.cos(lon) * np.cos(lat)


def _patch_directions(lon, lat, n, pixel):
    projector = healpy.projector.GnomonicProj(rot=(lon, lat, 0.0), xsize=n, ysize=n, reso=pixel)
    vectors = projector.xy2vec(*projector.ij2xy())
    theta, phi = healpy.vec2ang(np.stack([v.ravel() for v in vectors], axis=1))
    return np.degrees(phi).reshape(n, n), (90 - np.degrees(theta)).reshape(n, n)


def test_a_healpix_patch_samples_the_sky_at_its_pixels_directions():
    theta, phi = healpy.pix2ang(NSIDE, np.arange(healpy.nside2npix(NSIDE)))
    smooth = _z_of(np.degrees(phi), 90 - np.degrees(theta))
    patch = sky.healpix_patch(smooth, 40.0, 30.0, 128, 6.0)
    lon, lat = _patch_directions(40.0, 30.0, 128, 6.0)
    # bilinear between pixels 3.4′ apart of a function varying on radians: ~1e-6
    np.testing.assert_allclose(patch.image, _z_of(lon, lat), atol=2e-5)
    assert patch.observed.all()
    # the patch is 128 × 6′ = 12.8° wide, centred where asked
    assert lon.max() - lon.min() == pytest.approx(12.8 / np.cos(np.radians(30)), rel=0.1)
    assert lat[64, 64] == pytest.approx(30.0, abs=0.1)


def test_a_car_patch_samples_the_map_at_its_pixels_directions():
    from astropy.wcs import WCS

    wcs = WCS(naxis=2)
    wcs.wcs.ctype = ["RA---CAR", "DEC--CAR"]
    wcs.wcs.cdelt = [-0.05, 0.05]
    wcs.wcs.crval = [40.0, 0.0]
    wcs.wcs.crpix = [601, 301]
    rows, cols = np.mgrid[:600, :1200]
    lon, lat = wcs.pixel_to_world_values(cols, rows)
    image = _z_of(lon, lat)
    image[290:310, 590:610] = np.nan  # a hole at the centre
    patch = sky.car_patch(image, wcs, 40.0, 0.0, 128, 6.0)
    lon_p, lat_p = _patch_directions(40.0, 0.0, 128, 6.0)
    observed = patch.observed
    np.testing.assert_allclose(patch.image[observed], _z_of(lon_p, lat_p)[observed], atol=1e-4)
    assert not observed[64, 64] and observed.mean() > 0.9
    outside = sky.car_patch(image, wcs, 40.0, 15.0, 128, 6.0)  # half beyond the top edge
    assert 0.2 < outside.observed_fraction < 0.8


def test_the_tiling_covers_the_sphere_once():
    centres = sky.patch_centres(256, 6.0)  # 25.6° patches
    area = len(centres) * np.radians(25.6) ** 2
    assert area == pytest.approx(4 * np.pi, rel=0.15)


@pytest.mark.slow
def test_a_gaussian_healpix_sky_with_a_galactic_cut_is_gaussian_patch_by_patch(tmp_path):
    from nongauss.settings import settings_from_config
    from nongauss.sims.spectrum import compute_cmb_spectrum

    spectrum = compute_cmb_spectrum(settings_from_config().cosmology)
    np.random.seed(3)  # noqa: NPY002 - healpy's synfast draws from numpy's global generator
    values = healpy.synfast(spectrum.cl_tt[: 3 * NSIDE], NSIDE, lmax=3 * NSIDE - 1)
    theta, _ = healpy.pix2ang(NSIDE, np.arange(values.size))
    cut = np.abs(np.pi / 2 - theta) < np.radians(20)  # |b| < 20°
    values[cut] = healpy.UNSEEN
    path = tmp_path / "sky.fits"
    healpy.write_map(path, values, dtype=np.float64)
    out = tmp_path / "sky.csv"
    argv = ["analyse", str(path), "--healpix", "--patch-pixels", "256", "--twins", "10"]
    assert main([*argv, "--transforms", "atrous", "owt", "--out", str(out)]) == 0
    per_patch = pd.read_csv(out)
    combined = pd.read_csv(tmp_path / "sky_combined.csv")
    n_patches = per_patch["patch"].nunique()
    assert 8 <= n_patches <= 14  # of the tiling's 23 patches of 43°, those ≥ 50 % observed
    assert per_patch["observed_fraction"].min() >= 0.5
    # Stouffer's sum over the patches of a Gaussian sky: no band detected
    valid = combined["combined_normalised_kurtosis"].dropna()
    assert len(valid) >= 15 and np.abs(valid).max() < 3.5, combined
