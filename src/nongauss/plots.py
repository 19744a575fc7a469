"""The study's figures (matplotlib, Agg backend, PNG)."""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from nongauss.flatsky import band_average, mean_band_power, pixel_averaged_power
from nongauss.registry import TRANSFORMS, transform_of
from nongauss.sims.cmb import pixel_averaged_cmb_power
from nongauss.sims.ksz import map_solid_angle, one_halo_spectrum

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "plot_band_kurtosis",
    "plot_detection",
    "plot_gmu_limits",
    "plot_roc",
    "plot_single_map_rates",
    "plot_study_comparison",
    "plot_maps",
    "plot_normalised_kurtosis",
    "plot_products",
    "plot_spectra",
]


def _tex(text: str) -> str:
    """Plot-safe text: the script K of the paper as mathtext (fonts lack U+1D4A6)."""
    return text.replace("𝒦", r"$\mathcal{K}$")


#: Distinct colours (Okabe-Ito and tab10, colour-blind safe first) and markers: every
#: series of a panel gets its own pair, so no two series look alike.
_COLOURS = (
    "#000000",
    "#E69F00",
    "#56B4E9",
    "#009E73",
    "#D55E00",
    "#0072B2",
    "#CC79A7",
    "#F0E442",
    "#7f7f7f",
    "#8c564b",
    "#bcbd22",
    "#17becf",
    "#9467bd",
)
_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "*", "h", "<", ">", "p", "d")


