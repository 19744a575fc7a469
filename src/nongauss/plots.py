"""The study's figures (matplotlib, Agg backend, PNG)."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import numpy as np

__all__ = ["plot_maps", "plot_spectra"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_maps(
    maps: Mapping[str, np.ndarray], pixel_arcmin: float, path: str | os.PathLike[str]
) -> None:
    """Maps side by side (two per row), each with its own μK colour bar, degree axes.

    The paper's Fig. 1: primary CMB, kinetic SZ, cosmic strings and the mixture D3.
    """
    plt = _pyplot()
    n_rows = (len(maps) + 1) // 2
    figure, axes = plt.subplots(n_rows, 2, figsize=(10, 4.6 * n_rows), squeeze=False)
    for axis, (title, image) in zip(axes.ravel(), maps.items(), strict=False):
        side_deg = np.array(image.shape) * pixel_arcmin / 60
        limit = np.percentile(np.abs(image), 99.5)
        shown = axis.imshow(
            image,
            origin="lower",
            extent=(0, side_deg[1], 0, side_deg[0]),
            cmap="RdBu_r",
            vmin=-limit,
            vmax=limit,
            interpolation="nearest",
        )
        axis.set_title(title)
        axis.set_xlabel("degrees")
        axis.set_ylabel("degrees")
        figure.colorbar(shown, ax=axis, label="ΔT [μK]", shrink=0.85)
    for axis in axes.ravel()[len(maps) :]:
        axis.set_visible(False)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_spectra(
    curves: Sequence[tuple[str, np.ndarray, np.ndarray, dict]],
    path: str | os.PathLike[str],
    title: str = "",
) -> None:
    """ℓ(ℓ+1)C_ℓ/2π curves on log axes; each curve is (label, ℓ, D_ℓ in μK², style)."""
    plt = _pyplot()
    figure, axis = plt.subplots(figsize=(7, 5))
    for label, ell, band_power, style in curves:
        keep = np.isfinite(band_power) & (band_power > 0)
        axis.loglog(ell[keep], band_power[keep], label=label, **style)
    axis.set_xlabel("multipole ℓ")
    axis.set_ylabel("ℓ(ℓ+1) C_ℓ / 2π  [μK²]")
    axis.set_title(title)
    axis.grid(True, which="both", alpha=0.3)
    axis.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
