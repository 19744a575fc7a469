"""The reduction of the paper (§4.2) on hand-made per-map tables with known answers."""

import numpy as np
import pandas as pd
import pytest

from nongauss.io import STATS_COLUMNS
from nongauss.stats.reduce import (
    kurtosis_products,
    normalised_kurtosis,
    study_tables,
)

BANDS = [
    ("owt", "1,3"),
    ("atrous", "1"),
    ("atrous", "2"),
    ("ridgelet16", "1"),
    ("curvelet", "1,1"),
    ("curvelet", "2,1"),
]


def per_map_table(values: dict[str, np.ndarray], alpha: float = 0.82) -> pd.DataFrame:
    """Rows for each dataset: values[dataset] is (n_realisations, n_bands) of kurtosis."""
    rows = []
    for dataset, kurtosis in values.items():
        a = alpha if dataset in {"d2", "d3", "g2", "g3"} else np.nan
        for i, row in enumerate(kurtosis):
            for (transform, band), value in zip(BANDS, row, strict=True):
                rows.append((dataset, a, i, transform, band, value, 0.0, 100))
    return pd.DataFrame(rows, columns=list(STATS_COLUMNS))


def test_normalised_kurtosis_by_hand():
    twins = np.array([[0.0], [1.0], [2.0]])  # mean 1, sample std 1
    maps = np.array([[4.0], [5.0], [6.0]])  # mean 5
    value, _ = normalised_kurtosis(maps, twins)
    assert value == pytest.approx([4.0])


def test_bootstrap_error_shrinks_with_more_realisations():
    rng = np.random.default_rng(0)
    errors = []
    for n in (25, 400):
        maps = rng.normal(1.0, 1.0, (n, 1))
        twins = rng.normal(0.0, 1.0, (n, 1))
        resamples = rng.integers(0, n, (500, n))
        _, replicates = normalised_kurtosis(maps, twins, resamples)
        errors.append(replicates.std())
    # The error of a mean difference in units of sigma: about sqrt(2/n).
    assert errors[0] == pytest.approx(np.sqrt(2 / 25), rel=0.3)
    assert errors[1] == pytest.approx(np.sqrt(2 / 400), rel=0.3)


def test_products_pair_bands_of_the_same_scale():
    bands = pd.DataFrame(BANDS, columns=["transform", "band"])
    value = np.array([10.0, 2.0, 3.0, 5.0, 7.0, 11.0])
    products = kurtosis_products(bands, value).set_index(["product", "band_a", "band_b"])
    assert products.loc[("atrous_x_curvelet", "1", "1,1"), "value"] == 14.0
    assert products.loc[("atrous_x_curvelet", "2", "2,1"), "value"] == 33.0
    assert products.loc[("atrous_x_ridgelet16", "1", "1"), "value"] == 10.0
    assert products.loc[("owt_x_curvelet", "1,3", "1,1"), "value"] == 70.0
    assert ("atrous_x_curvelet", "1", "2,1") not in products.index  # different scales
    assert ("atrous_x_ridgelet16", "2", "1") not in products.index


def test_study_tables_known_means_scatters_and_normalised_values():
    n = 4
    base = np.arange(n, dtype=float)[:, None] * np.ones(len(BANDS))  # 0, 1, 2, 3: std 1.29
    values = {
        "cmb": base,
        "ksz": base * 2 + 10,
        "cs": base[:3] + 1,
        "d1": base + 3,
        "g1": base,
        "d2": base * 0 + 7,
        "g2": base,
        "d3": base + 1,
        "g3": base,
    }
    summary, products = study_tables(per_map_table(values), 1, 200)
    rows = summary.set_index(["group", "transform", "band"])
    sigma = np.std(np.arange(n), ddof=1)
    assert rows.loc[("ksz", "atrous", "1"), "kurtosis_mean"] == pytest.approx(13.0)
    assert rows.loc[("ksz", "atrous", "1"), "kurtosis_std"] == pytest.approx(2 * sigma)
    assert rows.loc[("d1", "owt", "1,3"), "normalised_kurtosis"] == pytest.approx(3 / sigma)
    assert rows.loc[("d2/alpha_0.82", "curvelet", "1,1"), "normalised_kurtosis"] == (
        pytest.approx((7 - 1.5) / sigma)
    )
    # Components against the Gaussian CMB set: K / sigma_K(CMB), as in Tables 1-3.
    assert rows.loc[("ksz", "atrous", "1"), "kurtosis_over_sigma_gaussian"] == (
        pytest.approx(13.0 / sigma)
    )
    assert np.isnan(rows.loc[("cmb", "atrous", "1"), "normalised_kurtosis"])  # no twins
    assert rows.loc[("cs", "atrous", "1"), "n_realisations"] == 3
    product = products.set_index(["group", "product", "band_a", "band_b"])
    expected = (3 / sigma) * (3 / sigma)
    assert product.loc[("d1", "atrous_x_curvelet", "1", "1,1"), "value"] == pytest.approx(expected)
    assert set(products["group"]) == {"d1", "d2/alpha_0.82", "d3/alpha_0.82"}
    assert np.all(np.isfinite(summary.loc[summary["group"] == "d1", "normalised_kurtosis_error"]))


def test_mismatched_twins_are_refused():
    with pytest.raises(ValueError, match="same realisations and bands"):
        normalised_kurtosis(np.zeros((3, 2)), np.zeros((4, 2)))


def test_a_groups_bootstrap_errors_do_not_depend_on_the_other_groups():
    # Adding an alpha to a finished study must not move the error bars of the alphas it
    # had: each group's resamples are keyed on the group (dataset, alpha), not drawn in
    # turn from one generator shared by every group of the table.
    random = np.random.default_rng(3)
    n = 12

    def sample(shift):
        return random.normal(shift, 1.0, (n, len(BANDS)))

    first = {"d1": sample(2), "g1": sample(0), "d3": sample(3), "g3": sample(0)}
    other_alpha = {"d2": sample(1), "g2": sample(0), "d3": sample(2), "g3": sample(0)}
    alone = per_map_table(first)
    together = pd.concat([per_map_table(other_alpha, alpha=0.5), alone], ignore_index=True)
    columns = ["group", "transform", "band", "normalised_kurtosis_error"]
    errors_alone = study_tables(alone, 7, 300)[0][columns].set_index(columns[:3])
    errors_together = study_tables(together, 7, 300)[0][columns].set_index(columns[:3])
    for group in ("d1", "d3/alpha_0.82"):
        assert errors_alone.loc[group].notna().all().all()
        pd.testing.assert_frame_equal(errors_together.loc[group], errors_alone.loc[group])
    # ...and the groups are resampled differently from one another.
    assert not np.array_equal(
        errors_together.loc["d3/alpha_0.5"].to_numpy(), errors_alone.loc["d3/alpha_0.82"].to_numpy()
    )
