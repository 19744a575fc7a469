import numpy as np
import pandas as pd
import pytest

from nongauss.io import CorruptFileError, read_map, read_stats, write_map, write_stats


def test_map_round_trip_is_float32_with_provenance(tmp_path):
    image = np.random.default_rng(0).standard_normal((16, 12)) * 100
    write_map(tmp_path / "m.h5", image, {"root_seed": "7", "spawn_key": (1, 2)})
    back, attrs = read_map(tmp_path / "m.h5")
    assert np.array_equal(back, image.astype(np.float32).astype(np.float64))
    assert attrs["root_seed"] == "7"
    assert list(attrs["spawn_key"]) == [1, 2]
    assert attrs["units"] == "uK"


def test_same_data_same_bytes(tmp_path):
    image = np.arange(64.0).reshape(8, 8)
    write_map(tmp_path / "a.h5", image, {"root_seed": "1"})
    write_map(tmp_path / "b.h5", image, {"root_seed": "1"})
    assert (tmp_path / "a.h5").read_bytes() == (tmp_path / "b.h5").read_bytes()


def test_failed_write_leaves_no_file(tmp_path):
    with pytest.raises(ValueError):
        write_stats(tmp_path / "s.h5", pd.DataFrame({"kurtosis": [1.0]}), {})
    assert list(tmp_path.iterdir()) == []


def test_truncated_file_names_itself_and_the_remedy(tmp_path):
    frame = pd.DataFrame(
        {
            "dataset": ["cmb"],
            "alpha": [np.nan],
            "realisation": [0],
            "transform": ["atrous"],
            "band": ["1"],
            "kurtosis": [0.1],
            "skewness": [0.0],
            "n_coefficients": [100],
        }
    )
    path = tmp_path / "s.h5"
    write_stats(path, frame, {})
    pd.testing.assert_frame_equal(read_stats(path), frame)
    path.write_bytes(path.read_bytes()[:300])
    with pytest.raises(CorruptFileError, match=r"s\.h5.*regenerate it with: make it"):
        read_stats(path, remedy="make it")


def test_a_band_whose_mean_is_undefined_reads_back_as_nan(tmp_path):
    # Empty KSZ maps: the band's mean is left out of the file; the band must stay a row.
    from nongauss.io import STATS_COLUMNS, read_kurtosis_table, write_kurtosis_table
    from nongauss.stats.reduce import add_group_column, summarise

    per_map = add_group_column(
        pd.DataFrame(
            [
                ("ksz", np.nan, 0, "atrous", "1", 1.0, 0.5, 10),
                ("ksz", np.nan, 1, "atrous", "1", 3.0, 1.5, 10),
                ("ksz", np.nan, 0, "owt", "1,1", np.nan, np.nan, 10),
                ("ksz", np.nan, 1, "owt", "1,1", np.nan, np.nan, 10),
            ],
            columns=list(STATS_COLUMNS),
        )
    )
    write_kurtosis_table(tmp_path / "k.h5", summarise(per_map), per_map, {})
    table = read_kurtosis_table(tmp_path / "k.h5").set_index("transform")
    assert list(table.index) == ["atrous", "owt"]
    assert table.loc["atrous", "kurtosis_mean"] == 2.0
    assert np.isnan(table.loc["owt", "kurtosis_mean"])
    assert table.loc["owt", "n_realisations"] == 0
