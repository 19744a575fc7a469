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
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from nongauss.analysis import _runner, _settings, band_columns
from nongauss.flatsky import check_map
from nongauss.masks import observed_pixels
from nongauss.registry import COMPONENTS
from nongauss.seeds import generator, stream_codes
from nongauss.settings import Settings, settings_from_config
from nongauss.sims.instrument import observe_study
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
    "limit_gmu",
    "look_elsewhere_level",
    "neyman_upper_limit",
    "patch_area_deg2",
    "string_map",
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
    shrinkage: float = 0.5,
) -> CombinedStatistic:
    """The Fisher discriminant of ``signal_train`` against ``null_train`` (maps × bands):
    w = Σ_λ⁻¹ Δμ, Σ_λ = (1 − λ)Σ + λ·diag Σ (``shrinkage`` λ: tens of simulations for
    44 bands), standardised to zero mean and unit scatter on ``null_calibration``."""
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
    linearly in log Gμ between the grid points that bracket it; NaN if never, and the
    first grid point if already there."""
    grid, values = np.asarray(grid, dtype=np.float64), np.asarray(values, dtype=np.float64)
    above = np.flatnonzero(values >= level)
    if above.size == 0:
        return math.nan
    i = int(above[0])
    if i == 0:
        return float(grid[0])
    low, high = values[i - 1], values[i]
    fraction = (level - low) / (high - low)
    log_g = math.log(grid[i - 1]) + fraction * (math.log(grid[i]) - math.log(grid[i - 1]))
    return math.exp(log_g)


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
    at_or_below = np.flatnonzero(fractions <= level)
    if at_or_below.size == 0:
        return math.inf
    i = int(at_or_below[0])
    if i == 0:
        return float(grid[0])
    high, low = fractions[i - 1], fractions[i]
    fraction = (high - level) / (high - low)
    return math.exp(math.log(grid[i - 1]) + fraction * (math.log(grid[i]) - math.log(grid[i - 1])))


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
) -> LimitResult:
    """The detection significance of strings in ``image`` and a 95 % upper limit on Gμ.

    ``sims`` null maps of the map's geometry (:func:`nongauss.skies.null_sky` with
    ``instrument``: lensed CMB, KSZ, sources below its cut, its beam and noise; none:
    a noiseless map at its own pixel size) go through the map's ``mask``, with strings
    injected at every Gμ of ``grid``. Even-numbered maps train the combined statistic,
    odd ones calibrate it and give the Neyman belt (module docstring).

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
    null = null_sky(settings, instrument, n_pixels=image.shape[0])
    full_grid = [0.0, *grid]
    kurtosis = injection_kurtosis(
        null, range(sims), full_grid, settings, transforms, observed, jobs, progress
    )
    observed_kurtosis = np.asarray(
        band_columns(image, settings, transforms, observed)["kurtosis"], dtype=np.float64
    )
    train, calibrate = kurtosis[0::2], kurtosis[1::2]
    statistic = _trained_statistic(train, calibrate[:, 0])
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


def _trained_statistic(train: np.ndarray, null_calibration: np.ndarray) -> CombinedStatistic:
    """The combined statistic trained on ``train`` (maps × [0, grid…] × bands) at the
    first Gμ where the training set's best band reaches 3σ (the last one if none)."""
    null_train = train[:, 0]
    z = band_significance(train[:, 1:], null_train)  # maps × grid × bands
    best = np.nanmax(np.nanmean(z, axis=0), axis=1)  # per Gμ
    reached = np.flatnonzero(best >= 3.0)
    at = int(reached[0]) if reached.size else train.shape[1] - 2
    return fit_combined(null_train, train[:, at + 1], null_calibration)
