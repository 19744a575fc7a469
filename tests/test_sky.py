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
    # the look-up (the harmonic default has its own test below, and costs a map2alm)
    patch = sky.healpix_patch(smooth, 40.0, 30.0, 128, 6.0, interpolation="bilinear")
    lon, lat = _patch_directions(40.0, 30.0, 128, 6.0)
    # bilinear between pixels 3.4′ apart of a function varying on radians: ~1e-6
    np.testing.assert_allclose(patch.image, _z_of(lon, lat), atol=2e-5)
    assert patch.observed.all()
    # the patch is 128 × 6′ = 12.8° wide, centred where asked
    assert lon.max() - lon.min() == pytest.approx(12.8 / np.cos(np.radians(30)), rel=0.1)
    assert lat[64, 64] == pytest.approx(30.0, abs=0.1)


def test_a_car_patch_samples_the_map_at_its_pixels_directions(car_wcs):
    wcs = car_wcs(0.05, (40.0, 0.0), (601, 301))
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


def test_a_harmonic_patch_is_the_band_limited_sky_at_its_pixels_directions():
    # ℓ ≤ 1: the a_ℓm of 3 map2alm iterations give it back to ~1e-7 (bilinear: 1e-4)
    nside = 128
    theta, phi = healpy.pix2ang(nside, np.arange(healpy.nside2npix(nside)))
    smooth = _z_of(np.degrees(phi), 90 - np.degrees(theta))
    lon, lat = _patch_directions(40.0, 30.0, 96, 12.0)
    harmonic = sky.healpix_patch(smooth, 40.0, 30.0, 96, 12.0)
    np.testing.assert_allclose(harmonic.image, _z_of(lon, lat), atol=1e-6)
    bilinear = sky.healpix_patch(smooth, 40.0, 30.0, 96, 12.0, interpolation="bilinear")
    assert np.abs(bilinear.image - _z_of(lon, lat)).max() > 10 * 1e-6
    hole = smooth.copy()
    hole[healpy.ang2pix(nside, 40.0, 30.0, lonlat=True)] = healpy.UNSEEN
    holed = sky.healpix_patch(hole, 40.0, 30.0, 96, 12.0)
    # the hole and its margin are unobserved; elsewhere the filled hole (a pixel of 0.66
    # set to the mean, band-limited) rings at ≲ 6e-3, decaying as r^-3/2; a linear
    # function of the sky, so a Gaussian sky stays Gaussian
    assert not holed.observed[48, 48] and 0.95 < holed.observed.mean() < 1
    far = holed.observed.copy()
    far[30:66, 30:66] = False
    np.testing.assert_allclose(holed.image[far], _z_of(lon, lat)[far], atol=1e-2)


@pytest.mark.parametrize(
    ("n_pixels", "pixel"),
    [pytest.param(n, p, marks=pytest.mark.slow) for n, p in ((500, 1.5), (256, 3.0))]
    + [(174, 6.87), (64, 18.0)],
)
def test_the_tiling_covers_the_sphere_once_with_disjoint_patches(n_pixels, pixel):
    """Issue 29: the old tiling covered 5.7 % of the sky twice and left 2.6 % out. Each
    patch's owned pixels (gnomonic solid angle reso²/(1 + x² + y²)^{3/2} each) add up to
    4π, and every direction lies in the square of the centre that owns it."""
    centres = sky.patch_centres(n_pixels, pixel)
    total = 0.0
    for lon, lat in centres:
        owned = sky.owned_pixels(lon, lat, n_pixels, pixel, centres)
        projector = healpy.projector.GnomonicProj(
            rot=(lon, lat, 0.0), xsize=n_pixels, ysize=n_pixels, reso=pixel
        )
        x, y = projector.ij2xy()
        area = np.radians(pixel / 60) ** 2 / (1 + x**2 + y**2) ** 1.5
        total += area[owned].sum()
    # pixels are owned whole: the ragged edges of the cells cost ~pixel/side
    assert total == pytest.approx(4 * np.pi, rel=0.5 * pixel * 60 / (n_pixels * pixel * 60))
    rng = np.random.default_rng(0)
    directions = rng.standard_normal((3, 20000))
    directions /= np.linalg.norm(directions, axis=0)
    vectors = sky._unit_vectors(centres)
    owner = np.argmax(vectors.T @ directions, axis=0)
    half = np.radians(n_pixels * pixel / 60) / 2
    for index in np.unique(owner):
        lon, lat = centres[index]
        projector = healpy.projector.GnomonicProj(rot=(lon, lat, 0.0), xsize=8, ysize=8, reso=1)
        x, y = projector.vec2xy(*directions[:, owner == index])
        assert np.abs(x).max() < half and np.abs(y).max() < half


