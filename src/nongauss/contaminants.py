"""False detections: what string-free skies look like to Gaussian twins and to a
realistic null (docs/science.md, "What fools the twins").

Beyond the paper. Five cumulative skies, each without strings: the lensed CMB; + the
KSZ; + the point sources below the instrument's flux cut (the brighter ones a survey
masks); + the thermal SZ residual of the KSZ's clusters; + the instrument's beam and
noise. For each level, ``maps`` realisations are read as
the paper reads a mixture (§4.2): each map with one Gaussian twin, 𝒦 = (K̄_D − K̄_G)/σ_G
over the realisations, and against ``maps`` independent simulations of the same level,
the realistic null (𝒦 ≈ 0 ± 1/√N when the null holds the contaminant). Draws come from
the "null" stream with the level's code, so no map is one of the study's.
"""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd

from nongauss.analysis import band_columns
from nongauss.markdown import markdown_table
from nongauss.seeds import STREAM_CODES, generator
from nongauss.settings import Settings, settings_from_config
from nongauss.sims.mixtures import gaussian_twin
from nongauss.sims.noise import instrument_preset
from nongauss.skies import NullSky, simulate_null_map

__all__ = [
    "LEVELS",
    "false_detection_table",
    "frames_of_level",
    "level_of_frames",
    "level_kurtosis",
    "level_sky",
    "render_false_detections",
]

#: The cumulative string-free skies, in order.
LEVELS: tuple[str, ...] = ("lensed", "ksz", "sources", "tsz", "noise")
_LEVEL_TITLES = {
    "lensed": "lensed CMB",
    "ksz": "+ KSZ",
    "sources": "+ sources",
    "tsz": "+ tSZ residual",
    "noise": "+ beam and noise",
}


def level_sky(settings: Settings, level: str) -> NullSky:
    """The sky of ``level`` for the study's ``settings`` (their instrument, sources and
    ``tsz.residual``), as a :class:`~nongauss.skies.NullSky` recipe."""
    if level not in LEVELS:
        raise ValueError(f"contaminant level {level!r}: expected one of {list(LEVELS)}")
    depth = LEVELS.index(level)
    config = copy.deepcopy(settings.config)
    config["cmb"] = {"lensed": True}
    config["cosmology"]["lensed"] = False
    config["sources"] = {**config["sources"], "enabled": depth >= 2}
    config["tsz"] = {"residual": config["tsz"]["residual"] if depth >= 3 else 0.0}
    if depth < 4:  # the sky alone: no beam, no noise, the instrument's frequency kept
        preset = config["instrument"].get("preset")
        frequency = config["instrument"].get("frequency_ghz", 150)
        if preset:
            frequency = instrument_preset(preset).frequency_ghz
            cut = config["sources"].get("flux_cut_mjy") or instrument_preset(preset).flux_cut_mjy
            config["sources"]["flux_cut_mjy"] = cut
        config["instrument"] = {"frequency_ghz": frequency}
    level_settings = settings_from_config(config, check_map_size=False)
    return NullSky(
        level_settings,
        lensed=True,
        ksz=depth >= 1,
        sources=depth >= 2,
        tsz_residual=level_settings.tsz_residual,
    )


def level_kurtosis(
    settings: Settings, level: str, maps: int
) -> tuple[dict[str, np.ndarray], pd.DataFrame]:
    """The (maps × bands) kurtosis of ``level``'s skies ("sky"), of one Gaussian twin of
    each ("twin") and of as many independent simulations of the level ("null"), with
    the study's transforms (``settings``); and the bands (transform, band)."""
    sky = level_sky(settings, level)
    code = LEVELS.index(level)
    rows: dict[str, list] = {"sky": [], "twin": [], "null": []}
    bands = None
    for index in range(maps):
        image = simulate_null_map(sky, _index(code, index))
        rng = generator(settings.root_seed, "null", STREAM_CODES["twin"], code, index)
        columns = band_columns(image, settings)
        if bands is None:
            bands = pd.DataFrame({key: columns[key] for key in ("transform", "band")})
        rows["sky"].append(columns["kurtosis"])
        rows["twin"].append(band_columns(gaussian_twin(image, rng), settings)["kurtosis"])
        null = simulate_null_map(sky, _index(code, maps + index))
        rows["null"].append(band_columns(null, settings)["kurtosis"])
    values = {key: np.array(value, dtype=np.float64) for key, value in rows.items()}
    return values, bands


