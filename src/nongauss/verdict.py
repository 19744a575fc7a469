"""A reading of one map's bands against its twins: Gaussian or not, where, and of what kind.

The table of :func:`nongauss.analyse_against_twins` has a normalised kurtosis
𝒦 = (K − mean of the twins)/(scatter of the twins) per band. Two rules make it a
verdict, both stated in the reading:

- **Detection, the look-elsewhere effect counted.** Under the null (a Gaussian map of the
  map's spectrum) 𝒦 of one band, with N twins, is close to Student's t with N − 1
  degrees of freedom times √(1 + 1/N) (the twins' mean and scatter are estimates). A
  band is significant beyond the threshold whose two-sided probability is
  ``false_alarm`` / (the number of bands): the chance that a Gaussian map has any band
  beyond it is at most ``false_alarm`` (Bonferroni). With 44 bands and 20 twins at 5 %
  the threshold is |𝒦| = 3.9; with 10 twins 4.9, with 100 twins 3.4. Measured on
  Gaussian CMB maps the rate is higher (12 ± 5 %, docs/reading.md): a coarse band's
  kurtosis has a heavier tail than a normal law.
- **Strings or clusters.** In the study (paper §4.2, findings (e) and (f);
  docs/science.md) the directional transforms (the ridgelets and curvelets: registry
  ``product_role`` "directional") respond to the strings of D2 and D3 more than the
  wavelets (OWT, à trous) do (curvelet 𝒦 309 against OWT 79 in D2), and not at all to
  the clusters of D1 (curvelet 0.3 against OWT 93). So the map reads string-like when
  its largest significant 𝒦 is a directional band's, cluster-like when it is a
  wavelet's (compact sources; in an unlensed, noiseless sky also the empty finest
  scales of the CMB, docs/science.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from nongauss.registry import transform_of

__all__ = [
    "FALSE_ALARM",
    "NullReading",
    "Reading",
    "detection_threshold",
    "null_reading",
    "reading",
]

#: The family-wise false-alarm probability of the verdict: a Gaussian map reads
#: non-Gaussian at most this often.
FALSE_ALARM = 0.05


def detection_threshold(n_bands: int, n_twins: int, false_alarm: float = FALSE_ALARM) -> float:
    """The |𝒦| beyond which one of ``n_bands`` bands is significant at family-wise
    ``false_alarm`` with ``n_twins`` twins (module docstring).

    >>> round(detection_threshold(44, 20), 2)
    3.92
    """
    if n_twins < 2:
        raise ValueError(f"a normalised kurtosis needs at least 2 twins, got {n_twins}")
    if n_bands < 1:
        raise ValueError(f"n_bands must be >= 1, got {n_bands}")
    per_band = false_alarm / n_bands
    return float(math.sqrt(1.0 + 1.0 / n_twins) * stats.t.isf(per_band / 2.0, n_twins - 1))


@dataclass(frozen=True)
class Reading:
    """The verdict on one map: ``kind`` is "Gaussian", "string-like" or "cluster-like"."""

    kind: str
    threshold: float
    n_bands: int
    n_twins: int
    #: The significant bands (transform, band, normalised_kurtosis), largest |𝒦| first.
    significant: pd.DataFrame

    @property
    def gaussian(self) -> bool:
        return self.kind == "Gaussian"

    def lines(self) -> list[str]:
        """The reading in words, its thresholds stated."""
        rule = (
            f"|𝒦| > {self.threshold:.2g}: Bonferroni at {FALSE_ALARM:.0%} over "
            f"{self.n_bands} bands with {self.n_twins} twins, a normal null; Gaussian maps "
            "exceed it more often, docs/reading.md"
        )
        if self.gaussian:
            return [f"reading: Gaussian (no band with {rule})"]
        where = ", ".join(
            f"{r.transform} {r.band} ({r.normalised_kurtosis:.3g})"
            for r in self.significant.head(6).itertuples(index=False)
        )
        more = len(self.significant) - 6
        where += f" and {more} more" if more > 0 else ""
        why = (
            "a ridgelet or curvelet band leads, as the strings of D2/D3 do in the study "
            "(the clusters of D1 leave them at 0)"
            if self.kind == "string-like"
            else "a wavelet band leads, as the clusters of D1 do in the study (strings "
            "put the ridgelets and curvelets ahead)"
        )
        return [
            f"reading: non-Gaussian in {len(self.significant)} bands ({rule}): {where}",
            f"reading: {self.kind}: {why}",
        ]


def reading(
    bands: pd.DataFrame, n_twins: int | None = None, false_alarm: float = FALSE_ALARM
) -> Reading:
    """The verdict on the ``bands`` of :func:`nongauss.analyse_against_twins` (its number
    of twins from the table's ``attrs["n_twins"]`` unless given).

    >>> table = pd.DataFrame({"transform": ["owt", "curvelet"], "band": ["1,3", "1,1"],
    ...                       "normalised_kurtosis": [1.2, 9.0]})
    >>> reading(table, n_twins=20).kind
    'string-like'
    """
    if n_twins is None:
        if "n_twins" not in bands.attrs:
            raise ValueError("give n_twins: the table does not say how many twins it had")
        n_twins = int(bands.attrs["n_twins"])
    valid = bands[np.isfinite(bands["normalised_kurtosis"])]
    threshold = detection_threshold(max(len(valid), 1), n_twins, false_alarm)
    significant = valid[np.abs(valid["normalised_kurtosis"]) > threshold]
    significant = significant.iloc[np.argsort(-np.abs(significant["normalised_kurtosis"]))]
    significant = significant[["transform", "band", "normalised_kurtosis"]]
    if significant.empty:
        kind = "Gaussian"
    elif _directional(significant["transform"].iloc[0]):  # the largest |𝒦| leads
        kind = "string-like"
    else:
        kind = "cluster-like"
    return Reading(kind, threshold, len(valid), n_twins, significant.reset_index(drop=True))


def _directional(table_name: str) -> bool:
    try:
        return transform_of(table_name).product_role == "directional"
    except ValueError:  # a table of no registered transform
        return False


@dataclass(frozen=True)
class NullReading:
    """The verdict on one map against a simulated null (:func:`null_reading`)."""

    kind: str
    #: |𝒦| above which a band counts: the (1 − false_alarm) quantile of the null maps'
    #: largest |𝒦| over every band (the look-elsewhere effect, measured).
    threshold: float
    false_alarm: float
    n_bands: int
    n_null: int
    null: str
    significant: pd.DataFrame
    #: The map's largest |𝒦| and the share of null maps whose largest is larger.
    largest: float
    p_value: float

    def lines(self) -> list[str]:
        """The reading in words, its null and threshold stated."""
        rule = (
            f"|𝒦| > {self.threshold:.3g}: exceeded by {self.false_alarm:.0%} of the "
            f"{self.n_null} null maps over all {self.n_bands} bands"
        )
        head = f"null: {self.null}, {self.n_null} simulations"
        chance = f"largest |𝒦| {self.largest:.3g}, p = {self.p_value:.3g} under this null"
        if self.kind == "consistent with the null":
            return [head, f"reading: consistent with the null ({chance}; no band with {rule})"]
        where = ", ".join(
            f"{r.transform} {r.band} ({r.null_normalised_kurtosis:.3g})"
            for r in self.significant.head(6).itertuples(index=False)
        )
        return [
            head,
            f"reading: beyond the null in {len(self.significant)} bands ({rule}): {where}",
            f"reading: {self.kind} ({chance})",
        ]


def null_reading(bands: pd.DataFrame, false_alarm: float = FALSE_ALARM) -> NullReading:
    """The verdict on the ``bands`` of :func:`nongauss.analyse_against_null`: the bands
    whose |𝒦| exceeds what a fraction ``false_alarm`` of the null's own maps reach in
    their largest band; "string-like" when a ridgelet or curvelet band leads, else
    "cluster-like" (something the null lacks that wavelets see best), or "consistent
    with the null".

    >>> table = pd.DataFrame({"transform": ["owt", "curvelet"], "band": ["1,3", "1,1"],
    ...                       "null_normalised_kurtosis": [1.2, 9.0]})
    >>> table.attrs.update(null="a null", n_null=20, null_largest=[2.0, 3.0, 3.5, 2.5])
    >>> null_reading(table).kind
    'string-like'
    """
    largest_null = np.asarray(bands.attrs["null_largest"], dtype=np.float64)
    largest_null = largest_null[np.isfinite(largest_null)]
    threshold = float(np.quantile(largest_null, 1 - false_alarm))
    values = bands["null_normalised_kurtosis"]
    valid = bands[np.isfinite(values)]
    largest = float(np.abs(valid["null_normalised_kurtosis"]).max()) if len(valid) else 0.0
    p_value = float((np.sum(largest_null >= largest) + 1) / (largest_null.size + 1))
    significant = valid[np.abs(valid["null_normalised_kurtosis"]) > threshold]
    order = np.argsort(-np.abs(significant["null_normalised_kurtosis"].to_numpy()))
    significant = significant.iloc[order][["transform", "band", "null_normalised_kurtosis"]]
    if significant.empty:
        kind = "consistent with the null"
    elif _directional(significant["transform"].iloc[0]):
        kind = "string-like"
    else:
        kind = "cluster-like"
    return NullReading(
        kind,
        threshold,
        false_alarm,
        len(valid),
        int(bands.attrs["n_null"]),
        str(bands.attrs["null"]),
        significant.reset_index(drop=True),
        largest,
        p_value,
    )