def test_patch_geometry_is_refused_with_the_sizes_that_fit():
    with pytest.raises(ValueError, match="expected 64 to 800 pixels"):
        sky.check_patch_geometry(1000, 1.5)  # 25°
    with pytest.raises(ValueError, match="at most 18.8′"):
        sky.check_patch_geometry(64, 27.5)  # nside 128's pixel: 64 of them are 29°
    assert sky.default_patch_pixels(1.5) == 500 and sky.default_patch_pixels(6.87) == 174


@pytest.mark.slow
def test_a_gaussian_healpix_sky_with_a_galactic_cut_is_gaussian_patch_by_patch(tmp_path):
    from nongauss.settings import settings_from_config
    from nongauss.sims.spectrum import compute_cmb_spectrum

    spectrum = compute_cmb_spectrum(settings_from_config().cosmology)
    np.random.seed(3)  # noqa: NPY002 - healpy's synfast draws from numpy's global generator
    values = healpy.synfast(spectrum.cl_tt[: 3 * NSIDE], NSIDE, lmax=3 * NSIDE - 1)
    lon, lat = healpy.pix2ang(NSIDE, np.arange(values.size), lonlat=True)
    cut = np.abs(lat) < 20  # |b| < 20°, seen in a 35° slice of longitude (~12 patches)
    values[cut | (lon > 35)] = healpy.UNSEEN
    path = tmp_path / "sky.fits"
    healpy.write_map(path, values, dtype=np.float64)
    out = tmp_path / "sky.csv"
    argv = ["analyse", str(path), "--healpix", "--twins", "10", "--jobs", "2"]
    assert main([*argv, "--transforms", "atrous", "owt", "--out", str(out)]) == 0
    per_patch = pd.read_csv(out)
    combined = pd.read_csv(tmp_path / "sky_combined.csv")
    # defaults: patches of 349 pixels of 3.44′ (20°), disjoint, those ≥ 50 % observed
    n_patches = per_patch["patch"].nunique()
    assert 6 <= n_patches <= 20, n_patches  # ~6 % of the sky in a 228-patch tiling
    assert per_patch["observed_fraction"].min() >= 0.5
    # Stouffer's sum over the patches of a Gaussian sky: no band detected. On 349-pixel
    # patches half observed, the OWT's scales 4-5 (≤ 22 pixels) keep too few valid
    # coefficients and are NaN in every patch; the 9 finer OWT and 5 à trous bands count.
    valid = combined.dropna(subset="combined_normalised_kurtosis")
    assert sorted(valid["band"][valid["transform"] == "owt"]) == [
        f"{j},{d}" for j in (1, 2, 3) for d in (1, 2, 3)
    ], combined
    assert (valid["transform"] == "atrous").sum() == 5, combined
    assert np.abs(valid["combined_normalised_kurtosis"]).max() < 4, combined


