"""analyse_map: every transform together, rectangular maps, Gaussian fields, bad input."""

import numpy as np
import pandas as pd
import pytest

import nongauss
from nongauss.transforms import BOUNDARY_MODES

EXPECTED_BANDS = {"owt": 15, "atrous": 5, "ridgelet16": 2, "ridgelet32": 3, "curvelet": 19}


def test_columns_and_band_list():
    table = nongauss.analyse_map(np.random.default_rng(0).standard_normal((256, 256)))
    assert list(table.columns) == [
        "transform",
        "band",
        "kurtosis",
        "skewness",
        "n_coefficients",
        "note",
    ]
    assert list(table["transform"].unique()) == list(EXPECTED_BANDS)
    assert table.groupby("transform", sort=False).size().to_dict() == EXPECTED_BANDS
    assert table["kurtosis"].dtype == np.float64


def test_every_transform_runs_on_a_rectangular_map():
    table = nongauss.analyse_map(np.random.default_rng(1).standard_normal((300, 240)))
    assert table.groupby("transform", sort=False).size().to_dict() == EXPECTED_BANDS
    assert np.all(np.isfinite(table["kurtosis"]))
    wide = nongauss.analyse_map(np.random.default_rng(1).standard_normal((240, 300)))
    assert wide["n_coefficients"].sum() == table["n_coefficients"].sum()


def test_an_empty_map_has_undefined_moments_not_an_error():
    # A KSZ map without any cluster: every band is constant, its moments undefined.
    table = nongauss.analyse_map(np.zeros((256, 256)))
    assert table.groupby("transform", sort=False).size().to_dict() == EXPECTED_BANDS
    assert table["kurtosis"].isna().all() and table["skewness"].isna().all()
    assert (table["n_coefficients"] > 0).all()


def test_a_200_pixel_axis_is_too_short_for_five_owt_levels():
    with pytest.raises(ValueError, match="too small for 5 OWT levels"):
        nongauss.analyse_map(np.zeros((300, 200)))
    # ... and with four levels the 300 x 200 map runs through every transform.
    table = nongauss.analyse_map(
        np.random.default_rng(2).standard_normal((300, 200)),
        {"map": {"n_pixels": 300}, "transforms": {"owt": {"n_scales": 4}}},
    )
    assert (table["transform"] == "owt").sum() == 12


@pytest.mark.parametrize("boundary", sorted(BOUNDARY_MODES))
def test_gaussian_field_wavelet_bands_have_zero_kurtosis(boundary):
    # Bands with at least 500 coefficients; the sample kurtosis of n values is biased
    # by -6/(n + 1), negligible here.
    settings = {"map": {"n_pixels": 256}, "boundary": boundary}
    tables = [
        nongauss.analyse_map(np.random.default_rng(10 + s).standard_normal((256, 256)), settings)
        for s in range(10)
    ]
    stacked = np.array([t["kurtosis"].to_numpy() for t in tables])
    first = tables[0]
    wavelet = first["transform"].isin(["owt", "atrous"]) & (first["n_coefficients"] >= 500)
    mean = stacked.mean(axis=0)[wavelet]
    error = stacked.std(axis=0, ddof=1)[wavelet] / np.sqrt(len(tables))
    assert np.all(np.abs(mean) < 4 * error + 0.01), first[wavelet].assign(mean=mean, error=error)


@pytest.mark.parametrize(
    ("image", "message"),
    [
        (np.zeros(500), "2-D"),
        (np.full((256, 256), np.nan), "NaN or infinite"),
        (np.array([["a"]]), "real numbers"),
    ],
)
def test_bad_maps_are_refused(image, message):
    with pytest.raises(ValueError, match=message):
        nongauss.analyse_map(image)


def test_a_map_against_its_twins_is_the_map_and_gaussian_twins():
    from nongauss import simulate

    config = {"map": {"n_pixels": 256}}
    image = simulate("cs", 0, config)
    table, _ = nongauss.analysis.analyse_against_twins(image, 3, np.random.default_rng(0), config)
    own = nongauss.analyse_map(image, config)
    pd.testing.assert_frame_equal(table[own.columns], own)
    curvelet = (table["transform"] == "curvelet") & (table["band"] == "1,1")
    assert table.loc[curvelet, "kurtosis"].item() > 0.5  # strings: edges
    assert abs(table.loc[curvelet, "twin_kurtosis_mean"].item()) < 0.3  # the MAD offset only


@pytest.mark.parametrize("curvelet_scales", [5, 4])
def test_shared_starlet_planes_give_the_bands_of_each_transform_alone(curvelet_scales):
    # run_transforms makes the starlet planes once for the a trous wavelet and the
    # curvelets when their n_scales agree (and not otherwise): the same bands as alone.
    from nongauss.analysis import run_transforms
    from nongauss.settings import settings_from_config
    from nongauss.transforms import atrous, curvelet

    settings = settings_from_config(
        {"map": {"n_pixels": 256}, "transforms": {"curvelet": {"n_scales": curvelet_scales}}}
    )
    image = np.random.default_rng(4).standard_normal((256, 256))
    bands = run_transforms(image, settings.transforms, settings.boundary, ["atrous", "curvelet"])
    alone = {
        "atrous": atrous(image, **settings.transforms["atrous"], boundary=settings.boundary),
        "curvelet": curvelet(image, **settings.transforms["curvelet"], boundary=settings.boundary),
    }
    for name, expected in alone.items():
        assert [band.label for band in bands[name]] == [band.label for band in expected]
        for band, reference in zip(bands[name], expected, strict=True):
            np.testing.assert_array_equal(band.coefficients, reference.coefficients)


def test_analyse_map_refuses_what_the_command_line_refuses():
    # One check for both: a masked array's mask was ignored and UNSEEN placeholders
    # analysed as temperatures by the library, while the command line refused them.
    # A masked array's mask is now used, as the command line's --mask.
    from nongauss.flatsky import HEALPIX_UNSEEN

    image = np.random.default_rng(2).standard_normal((256, 256))
    masked = np.ma.masked_array(image, mask=image > 2.5)
    by_mask = nongauss.analyse_map(image, transforms=["atrous"], mask=~masked.mask)
    by_array = nongauss.analyse_map(masked, transforms=["atrous"])
    np.testing.assert_array_equal(by_array["kurtosis"], by_mask["kurtosis"])
    assert (
        by_array["n_coefficients"]
        < nongauss.analyse_map(image, transforms=["atrous"])["n_coefficients"]
    ).all()
    holes = image.copy()
    holes[10:20, 10:20] = HEALPIX_UNSEEN
    with pytest.raises(ValueError, match="100 HEALPix UNSEEN pixels"):
        nongauss.analyse_map(holes)
