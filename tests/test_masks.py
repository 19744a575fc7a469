"""Masked maps (issue 20): valid coefficients, fills, twins through the same mask, and
the known answers: no false detection on a masked Gaussian sky, and the false one that
zero-filling without the mask creates."""

from __future__ import annotations

import numpy as np
import pytest

import nongauss
from nongauss.analysis import analyse_against_twins, run_transforms
from nongauss.flatsky import HEALPIX_UNSEEN
from nongauss.masks import (
    MIN_COEFFICIENTS,
    MaskRule,
    check_mask,
    disc_holes,
    fill_masked,
    observed_pixels,
    point_source_mask,
    study_mask,
)
from nongauss.settings import settings_from_config

SETTINGS = settings_from_config({"map": {"n_pixels": 256}})


def _field(seed: int = 0, side: int = 256) -> np.ndarray:
    return np.random.default_rng(seed).standard_normal((side, side))


def _mask(seed: int = 1, side: int = 256, holes: int = 40, edge: int = 12) -> np.ndarray:
    return point_source_mask((side, side), np.random.default_rng(seed), holes, (2.0, 6.7), edge)


def test_point_source_mask_has_its_holes_and_edge():
    observed = point_source_mask((500, 500), np.random.default_rng(0), 200, (2.0, 6.7), 20)
    assert not observed[:, -20:].any() and observed[:, :-20].mean() > 0.9
    # 200 discs of mean area π<r²> = π(2² + 2·6.7 + 6.7²)/3 px, some overlapping or cut
    expected = 200 * np.pi * (4 + 13.4 + 6.7**2) / 3 / (500 * 480)
    assert (~observed[:, :-20]).mean() == pytest.approx(expected, rel=0.15)


def test_the_kept_coefficients_do_not_see_the_masked_pixels():
    """The defining property of the validity rule, for every transform: whatever the
    masked pixels hold, every kept coefficient is the same (to the rounding of the
    ridgelets' float32 working copy, whose unit the masked pixels set)."""
    observed = _mask()
    rule = MaskRule(observed)
    image = _field()
    other = image.copy()
    other[~observed] = 1e3 * np.random.default_rng(9).standard_normal((~observed).sum())
    bands = run_transforms(image, SETTINGS.transforms, SETTINGS.boundary, mask=rule)
    changed = run_transforms(other, SETTINGS.transforms, SETTINGS.boundary, mask=rule)
    for name, table in bands.items():
        for band, twin in zip(table, changed[name], strict=True):
            assert band.coefficients.size == twin.coefficients.size, (name, band.label)
            scale = band.coefficients.std() if band.coefficients.size else 1.0
            np.testing.assert_allclose(
                twin.coefficients,
                band.coefficients,
                atol=2e-5 * scale,
                err_msg=f"{name} {band.label}",
            )


def test_without_the_validity_rule_the_masked_pixels_leak():
    """The property above is not vacuous: all coefficients do see the masked pixels."""
    observed = _mask()
    image, other = _field(0), _field(1)
    other[observed] = image[observed]
    bands = run_transforms(image, SETTINGS.transforms, SETTINGS.boundary, ["atrous", "owt"])
    changed = run_transforms(other, SETTINGS.transforms, SETTINGS.boundary, ["atrous", "owt"])
    for name in bands:
        for band, twin in zip(bands[name], changed[name], strict=True):
            assert not np.allclose(band.coefficients, twin.coefficients), (name, band.label)


def test_a_fully_observed_mask_changes_nothing():
    image = _field()
    plain = nongauss.analyse_map(image, SETTINGS)
    masked = nongauss.analyse_map(image, SETTINGS, mask=np.ones(image.shape))
    np.testing.assert_array_equal(plain["n_coefficients"], masked["n_coefficients"])
    np.testing.assert_allclose(masked["kurtosis"], plain["kurtosis"], atol=1e-12)


def test_the_atrous_support_is_the_kernels():
    """One masked pixel: scale j loses exactly the coefficients within 2(2^j − 1) pixels
    (the support of c_j), an independent count from the kernel's width."""
    observed = np.ones((256, 256), dtype=bool)
    observed[128, 128] = False
    bands = nongauss.transforms.atrous(_field(), mask=MaskRule(observed))
    full = nongauss.transforms.atrous(_field())
    for j, (band, whole) in enumerate(zip(bands, full, strict=True), start=1):
        radius = 2 * (2**j - 1)
        assert whole.coefficients.size - band.coefficients.size == (2 * radius + 1) ** 2