def _analyse_polar_cap(tmp_path, values, radius, twins=10):
    """``nongauss analyse --healpix`` of HEALPix ``values`` seen in a cap of ``radius``°
    around the north pole (2 jobs): (per patch, combined) tables."""
    nside = healpy.npix2nside(values.size)
    theta, _ = healpy.pix2ang(nside, np.arange(values.size))
    healpy.write_map(tmp_path / "sky.fits", values, dtype=np.float64)
    healpy.write_map(tmp_path / "cap.fits", (theta < np.radians(radius)) * 1.0, dtype=np.float64)
    argv = ["analyse", str(tmp_path / "sky.fits"), "--healpix"]
    argv += ["--mask", str(tmp_path / "cap.fits"), "--twins", str(twins), "--jobs", "2"]
    assert main([*argv, "--out", str(tmp_path / "sky.csv")]) == 0
    return pd.read_csv(tmp_path / "sky.csv"), pd.read_csv(tmp_path / "sky_combined.csv")


@pytest.mark.slow
def test_a_gaussian_healpix_sky_with_the_defaults_is_gaussian_in_every_band(tmp_path):
    """Issue 29: with the old defaults (3 map pixels a patch pixel, 500 of them) a
    Gaussian nside-512 sky gave a combined 𝒦 of 49 to 181. The observed cap keeps the
    test to ~5-15 patches; every transform that fits runs. The same at nside 2048 (a
    15° cap: 866 s) is `python bench/sky_null.py`, tested at nside 256 in test_bench."""
    nside, radius = 512, 30.0
    from nongauss.settings import settings_from_config
    from nongauss.sims.spectrum import compute_cmb_spectrum

    spectrum = compute_cmb_spectrum(settings_from_config().cosmology)
    np.random.seed(nside)  # noqa: NPY002 - healpy's synfast draws from numpy's global generator
    values = healpy.synfast(spectrum.cl_tt[: 3 * nside], nside, lmax=3 * nside - 1)
    _, combined = _analyse_polar_cap(tmp_path, values, radius)
    valid = combined["combined_normalised_kurtosis"].dropna()
    assert len(valid) >= 8 and np.abs(valid).max() <= 4, combined


def _car_file(path, data, wcs_header=True):
    from astropy.io import fits
    from astropy.wcs import WCS

    wcs = WCS(naxis=2)
    wcs.wcs.ctype = ["RA---CAR", "DEC--CAR"]
    wcs.wcs.cdelt = [-0.1, 0.1]
    wcs.wcs.crval = [0.0, 0.0]
    wcs.wcs.crpix = [1, 1]  # CRVAL at a corner: the map's centre is (−20, 20)
    header = wcs.to_header() if wcs_header else fits.Header()
    fits.HDUList([fits.PrimaryHDU(data, header=header)]).writeto(path)


