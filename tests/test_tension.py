"""Gμ limits: thresholds, the combined statistic, Neyman limits (issue 33)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from nongauss.cli import main
from nongauss.settings import settings_from_config
from nongauss.tension import (
    crossing,
    fit_combined,
    look_elsewhere_level,
    neyman_upper_limit,
    threshold_with_interval,
)

SMALL = {
    "map": {"n_pixels": 128},
    "transforms": {"owt": {"n_scales": 3}, "curvelet": {"n_scales": 3}},
}


def test_a_crossing_is_interpolated_in_log_gmu_between_its_brackets():
    grid = [1e-8, 1e-7, 1e-6]
    # linear in log Gμ: 0 at 1e-8, 6 at 1e-6, so 3 is reached at 1e-7 exactly
    assert crossing(grid, [0.0, 3.0, 6.0], 3.0) == pytest.approx(1e-7)
    value = crossing(grid, [0.0, 2.0, 6.0], 3.0)
    assert 1e-7 < value < 1e-6
    # both brackets positive: straight in log-log, exact on a power law of Gμ
    assert value == pytest.approx(10 ** (-7 + math.log(1.5) / math.log(3)))
    power_law = [3 * (g / 1e-7) ** 4 for g in (1e-8, 3e-7)]
    assert crossing([1e-8, 3e-7], power_law, 3.0) == pytest.approx(1e-7)
    assert math.isnan(crossing(grid, [0.0, 1.0, 2.0], 3.0))
    assert crossing(grid, [4.0, 5.0, 6.0], 3.0) == 1e-8


def test_the_look_elsewhere_level_is_sidaks():
    assert look_elsewhere_level(1) == pytest.approx(3.0)
    level = look_elsewhere_level(44)
    # 44 independent bands each beyond it: the whole map's one-sided 3σ
    assert 1 - stats.norm.cdf(level) ** 44 == pytest.approx(stats.norm.sf(3.0), rel=1e-9)
    assert 4.0 < level < 4.4


def test_the_neyman_limit_covers_by_construction():
    """A Gaussian statistic of mean 10·Gμ/1e-6 and unit scatter: the 95 % limit of an
    observed t is where the mean is t + 1.645."""
    rng = np.random.default_rng(0)
    grid = np.geomspace(1e-8, 1e-6, 200)
    samples = rng.standard_normal((20_000, 1)) + 10 * grid / 1e-6
    limit = neyman_upper_limit(2.0, grid, samples)
    assert limit == pytest.approx((2.0 + 1.645) / 10 * 1e-6, rel=0.02)
    assert neyman_upper_limit(50.0, grid, samples) == math.inf


def test_the_combined_statistic_is_standardised_on_maps_it_was_not_trained_on():
    rng = np.random.default_rng(1)
    covariance = np.array([[1.0, 0.6, 0.0], [0.6, 1.0, 0.0], [0.0, 0.0, 2.0]])
    shift = np.array([0.5, -0.5, 0.2])

    def draw(n, signal=False):
        values = rng.multivariate_normal(np.zeros(3), covariance, n)
        return values + shift if signal else values

    statistic = fit_combined(draw(400), draw(400, True), draw(400), shrinkage=0.0)
    held_out = statistic(draw(20_000))
    # standardised on 400 maps: its mean known to 1/√400, its scatter to 1/√800
    assert held_out.mean() == pytest.approx(0.0, abs=3 / math.sqrt(400))
    assert held_out.std() == pytest.approx(1.0, rel=3 / math.sqrt(800))
    # the Fisher direction gains over any one variable: its separation is Δμᵀ Σ⁻¹ Δμ
    separation = statistic(draw(20_000, True)).mean()
    optimal = math.sqrt(shift @ np.linalg.solve(covariance, shift))
    assert separation == pytest.approx(optimal, rel=0.08)
    assert separation > max(abs(shift) / np.sqrt(np.diag(covariance)))


def test_a_bootstrap_interval_brackets_its_threshold():
    rng = np.random.default_rng(2)
    grid = np.geomspace(1e-8, 1e-6, 9)
    values = rng.standard_normal((40, 9)) + np.linspace(0, 6, 9)
    threshold, low, high = threshold_with_interval(grid, values)
    assert low <= threshold <= high
    above = np.flatnonzero(values.mean(axis=0) >= 3)[0]
    assert grid[above - 1] <= threshold <= grid[above]


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--instrument", "bicep"], "--instrument 'bicep': expected one of"),
        (["--sims", "5"], "--sims 5: fewer than 20"),
        (["--grid", "1e-6", "1e-8", "5"], "expected 0 < low < high"),
        (["--jobs", "0"], "--jobs must be >= 1"),
    ],
)
def test_bad_limit_options_are_refused_in_one_line(tmp_path, capsys, options, message):
    path = tmp_path / "map.npy"
    np.save(path, np.zeros((128, 128)))
    out = tmp_path / "limit.csv"
    assert main(["limit", str(path), *options, "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert message in error and error.count("\n") == 1
    assert not out.exists()


def test_nongauss_limit_states_its_significance_and_limit_last(tmp_path, capsys):
    from nongauss.skies import null_sky, simulate_null_map

    settings = settings_from_config(SMALL, check_map_size=False)
    path, config = tmp_path / "map.npy", tmp_path / "small.yaml"
    np.save(path, simulate_null_map(null_sky(settings, "so_lat", n_pixels=128), 90_000))
    import yaml

    config.write_text(yaml.safe_dump(SMALL))
    out = tmp_path / "limit.csv"
    command = ["limit", str(path), "--instrument", "so_lat", "--sims", "20", "--grid"]
    command += ["1e-7", "1e-5", "5", "--config", str(config), "--out", str(out)]
    assert main(command) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith(("no detection (", "detection ("))
    assert "Gμ < " in last or "no upper limit" in last
    table = pd.read_csv(out)
    assert list(table["g_mu"]) == pytest.approx([0, 1e-7, 10**-6.5, 1e-6, 10**-5.5, 1e-5])
    # the strings win at the top of the grid: a string-free map is excluded there
    assert table["mean_statistic"].iloc[-1] > 3


@pytest.fixture(scope="module")
def belt():
    """300 SO-like null maps of 128² with strings at a 9-point grid (plus 0): the
    calibration of the slow known answers below (~1 min on 2 cores)."""
    from nongauss.skies import null_sky
    from nongauss.tension import injection_kurtosis

    settings = settings_from_config(SMALL, check_map_size=False)
    null = null_sky(settings, "so_lat", n_pixels=128)
    grid = [0.0, *np.geomspace(1e-7, 1e-5, 9)]
    kurtosis = injection_kurtosis(null, range(300), grid, settings, jobs=2)
    return settings, null, grid, kurtosis


@pytest.mark.slow
def test_the_upper_limit_covers_an_injected_gmu_in_95_percent_of_maps(belt):
    """Maps with strings at the expected limit of a string-free sky: the 95 % Neyman
    limit from the belt lies at or above the injected Gμ in 95 % of 300 unseen maps
    (binomial error of 300 maps and of the belt's 150 calibration maps, 3σ)."""
    from nongauss.tension import _trained_statistic, injection_kurtosis

    settings, null, grid, kurtosis = belt
    train, calibrate = kurtosis[0::2], kurtosis[1::2]
    statistic = _trained_statistic(train, calibrate[:, 0], grid[1:])
    belt_t = statistic(calibrate)
    expected = np.median([neyman_upper_limit(t, grid[1:], belt_t[:, 1:]) for t in belt_t[:, 0]])
    assert grid[1] < expected < grid[-1]
    unseen = injection_kurtosis(null, range(200_000, 200_300), [expected], settings, jobs=2)
    # the belt at the injected Gμ itself: the grid with it added, by interpolation in log Gμ
    observed = statistic(unseen[:, 0])
    limits = np.array([neyman_upper_limit(t, grid[1:], belt_t[:, 1:]) for t in observed])
    coverage = np.mean(limits >= expected)
    error = math.sqrt(0.05 * 0.95 / 300 + 0.05 * 0.95 / 150)
    assert abs(coverage - 0.95) < 3 * error, coverage


@pytest.mark.slow
def test_the_combined_statistic_false_alarm_rate_is_nominal_on_1000_null_maps(belt):
    """Trained and standardised on the belt, the statistic of 1,000 unseen string-free
    maps (128², SO-like) exceeds 2σ and 3σ as often as a unit normal does."""
    from nongauss.tension import _trained_statistic, injection_kurtosis

    settings, null, grid, kurtosis = belt
    statistic = _trained_statistic(kurtosis[0::2], kurtosis[1::2, 0], grid[1:])
    unseen = injection_kurtosis(null, range(300_000, 301_000), [0.0], settings, jobs=2)
    t = statistic(unseen[:, 0])
    for level in (2.0, 3.0):
        nominal = stats.norm.sf(level)
        error = math.sqrt(nominal * (1 - nominal) / t.size)
        assert abs(np.mean(t > level) - nominal) < 3 * error + 1 / t.size, (
            level,
            np.mean(t > level),
        )


@pytest.mark.slow
def test_a_threshold_moves_less_than_its_interval_when_the_grid_is_refined():
    from nongauss.tension import limit_case

    settings = settings_from_config(SMALL, check_map_size=False)
    frames = limit_case(settings, "so_lat", True, 40, np.geomspace(1e-7, 1e-5, 17), jobs=2)
    row = frames["thresholds"].iloc[0]
    fine, coarse = row["patch_combined_fine"], row["patch_combined_coarse"]
    low, high = row["patch_combined_fine_low"], row["patch_combined_fine_high"]
    assert np.isfinite([fine, coarse, low, high]).all()
    assert abs(math.log(fine) - math.log(coarse)) < math.log(high) - math.log(low)
    curve = frames["curve"]
    above = int(np.flatnonzero(curve["patch_combined"].to_numpy() >= 3)[0])
    assert curve["g_mu"].iloc[above - 1] <= fine <= curve["g_mu"].iloc[above]