def test_a_band_with_too_few_coefficients_is_nan_with_its_reason():
    table = nongauss.analyse_map(_field(), SETTINGS, mask=_mask(holes=150))
    few = table[table["n_coefficients"] < MIN_COEFFICIENTS]
    assert len(few) > 0 and few["kurtosis"].isna().all()
    assert set(few["note"]) == {f"fewer than {MIN_COEFFICIENTS} unmasked coefficients"}
    fine = table[table["n_coefficients"] >= MIN_COEFFICIENTS]
    assert fine["kurtosis"].notna().all() and (fine["note"] == "").all()


def test_the_diffusion_fill_continues_a_smooth_field_and_keeps_the_observed_pixels():
    y, x = np.mgrid[:128, :128] / 128.0
    smooth = np.sin(2 * np.pi * x) + np.cos(2 * np.pi * y)
    observed = np.ones(smooth.shape, dtype=bool)
    observed[10:16, 30:36] = False  # where the field is ~1.8, far from its mean 0
    filled = fill_masked(smooth, observed)
    np.testing.assert_array_equal(filled[observed], smooth[observed])
    assert np.abs(filled - smooth).max() < 0.03  # a harmonic fill of a smooth field
    mean_fill = fill_masked(smooth, observed, "mean")
    assert np.abs(mean_fill - smooth).max() > 0.5


def test_masks_from_unseen_pixels_and_masked_arrays():
    image = _field()
    observed = _mask()
    with_holes = np.where(observed, image, HEALPIX_UNSEEN)
    zeroed, found = observed_pixels(with_holes, "unseen")
    np.testing.assert_array_equal(found, observed)
    assert np.all(zeroed[~observed] == 0)
    _, from_array = observed_pixels(np.ma.masked_array(image, mask=~observed))
    np.testing.assert_array_equal(from_array, observed)
    by_unseen = nongauss.analyse_map(with_holes, SETTINGS, ["atrous"], mask="unseen")
    by_array = nongauss.analyse_map(image, SETTINGS, ["atrous"], mask=observed)
    np.testing.assert_allclose(by_unseen["kurtosis"], by_array["kurtosis"])


@pytest.mark.parametrize(
    ("mask", "message"),
    [
        (np.ones((10, 10)), "expected the map's"),
        (np.full((256, 256), 0.5), "only 0 .masked. and 1"),
        (np.zeros((256, 256)), "observes no pixel"),
        (np.full((256, 256), np.nan), "only 0 .masked. and 1"),
        ("everything", "'unseen'"),
    ],
)
def test_bad_masks_are_refused_naming_the_problem(mask, message):
    with pytest.raises(ValueError, match=message):
        nongauss.analyse_map(_field(), SETTINGS, mask=mask)


def test_check_mask_takes_booleans_and_integers():
    assert check_mask(np.array([[True, False]]), (1, 2)).tolist() == [[True, False]]
    assert check_mask(np.array([[1, 0]], dtype=np.uint8), (1, 2)).tolist() == [[True, False]]


def test_the_study_mask_is_fixed_by_the_root_seed():
    config = {"mask": {"enabled": True}, "map": {"n_pixels": 256}}
    first = study_mask(settings_from_config(config))
    assert np.array_equal(first, study_mask(settings_from_config(config)))
    other = study_mask(settings_from_config({**config, "root_seed": 7}))
    assert not np.array_equal(first, other)
    assert study_mask(settings_from_config({"map": {"n_pixels": 256}})) is None


def test_check_mask_names_the_wrong_dtype_and_the_first_wrong_values():
    with pytest.raises(ValueError, match=r"^mask has shape \(2,\), expected the map's \(1, 2\)"):
        check_mask(np.ones(2), (1, 2))
    for bad in (np.array([["0", "1"]]), np.array([[1 + 0j, 0j]])):
        with pytest.raises(ValueError, match=f"^mask must hold 0 and 1, got dtype {bad.dtype}$"):
            check_mask(bad, (1, 2))
    # the first three values that are neither 0 nor 1, in increasing order
    found = r"only 0 \(masked\) and 1 \(observed\), found -1, 0.3, 2$"
    with pytest.raises(ValueError, match=found):
        check_mask(np.array([[0, 1, 2, 0.3], [-1, 5, 1, 0]]), (2, 4))


