"""Limits on the string tension Gμ: strings injected into a realistic null, a combined
statistic over every band, measured thresholds and Neyman upper limits (docs/limits.md).

Beyond the paper, whose "limits" are mixing ratios of noiseless skies. Here the
strings are normalised by Gμ itself: string map k is simulated at
:data:`G_MU_SIMULATED` and scaled (the Kaiser-Stebbins maps are linear in Gμ), added
to null sky k (lensed CMB, KSZ, sources below the cut) *before* the instrument's beam,
and the same noise realisation is added at every Gμ (common random numbers: the curves
against Gμ are smooth). Each map gives the kurtosis of every band.

Statistics, per 500² patch (156 deg² at 1.5′):

- the **combined statistic** t: a Fisher linear discriminant of the kurtosis vector,
  w = (Σ + shrinkage)⁻¹(μ_strings − μ_null), trained on half of the simulations at the
  Gμ where the training set's best band first reaches 3σ, and standardised on the
  other half's null maps (its 3σ is a measured 3σ of the null);
- the **best single band**: z_b = (K_b − μ_b)/σ_b, whose threshold counts the look-
  elsewhere effect over the n bands (Šidák: one-sided p = Φ(−3) for the whole map).

A survey of A deg² holds A/156 independent patches; its combined statistic is the sum
of the patches' t over √N, so its mean significance is √N times a patch's.
"""

from __future__ import annotations

import copy
import io
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from importlib import resources
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from nongauss.analysis import _runner, _settings, band_columns
from nongauss.flatsky import check_map
from nongauss.markdown import markdown_table
from nongauss.masks import observed_pixels
from nongauss.registry import COMPONENTS, transform_instances
from nongauss.seeds import generator, stream_codes
from nongauss.settings import Settings, settings_from_config
from nongauss.sims.cmb import expected_pixel_variance
from nongauss.sims.instrument import observe_study
from nongauss.sims.noise import instrument_preset
from nongauss.sims.spectrum import compute_cmb_spectrum
from nongauss.skies import (
    MIN_NULL_SIMULATIONS,
    NullSky,
    null_noise_generator,
    null_sky,
    null_sky_map,
)

__all__ = [
    "CONFIDENCE",
    "DEFAULT_GRID",
    "G_MU_SIMULATED",
    "CombinedStatistic",
    "LimitResult",
    "PATCH_AREA_DEG2",
    "band_significance",
    "crossing",
    "fit_combined",
    "injection_kurtosis",
    "alpha_of",
    "limit_case",
    "limit_case_from_kurtosis",
    "literature_limits",
    "render_gmu_limits",
    "limit_gmu",
    "look_elsewhere_level",
    "neyman_upper_limit",
    "patch_area_deg2",
    "string_map",
    "string_share",
    "survey_patches",
    "threshold_with_interval",
]

#: The Gμ at which string maps are simulated, then scaled.
G_MU_SIMULATED = 1e-6
#: The Gμ grid of a limit: 10⁻⁸ … 10⁻⁶, four points a decade.
DEFAULT_GRID: tuple[float, ...] = tuple(float(g) for g in np.geomspace(1e-8, 1e-6, 9))
#: The confidence of an upper limit.
CONFIDENCE = 0.95
#: The area of the study's 500² patch of 1.5′ pixels.
PATCH_AREA_DEG2 = (500 * 1.5 / 60) ** 2
#: One-sided probability of 3σ.
THREE_SIGMA_P = float(stats.norm.sf(3.0))


def patch_area_deg2(settings: Settings) -> float:
    """The area of one map of ``settings``, deg²."""
    return (settings.map.n_pixels * settings.map.pixel_arcmin / 60) ** 2


def string_map(null: NullSky, index: int) -> np.ndarray:
    """String map ``index`` (μK) at Gμ = :data:`G_MU_SIMULATED`, as simulated (no
    normalisation), from the null stream: the strings injected into null map ``index``."""
    config = copy.deepcopy(null.settings.config)
    config["strings"] = {**config["strings"], "g_mu": G_MU_SIMULATED, "normalisation": "g_mu"}
    settings = settings_from_config(config, check_map_size=False, validate=False)
    rng = generator(settings.root_seed, "null", stream_codes()["cs"], index)
    return COMPONENTS["cs"].simulate(settings, rng, {})


