"""Sky patches on small skies, each rule against a second computation: the geometry's
limits, what is unobserved, the three resamplings and their margins, the tiling's
centres, the tiled cut of a masked HEALPix sky and the patches' combination."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest
from scipy.ndimage import distance_transform_cdt, map_coordinates

healpy = pytest.importorskip("healpy")

from nongauss import sky  # noqa: E402
from nongauss.analysis import analyse_against_twins  # noqa: E402
from nongauss.flatsky import HEALPIX_UNSEEN  # noqa: E402

NSIDE = 64


def _sky(nside: int = NSIDE, seed: int = 0) -> np.ndarray:
    """A band-limited random sky (ℓ ≤ 2·nside), smooth on the patches' pixels."""
    lmax = 2 * nside
    noise = np.random.default_rng(seed).standard_normal(healpy.nside2npix(nside))
    alm = healpy.map2alm(noise, lmax=lmax, iter=0)
    return healpy.alm2map(healpy.almxfl(alm, 1.0 / (1.0 + np.arange(lmax + 1))), nside)


def _directions(lon: float, lat: float, n: int, pixel: float) -> np.ndarray:
    projector = healpy.projector.GnomonicProj(rot=(lon, lat, 0.0), xsize=n, ysize=n, reso=pixel)
    return np.asarray(projector.xy2vec(*projector.ij2xy()))


def _with_margin(unobserved: np.ndarray, margin: int) -> np.ndarray:
    """Unobserved, or within ``margin`` steps along rows and columns of an unobserved pixel."""
    if not unobserved.any():
        return unobserved
    return distance_transform_cdt(~unobserved, metric="taxicab") <= margin


# -- the geometry's limits -------------------------------------------------------------


def test_patch_geometry_accepts_its_limits():
    sky.check_patch_geometry(800, 1.5)  # 20° exactly
    sky.check_patch_geometry(64, 1.5)  # the transforms' minimum
    sky.check_patch_geometry(64, 18.75)  # 64 pixels of 18.75′ are 20°
    sky.check_patch_geometry(500, 0.5)