def _index(level_code: int, index: int) -> int:
    # disjoint null indices per level: level k's maps are k·10⁶ + i
    return level_code * 1_000_000 + index


def false_detection_table(
    kurtosis_by_level: dict[str, dict[str, np.ndarray]], bands: pd.DataFrame
) -> pd.DataFrame:
    """One row per (level, transform, band): the skies' mean kurtosis, 𝒦 against the
    twins (the study's normalised kurtosis) and against the realistic null, each with
    its error σ/σ_G·1/√N, and whether |𝒦| > 3 (a false detection)."""
    frames = []
    for level, values in kurtosis_by_level.items():
        sky, twin, null = values["sky"], values["twin"], values["null"]
        n = sky.shape[0]
        frame = bands[["transform", "band"]].copy()
        frame.insert(0, "level", level)
        frame.insert(1, "sky", _LEVEL_TITLES[level])
        frame["kurtosis"] = sky.mean(axis=0)
        for name, reference in (("twins", twin), ("null", null)):
            scatter = reference.std(axis=0, ddof=1)
            value = (sky.mean(axis=0) - reference.mean(axis=0)) / scatter
            frame[f"normalised_{name}"] = value
            frame[f"error_{name}"] = np.sqrt(sky.var(axis=0, ddof=1) / n) / scatter
        frame["false_twins"] = np.abs(frame["normalised_twins"]) > 3
        frame["false_null"] = np.abs(frame["normalised_null"]) > 3
        frame["n_maps"] = n
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def render_false_detections(table: pd.DataFrame, description: str) -> str:
    """The table in Markdown: per band, 𝒦 against the twins | against the null at each
    level, false detections (|𝒦| > 3) in bold; then the count per transform."""
    levels = list(dict.fromkeys(table["level"]))
    header = ["transform", "band"] + [
        f"{_LEVEL_TITLES[level]} ({kind})" for level in levels for kind in ("twins", "null")
    ]
    rows = []
    first = table[table["level"] == levels[0]]
    for position in range(len(first)):
        transform, band = first.iloc[position][["transform", "band"]]
        row = [transform, band]
        for level in levels:
            entry = table[table["level"] == level].iloc[position]
            for kind in ("twins", "null"):
                value = entry[f"normalised_{kind}"]
                text = "—" if not np.isfinite(value) else f"{value:.3g}"
                row.append(f"**{text}**" if entry[f"false_{kind}"] else text)
        rows.append(row)
    counts = (
        table.groupby(["level", "transform"], sort=False)[["false_twins", "false_null"]]
        .sum()
        .reset_index()
    )
    count_rows = [
        [_LEVEL_TITLES[r.level], r.transform, int(r.false_twins), int(r.false_null)]
        for r in counts.itertuples(index=False)
    ]
    n_maps = int(table["n_maps"].iloc[0])
    return "\n".join(
        [
            "# False detections: string-free skies against Gaussian twins and a realistic null",
            "",
            f"{description}. {n_maps} realisations per sky, each with one Gaussian twin "
            "(the paper's 𝒦 = (K̄_D − K̄_G)/σ_G) and against as many simulations of the "
            "same sky (the realistic null). Bold: |𝒦| > 3, a false detection; the skies "
            "are cumulative, left to right.",
            "",
            *markdown_table(header, rows),
            "",
            "## False detections per transform",
            "",
            *markdown_table(["sky", "transform", "against twins", "against the null"], count_rows),
            "",
        ]
    )


def _column(transform: str, band: str) -> str:
    return f"{transform}:{band}"


def frames_of_level(values: dict[str, np.ndarray], bands: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """:func:`level_kurtosis`'s arrays as tables for :func:`nongauss.io.write_frames`:
    one per kind (sky, twin, null), a column per band ("transform:band"), and the bands."""
    names = [_column(t, b) for t, b in zip(bands["transform"], bands["band"], strict=True)]
    frames = {kind: pd.DataFrame(array, columns=names) for kind, array in values.items()}
    return {**frames, "bands": bands[["transform", "band"]].reset_index(drop=True)}


def level_of_frames(frames: dict[str, pd.DataFrame]) -> tuple[dict[str, np.ndarray], pd.DataFrame]:
    """The inverse of :func:`frames_of_level`: (arrays by kind, bands)."""
    bands = frames["bands"]
    names = [_column(t, b) for t, b in zip(bands["transform"], bands["band"], strict=True)]
    values = {
        kind: frames[kind][names].to_numpy(dtype=np.float64) for kind in ("sky", "twin", "null")
    }
    return values, bands