def injected_kurtosis(index: int, work: tuple) -> list[list[float]]:
    """The kurtosis columns of null map ``index`` with strings at each Gμ of the grid:
    ``work`` = (null sky, analysis settings, transforms, observed pixels or None, grid)."""
    null, settings, transforms, observed, grid = work
    sky = null_sky_map(null, index)
    strings = string_map(null, index) if any(g > 0 for g in grid) else None
    columns = []
    for g_mu in grid:
        image = sky if g_mu == 0 else sky + (g_mu / G_MU_SIMULATED) * strings
        image = observe_study(image, null.settings, null_noise_generator(null, index))
        if observed is not None:
            image = np.where(observed, image, 0.0)
        columns.append(band_columns(image, settings, transforms, observed)["kurtosis"])
    return columns


def injection_kurtosis(
    null: NullSky,
    indices: Sequence[int],
    grid: Sequence[float],
    settings: Settings,
    transforms: Sequence[str] | None = None,
    observed: np.ndarray | None = None,
    jobs: int = 1,
    progress: Callable[[Iterable, int], Iterable] | None = None,
) -> np.ndarray:
    """(maps × grid × bands) kurtosis of null maps ``indices`` with strings injected at
    every Gμ of ``grid`` (0 included if wanted), over ``jobs`` processes: the same
    numbers for any ``jobs``."""
    grid = [float(g) for g in grid]
    work = (null, settings, transforms, observed, grid)
    items = [int(i) for i in indices]
    with _runner("nongauss.tension:injected_kurtosis", work, min(int(jobs), len(items))) as run:
        results: Iterable[list[list[float]]] = run(items)
        if progress is not None:
            results = progress(results, len(items))
        return np.array(list(results), dtype=np.float64)


def look_elsewhere_level(n_bands: int, sigma: float = 3.0) -> float:
    """The z a single band must reach for the map, over ``n_bands`` bands, to hold the
    one-sided false-alarm probability of ``sigma`` (Šidák; 4.2 for 44 bands at 3σ)."""
    p = stats.norm.sf(sigma)
    return float(stats.norm.isf(1 - (1 - p) ** (1 / max(n_bands, 1))))


