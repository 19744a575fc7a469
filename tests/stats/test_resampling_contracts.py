"""Contracts of the statistics layer's resampling: pairing, keying, clusters, pairs of groups."""

import numpy as np
import pandas as pd
import pytest

from nongauss.io import STATS_COLUMNS
from nongauss.stats.reduce import (
    bootstrap_indices,
    normalised_kurtosis,
    replicate_scatter,
    study_tables,
)


def _mixture_rows(dataset, alpha, kurtosis):
    return [(dataset, alpha, i, "atrous", "1", float(k), 0.0, 100) for i, k in enumerate(kurtosis)]


def _frame(groups):
    rows = [
        row for dataset, alpha, values in groups for row in _mixture_rows(dataset, alpha, values)
    ]
    return pd.DataFrame(rows, columns=list(STATS_COLUMNS))


def test_a_map_is_resampled_with_its_own_twin():
    # A map's kurtosis follows its twin's (the same CMB): paired resampling sees only the
    # scatter of K − G, ≈ σ(K − G)/√n; pairing a map with another realisation's twin would
    # give the unpaired error, √2·σ_G/√n here, several times larger.
    rng = np.random.default_rng(0)
    n = 400
    twins = rng.normal(0.0, 1.0, n)
    maps = twins + 0.5 + rng.normal(0.0, 0.1, n)
    resamples = bootstrap_indices(n, 2000, np.random.default_rng(1))
    _, replicates = normalised_kurtosis(maps[:, None], twins[:, None], resamples)
    paired_error = replicate_scatter(replicates)[0]
    expected = np.std(maps - twins, ddof=1) / np.sqrt(n) / np.std(twins, ddof=1)
    unpaired = np.sqrt(2) / np.sqrt(n)
    # 𝒦's error also carries σ_G's own resampling: ~𝒦/√(2n) in quadrature.
    with_sigma = np.hypot(expected, 0.5 / np.sqrt(2 * n))
    assert paired_error == pytest.approx(with_sigma, rel=0.15)
    assert paired_error < unpaired / 2


def test_resamples_are_keyed_on_the_group():
    # Identical data in two groups (two α of one dataset) must get different resamples,
    # and the same group twice the same ones: the key is (dataset, α), nothing else.
    values = np.random.default_rng(3).normal(0, 1, 30)
    twins = np.random.default_rng(4).normal(0, 1, 30)
    frame = _frame(
        [("d2", 0.82, values + 1), ("g2", 0.82, twins), ("d2", 0.9, values + 1), ("g2", 0.9, twins)]
    )
    first, _ = study_tables(frame, root_seed=7, n_bootstrap=200)
    again, _ = study_tables(frame, root_seed=7, n_bootstrap=200)
    errors = first.set_index("group")["normalised_kurtosis_error"]
    assert errors["d2/alpha_0.82"] != errors["d2/alpha_0.9"]  # same data, other key
    values_again = again.set_index("group")["normalised_kurtosis_error"]
    assert errors["d2/alpha_0.82"] == values_again["d2/alpha_0.82"]
    assert first.set_index("group").loc["d2/alpha_0.82", "normalised_kurtosis"] == pytest.approx(
        first.set_index("group").loc["d2/alpha_0.9", "normalised_kurtosis"]
    )


def test_a_cluster_bootstrap_draws_whole_string_maps():
    clusters = np.arange(30) % 3
    resamples = bootstrap_indices(30, 500, np.random.default_rng(2), clusters)
    assert resamples.shape == (500, 30)
    drawn = clusters[resamples]
    # Each resample holds realisations of at most 3 drawn maps; some hold only one or two.
    per_resample = np.array([np.unique(row).size for row in drawn])
    assert per_resample.max() <= 3 and (per_resample < 3).mean() > 0.5


def test_realisations_sharing_a_string_map_are_not_counted_as_independent():
    # Each string map sets its realisations' kurtosis (+3 offsets between maps), as the
    # paper's 3 maps for 100 realisations do: resampling realisations alone gives an error
    # ~√(k/n) too small; resampling maps as clusters gives the maps' scatter.
    n, k = 99, 3
    rng = np.random.default_rng(5)
    offsets = np.array([-3.0, 0.0, 3.0])
    twins = rng.normal(0, 1, n)
    maps = 1 + offsets[np.arange(n) % k] + rng.normal(0, 0.1, n)
    frame = _frame([("d2", 0.82, maps), ("g2", 0.82, twins)])
    naive, _ = study_tables(frame, root_seed=1, n_bootstrap=1000)
    clustered, _ = study_tables(frame, root_seed=1, n_bootstrap=1000, n_string_maps=k)
    naive_error = naive.set_index("group").loc["d2/alpha_0.82", "normalised_kurtosis_error"]
    cluster_error = clustered.set_index("group").loc["d2/alpha_0.82", "normalised_kurtosis_error"]
    # The maps' mean kurtosis has scatter 3/√3 ≈ 1.7 in units of σ_G ≈ 1.
    assert cluster_error > 1.0
    assert naive_error < 0.5


def test_d3_against_d2_is_compared_by_a_paired_bootstrap():
    # D3 = D2 + a small shift with the same realisations: their difference is known to
    # ~0.05, far better than either error in quadrature.
    n = 120
    rng = np.random.default_rng(6)
    twins = rng.normal(0, 1, n)
    d2 = 2 + rng.normal(0, 1, n)
    d3 = d2 + 0.3 + rng.normal(0, 0.05, n)
    frame = _frame([("d2", 0.82, d2), ("g2", 0.82, twins), ("d3", 0.82, d3), ("g3", 0.82, twins)])
    summary, _ = study_tables(frame, root_seed=2, n_bootstrap=1000, n_string_maps=3)
    rows = summary.set_index("group")
    paired = rows.loc["d3/alpha_0.82", "paired_d2_difference_error"]
    quadrature = np.hypot(
        rows.loc["d2/alpha_0.82", "normalised_kurtosis_error"],
        rows.loc["d3/alpha_0.82", "normalised_kurtosis_error"],
    )
    assert paired < quadrature / 4
    assert np.isnan(rows.loc["d2/alpha_0.82", "paired_d2_difference_error"])