def _style(index: int) -> dict[str, Any]:
    """Colour and marker of the ``index``-th series (unique for the first 169)."""
    colour = _COLOURS[index % len(_COLOURS)]
    marker = _MARKERS[(index + index // len(_COLOURS)) % len(_MARKERS)]
    return {"color": colour, "marker": marker}


def _fraction_axis(axis: Any, fractions: Iterable[float]) -> None:
    """The string-fraction axis: symlog (1 − α = 0 is the null) ticked at every value."""
    values = sorted({float(f) for f in fractions})
    axis.set_xscale("symlog", linthresh=0.01)
    # Labels turned: 0.05, 0.1 and 0.18 sit close together on a log axis.
    axis.set_xticks(values, [f"{v:g}" for v in values], rotation=45, fontsize=8)
    axis.set_xlim(-0.002, max(values) * 1.15 if values and max(values) > 0 else 1.0)
    axis.minorticks_off()
    axis.set_xlabel("string power fraction 1 − α")


def _headroom(axis: Any) -> None:
    """Room above and below every drawn point on a symlog axis (nothing clipped)."""
    values = []
    for line in axis.get_lines():
        values.extend(np.asarray(line.get_ydata(), dtype=float).ravel())
    for collection in axis.collections:  # error bars
        for segment in getattr(collection, "get_segments", lambda: [])():
            values.extend(np.asarray(segment)[:, 1])
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size:
        top, bottom = values.max(), values.min()
        axis.set_ylim(min(bottom * 2, -1.0) if bottom < 0 else -0.5, max(top * 2, 4.0))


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


#: What a band label means, written under every band figure.
BAND_LABELS = (
    "band: à trous and ridgelets j = scale (1 finest); OWT j,d = scale, direction (d = 1 "
    "horizontal, 2 vertical, 3 diagonal); curvelets j,r = block scale, ridgelet scale"
)


def _band_series(
    axis: Any,
    summary: pd.DataFrame,
    transform: str,
    groups: Mapping[str, str],
    value: str,
    error: str,
    first_style: int = 0,
) -> tuple[float, float]:
    """Each group's ``value`` per band of ``transform`` with ``error`` bars, side by side
    within a band; the (lowest, highest) reach of the bars."""
    top, bottom = 0.0, 0.0
    for offset, (label, group) in enumerate(groups.items()):
        rows = summary[(summary["group"] == group) & (summary["transform"] == transform)]
        if rows.empty or rows[value].isna().all():
            continue
        # Side by side within a band: the groups span 80 % of the band spacing.
        x = np.arange(len(rows)) + 0.8 / len(groups) * (offset - (len(groups) - 1) / 2)
        style = _style(first_style + offset)
        axis.errorbar(
            x,
            rows[value],
            yerr=rows[error],
            ls="none",
            ms=4,
            capsize=2,
            label=label,
            color=style["color"],
            marker=style["marker"],
        )
        axis.set_xticks(np.arange(len(rows)), rows["band"], fontsize=8)
        spread = rows[error].fillna(0)
        top = max(top, np.nanmax((rows[value] + spread).to_numpy(dtype=float)))
        bottom = min(bottom, np.nanmin((rows[value] - spread).to_numpy(dtype=float)))
    return bottom, top


def _twin_range(axis: Any, summary: pd.DataFrame, transform: str, twins: Sequence[str]) -> None:
    """The twins' K̄ ± σ_K, all of them, as one grey band behind the mixtures."""
    rows = summary[summary["group"].isin(twins) & (summary["transform"] == transform)]
    if rows.empty:
        return
    by_band = rows.groupby("band", sort=False)
    low = by_band.apply(lambda r: (r["kurtosis_mean"] - r["kurtosis_std"]).min())
    high = by_band.apply(lambda r: (r["kurtosis_mean"] + r["kurtosis_std"]).max())
    x = np.arange(len(low))
    axis.fill_between(
        x,
        low.to_numpy(float),
        high.to_numpy(float),
        color="0.85",
        step="mid",
        lw=0,
        label="Gaussian twins (K̄ ± σ_K)",
    )


def _finish_axis(axis: Any, bottom: float, top: float, ylabel: str, title: str) -> None:
    axis.axhline(0, color="k", lw=0.6)
    axis.set_yscale("symlog", linthresh=0.1)
    # Head room above the largest point and its error bar: nothing is clipped.
    axis.set_ylim(bottom * 3 if bottom < -0.1 else -0.3, max(top * 3, 1.0))
    axis.set_ylabel(_tex(ylabel), fontsize=10)
    axis.set_title(title, fontsize=10, loc="left")
    axis.grid(True, alpha=0.3)


def _save_with_legends(figure: Any, axes: Any, path: str | os.PathLike[str], title: str) -> None:
    for column in range(axes.shape[1]):  # above the panels: no point hidden under it
        axes[0, column].legend(
            fontsize=8, ncol=4, loc="lower right", bbox_to_anchor=(1.0, 1.1), frameon=False
        )
    figure.supxlabel(BAND_LABELS, fontsize=9)
    figure.suptitle(_tex(title), fontsize=12)
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    _pyplot().close(figure)


def _transform_rows(summary: pd.DataFrame, columns: int, width: float) -> tuple:
    """(the transforms of ``summary``, a figure, its axes): a row of panels each."""
    transforms = list(dict.fromkeys(summary["transform"]))
    figure, axes = _pyplot().subplots(
        len(transforms), columns, figsize=(width, 2.7 * len(transforms)), squeeze=False
    )
    return transforms, figure, axes


def plot_band_kurtosis(
    summary: pd.DataFrame,
    components: Mapping[str, str],
    mixtures: Mapping[str, str],
    twins: Sequence[str],
    path: str | os.PathLike[str],
) -> None:
    """Mean excess kurtosis K̄ per band with its scatter σ_K: a row per transform, the
    components ({title: group}) on the left, the mixtures on the right over the range
    of their Gaussian twins (``twins``: groups), so that no panel has more than three
    series."""
    transforms, figure, axes = _transform_rows(summary, 2, 16)
    for row, transform in enumerate(transforms):
        low, high = _band_series(
            axes[row, 0], summary, transform, components, "kurtosis_mean", "kurtosis_std"
        )
        _finish_axis(axes[row, 0], low, high, "K̄ ± σ_K", f"{transform}: components")
        _twin_range(axes[row, 1], summary, transform, twins)
        low, high = _band_series(
            axes[row, 1], summary, transform, mixtures, "kurtosis_mean", "kurtosis_std", 3
        )
        _finish_axis(axes[row, 1], low, high, "K̄ ± σ_K", f"{transform}: mixtures")
    title = "Mean excess kurtosis per band (error bars: scatter over realisations)"
    _save_with_legends(figure, axes, path, title)


def plot_normalised_kurtosis(
    summary: pd.DataFrame, groups: Mapping[str, str], path: str | os.PathLike[str]
) -> None:
    """Normalised kurtosis 𝒦 per band of the mixtures ({title: group}), with bootstrap
    errors: a panel per transform."""
    transforms, figure, axes = _transform_rows(summary, 1, 11)
    for row, transform in enumerate(transforms):
        low, high = _band_series(
            axes[row, 0],
            summary,
            transform,
            groups,
            "normalised_kurtosis",
            "normalised_kurtosis_error",
        )
        _finish_axis(axes[row, 0], low, high, "𝒦", transform)
    title = (
        r"Normalised kurtosis $\mathcal{K} = (\bar K_D - \bar K_G)/\sigma_{K,G}$ per band "
        "(bootstrap errors)"
    )
    _save_with_legends(figure, axes, path, title)


def plot_products(
    table: pd.DataFrame, columns: Sequence[str], path: str | os.PathLike[str]
) -> None:
    """Heat map of log10 |product| (rows: band pairs; columns: mixtures), values printed."""
    plt = _pyplot()
    values = table[list(columns)].to_numpy(dtype=float)
    shown = np.log10(np.clip(np.abs(values), 1e-3, None))
    figure, axis = plt.subplots(figsize=(9, 0.42 * len(table) + 2.0))
    image = axis.imshow(shown, aspect="auto", cmap="viridis", vmin=-3)
    axis.set_xticks(range(len(columns)), columns, fontsize=10)
    axis.set_yticks(
        range(len(table)),
        [_tex(p) + "  " + b for p, b in zip(table["product"], table["bands"], strict=True)],
        fontsize=10,
    )
    for (i, j), value in np.ndenumerate(values):
        axis.text(
            j,
            i,
            f"{value:.3g}",
            ha="center",
            va="center",
            fontsize=9,
            color="w" if shown[i, j] < shown.max() - 1.5 else "k",
        )
    colour_bar = figure.colorbar(image, ax=axis)
    colour_bar.set_label(_tex("log10 |𝒦_A · 𝒦_B| (dimensionless)"), fontsize=10)
    axis.set_xlabel("mixture", fontsize=10)
    axis.set_title("Products of normalised kurtosis (signed values printed)", fontsize=11)
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


#: A ROC curve of fewer held-out maps than this is drawn as a note instead.
MIN_ROC_MAPS = 5


def _note_figure(path: str | os.PathLike[str], title: str, note: str) -> None:
    """A figure that says why there is nothing to draw (a degenerate run)."""
    plt = _pyplot()
    figure, axis = plt.subplots(figsize=(7, 2.6))
    axis.axis("off")
    axis.set_title(title)
    axis.text(0.5, 0.5, note, ha="center", va="center", wrap=True, fontsize=11)
    figure.savefig(path, dpi=100)
    plt.close(figure)


def _noted_one_fraction(
    tables: Iterable[pd.DataFrame], path: str | os.PathLike[str], title: str, where: str = ""
) -> bool:
    """For a run of one string fraction, a note figure instead of a one-point curve."""
    fractions = {float(f) for t in tables for f in t["string_fraction"].dropna()}
    if len(fractions) != 1:
        return False
    note = (
        f"This run has one string fraction, 1 − α = {fractions.pop():.3g}{where}: a curve "
        "needs two or more α (config/sweep.yaml runs a sweep)."
    )
    _note_figure(path, title, note)
    return True


def plot_detection(curves: Mapping[str, pd.DataFrame], path: str | os.PathLike[str]) -> None:
    """Significance 𝒦/error of each estimator against the string power fraction 1 − α."""
    if _noted_one_fraction(curves.values(), path, "Detection against the string fraction"):
        return
    plt = _pyplot()
    # a row per family of estimators (the bands alone; the products of each first
    # factor): at most five series a panel
    families = list(dict.fromkeys(_family(e) for t in curves.values() for e in t["estimator"]))
    figure, axes = plt.subplots(
        len(families),
        len(curves),
        figsize=(6.5 * len(curves), 3.6 * len(families)),
        squeeze=False,
        sharex=True,
    )
    for column, (title, table) in enumerate(curves.items()):
        for row, family in enumerate(families):
            axis = axes[row, column]
            rows_of = table[table["estimator"].map(_family) == family]
            for index, ((estimator, band), rows) in enumerate(
                rows_of.groupby(["estimator", "band"], sort=False)
            ):
                axis.errorbar(
                    rows["string_fraction"],
                    rows["value"],
                    yerr=rows["error"],
                    ms=4,
                    capsize=2,
                    label=f"{estimator} ({band})",
                    **_style(index),
                )
            _fraction_axis(axis, table["string_fraction"])
            axis.set_yscale("symlog", linthresh=1)
            _headroom(axis)
            axis.set_ylabel(_tex("𝒦" if family == "bands" else "product of 𝒦"))
            axis.set_title(f"{title}: {family}", fontsize=10, loc="left")
            axis.grid(True, alpha=0.3)
            axis.legend(fontsize=7, loc="upper left")
    figure.suptitle("Detection against the string power fraction (bootstrap errors)")
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def _family(estimator: str) -> str:
    """ "bands" for a transform's best band, "<first factor> products" for a product."""
    first, product, _ = estimator.partition("_x_")
    return f"{first} products" if product else "bands"


def _held_out_maps(detection: np.ndarray) -> int:
    """The number of maps a ROC curve's detection rates are fractions of (its step)."""
    steps = np.diff(np.unique(np.asarray(detection, dtype=float)))
    steps = steps[steps > 1e-12]
    return int(round(1.0 / steps.min())) if steps.size else 1


def plot_roc(curves: Mapping[str, Mapping[str, tuple]], path: str | os.PathLike[str]) -> None:
    """ROC curves of the single-map test of each estimator, one panel per mixture; a
    note instead when the run holds out fewer than :data:`MIN_ROC_MAPS` maps."""
    held_out = min(
        (_held_out_maps(d) for estimators in curves.values() for _, d in estimators.values()),
        default=0,
    )
    if held_out < MIN_ROC_MAPS:
        note = (
            f"This run scores {held_out} held-out map(s) a mixture (the odd realisations): "
            f"a ROC curve needs {MIN_ROC_MAPS} or more; run more realisations."
        )
        _note_figure(path, "Single-map ROC curves", note)
        return
    plt = _pyplot()
    figure, axes = plt.subplots(1, len(curves), figsize=(5 * len(curves), 4.5), squeeze=False)
    for axis, (title, estimators) in zip(axes[0], curves.items(), strict=True):
        for index, (name, (false_alarm, detection)) in enumerate(estimators.items()):
            style = _style(index)
            axis.plot(
                false_alarm,
                detection,
                label=name,
                drawstyle="steps-post",
                color=style["color"],
                marker=style["marker"],
                markevery=0.1,
                ms=4,
            )
        axis.plot([0, 1], [0, 1], color="k", lw=0.6, ls=":")
        axis.set_xlabel("false-alarm rate (twins above threshold)")
        axis.set_ylabel("detection rate (maps above threshold)")
        axis.set_title(title)
        axis.legend(fontsize=7, loc="lower right")
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def plot_single_map_rates(
    rates: Mapping[str, pd.DataFrame], path: str | os.PathLike[str], false_alarm: str = "1pc"
) -> None:
    """Fraction of single maps detected at a fixed false-alarm rate against 1 − α."""
    title, where = "Single maps detected against the string fraction", " (its rates: detection.h5)"
    if _noted_one_fraction(rates.values(), path, title, where):
        return
    plt = _pyplot()
    figure, axes = plt.subplots(1, len(rates), figsize=(6.5 * len(rates), 5.5), squeeze=False)
    column = f"detected_at_{false_alarm}"
    level = float(false_alarm.removesuffix("pc")) / 100
    for axis, (title, table) in zip(axes[0], rates.items(), strict=True):
        for index, (estimator, rows) in enumerate(table.groupby("estimator", sort=False)):
            axis.plot(rows["string_fraction"], rows[column], ms=4, label=estimator, **_style(index))
        axis.axhline(level, color="k", lw=0.6, ls=":", label=f"false-alarm rate {level:g}")
        _fraction_axis(axis, table["string_fraction"])
        axis.set_ylim(-0.02, 1.02)
        axis.set_ylabel(f"maps detected at {100 * level:g} % false alarm")
        axis.set_title(f"{title}: one observed sky")
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=8, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


#: Beside every transform, the paper's string discriminant 𝒦_AT·𝒦_CUR is drawn in
#: :func:`plot_study_comparison`.
COMPARED_PRODUCTS: tuple[str, ...] = ("atrous_x_curvelet",)


def plot_study_comparison(
    studies: Mapping[str, Mapping[str, pd.DataFrame]], path: str | os.PathLike[str]
) -> None:
    """Significance of each estimator against 1 − α, one line per study (e.g. instrument).

    ``studies[label]`` are the frames of a study's detection table; rows of panels are
    D2 and D3, columns the transforms of the first study (in its order) and the
    products of :data:`COMPARED_PRODUCTS` present in it.
    """

    plt = _pyplot()
    first = next(iter(studies.values()))
    present = list(dict.fromkeys(first["curves/d2"]["estimator"]))

    def is_transform(name: str) -> bool:
        try:
            return transform_of(name).name in TRANSFORMS
        except ValueError:
            return False

    estimators = [e for e in present if is_transform(e)]
    estimators += [e for e in COMPARED_PRODUCTS if e in present]
    figure, axes = plt.subplots(
        2, len(estimators), figsize=(3.2 * len(estimators), 6.4), squeeze=False, sharex=True
    )
    for row, (mixture, title) in enumerate((("d2", "D2"), ("d3", "D3"))):
        for axis, estimator in zip(axes[row], estimators, strict=True):
            fractions = []
            for index, (label, frames) in enumerate(studies.items()):
                curves = frames[f"curves/{mixture}"]
                rows = curves[curves["estimator"] == estimator].sort_values("string_fraction")
                band = rows["band"].iloc[0] if len(rows) else "?"
                fractions += list(rows["string_fraction"])
                axis.plot(
                    rows["string_fraction"],
                    rows["significance"],
                    ms=4,
                    label=f"{label} ({band})",
                    **_style(index),
                )
            axis.axhline(3.0, color="k", lw=0.6, ls=":")
            _fraction_axis(axis, fractions)
            axis.set_yscale("symlog", linthresh=1)
            _headroom(axis)
            axis.set_title(f"{title}, {estimator}", fontsize=9)
            axis.grid(True, alpha=0.3)
            axis.legend(fontsize=7)
            if row == 0:
                axis.set_xlabel("")
        axes[row][0].set_ylabel(_tex("significance 𝒦 / error"))
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def component_spectra_figure(
    cmb_maps: Iterable[np.ndarray],
    ksz_maps: Iterable[np.ndarray],
    string_maps: Iterable[np.ndarray],
    spectrum: Any,
    cluster_model: Any,
    settings: Any,
    string_factor: float,
    alpha: float,
    path: str | os.PathLike[str],
) -> None:
    """The paper's Fig. 2: D_ℓ of the CMB, the KSZ and the α-weighted strings.

    Measured from the maps (means over realisations) and, for the CMB and the KSZ,
    the models they were drawn from, binned in the same bins on the same grid with the
    pixel window (CAMB's C_ℓ; the KSZ's one-halo Limber sum,
    :func:`nongauss.sims.ksz.one_halo_spectrum`): a model and its maps must agree.
    """

    n, pixel = settings.map.n_pixels, settings.map.pixel_arcmin
    nyquist = np.pi / np.radians(pixel / 60)
    edges = np.geomspace(60, nyquist, 31)

    def model(label: str, power: np.ndarray, colour: str) -> tuple:
        ell, cl, _ = band_average(power, pixel, edges)
        return label, ell, ell * (ell + 1) * cl / (2 * np.pi), {"color": colour, "lw": 1}

    def measured(label: str, maps: Iterable[np.ndarray], scale: float, style: dict) -> tuple:
        ell, d_ell, count = mean_band_power(maps, pixel, edges)
        return f"{label} (mean of {count})", ell, scale * d_ell, {"ms": 3, **style}

    ell_grid = np.geomspace(10, 3e5, 300)
    sky = one_halo_spectrum(cluster_model, settings.ksz, ell_grid, map_solid_angle(n, pixel))

    def ksz_power(values: np.ndarray) -> np.ndarray:
        at = np.log(np.maximum(values, 1.0))
        return np.exp(np.interp(at, np.log(ell_grid), np.log(sky)))

    curves = [
        model(
            "CAMB input, pixel-averaged",
            pixel_averaged_cmb_power(spectrum, (n, n), pixel, real=False),
            "k",
        ),
        measured("CMB maps", cmb_maps, 1.0, {"color": "k", "ls": "none", "marker": "o"}),
        model(
            "KSZ one-halo model, pixel-averaged",
            pixel_averaged_power(ksz_power, (n, n), pixel, 4, real=False),
            "tab:red",
        ),
        measured("KSZ maps", ksz_maps, 1.0, {"color": "tab:red", "ls": "none", "marker": "s"}),
        measured(
            f"(1−α)·CS, α = {alpha:g}",
            string_maps,
            (1 - alpha) * string_factor**2,
            {"color": "tab:blue", "ls": "--", "marker": "^"},
        ),
    ]
    plot_spectra(curves, path, title="Power spectra of the simulated components")


def plot_gmu_limits(
    curves: Mapping[tuple[str, bool], pd.DataFrame],
    thresholds: pd.DataFrame,
    path: str | os.PathLike[str],
) -> None:
    """Significance of the combined statistic against Gμ, per patch and for each
    instrument's survey (solid: with contaminants; dashed: without), the 3σ line and
    each survey threshold marked."""
    plt = _pyplot()
    figure, axes = plt.subplots(1, 2, figsize=(13, 4.8), sharex=True)
    instruments = list(dict.fromkeys(name for name, _ in curves))
    for (instrument, contaminants), curve in curves.items():
        style = _style(instruments.index(instrument))
        line = "-" if contaminants else "--"
        label = f"{instrument} ({'with' if contaminants else 'without'} contaminants)"
        for axis, column in zip(axes, ("patch_combined", "survey_combined"), strict=True):
            axis.plot(curve["g_mu"], curve[column], line, color=style["color"], label=label)
        row = thresholds[
            (thresholds["instrument"] == instrument) & (thresholds["contaminants"] == contaminants)
        ]
        if len(row) and np.isfinite(row["survey_combined_fine"].iloc[0]):
            axes[1].plot(
                row["survey_combined_fine"].iloc[0], 3.0, style["marker"], color=style["color"]
            )
    for axis, title in zip(axes, ("one patch", "the instrument's survey"), strict=True):
        axis.axhline(3.0, color="grey", lw=0.8)
        axis.set_xscale("log")
        axis.set_yscale("symlog", linthresh=1)
        axis.set_xlabel("Gμ")
        axis.set_ylabel("combined statistic (σ of the null)")
        axis.set_title(f"Significance against Gμ: {title}", fontsize=10, loc="left")
        axis.grid(True, alpha=0.3)
    axes[1].legend(fontsize=7, loc="upper left")
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
