"""Reductions over realisations (paper §4.1-4.2): means and scatters per band."""

from __future__ import annotations

import numpy as np
import pandas as pd

from nongauss.datasets import group_path

__all__ = ["add_group_column", "summarise"]

_KEYS = ["group", "transform", "band"]


def add_group_column(per_map: pd.DataFrame) -> pd.DataFrame:
    """A copy of a per-map table with its HDF5 ``group`` (dataset, and α where it matters)."""
    frame = per_map.copy()
    frame["group"] = [
        group_path(dataset, None if np.isnan(alpha) else alpha)
        for dataset, alpha in zip(frame["dataset"], frame["alpha"], strict=True)
    ]
    return frame


def summarise(per_map: pd.DataFrame) -> pd.DataFrame:
    """Mean and standard deviation over realisations of kurtosis and skewness.

    One row per (group, transform, band), in the order they first appear.
    The scatter is the sample standard deviation (ddof = 1), as the spread of
    one realisation's value; the standard error of the mean is it / sqrt(n).
    Duplicated realisations are an error, not silently averaged.
    """
    frame = per_map if "group" in per_map else add_group_column(per_map)
    duplicated = frame.duplicated([*_KEYS, "realisation"])
    if duplicated.any():
        first = frame[duplicated].iloc[0]
        raise ValueError(
            f"realisation {first['realisation']} of {first['group']}/"
            f"{first['transform']}/{first['band']} appears more than once"
        )
    grouped = frame.groupby(_KEYS, sort=False)
    summary = grouped.agg(
        kurtosis_mean=("kurtosis", "mean"),
        kurtosis_std=(
            "kurtosis",
            lambda v: float(np.std(v, ddof=1)) if len(v) > 1 else np.nan,
        ),
        skewness_mean=("skewness", "mean"),
        skewness_std=(
            "skewness",
            lambda v: float(np.std(v, ddof=1)) if len(v) > 1 else np.nan,
        ),
        n_realisations=("kurtosis", "size"),
    )
    return summary.reset_index()