@pytest.mark.parametrize(
    ("n_pixels", "pixel", "message"),
    [
        (801, 1.5, "patches of 801 pixels of 1.5′ (20.0° a side): expected 64 to 800 pixels "
         "(20° at most: the tangent plane distorts larger patches)"),
        (63, 1.5, "patches of 63 pixels of 1.5′ (1.6° a side)"),
        (64, 60, "patch pixels of 60′: 64 of them span 64.0°, more than the 20° a gnomonic "
         "patch may; give pixels of at most 18.8′ (a finer map, or --pixel-arcmin)"),
        (64, 18.76, "patch pixels of 18.8′"),  # 63 of them fit
        (64, 0, "patch pixel 0′: expected (0, 60]′"),
        (64, -1.5, "patch pixel -1.5′: expected (0, 60]′"),
        (64, 60.5, "patch pixel 60.5′: expected (0, 60]′"),
    ],
)  # fmt: skip
def test_patch_geometry_beyond_its_limits_is_refused_in_words(n_pixels, pixel, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        sky.check_patch_geometry(n_pixels, pixel)


def test_the_default_patch_is_the_maps_pixel_and_at_most_500_or_20_degrees():
    assert sky.default_pixel_arcmin(3) == 3.0 and isinstance(sky.default_pixel_arcmin(3), float)
    assert [sky.default_patch_pixels(p) for p in (1.5, 2.4, 3.0, 18.75)] == [500, 500, 400, 64]


# -- what is unobserved ----------------------------------------------------------------


def test_unseen_nan_and_infinities_are_unobserved_to_a_millionth_of_unseen():
    values = np.array(
        [0.0, np.nan, np.inf, -np.inf, HEALPIX_UNSEEN, HEALPIX_UNSEEN * (1 + 0.9e-6)]
        + [HEALPIX_UNSEEN * (1 - 0.9e-6), HEALPIX_UNSEEN * (1 + 1.1e-6), -HEALPIX_UNSEEN, 1e30]
    )
    expected = [False, True, True, True, True, True, True, False, False, False]
    assert list(sky._unobserved(values)) == expected


def test_a_healpix_mask_hides_its_zeros_halves_and_nans_and_must_fit_the_map():
    values = np.zeros(12)
    mask = np.array([1, 0, 0.5, 0.51, np.nan, 2, 1, 1, 1, 1, 1, 1])
    values[6] = np.nan
    bad = sky._healpix_unobserved(values, mask)
    assert list(np.flatnonzero(bad)) == [1, 2, 4, 6]
    assert list(np.flatnonzero(sky._healpix_unobserved(values, None))) == [6]
    with pytest.raises(ValueError, match="mask has 10 pixels, the HEALPix map 12"):
        sky._healpix_unobserved(values, np.ones(10))


def test_the_alm_are_three_iterations_of_the_sky_filled_with_its_observed_mean():
    values = _sky()
    mask = np.ones_like(values)
    mask[:5000] = 0
    values[100] = HEALPIX_UNSEEN
    observed = mask > 0
    filled = np.where(observed, values, values[observed].mean())
    expected = healpy.map2alm(filled, lmax=3 * NSIDE - 1, iter=3, use_pixel_weights=False)
    np.testing.assert_allclose(sky.healpix_alm(values, mask), expected, rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="^no pixel of the HEALPix map is observed$"):
        sky.healpix_alm(values, np.zeros_like(values))


# -- the three resamplings -------------------------------------------------------------


def _holed_sky() -> tuple[np.ndarray, np.ndarray]:
    values = _sky()
    mask = np.ones_like(values)
    mask[healpy.query_disc(NSIDE, healpy.ang2vec(40.0, 30.0, lonlat=True), np.radians(2.0))] = 0
    return values, mask


def test_a_nearest_patch_takes_the_pixel_holding_each_direction():
    values, mask = _holed_sky()
    patch = sky.healpix_patch(values, 40.0, 30.0, 64, 15.0, mask=mask, interpolation="nearest")
    pixels = healpy.vec2pix(NSIDE, *_directions(40.0, 30.0, 64, 15.0))
    observed = mask[pixels] > 0
    assert (patch.lon, patch.lat) == (40.0, 30.0) and patch.owned is None
    np.testing.assert_array_equal(patch.observed, observed)
    np.testing.assert_array_equal(patch.image, np.where(observed, values[pixels], 0.0))
    assert 0.5 < observed.mean() < 0.99


def test_a_bilinear_patch_is_healpys_interpolation_where_all_four_pixels_are_observed():
    values, mask = _holed_sky()
    patch = sky.healpix_patch(values, 40.0, 30.0, 64, 15.0, mask=mask, interpolation="bilinear")
    theta, phi = healpy.vec2ang(_directions(40.0, 30.0, 64, 15.0).reshape(3, -1).T)
    neighbours, _ = healpy.get_interp_weights(NSIDE, theta, phi)
    observed = (mask[neighbours] > 0).all(axis=0).reshape(64, 64)
    interpolated = healpy.get_interp_val(values, theta, phi).reshape(64, 64)
    np.testing.assert_array_equal(patch.observed, observed)
    np.testing.assert_allclose(patch.image[observed], interpolated[observed], rtol=1e-12)
    assert (patch.image[~observed] == 0).all() and 0.5 < observed.mean() < 0.99


def test_a_harmonic_patch_synthesises_the_given_alm_and_widens_the_hole_by_its_margin():
    values, mask = _holed_sky()
    bilinear = sky.healpix_patch(values, 40.0, 30.0, 64, 15.0, mask=mask, interpolation="bilinear")
    patch = sky.healpix_patch(values, 40.0, 30.0, 64, 15.0, mask=mask)
    observed = ~_with_margin(~bilinear.observed, sky.HARMONIC_MARGIN)
    assert sky.HARMONIC_MARGIN == 2
    np.testing.assert_array_equal(patch.observed, observed)
    assert (patch.lon, patch.lat) == (40.0, 30.0) and (patch.image[~observed] == 0).all()
    # given a_ℓm are used as they are: those of another sky give that sky
    other = _sky(seed=1)
    alm = healpy.map2alm(other, lmax=3 * NSIDE - 1, iter=3)
    given = sky.healpix_patch(values, 40.0, 30.0, 64, 15.0, mask=mask, alm=alm)
    expected = sky.healpix_patch(other, 40.0, 30.0, 64, 15.0).image
    np.testing.assert_allclose(given.image[observed], expected[observed], rtol=0, atol=1e-12)
    assert np.abs(patch.image - expected)[observed].max() > other.std()
    # a whole sky has no margin
    assert sky.healpix_patch(values, 40.0, 30.0, 64, 15.0).observed.all()


def test_an_interpolation_that_does_not_exist_is_named():
    for cut in (
        lambda: sky.healpix_patch(np.zeros(12), 0.0, 0.0, 64, 15.0, interpolation="cubic"),
        lambda: next(sky.patches_of_healpix(np.zeros(12), 64, 15.0, interpolation="cubic")),
    ):
        message = "interpolation 'cubic': expected 'harmonic', 'bilinear' or 'nearest'"
        with pytest.raises(ValueError, match=re.escape(message)):
            cut()


# -- CAR maps ----------------------------------------------------------------------------


def _car(car_wcs) -> tuple[np.ndarray, object]:
    wcs = car_wcs(0.25, (40.0, 0.0), (121, 61))
    rows, columns = np.mgrid[:120, :240]
    lon, lat = wcs.pixel_to_world_values(columns, rows)
    lon, lat = np.radians(lon), np.radians(lat)
    return np.sin(3 * lat) + np.cos(2 * lon) * np.cos(lat), wcs


@pytest.mark.parametrize("centre", [(40.0, 10.0), (68.0, -12.0)], ids=["top", "corner"])
def test_a_car_patch_is_the_cubic_spline_inside_the_footprint_and_off_a_margin_of_holes(
    car_wcs, centre
):
    # the map spans longitudes 10-70° (column 0 at 70°) and latitudes ±15°; a patch of
    # 32° crosses its top edge, or its bottom and left edges in the corner
    image, wcs = _car(car_wcs)
    image[20, 200] = np.nan  # unobserved without the mask's say
    mask = np.ones_like(image)
    mask[55:65, 115:125] = 0.5  # a hole at the centre (a half is not observed)
    mask[0:3, :] = 0.51  # observed
    lon, lat = centre
    patch = sky.car_patch(image, wcs, lon, lat, 64, 30.0, mask=mask)
    theta, phi = healpy.vec2ang(_directions(lon, lat, 64, 30.0).reshape(3, -1).T)
    column, row = wcs.world_to_pixel_values(np.degrees(phi), 90 - np.degrees(theta))
    inside = (row >= 0) & (row <= 119) & (column >= 0) & (column <= 239)
    # a patch pixel draws on the four map pixels around it: on a hole's when it lies
    # strictly between the rows (columns) next to the hole's first and last
    hole = (row > 54) & (row < 65) & (column > 114) & (column < 125)
    hole |= (row > 19) & (row < 21) & (column > 199) & (column < 201)
    observed = ~_with_margin(~(inside & ~hole).reshape(64, 64), sky.HARMONIC_MARGIN)
    np.testing.assert_array_equal(patch.observed, observed)
    bad = (mask <= 0.5) | np.isnan(image)
    filled = np.where(bad, image[~bad].mean(), image)
    spline = map_coordinates(filled, np.stack([row, column]), order=3, mode="nearest")
    np.testing.assert_allclose(patch.image[observed], spline.reshape(64, 64)[observed], rtol=1e-12)
    assert (patch.image[~observed] == 0).all()
    assert (patch.lon, patch.lat) == centre and 0.2 < observed.mean() < 0.9
    # an integer map is read as numbers
    integer = sky.car_patch(np.rint(10 * filled).astype(int), wcs, lon, lat, 64, 30.0, mask=mask)
    assert integer.image.dtype == np.float64 and integer.observed.sum() >= observed.sum()


def test_the_patches_defaults_are_500_pixels_of_1_5_arcmin(car_wcs):
    values = _sky(32)
    default = sky.healpix_patch(values, 20.0, 10.0, interpolation="nearest")
    explicit = sky.healpix_patch(values, 20.0, 10.0, 500, 1.5, interpolation="nearest")
    assert default.image.shape == (500, 500)
    np.testing.assert_array_equal(default.image, explicit.image)
    (tiled,) = sky.patches_of_healpix(values, centres=[(20.0, 10.0)], interpolation="nearest")
    np.testing.assert_array_equal(tiled.image, explicit.image)
    image, wcs = _car(car_wcs)
    np.testing.assert_array_equal(
        sky.car_patch(image, wcs, 40.0, 0.0).image,
        sky.car_patch(image, wcs, 40.0, 0.0, 500, 1.5).image,
    )
    assert sky.car_patch(image, wcs, 40.0, 0.0).image.shape == (500, 500)


def test_without_healpy_or_ducc0_the_sky_says_what_to_install(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "healpy", None)  # import healpy now fails
    message = "sky maps need healpy: pip install -e '.[sky]' (or pip install healpy)"
    with pytest.raises(ImportError, match=f"^{re.escape(message)}$"):
        sky.healpix_alm(np.zeros(12))
    monkeypatch.setitem(sys.modules, "ducc0", None)
    message = "harmonic resampling needs ducc0: pip install -e '.[sky]' (or pip install ducc0)"
    with pytest.raises(ImportError, match=f"^{re.escape(message)}$"):
        sky._synthesis(np.zeros(3, complex), np.zeros(1), np.zeros(1), 1)


def test_a_car_patch_off_the_map_or_of_a_map_without_data_is_empty(car_wcs):
    image, wcs = _car(car_wcs)
    for patch in (
        sky.car_patch(image, wcs, 220.0, 0.0, 64, 30.0),  # the far side of the sky
        sky.car_patch(np.full_like(image, np.nan), wcs, 40.0, 0.0, 64, 30.0),
    ):
        assert patch.image.shape == (64, 64) and patch.observed.dtype == bool
        assert not patch.observed.any() and (patch.image == 0).all()
        assert (patch.lon, patch.lat) in ((220.0, 0.0), (40.0, 0.0))
    with pytest.raises(ValueError, match=re.escape("mask has shape (3, 3), the map (120, 240)")):
        sky.car_patch(image, wcs, 40.0, 0.0, 64, 30.0, mask=np.ones((3, 3)))


# -- the tiling ----------------------------------------------------------------------------


@pytest.mark.parametrize(("n_pixels", "pixel"), [(500, 1.5), (64, 18.0), (200, 6.0)])
def test_the_tiling_has_the_fewest_rings_and_patches_a_step_allows(n_pixels, pixel):
    """Poles, then rings equally spaced in latitude, each with its patches equally
    spaced from longitude 0: no gap larger than 0.75 side (along a ring, at its edge
    nearer the equator), and one ring or one patch fewer would leave one."""
    centres = sky.patch_centres(n_pixels, pixel)
    step = sky.TILING_STEP * n_pixels * pixel / 60
    assert centres[0] == (0.0, -90.0) and centres[-1] == (0.0, 90.0)
    rings = sorted({lat for _, lat in centres[1:-1]})
    gaps = np.diff([-90.0, *rings, 90.0])
    np.testing.assert_allclose(gaps, gaps[0], rtol=1e-12)
    assert gaps[0] <= step < 180 / (len(gaps) - 1)
    for lat in rings:
        lons = [lon for lon, ring in centres if ring == lat]
        count = len(lons)
        np.testing.assert_allclose(lons, 360.0 * np.arange(count) / count, rtol=0, atol=1e-12)
        stretch = np.cos(np.radians(max(abs(lat) - gaps[0] / 2, 0.0)))
        assert 360 * stretch / count <= step
        assert count == 1 or step < 360 * stretch / (count - 1) * (1 + 1e-9)  # ceil's rounding
    assert sky.patch_centres() == sky.patch_centres(500, 1.5)


def test_a_patch_owns_the_pixels_nearest_its_centre_among_all_centres():
    centres = sky.patch_centres(64, 18.0)
    lon, lat = centres[7]
    owned = sky.owned_pixels(lon, lat, 64, 18.0, centres)
    directions = _directions(lon, lat, 64, 18.0).reshape(3, -1)
    vectors = sky._unit_vectors(centres)
    np.testing.assert_allclose(vectors[:, 7], healpy.ang2vec(lon, lat, lonlat=True), atol=1e-15)
    nearest = np.argmax(vectors.T @ directions, axis=0)  # every centre, no shortcut
    np.testing.assert_array_equal(owned, (nearest == 7).reshape(64, 64))
    assert 0.3 < owned.mean() < 1


# -- the tiled cut of a masked sky -----------------------------------------------------


def test_the_tiled_cut_keeps_the_owned_patches_observed_enough_and_only_them():
    nside = 32  # few pixels, few patches: the rules, not the resolution
    values = _sky(nside)
    theta, _ = healpy.pix2ang(nside, np.arange(values.size))
    mask = (theta < np.radians(100)).astype(float)  # the sky north of −10°
    values[mask == 0] = 0.0
    n, pixel = 64, 18.0
    centres = sky.patch_centres(n, pixel)
    alm = sky.healpix_alm(values, mask)
    expected = []
    for lon, lat in centres:  # every centre, cut one by one
        whole = sky.healpix_patch(values, lon, lat, n, pixel, mask=mask, alm=alm)
        patch = whole.owning(sky.owned_pixels(lon, lat, n, pixel, centres))
        if patch.observed_fraction >= 0.6:
            expected.append(patch)
    patches = list(sky.patches_of_healpix(values, n, pixel, mask=mask, min_observed=0.6))
    assert [(p.lon, p.lat) for p in patches] == [(p.lon, p.lat) for p in expected]
    assert len(expected) > len(centres) / 3 and min(p.lat for p in patches) < 0
    assert any(p.observed_fraction < 1 for p in patches)
    for got, want in zip(patches, expected, strict=True):
        np.testing.assert_array_equal(got.observed, want.observed)
        np.testing.assert_array_equal(got.owned, want.owned)
        np.testing.assert_allclose(got.image, want.image, rtol=0, atol=1e-12)
    # given centres are cut whole; one in the masked south is not observed enough
    given = [(30.0, 40.0), (10.0, -60.0), (200.0, 5.0)]
    cut = list(sky.patches_of_healpix(values, n, pixel, mask=mask, centres=given))
    assert [(p.lon, p.lat, p.owned) for p in cut] == [(30.0, 40.0, None), (200.0, 5.0, None)]
    whole = sky.healpix_patch(values, 200.0, 5.0, n, pixel, mask=mask, interpolation="nearest")
    nearest = list(
        sky.patches_of_healpix(values, n, pixel, mask, centres=given, interpolation="nearest")
    )
    np.testing.assert_array_equal(nearest[-1].image, whole.image)
    bilinear = list(
        sky.patches_of_healpix(values, n, pixel, mask, centres=given, interpolation="bilinear")
    )
    assert [(p.lon, p.lat) for p in bilinear] == [(30.0, 40.0), (200.0, 5.0)]
    # a whole patch is observed enough at a minimum of 1 (≥, not >)
    (full,) = sky.patches_of_healpix(values, n, pixel, mask, 1.0, [(30.0, 40.0)])
    assert full.observed.all()


def test_a_patch_observed_only_in_its_corner_is_not_skipped():
    # the cut skips a patch whose disc (half-diagonal + 2 HEALPix pixels) sees nothing
    # observed: a small observed spot in a corner is inside that disc
    nside, n, pixel = 32, 64, 18.0
    corner = _directions(0.0, 0.0, n, pixel)[:, 3, 3]
    mask = np.zeros(healpy.nside2npix(nside))
    mask[healpy.query_disc(nside, corner, np.radians(2.5))] = 1
    values = _sky(nside)
    (patch,) = sky.patches_of_healpix(
        values, n, pixel, mask, 1e-4, [(0.0, 0.0)], interpolation="nearest"
    )
    assert patch.observed[:8, :8].any() and not patch.observed[16:, 16:].any()


def test_an_owned_patch_counts_its_observed_share_of_what_it_owns():
    image = np.arange(16.0).reshape(4, 4)
    observed = np.ones((4, 4), dtype=bool)
    observed[0] = False
    patch = sky.Patch(1.0, 2.0, image, observed)
    assert patch.observed_fraction == 0.75
    owned = np.zeros((4, 4), dtype=bool)
    owned[:2] = True
    mine = patch.owning(owned)
    assert (mine.lon, mine.lat) == (1.0, 2.0) and mine.observed_fraction == 0.5
    np.testing.assert_array_equal(mine.observed, observed & owned)
    np.testing.assert_array_equal(mine.image, np.where(observed & owned, image, 0.0))
    assert patch.owning(np.zeros((4, 4), dtype=bool)).observed_fraction == 0.0


# -- the patches' combination ------------------------------------------------------------


def test_patches_are_each_analysed_through_their_mask_and_combined_by_stouffer():
    rng = np.random.default_rng(5)
    images = [rng.standard_normal((64, 64)) for _ in range(3)]
    observed = np.ones((64, 64), dtype=bool)
    observed[:, :20] = False
    masks = [np.ones((64, 64), dtype=bool), observed, observed]
    patches = [
        sky.Patch(10.0 * k, -5.0 * k, np.where(m, im, 0.0), m)
        for k, (im, m) in enumerate(zip(images, masks, strict=True))
    ]
    # not the defaults (5 scales); the OWT before the à trous: the bands keep that order
    settings = {"transforms": {"atrous": {"n_scales": 3}, "owt": {"n_scales": 2}}}
    names = ["owt", "atrous"]
    calls = []

    def progress(steps, total):
        calls.append(total)
        return list(steps)

    per_patch, combined = sky.analyse_patches(
        patches, 3, np.random.default_rng(9), settings, names, progress=progress
    )
    assert calls == [3]
    # the same patches one by one, from the same generator in the same order
    generator = np.random.default_rng(9)
    tables = []
    for patch in patches:
        mask = None if patch.observed.all() else patch.observed
        table, _ = analyse_against_twins(patch.image, 3, generator, settings, names, mask=mask)
        tables.append(table)
    n_bands = len(tables[0])
    assert n_bands == 6 + 3
    assert list(per_patch.columns[:4]) == ["patch", "lon", "lat", "observed_fraction"]
    assert list(per_patch.index) == list(range(3 * n_bands))
    assert list(per_patch["patch"]) == [0] * n_bands + [1] * n_bands + [2] * n_bands
    assert list(per_patch["lat"][::n_bands]) == [0.0, -5.0, -10.0]
    assert list(per_patch["lon"][::n_bands]) == [0.0, 10.0, 20.0]
    assert list(per_patch["observed_fraction"][::n_bands]) == [1.0, 44 / 64, 44 / 64]
    for index, table in enumerate(tables):
        rows = per_patch[per_patch["patch"] == index]
        np.testing.assert_array_equal(rows["kurtosis"], table["kurtosis"])
        np.testing.assert_array_equal(rows["normalised_kurtosis"], table["normalised_kurtosis"])
    kurtosis = np.array([t["kurtosis"] for t in tables])
    normalised = np.array([t["normalised_kurtosis"] for t in tables])
    assert list(combined["band"]) == list(tables[0]["band"])  # the bands' own order
    assert list(combined["transform"]) == list(tables[0]["transform"])
    # a band the mask leaves too few coefficients has no kurtosis in that patch: the
    # combination is over the patches that have one
    counts = np.isfinite(kurtosis).sum(axis=0)
    assert list(combined["n_patches"]) == list(counts) and counts.min() == 1 < counts.max()
    np.testing.assert_allclose(combined["kurtosis"], np.nanmean(kurtosis, axis=0), rtol=1e-12)
    scatter = np.array(
        [
            np.std(k[np.isfinite(k)], ddof=1) if np.isfinite(k).sum() > 1 else np.nan
            for k in kurtosis.T
        ]
    )
    np.testing.assert_allclose(combined["kurtosis_error"], scatter / np.sqrt(counts), rtol=1e-12)
    stouffer = np.nansum(normalised, axis=0) / np.sqrt(np.isfinite(normalised).sum(axis=0))
    np.testing.assert_allclose(combined["combined_normalised_kurtosis"], stouffer, rtol=1e-12)
    alone, _ = sky.analyse_patches(patches[:1], 2, np.random.default_rng(1), settings, names)
    assert list(alone["patch"].unique()) == [0]  # without a progress
    with pytest.raises(ValueError, match="^no patch is observed enough: lower the minimum"):
        sky.analyse_patches([], 3, np.random.default_rng(0))


def test_the_harmonic_synthesis_is_one_threads_bits():
    # ducc0's general synthesis differs in its last bits between thread counts: the
    # patches use one thread, so that every machine gives the same bytes
    import ducc0

    values = _sky()
    alm = sky.healpix_alm(values)
    patch = sky.healpix_patch(values, 40.0, 30.0, 64, 15.0, alm=alm)
    theta, phi = healpy.vec2ang(_directions(40.0, 30.0, 64, 15.0).reshape(3, -1).T)
    location = np.stack([theta, phi], axis=1)
    one, two = (
        ducc0.sht.synthesis_general(
            alm=alm[None], spin=0, lmax=3 * NSIDE - 1, loc=location, epsilon=1e-10, nthreads=n
        )[0].reshape(64, 64)
        for n in (1, 2)
    )
    # two threads give other last bits, unless the environment holds ducc0 to one
    # thread (OMP_NUM_THREADS=1, as bench/mutation.sh sets)
    assert not np.array_equal(one, two) or os.environ.get("OMP_NUM_THREADS") == "1"
    np.testing.assert_array_equal(patch.image, one)
