"""``analyse_against_twins`` on a user's map, masked or not, against the same reduction
computed by hand from its definition (paper §4.2): each band's excess kurtosis from
the transform's own coefficients (scipy's), each twin a phase-randomised copy of the
(filled) map through the same mask, 𝒦 = (K − mean of the twins)/their scatter (n − 1),
the products 𝒦_AT(j)·𝒦_CUR(j, r) of the same scale."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.stats

from nongauss.analysis import analyse_against_twins
from nongauss.masks import MaskRule, fill_masked, point_source_mask
from nongauss.settings import settings_from_config
from nongauss.sims.mixtures import gaussian_twin
from nongauss.transforms import atrous, curvelet

N_TWINS = 4
SETTINGS = settings_from_config({"map": {"n_pixels": 256}})


def _image() -> np.ndarray:
    """A Gaussian field with a few bright points: non-Gaussian, bands far from 𝒦 = 0."""
    rng = np.random.default_rng(31)
    image = rng.standard_normal((256, 256))
    image[rng.integers(20, 236, 12), rng.integers(20, 236, 12)] += 15.0
    return image


def _kurtosis_by_hand(image: np.ndarray, observed: np.ndarray | None) -> dict[str, float]:
    """{"atrous/j" or "curvelet/j,r": excess kurtosis of that band's coefficients}."""
    rule = None if observed is None else MaskRule(observed)
    options = SETTINGS.transforms
    bands = {
        "atrous": atrous(image, n_scales=options["atrous"]["n_scales"], mask=rule),
        "curvelet": curvelet(image, mask=rule),
    }
    return {
        f"{name}/{band.label}": float(
            scipy.stats.kurtosis(band.coefficients.astype(np.float64), axis=None)
        )
        for name, table in bands.items()
        for band in table
        if band.coefficients.size >= 100  # fewer: the reduction's NaN
    }


@pytest.mark.parametrize("masked", [False, True], ids=["whole map", "masked map"])
def test_the_user_map_reduction_is_its_definition(masked):
    image = _image()
    observed = None
    if masked:
        observed = point_source_mask(image.shape, np.random.default_rng(5), 25, (2.0, 5.0), 8)
    bands, products = analyse_against_twins(
        image, N_TWINS, np.random.default_rng(77), SETTINGS, ["atrous", "curvelet"], mask=observed
    )
    filled = image if observed is None else fill_masked(image, observed, SETTINGS.mask.fill)
    own = _kurtosis_by_hand(filled, observed)
    twins = [
        _kurtosis_by_hand(gaussian_twin(filled, generator), observed)
        for generator in np.random.default_rng(77).spawn(N_TWINS)
    ]
    table = bands.assign(key=bands["transform"] + "/" + bands["band"]).set_index("key")
    assert set(own) == set(table.index[table["kurtosis"].notna()])
    normalised = {}
    for key, kurtosis in own.items():
        values = np.array([twin[key] for twin in twins])
        mean = values.sum() / N_TWINS
        scatter = np.sqrt(((values - mean) ** 2).sum() / (N_TWINS - 1))
        normalised[key] = (kurtosis - mean) / scatter
        row = table.loc[key]
        # The curvelets' float32 coefficients round differently when the à trous planes
        # are shared (the analysis) or made again (here): K agrees to ~1e-7, a ten
        # thousandth of its scatter over twins (~0.008 for 4·10⁵ coefficients).
        assert row["kurtosis"] == pytest.approx(kurtosis, rel=1e-6, abs=1e-6), key
        assert row["twin_kurtosis_mean"] == pytest.approx(mean, rel=1e-6, abs=1e-6), key
        assert row["twin_kurtosis_std"] == pytest.approx(scatter, rel=1e-3), key
        assert row["normalised_kurtosis"] == pytest.approx(normalised[key], rel=1e-3, abs=1e-3)
    # The bright points: some band is far from its twins, else the test would be empty.
    assert max(abs(v) for v in normalised.values()) > 5
    checked = 0
    for product in products.itertuples():
        assert product.product == "atrous_x_curvelet"
        assert product.band_b.split(",")[0] == product.band_a  # the same scale j
        first, second = f"atrous/{product.band_a}", f"curvelet/{product.band_b}"
        if first in normalised and second in normalised:
            expected = normalised[first] * normalised[second]
            assert product.value == pytest.approx(expected, rel=1e-3, abs=1e-3)
            checked += 1
    expected_pairs = sum(
        1 for a in own if a.startswith("atrous/") for b in own if b.startswith(f"curvelet/{a[7:]},")
    )
    assert checked == expected_pairs > 0