def test_sky_options_and_files_are_refused_in_one_line(tmp_path, capsys):
    """Issue 29, low and medium: each gave a traceback or was accepted."""

    rng = np.random.default_rng(0)
    _car_file(tmp_path / "car.fits", rng.standard_normal((400, 400)))
    car = ["analyse", str(tmp_path / "car.fits"), "--car", "--twins", "0"]
    assert main([*car, "--centre", "0", "100"]) == 2  # was accepted
    assert "latitude not in [-90, 90]" in capsys.readouterr().err
    assert main([*car, "--hdu", "5"]) == 2  # IndexError
    assert "has no such HDU; it has 0 (PRIMARY)" in capsys.readouterr().err
    assert main([*car, "--hdu", "PRIMARY", "--transforms", "atrous"]) == 0  # a name, as --help says
    capsys.readouterr()
    _car_file(tmp_path / "plain.fits", rng.standard_normal((400, 400)), wcs_header=False)
    assert main(["analyse", str(tmp_path / "plain.fits"), "--car"]) == 2  # "not enough values"
    assert "has no celestial WCS" in capsys.readouterr().err
    # the default patch pixel (the map's, 6′ here) is held to the same geometry limits
    assert main([*car, "--patch-pixels", "400"]) == 2
    assert "expected 64 to 200 pixels" in capsys.readouterr().err
    # nside 32: 110′ pixels, beyond the 60′ a given --pixel-arcmin must meet
    healpy.write_map(tmp_path / "coarse.fits", rng.standard_normal(12 * 32**2), dtype=np.float64)
    assert main(["analyse", str(tmp_path / "coarse.fits"), "--healpix"]) == 2
    assert "expected (0, 60]′" in capsys.readouterr().err
    # a HEALPix mask of 0.3 / 0.7 was thresholded silently (a flat 0.5 is refused)
    nside = 64
    healpy.write_map(tmp_path / "sky.fits", rng.standard_normal(12 * nside**2), dtype=np.float64)
    soft = np.where(np.arange(12 * nside**2) % 2, 0.3, 0.7)
    healpy.write_map(tmp_path / "soft.fits", soft, dtype=np.float64)
    argv = ["analyse", str(tmp_path / "sky.fits"), "--healpix", "--pixel-arcmin", "15"]
    assert main([*argv, "--mask", str(tmp_path / "soft.fits")]) == 2
    assert "neither 0 nor 1 (e.g. 0.7)" in capsys.readouterr().err
    # a HEALPix mask error names the mask, not the map
    (tmp_path / "broken.fits").write_bytes(b"not a fits file")
    assert main([*argv, "--mask", str(tmp_path / "broken.fits")]) == 2
    err = capsys.readouterr().err
    assert "cannot read --mask" in err and "broken.fits" in err


def test_a_car_stokes_cube_is_analysed_through_its_intensity(tmp_path, capsys):
    from astropy.io import fits
    from astropy.wcs import WCS

    rng = np.random.default_rng(1)
    wcs = WCS(naxis=3)
    wcs.wcs.ctype = ["RA---CAR", "DEC--CAR", "STOKES"]
    wcs.wcs.cdelt = [-0.1, 0.1, 1]
    wcs.wcs.crval = [0.0, 0.0, 1]
    wcs.wcs.crpix = [200, 200, 1]
    cube = rng.standard_normal((3, 400, 400))
    fits.PrimaryHDU(cube, header=wcs.to_header()).writeto(tmp_path / "iqu.fits")
    argv = [
        "analyse",
        str(tmp_path / "iqu.fits"),
        "--car",
        "--twins",
        "0",
        "--transforms",
        "atrous",
    ]
    assert main([*argv, "--centre", "0", "0", "--out", str(tmp_path / "i.csv")]) == 0
    assert "analysing its first plane (Stokes I)" in capsys.readouterr().err  # a traceback