def _jacobi_reference(image, observed, sweeps):
    """The diffusion fill by hand: each masked pixel replaced by the mean of its four
    neighbours, mirrored at the edges (pixel -1 is pixel 1, pixel n is n - 2)."""
    filled = np.where(observed, image, image[observed].mean())
    padded_rows = np.r_[1, np.arange(image.shape[0]), image.shape[0] - 2]
    padded_cols = np.r_[1, np.arange(image.shape[1]), image.shape[1] - 2]
    for _ in range(sweeps):
        padded = filled[np.ix_(padded_rows, padded_cols)]
        vertical = padded[:-2, 1:-1] + padded[2:, 1:-1]
        average = 0.25 * (vertical + padded[1:-1, :-2] + padded[1:-1, 2:])
        filled = np.where(observed, image, average)
    return filled


def test_the_diffusion_fill_is_jacobis_mirrored_at_every_edge():
    image = np.random.default_rng(3).standard_normal((9, 12))
    observed = np.ones(image.shape, dtype=bool)
    # single pixels at the four edges, the corners and inside, and a hole of 3 × 3
    for row, col in [(0, 5), (8, 6), (4, 0), (3, 11), (0, 0), (8, 11), (0, 11), (2, 6)]:
        observed[row, col] = False
    observed[4:7, 3:6] = False
    for sweeps in (1, 7):
        expected = _jacobi_reference(image, observed, sweeps)
        np.testing.assert_allclose(fill_masked(image, observed, iterations=sweeps), expected)
    # 200 sweeps by default; a fill is float64 even of an integer map, its mean exact
    default = fill_masked(image, observed)
    assert np.array_equal(default, fill_masked(image, observed, iterations=200))
    assert not np.array_equal(default, fill_masked(image, observed, iterations=201))
    integers = np.arange(4).reshape(2, 2)
    filled = fill_masked(integers, np.array([[True, True], [True, False]]), "mean")
    assert filled.dtype == np.float64 and filled[1, 1] == 1.0
    expected_methods = r"^fill method 'median': expected one of \['diffusion', 'mean'\]$"
    with pytest.raises(ValueError, match=expected_methods):
        fill_masked(image, observed, "median")


def _discs_by_brute_force(shape, centres, radii):
    rows, cols = np.mgrid[: shape[0], : shape[1]] + 0.5  # pixel centres
    holes = np.zeros(shape, dtype=bool)
    for (c0, c1), radius in zip(centres, radii, strict=True):
        holes |= np.hypot(rows - c0, cols - c1) <= radius
    return holes


@pytest.mark.parametrize("n_discs", [0, 1, 40])
def test_disc_holes_are_the_pixels_whose_centre_lies_within_a_radius(n_discs):
    rng = np.random.default_rng(n_discs)
    shape = (23, 37)  # not square: rows and columns are not interchangeable
    # centres beyond every edge too: the discs are clipped, not wrapped
    centres = rng.uniform((-3, -3), (26, 40), (n_discs, 2))
    radii = rng.uniform(0.5, 6.5, n_discs)
    holes = disc_holes(shape, centres, radii)
    np.testing.assert_array_equal(holes, _discs_by_brute_force(shape, centres, radii))
    # a pixel centre exactly one radius away is inside (≤)
    on_the_rim = disc_holes(shape, np.array([[5.5, 5.5]]), np.array([1.0]))
    assert on_the_rim[6, 5] and on_the_rim[4, 5] and on_the_rim[5, 6] and not on_the_rim[6, 6]
    # a disc centred on the first row and column reaches pixel (0, 0)
    assert disc_holes(shape, np.array([[0.2, 0.2]]), np.array([1.0]))[0, 0]


def test_point_source_mask_defaults_are_200_holes_and_no_edge():
    shape = (64, 64)
    default = point_source_mask(shape, np.random.default_rng(4))
    explicit = point_source_mask(shape, np.random.default_rng(4), 200, (2.0, 6.7), 0)
    assert np.array_equal(default, explicit) and default[:, -1].any()
    more = point_source_mask(shape, np.random.default_rng(4), 201, (2.0, 6.7), 0)
    assert not np.array_equal(default, more)