def band_significance(kurtosis: np.ndarray, null_kurtosis: np.ndarray) -> np.ndarray:
    """z = (K − μ)/σ per band, μ and σ those of ``null_kurtosis`` (maps × bands)."""
    mean = np.nanmean(null_kurtosis, axis=0)
    scatter = np.nanstd(null_kurtosis, axis=0, ddof=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (kurtosis - mean) / scatter


@dataclass(frozen=True)
class CombinedStatistic:
    """t = (w·(K − μ) − offset)/scale over the bands ``valid``: a Fisher discriminant,
    standardised on null maps it was not trained on."""

    mean: np.ndarray
    weights: np.ndarray
    valid: np.ndarray
    offset: float
    scale: float

    def __call__(self, kurtosis: np.ndarray) -> np.ndarray:
        values = np.asarray(kurtosis, dtype=np.float64)[..., self.valid]
        raw = (values - self.mean) @ self.weights
        return (raw - self.offset) / self.scale


def fit_combined(
    null_train: np.ndarray,
    signal_train: np.ndarray,
    null_calibration: np.ndarray,
    shrinkage: float = 0.9,
) -> CombinedStatistic:
    """The Fisher discriminant of ``signal_train`` against ``null_train`` (maps × bands):
    w = Σ_λ⁻¹ Δμ, Σ_λ = (1 − λ)Σ + λ·diag Σ, standardised to zero mean and unit scatter
    on ``null_calibration``. ``shrinkage`` λ = 0.9: with tens of simulations for 44
    bands the off-diagonal covariance is mostly noise (on 30 training maps, λ = 0.9
    gave SO-like thresholds 10 % lower than λ = 0.5, and λ = 0 none at all)."""
    together = np.concatenate([null_train, signal_train, null_calibration])
    valid = np.all(np.isfinite(together), axis=0)
    valid &= np.nanstd(null_train, axis=0) > 0
    if not valid.any():
        raise ValueError("no band has a finite, varying kurtosis in every simulation")
    null, signal = null_train[:, valid], signal_train[:, valid]
    mean = null.mean(axis=0)
    covariance = np.atleast_2d(np.cov(null, rowvar=False))
    regular = (1 - shrinkage) * covariance + shrinkage * np.diag(np.diag(covariance))
    weights = np.linalg.solve(regular, signal.mean(axis=0) - mean)
    raw = (null_calibration[:, valid] - mean) @ weights
    scale = float(raw.std(ddof=1))
    if not scale > 0:
        raise ValueError("the combined statistic does not vary over the null: no limit")
    return CombinedStatistic(mean, weights, valid, float(raw.mean()), scale)


def crossing(grid: Sequence[float], values: Sequence[float], level: float) -> float:
    """The first Gμ where ``values`` (rising with Gμ) reach ``level``, interpolated
    between the grid points that bracket it: straight in log value against log Gμ when
    both values are positive (the significance rises as a power of Gμ: linear
    interpolation of a steep rise moved ACT-like thresholds by 15 % between a grid of
    three and of six points a decade), else linear in the value; NaN if never, and the
    first grid point if already there."""
    grid, values = np.asarray(grid, dtype=np.float64), np.asarray(values, dtype=np.float64)
    i = _first(values >= level)
    if i is None or i == 0:
        return math.nan if i is None else float(grid[0])
    low, high = values[i - 1], values[i]
    if low > 0 and level > 0:  # a power law in Gμ between them: straight in log-log
        fraction = (math.log(level) - math.log(low)) / (math.log(high) - math.log(low))
    else:
        fraction = (level - low) / (high - low)
    return _between_in_log(grid, i, fraction)


def _first(condition: np.ndarray) -> int | None:
    """The first index where ``condition`` holds, None if nowhere."""
    where = np.flatnonzero(condition)
    return int(where[0]) if where.size else None


def _between_in_log(grid: np.ndarray, i: int, fraction: float) -> float:
    """The Gμ ``fraction`` of the way from grid point i − 1 to i, in log Gμ."""
    return math.exp(math.log(grid[i - 1]) + fraction * (math.log(grid[i]) - math.log(grid[i - 1])))


def threshold_with_interval(
    grid: Sequence[float],
    values: np.ndarray,
    level: float = 3.0,
    scale: float = 1.0,
    n_bootstrap: int = 500,
    rng: np.random.Generator | None = None,
) -> tuple[float, float, float]:
    """(threshold, 16th, 84th percentile): where ``scale`` × the mean over maps of
    ``values`` (maps × grid) reaches ``level``, and its bootstrap interval over maps."""
    values = np.asarray(values, dtype=np.float64)
    threshold = crossing(grid, scale * np.nanmean(values, axis=0), level)
    rng = np.random.default_rng(0) if rng is None else rng
    draws = rng.integers(0, values.shape[0], (n_bootstrap, values.shape[0]))
    samples = np.array(
        [crossing(grid, scale * np.nanmean(values[d], axis=0), level) for d in draws]
    )
    finite = samples[np.isfinite(samples)]
    if finite.size < n_bootstrap / 2:
        return threshold, math.nan, math.nan
    return threshold, float(np.percentile(finite, 16)), float(np.percentile(finite, 84))


def neyman_upper_limit(
    observed: float, grid: Sequence[float], statistics: np.ndarray, confidence: float = CONFIDENCE
) -> float:
    """The smallest Gμ whose simulated statistic (maps × grid, rising with Gμ) falls at
    or below ``observed`` in at most 1 − ``confidence`` of the maps, interpolated in log
    Gμ: the Neyman upper limit; inf beyond the grid, the first point if already there."""
    below = np.mean(np.asarray(statistics) <= observed, axis=0)
    return _falling_crossing(np.asarray(grid, dtype=np.float64), below, 1 - confidence)


def _falling_crossing(grid: np.ndarray, fractions: np.ndarray, level: float) -> float:
    i = _first(fractions <= level)
    if i is None or i == 0:
        return math.inf if i is None else float(grid[0])
    high, low = fractions[i - 1], fractions[i]
    return _between_in_log(grid, i, (high - level) / (high - low))


@dataclass(frozen=True)
class LimitResult:
    """What :func:`limit_gmu` finds for one map."""

    #: The map's combined statistic, in σ of the null, and its one-sided p-value.
    significance: float
    p_value: float
    #: The 95 % upper limit on Gμ (inf: beyond the grid).
    upper_limit: float
    #: The expected limit of a string-free sky (median over the null's maps).
    expected_limit: float
    #: Where the mean combined statistic reaches 3σ in one patch like the map.
    threshold_3sigma: float
    null: str
    n_sims: int
    #: Per Gμ: mean combined statistic, its scatter, the share of maps at or below the
    #: map's value.
    table: pd.DataFrame

    def statement(self) -> str:
        """The result in words: "no detection (1.2σ); Gμ < 3.1e-07 at 95 %"."""
        limit = (
            f"Gμ < {self.upper_limit:.2g} at {CONFIDENCE:.0%}"
            if math.isfinite(self.upper_limit)
            else f"no upper limit within the grid (Gμ up to {self.table['g_mu'].max():.2g})"
        )
        limit = limit.replace("%", " %")
        if self.significance >= 3:
            return f"detection ({self.significance:.1f}σ, p = {self.p_value:.2g}); {limit}"
        return f"no detection ({self.significance:.1f}σ); {limit}"


def limit_gmu(
    image: Any,
    settings: Settings | dict | None = None,
    instrument: str | None = None,
    mask: Any = None,
    sims: int = 100,
    grid: Sequence[float] = DEFAULT_GRID,
    transforms: Sequence[str] | None = None,
    jobs: int = 1,
    progress: Callable[[Iterable, int], Iterable] | None = None,
    contaminants: bool = True,
) -> LimitResult:
    """The detection significance of strings in ``image`` and a 95 % upper limit on Gμ.

    ``sims`` null maps of the map's geometry (:func:`nongauss.skies.null_sky` with
    ``instrument``: lensed CMB, KSZ, sources below its cut, its beam and noise; none:
    a noiseless map at its own pixel size) go through the map's ``mask``, with strings
    injected at every Gμ of ``grid``. Even-numbered maps train the combined statistic,
    odd ones calibrate it and give the Neyman belt (module docstring).
    ``contaminants=False``: a null of the Gaussian unlensed CMB and noise alone.

    >>> import numpy as np
    >>> image = np.random.default_rng(0).standard_normal((128, 128))
    >>> result = limit_gmu(image, {"map": {"n_pixels": 128}}, sims=20,
    ...                    grid=[1e-7, 1e-6], transforms=["atrous"])
    >>> result.statement().split(";")[0].startswith(("no detection", "detection"))
    True
    """
    settings = _settings(settings)
    if sims < MIN_NULL_SIMULATIONS:
        raise ValueError(f"sims must be >= {MIN_NULL_SIMULATIONS}, got {sims}")
    grid = sorted(float(g) for g in grid)
    if not grid or grid[0] <= 0:
        raise ValueError(f"the Gμ grid must hold values > 0, got {grid}")
    image, observed = observed_pixels(image, mask)
    image = check_map(image)
    if image.shape[0] != image.shape[1]:
        raise ValueError(f"a limit needs a square map (the null skies are), got {image.shape}")
    null = null_sky(settings, instrument, n_pixels=image.shape[0], contaminants=contaminants)
    full_grid = [0.0, *grid]
    kurtosis = injection_kurtosis(
        null, range(sims), full_grid, settings, transforms, observed, jobs, progress
    )
    observed_kurtosis = np.asarray(
        band_columns(image, settings, transforms, observed)["kurtosis"], dtype=np.float64
    )
    train, calibrate = kurtosis[0::2], kurtosis[1::2]
    statistic = _trained_statistic(train, calibrate[:, 0], full_grid[1:])
    t_observed = float(statistic(observed_kurtosis))
    t_calibration = statistic(calibrate)  # maps × grid
    p_value = float((np.sum(t_calibration[:, 0] >= t_observed) + 1) / (len(calibrate) + 1))
    upper = neyman_upper_limit(t_observed, full_grid[1:], t_calibration[:, 1:])
    expected = float(
        np.median(
            [
                neyman_upper_limit(t, full_grid[1:], t_calibration[:, 1:])
                for t in t_calibration[:, 0]
            ]
        )
    )
    table = pd.DataFrame(
        {
            "g_mu": full_grid,
            "mean_statistic": t_calibration.mean(axis=0),
            "scatter_statistic": t_calibration.std(axis=0, ddof=1),
            "at_or_below_map": np.mean(t_calibration <= t_observed, axis=0),
        }
    )
    return LimitResult(
        t_observed,
        p_value,
        upper,
        expected,
        crossing(full_grid[1:], t_calibration[:, 1:].mean(axis=0), 3.0),
        null.describe(),
        sims,
        table,
    )


def _trained_statistic(
    train: np.ndarray, null_calibration: np.ndarray, grid: Sequence[float], scale: float = 1.0
) -> CombinedStatistic:
    """The combined statistic trained on ``train`` (maps × [0, grid…] × bands).

    A Fisher direction can be fitted at every Gμ of ``grid``: the response at low Gμ
    differs from that at high Gμ (there the strings first dilute the contaminants'
    kurtosis). The Gμ kept is the one whose direction gives the lowest threshold —
    ``scale`` × the mean significance reaching 3σ (``scale`` √N for a survey of N
    patches) — judged by two-fold cross-validation within ``train`` (fitted on one half,
    scored on the other), since at low Gμ a direction fitted to a handful of maps also
    fits their noise. The chosen direction is fitted on all of ``train`` and
    standardised on ``null_calibration``, maps it was not chosen on."""
    folds = (np.arange(train.shape[0]) % 2 == 0, np.arange(train.shape[0]) % 2 == 1)
    best, best_threshold = train.shape[1] - 1, math.inf
    for index in range(1, train.shape[1]):
        curves = []
        for fit_on, score_on in (folds, folds[::-1]):
            try:
                candidate = fit_combined(train[fit_on, 0], train[fit_on, index], train[score_on, 0])
            except (ValueError, np.linalg.LinAlgError):
                break
            curves.append(candidate(train[score_on, 1:]).mean(axis=0))
        if len(curves) < 2:
            continue
        threshold = crossing(grid, scale * np.mean(curves, axis=0), 3.0)
        if math.isfinite(threshold) and threshold < best_threshold:
            best, best_threshold = index, threshold
    return fit_combined(train[:, 0], train[:, best], null_calibration)


def survey_patches(settings: Settings, instrument: str | None) -> float:
    """Independent patches of the map's size in the instrument's survey (1: no
    instrument, a single patch)."""
    if instrument is None:
        return 1.0
    area = instrument_preset(instrument).area_deg2
    return max(area / patch_area_deg2(settings), 1.0)


def string_share(null: NullSky, indices: Sequence[int]) -> float:
    """The strings' pixel variance at Gμ = :data:`G_MU_SIMULATED` over the CMB's
    expected one: 1 − α = share·(Gμ/G_MU_SIMULATED)² for the paper's α."""
    settings = null.settings
    strings = np.mean([string_map(null, int(i)).var() for i in indices])
    spectrum = compute_cmb_spectrum(settings.cosmology)
    cmb = expected_pixel_variance(spectrum, settings.map.n_pixels, settings.map.pixel_arcmin)
    return float(strings / cmb)


def alpha_of(g_mu: float, share: float) -> float:
    """The paper's α of the strings of ``g_mu`` (1 − α: their share of the CMB's power)."""
    return 1.0 - share * (g_mu / G_MU_SIMULATED) ** 2 if math.isfinite(g_mu) else math.nan


def limit_case(
    settings: Settings,
    instrument: str | None,
    contaminants: bool,
    sims: int,
    grid: Sequence[float],
    jobs: int = 1,
    progress: Callable[[Iterable, int], Iterable] | None = None,
) -> dict[str, pd.DataFrame]:
    """One case of the limits study: ``sims`` null maps of ``instrument`` (with or without
    ``contaminants``) with strings at every Gμ of ``grid`` (dense: its every other point
    is the coarse grid, whose thresholds are kept beside to show the refinement's
    effect). Returns the tables "curve" (per Gμ: the combined statistic's and the best
    band's mean significance, per patch and for the survey), "thresholds" (one row) and
    "kurtosis" (every map's bands at every Gμ: the cached band statistics)."""
    null = null_sky(settings, instrument, contaminants=contaminants)
    grid = sorted(float(g) for g in grid)
    full = [0.0, *grid]
    kurtosis = injection_kurtosis(null, range(sims), full, settings, None, None, jobs, progress)
    share = string_share(null, range(min(sims, 10)))
    return limit_case_from_kurtosis(settings, instrument, contaminants, grid, kurtosis, share)


def limit_case_from_kurtosis(
    settings: Settings,
    instrument: str | None,
    contaminants: bool,
    grid: Sequence[float],
    kurtosis: np.ndarray,
    share: float,
) -> dict[str, pd.DataFrame]:
    """:func:`limit_case`'s tables from its cached band statistics: ``kurtosis`` (maps ×
    [0, grid…] × bands) and the strings' ``share`` of the CMB's variance at 10⁻⁶."""
    null = null_sky(settings, instrument, contaminants=contaminants)
    grid = sorted(float(g) for g in grid)
    full = [0.0, *grid]
    sims = kurtosis.shape[0]
    train, calibrate = kurtosis[0::2], kurtosis[1::2]
    patches = survey_patches(settings, instrument)
    # one statistic trained for a patch's threshold, one for the survey's (lower Gμ)
    trained = {
        name: _trained_statistic(train, calibrate[:, 0], grid, scale)
        for name, scale in (("patch", 1.0), ("survey", math.sqrt(patches)))
    }
    statistics = {name: value(calibrate) for name, value in trained.items()}  # maps × full
    z = band_significance(calibrate[:, 1:], calibrate[:, 0])  # maps × grid × bands
    n_bands = int(np.isfinite(z[0, 0]).sum())
    level = look_elsewhere_level(n_bands)
    band_mean = np.nanmean(z, axis=0)  # grid × bands
    labels = _band_labels(settings)

    def best_band_threshold(scale: float) -> tuple[float, str]:
        crossings = [crossing(grid, scale * band_mean[:, b], level) for b in range(z.shape[2])]
        finite = [(c, b) for b, c in enumerate(crossings) if math.isfinite(c)]
        if not finite:
            return math.nan, ""
        value, band = min(finite)
        return value, labels[band]

    rows = {}
    for name, scale in (("patch", 1.0), ("survey", math.sqrt(patches))):
        t = statistics[name][:, 1:]
        for which, values in (("fine", t), ("coarse", t[:, ::2])):
            points = grid if which == "fine" else grid[::2]
            value, low, high = threshold_with_interval(points, values, 3.0, scale)
            rows[f"{name}_combined_{which}"] = value
            rows[f"{name}_combined_{which}_low"] = low
            rows[f"{name}_combined_{which}_high"] = high
        rows[f"{name}_best_band"], rows[f"{name}_best_band_name"] = best_band_threshold(scale)
    # expected 95 % limits of a string-free sky: per patch by the Neyman belt of the
    # simulations, for the survey from its mean and scatter (√N·μ_t/σ_t reaches 1.645)
    patch_t = statistics["patch"]
    patch_limits = [neyman_upper_limit(value, grid, patch_t[:, 1:]) for value in patch_t[:, 0]]
    rows["patch_expected_limit"] = float(np.median(patch_limits))
    survey_t = statistics["survey"][:, 1:]
    survey_z = math.sqrt(patches) * survey_t.mean(axis=0) / survey_t.std(axis=0, ddof=1)
    rows["survey_expected_limit"] = crossing(grid, survey_z, stats.norm.isf(1 - CONFIDENCE))
    thresholds = pd.DataFrame(
        [
            {
                "instrument": instrument or "none",
                "contaminants": bool(contaminants),
                "null": null.describe(),
                "area_deg2": patches * patch_area_deg2(settings),
                "patches": patches,
                "sims": sims,
                "look_elsewhere_level": level,
                "string_share": share,
                **rows,
            }
        ]
    )
    for column in [
        c
        for c in thresholds.columns
        if c.endswith(("_combined_fine", "_best_band", "_expected_limit"))
    ]:
        thresholds[column.replace("_fine", "") + "_alpha"] = alpha_of(
            thresholds[column].iloc[0], share
        )
    curve = pd.DataFrame(
        {
            "g_mu": grid,
            "alpha": [alpha_of(g, share) for g in grid],
            "patch_combined": patch_t[:, 1:].mean(axis=0),
            "patch_combined_scatter": patch_t[:, 1:].std(axis=0, ddof=1),
            "survey_combined": math.sqrt(patches) * survey_t.mean(axis=0),
            "patch_best_band": np.nanmax(band_mean, axis=1),
        }
    )
    bands = [f"{label}" for label in labels]
    grid_index = np.repeat(np.arange(len(full))[None, :], sims, axis=0).ravel()
    raw = pd.DataFrame(kurtosis.reshape(sims * len(full), -1), columns=bands)
    raw.insert(0, "g_mu", np.asarray(full)[grid_index])
    raw.insert(0, "map", np.repeat(np.arange(sims), len(full)))
    return {"curve": curve, "thresholds": thresholds, "kurtosis": raw}


def _band_labels(settings: Settings) -> list[str]:
    instances = transform_instances(settings.transforms)
    return [f"{i.table_name} {band}" for i in instances for band in i.band_labels]


def literature_limits() -> pd.DataFrame:
    """The published Gμ limits and sensitivities that docs/limits.md and the limits
    table set beside ours (package data ``data/gmu_literature.csv``, cited there)."""
    text = resources.files("nongauss").joinpath("data/gmu_literature.csv").read_text()
    return pd.read_csv(io.StringIO(text), comment="#")


#: What each threshold column of the limits table is.
LIMIT_COLUMNS = {
    "patch_best_band": "3σ, best band, per patch",
    "patch_combined_fine": "3σ, combined, per patch",
    "survey_best_band": "3σ, best band, survey",
    "survey_combined_fine": "3σ, combined, survey",
    "survey_expected_limit": "95 % limit, survey",
}


def _shown_threshold(values: dict, name: str) -> str:
    value = values[name]
    if not math.isfinite(value):
        return "> grid"
    text = f"{value:.2g}"
    low, high = values.get(f"{name}_low"), values.get(f"{name}_high")
    if low is not None and math.isfinite(low) and math.isfinite(high):
        text += f" [{low:.2g}, {high:.2g}]"
    if name.endswith("best_band"):
        text += f" ({values[name + '_name']})"
    return text


def render_gmu_limits(thresholds: pd.DataFrame) -> str:
    """The limits table in Markdown: per instrument and contaminants, the smallest Gμ
    detected at 3σ per patch and for the survey (best band with its look-elsewhere
    effect, the combined statistic with its bootstrap interval), the expected 95 %
    limit of a string-free survey and the combined statistic's gain; then the
    literature."""
    header = ["instrument", "contaminants", "area (deg²)", *LIMIT_COLUMNS.values(), "gain"]
    rows = []
    for row in thresholds.itertuples(index=False):
        values = row._asdict()
        best, combined = values["survey_best_band"], values["survey_combined_fine"]
        gain = best / combined if math.isfinite(best) and math.isfinite(combined) else math.nan
        rows.append(
            [
                values["instrument"],
                "with" if values["contaminants"] else "without",
                f"{values['area_deg2']:,.0f}",
                *(_shown_threshold(values, name) for name in LIMIT_COLUMNS),
                "—" if not math.isfinite(gain) else f"{gain:.2g}×",
            ]
        )
    literature = literature_limits()
    published = [
        [
            r.reference,
            r.instrument,
            r.statistic,
            r.string_model,
            r.contaminants,
            f"{r.g_mu:.2g}",
            r.kind,
        ]
        for r in literature.itertuples(index=False)
    ]
    return "\n".join(
        [
            "# Gμ limits: measured thresholds per patch and per survey, beside the literature",
            "",
            "Strings (our Kaiser-Stebbins segments) injected into simulated string-free "
            "skies; a patch is one map of the study's geometry; a survey holds its "
            "instrument's area in independent patches. Gain: the best band's survey "
            "threshold over the combined statistic's. Intervals: 16-84 % bootstrap over "
            "the simulations (docs/limits.md).",
            "",
            *markdown_table(header, rows),
            "",
            "## Published",
            "",
            *markdown_table(
                ["reference", "instrument", "statistic", "strings", "contaminants", "Gμ", "kind"],
                published,
            ),
            "",
        ]
    )
