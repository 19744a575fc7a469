"""A null without strings: simulated realistic skies for a user's map (issue 32)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from nongauss import simulate
from nongauss.analysis import analyse_against_null, leave_one_out_normalised
from nongauss.cli import main
from nongauss.settings import settings_from_config
from nongauss.skies import NullSimulations, null_sky, simulate_null_map
from nongauss.verdict import null_reading


@pytest.fixture(scope="module")
def small_settings():
    return settings_from_config({"map": {"n_pixels": 256}})


def test_leave_one_out_is_each_map_against_the_others_by_hand():
    values = np.random.default_rng(0).standard_normal((7, 3))
    by_hand = np.empty_like(values)
    for j in range(7):
        others = np.delete(values, j, axis=0)
        by_hand[j] = (values[j] - others.mean(axis=0)) / others.std(axis=0, ddof=1)
    np.testing.assert_allclose(leave_one_out_normalised(values), by_hand, rtol=1e-10)


def test_given_null_maps_normalise_the_bands_by_their_mean_and_scatter(small_settings):
    rng = np.random.default_rng(3)
    image, *null = (rng.standard_normal((256, 256)) for _ in range(6))
    bands, products = analyse_against_null(image, null, small_settings, ["atrous"])
    from nongauss.analysis import analyse_map

    each = np.array([analyse_map(m, small_settings, ["atrous"])["kurtosis"] for m in null])
    np.testing.assert_allclose(bands["null_kurtosis_mean"], each.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(bands["null_kurtosis_std"], each.std(axis=0, ddof=1), rtol=1e-12)
    expected = (bands["kurtosis"] - each.mean(axis=0)) / each.std(axis=0, ddof=1)
    np.testing.assert_allclose(bands["null_normalised_kurtosis"], expected, rtol=1e-12)
    assert bands.attrs["n_null"] == 5 and len(bands.attrs["null_largest"]) == 5
    assert list(products.columns) == ["product", "band_a", "band_b", "value"]


def test_null_maps_are_keyed_on_their_index_and_are_none_of_the_studys(small_settings):
    null = null_sky(small_settings, "so_lat")
    first = simulate_null_map(null, 3)
    np.testing.assert_array_equal(first, simulate_null_map(null, 3))
    assert not np.allclose(first, simulate_null_map(null, 4))
    study_cmb = simulate("cmb", 3, {"map": {"n_pixels": 256}, "cmb": {"lensed": True}})
    assert abs(np.corrcoef(first.ravel(), study_cmb.ravel())[0, 1]) < 0.1


def test_the_null_holds_what_it_says(small_settings):
    described = null_sky(small_settings, "so_lat").describe()
    assert described.startswith("lensed CMB + KSZ + sources below 4.7 mJy + Simons")
    assert "10 μK·arcmin" in described
    noiseless = null_sky(small_settings).describe()
    assert noiseless == "lensed CMB + KSZ + no beam nor noise"
    # the instrument's noise is in the null's maps: white level 10 μK·arcmin at 1.5′
    null = null_sky(small_settings, "so_lat")
    sky = null_sky(small_settings, None)
    difference = simulate_null_map(null, 0) - simulate_null_map(sky, 0)
    high = np.fft.rfft2(difference)[100:128, 100:129]  # ℓ ≈ 5,500-7,000: noise-dominated
    assert np.sqrt(np.mean(np.abs(high) ** 2) / 256**2) == pytest.approx(10 / 1.5, rel=0.25)


def test_a_null_of_another_geometry_is_refused(small_settings):
    null = NullSimulations(null_sky(small_settings, n_pixels=128), 3)
    with pytest.raises(ValueError, match=r"128² pixels, the image \(256, 256\)"):
        analyse_against_null(np.zeros((256, 256)), null, small_settings)
    with pytest.raises(ValueError, match="at least 3 maps"):
        NullSimulations(null_sky(small_settings), 2)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--null", "sims", "--instrument", "bicep"], "--instrument 'bicep': expected one of"),
        (["--null", "sims", "--sims", "10"], "--sims 10: a null of fewer than 20"),
        (["--instrument", "so_lat"], "add --null sims"),
    ],
)
def test_bad_null_options_are_refused_in_one_line_before_work(tmp_path, capsys, options, message):
    path = tmp_path / "map.npy"
    np.save(path, np.zeros((256, 256)))
    out = tmp_path / "out.csv"
    assert main(["analyse", str(path), *options, "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert message in error and error.count("\n") == 1
    assert not out.exists()


def test_analyse_against_the_simulated_null_says_which_null(tmp_path, capsys, small_settings):
    null = null_sky(small_settings, "so_lat")
    path = tmp_path / "map.npy"
    np.save(path, simulate_null_map(null, 10_000))  # string-free, not among the null's
    out = tmp_path / "table.csv"
    command = ["analyse", str(path), "--null", "both", "--instrument", "so_lat"]
    options = ["--sims", "20", "--twins", "3", "--transforms", "atrous", "--out", str(out)]
    assert main([*command, *options]) == 0
    printed = capsys.readouterr().out
    assert "null: lensed CMB + KSZ + sources below 4.7 mJy + Simons Observatory" in printed
    assert "20 simulations" in printed and "under this null" in printed
    table = pd.read_csv(out)
    assert {"normalised_kurtosis", "null_normalised_kurtosis", "null_tail"} <= set(table)


@pytest.mark.slow
def test_the_realistic_null_is_calibrated_on_maps_it_has_not_seen(small_settings):
    """Fresh string-free SO-like maps read against a 60-map null: the share of bands
    beyond ±3 is the null's own (leave-one-out), and the share of maps beyond the
    map-level 5 % threshold over all 44 bands is 5 %, each within binomial error; the
    same maps against Gaussian twins exceed ±3 far more often (lensing, sources)."""
    null = NullSimulations(null_sky(small_settings, "so_lat"), 60)
    bands, _ = analyse_against_null(simulate_null_map(null.sky, 5000), null, small_settings, jobs=2)
    from nongauss.analysis import _kurtosis_of_ensemble

    fresh = list(range(20_000, 20_060))
    work = (null.sky, small_settings, None, None)
    kurtosis = _kurtosis_of_ensemble("null_kurtosis", fresh, work, 2, None, len(bands))
    normalised = (kurtosis - bands["null_kurtosis_mean"].to_numpy()) / bands[
        "null_kurtosis_std"
    ].to_numpy()
    valid = np.isfinite(normalised)
    beyond = np.abs(normalised[valid]) > 3
    own = float(np.mean(bands["null_tail"]))
    binomial = np.sqrt(max(own, 1 / valid.sum()) * (1 - own) / valid.sum())
    assert abs(beyond.mean() - own) < 3 * binomial + 0.002, (beyond.mean(), own)
    threshold = null_reading(bands).threshold
    largest = np.nanmax(np.abs(normalised), axis=1)
    rate = np.mean(largest > threshold)
    assert abs(rate - 0.05) < 3 * np.sqrt(0.05 * 0.95 / len(fresh)), rate
    # Gaussian twins of the same maps: the contaminants read as non-Gaussian
    from nongauss.analysis import analyse_against_twins

    flagged = 0
    for index in fresh[:10]:
        image = simulate_null_map(null.sky, index)
        twins, _ = analyse_against_twins(
            image, 10, np.random.default_rng(index), small_settings, jobs=2
        )
        flagged += int(np.sum(np.abs(twins["normalised_kurtosis"]) > 3))
    assert flagged / (10 * len(bands)) > 5 * own
