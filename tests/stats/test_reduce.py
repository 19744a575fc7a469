import numpy as np
import pandas as pd
import pytest

from nongauss.io import STATS_COLUMNS
from nongauss.stats import summarise
from nongauss.stats.reduce import normalised_kurtosis


def _per_map(rows):
    return pd.DataFrame(rows, columns=list(STATS_COLUMNS))


def test_means_and_scatters_by_hand():
    frame = _per_map(
        [
            ("cmb", np.nan, 0, "atrous", "1", 1.0, 0.0, 10),
            ("cmb", np.nan, 1, "atrous", "1", 3.0, 2.0, 10),
            ("d2", 0.82, 0, "atrous", "1", 5.0, 1.0, 10),
            ("d2", 0.82, 1, "atrous", "1", 9.0, 1.0, 10),
            ("d2", 0.9, 0, "atrous", "1", 0.0, 1.0, 10),
            ("d2", 0.9, 1, "atrous", "1", 2.0, 1.0, 10),
        ]
    )
    summary = summarise(frame).set_index("group")
    assert list(summary.index) == ["cmb", "d2/alpha_0.82", "d2/alpha_0.9"]
    assert summary.loc["cmb", "kurtosis_mean"] == 2.0
    assert summary.loc["cmb", "kurtosis_std"] == pytest.approx(np.sqrt(2.0))
    assert summary.loc["d2/alpha_0.82", "kurtosis_mean"] == 7.0
    assert summary.loc["d2/alpha_0.82", "skewness_std"] == 0.0
    assert summary.loc["d2/alpha_0.9", "n_realisations"] == 2


def test_duplicate_realisations_are_refused():
    row = ("cmb", np.nan, 0, "atrous", "1", 1.0, 0.0, 10)
    with pytest.raises(ValueError, match="realisation 0 of cmb/atrous/1 appears more than once"):
        summarise(_per_map([row, row]))


def test_means_and_scatters_skip_the_realisations_where_the_moments_are_undefined():
    # Realisation 1's KSZ map had no cluster: its kurtosis is NaN, not a number to average.
    frame = _per_map(
        [
            ("ksz", np.nan, 0, "atrous", "1", 1.0, 0.5, 10),
            ("ksz", np.nan, 1, "atrous", "1", np.nan, np.nan, 10),
            ("ksz", np.nan, 2, "atrous", "1", 3.0, 1.5, 10),
            ("ksz", np.nan, 0, "owt", "1,1", np.nan, np.nan, 10),
            ("ksz", np.nan, 1, "owt", "1,1", np.nan, np.nan, 10),
        ]
    )
    summary = summarise(frame).set_index("transform")
    assert summary.loc["atrous", "kurtosis_mean"] == 2.0
    assert summary.loc["atrous", "kurtosis_std"] == pytest.approx(np.sqrt(2.0))
    assert summary.loc["atrous", "skewness_std"] == pytest.approx(np.sqrt(0.5))
    assert summary.loc["atrous", "n_realisations"] == 2
    assert np.isnan(summary.loc["owt", "kurtosis_mean"])
    assert np.isnan(summary.loc["owt", "kurtosis_std"])
    assert summary.loc["owt", "n_realisations"] == 0


def test_a_resample_repeating_one_realisation_gives_no_replicate():
    # The std of three equal values 0.1 is 1.7e-17, not 0: the replicate was 5e16 and
    # swamped the bootstrap error of small studies (the tiny config has 3 realisations).
    kurtosis = np.array([[1.0], [2.0], [3.0]])
    twins = np.array([[0.1], [0.2], [0.4]])
    resamples = np.array([[0, 0, 0], [0, 1, 2], [1, 1, 2]])
    value, replicates = normalised_kurtosis(kurtosis, twins, resamples)
    assert np.isnan(replicates[0, 0])
    assert replicates[1, 0] == pytest.approx(value[0])
    assert np.isfinite(replicates[2, 0])


def test_normalised_kurtosis_uses_the_realisations_where_map_and_twin_are_defined():
    # Realisation 1's map is empty (NaN): band 0 comes from realisations 0, 2, 3 alone;
    # band 1 has a single defined realisation, so no value.
    kurtosis = np.array([[1.0, 5.0], [np.nan, np.nan], [3.0, np.nan], [2.0, np.nan]])
    twins = np.array([[0.1, 0.2], [0.5, 0.3], [0.3, 0.1], [0.2, 0.4]])
    value, replicates = normalised_kurtosis(kurtosis, twins, np.array([[0, 2, 3, 0], [1, 1, 1, 0]]))
    defined = [0, 2, 3]
    expected = (kurtosis[defined, 0].mean() - twins[defined, 0].mean()) / twins[defined, 0].std(
        ddof=1
    )
    assert value[0] == pytest.approx(expected)
    assert np.isnan(value[1])
    assert np.isfinite(replicates[0, 0]) and np.isnan(replicates[1, 0])  # one distinct defined
    assert np.isnan(replicates[:, 1]).all()


def test_bootstrap_blocks_give_the_replicates_of_one_block(monkeypatch):
    # Resamples go a block at a time (memory bounded for any statistics.n_bootstrap):
    # the replicates must not depend on the block size, to the bit.
    import nongauss.stats.reduce as reduce

    rng = np.random.default_rng(11)
    kurtosis, twins = rng.normal(size=(30, 6)), rng.normal(size=(30, 6))
    resamples = rng.integers(0, 30, size=(2500, 30))
    monkeypatch.setattr(reduce, "_RESAMPLES_PER_BLOCK", 10_000)
    _, whole = normalised_kurtosis(kurtosis, twins, resamples)
    monkeypatch.setattr(reduce, "_RESAMPLES_PER_BLOCK", 7)
    _, blocks = normalised_kurtosis(kurtosis, twins, resamples)
    np.testing.assert_array_equal(blocks, whole)