@pytest.mark.slow
def test_a_gaussian_car_sky_far_from_the_equator_is_gaussian_patch_by_patch(tmp_path, car_wcs):
    """Issue 29: a band-limited Gaussian sky sampled at the pixel centres of a CAR map of
    4′ pixels, RA 0-60°, Dec 10-70° (its pixels 3× narrower in RA at the top than at
    the bottom): the cubic-spline patches, tiled over the footprint, detect nothing."""
    import ducc0
    from astropy.io import fits
    from astropy.wcs import WCS

    from nongauss.settings import settings_from_config
    from nongauss.sims.spectrum import compute_cmb_spectrum

    lmax, step = 2000, 4.0 / 60.0
    spectrum = compute_cmb_spectrum(settings_from_config().cosmology)
    np.random.seed(11)  # noqa: NPY002 - healpy's synalm draws from numpy's global generator
    alm = healpy.synalm(spectrum.cl_tt[: lmax + 1], lmax=lmax)
    n_dec, n_ra = 900, 900
    dec = 10.0 + step * (np.arange(n_dec) + 0.5)
    ra = 60.0 - step * (np.arange(n_ra) + 0.5)  # RA grows to the left, as CDELT1 < 0
    theta, phi = np.meshgrid(np.radians(90.0 - dec), np.radians(ra), indexing="ij")
    locations = np.stack([theta.ravel(), phi.ravel()], axis=1)
    values = ducc0.sht.synthesis_general(
        alm=alm[None, :], spin=0, lmax=lmax, loc=locations, epsilon=1e-10, nthreads=2
    )[0].reshape(n_dec, n_ra)
    # the reference on the equator: a plain CAR grid
    wcs = car_wcs(step, (0.0, 0.0), (1.0 + ra[0] / step, 1.0 - dec[0] / step))
    fits.PrimaryHDU(values, header=wcs.to_header()).writeto(tmp_path / "car.fits")
    # the WCS places every pixel where it was synthesised
    world = WCS(fits.getheader(tmp_path / "car.fits")).pixel_to_world_values([0, 899], [0, 899])
    np.testing.assert_allclose(world, [[ra[0], ra[-1]], [dec[0], dec[-1]]], atol=1e-9)
    out = tmp_path / "car.csv"
    argv = ["analyse", str(tmp_path / "car.fits"), "--car", "--twins", "10", "--jobs", "2"]
    assert main([*argv, "--transforms", "atrous", "owt", "--out", str(out)]) == 0
    per_patch = pd.read_csv(out)
    assert per_patch["patch"].nunique() >= 4
    combined = pd.read_csv(tmp_path / "car_combined.csv")
    valid = combined["combined_normalised_kurtosis"].dropna()
    assert len(valid) >= 14 and np.abs(valid).max() < 4, combined


@pytest.mark.slow
def test_strings_painted_on_a_gaussian_healpix_sky_are_detected_where_they_are(tmp_path):
    """Issue 29: the harmonic patches that keep a Gaussian sky quiet still see a signal:
    a string map painted on a 15° square of an nside-512 Gaussian sky."""
    from nongauss import simulate
    from nongauss.settings import settings_from_config
    from nongauss.sims.spectrum import compute_cmb_spectrum

    nside, pixel = 512, healpy.nside2resol(512, arcmin=True)
    spectrum = compute_cmb_spectrum(settings_from_config().cosmology)
    np.random.seed(21)  # noqa: NPY002 - healpy's synfast draws from numpy's global generator
    values = healpy.synfast(spectrum.cl_tt[: 3 * nside], nside, lmax=3 * nside - 1)
    # the strings, on a flat map of the sky's own pixel, painted at their gnomonic place
    n = 130  # 130 pixels of 6.9′: 15°
    strings = simulate("cs", 0, {"map": {"n_pixels": n, "pixel_arcmin": pixel}})
    strings *= 2.0 * values.std() / strings.std()
    projector = healpy.projector.GnomonicProj(rot=(0.0, 90.0, 0.0), xsize=n, ysize=n, reso=pixel)
    inside = healpy.query_disc(nside, healpy.ang2vec(0.0, 0.0), np.radians(12.0))
    x, y = projector.vec2xy(np.stack(healpy.pix2vec(nside, inside)))
    i, j = projector.xy2ij(x, y)
    on = (i >= 0) & (i < n) & (j >= 0) & (j < n)
    values[inside[on]] += strings[i[on].astype(int), j[on].astype(int)]
    per_patch, _ = _analyse_polar_cap(tmp_path, values, 40.0, twins=5)  # 𝒦 of ~100 to see
    strongest = per_patch.loc[per_patch["normalised_kurtosis"].abs().idxmax()]
    # the strings reach 79° of latitude: the ten largest |𝒦| are all in patches up there
    # (one band of a Gaussian patch far away can reach 14.6: a coarse band's kurtosis has
    # a heavy tail, docs/reading.md; the strings' patches reach 160)
    assert strongest["normalised_kurtosis"] > 50, strongest
    largest = per_patch.dropna(subset="normalised_kurtosis")
    largest = largest.loc[largest["normalised_kurtosis"].abs().nlargest(10).index]
    assert (largest["lat"] > 70).all(), largest