def test_observed_pixels_combines_every_source_of_a_mask():
    image = _field(side=8)
    array_mask = np.ones((8, 8), dtype=bool)
    array_mask[0, 0] = False
    masked = np.ma.masked_array(image, mask=np.zeros((8, 8), dtype=bool))
    masked.mask[1, 1] = True
    _, observed = observed_pixels(masked, array_mask)  # both taken away
    assert not observed[0, 0] and not observed[1, 1] and observed.sum() == 62
    with_nan = masked.copy()
    with_nan.data[2, 2], with_nan.data[5, 5], with_nan.data[6, 6] = np.nan, np.inf, -np.inf
    _, observed = observed_pixels(with_nan, "unseen")
    assert not observed[[1, 2, 5, 6], [1, 2, 5, 6]].any() and observed.sum() == 60
    # an integer map is a map (no pixel of it can be UNSEEN)
    _, observed = observed_pixels(np.arange(16).reshape(4, 4), "unseen")
    assert observed.all()
    # UNSEEN to 10⁻⁶ relative: a value 5·10⁻⁶ away is a (strange) observed value
    near = image.copy()
    near[3, 3], near[4, 4] = HEALPIX_UNSEEN * (1 + 5e-7), HEALPIX_UNSEEN * (1 + 5e-6)
    _, observed = observed_pixels(near, "unseen")
    assert not observed[3, 3] and observed[4, 4]


@pytest.mark.parametrize(
    ("image", "message"),
    [
        (np.array([["a", "b"], ["c", "d"]]), "^image must hold real numbers, got dtype <U1$"),
        (np.zeros(10), r"^image must be a 2-D array of the mask's shape, got \(10,\)$"),
        (np.full((4, 4), np.nan), "^the mask observes no pixel of the map$"),
    ],
)
def test_observed_pixels_refuses_what_it_cannot_mask(image, message):
    with pytest.raises(ValueError, match=message):
        observed_pixels(image, "unseen")


def test_the_study_mask_is_the_configs_holes_and_edge_in_pixels():
    from nongauss.seeds import generator

    # one hole of 3′-6′ (2-4 pixels of 1.5′) where the study's mask stream draws it
    # (its centre, then its radius), and a survey edge of 15′ (10 columns)
    config = {
        "map": {"n_pixels": 256},
        "mask": {"enabled": True, "holes": 1, "radius_arcmin": [3.0, 6.0], "edge_arcmin": 15.0},
    }
    settings = settings_from_config(config)
    stream = generator(settings.root_seed, "mask", 0)
    centre = stream.uniform(0, 1, (1, 2)) * 256
    radius = stream.uniform(2.0, 4.0, 1)
    expected = ~_discs_by_brute_force((256, 256), centre, radius)
    expected[:, -10:] = False
    np.testing.assert_array_equal(study_mask(settings), expected)
    assert 0 < (~expected[:, :-10]).sum() <= np.pi * 4.5**2


@pytest.mark.slow
def test_a_masked_gaussian_sky_shows_no_non_gaussianity_but_a_zero_filled_one_does():
    """The issue's known answer: a Gaussian CMB map with ~200 holes of 3'-10' and a
    survey edge (9 % of the pixels) has |𝒦| < 3 in every band against 20 twins through
    the same mask; zero-filled and analysed as if observed, the holes' edges are a
    false detection of 𝒦 ≫ 3."""
    from nongauss import simulate

    cmb = simulate("cmb", 0)
    observed = point_source_mask((500, 500), np.random.default_rng(5), 200, (2.0, 6.7), 20)
    table, _ = analyse_against_twins(cmb, 20, np.random.default_rng(1), mask=observed)
    valid = table["normalised_kurtosis"].dropna()
    assert len(valid) >= 25  # the fine and middle scales of every transform survive
    assert np.abs(valid).max() < 3.0, table.loc[valid.abs().idxmax()]
    zero_filled = np.where(observed, cmb, 0.0)
    naive, _ = analyse_against_twins(zero_filled, 20, np.random.default_rng(1))
    assert np.nanmax(naive["normalised_kurtosis"]) > 30
