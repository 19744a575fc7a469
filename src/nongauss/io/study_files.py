"""HDF5 files of the study: maps, per-map statistics and the kurtosis table.

Layouts (documented in docs/outputs.md):

- map file: dataset ``map`` (float32, chunked, gzip 4 + shuffle, μK) with
  provenance attributes (``root_seed`` as text, ``spawn_key``,
  ``config_digest``, ``nongauss_version``, ``units``, ``pixel_arcmin``);
- per-map statistics: one column per dataset at the root (``dataset``,
  ``alpha``, ``realisation``, ``transform``, ``band``, ``kurtosis``,
  ``skewness``, ``n_coefficients``);
- kurtosis table: ``/<group>/<transform>/<band>`` with per-realisation
  ``realisation``, ``kurtosis``, ``skewness``, ``n_coefficients`` and the
  summary attributes ``kurtosis_mean``, ``kurtosis_std``, ``skewness_mean``,
  ``skewness_std``, ``n_realisations`` and, where they apply,
  ``normalised_kurtosis``, ``normalised_kurtosis_error`` (mixtures, and components
  with twins) and ``kurtosis_over_sigma_gaussian`` (components);
- products table: ``/<group>/<product>`` with ``band_a``, ``band_b`` (text),
  ``value`` and ``error`` (float64), one row per pair of bands.

Every write goes to a temporary file beside the target and is renamed into
place, so a killed job never leaves a file that looks complete. No time stamps
are written: the same data give the same bytes.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from nongauss import __version__
from nongauss.atomic import CorruptFileError, atomic_h5, verify_checksum
from nongauss.sims.ksz import ClusterModel
from nongauss.sims.spectrum import CMBSpectrum

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "STATS_COLUMNS",
    "read_kurtosis_table",
    "read_map",
    "read_cluster_model",
    "write_cluster_model",
    "read_stats",
    "read_all_stats",
    "read_spectrum",
    "write_spectrum",
    "read_scalars",
    "write_scalars",
    "write_kurtosis_table",
    "write_products_table",
    "read_products_table",
    "read_study_tables",
    "write_map",
    "write_stats",
    "write_frames",
    "read_frames",
    "read_per_map_kurtosis",
    "stats_rows",
    "concat_columns",
]

STATS_COLUMNS: tuple[str, ...] = (
    "dataset",
    "alpha",
    "realisation",
    "transform",
    "band",
    "kurtosis",
    "skewness",
    "n_coefficients",
)
_TEXT_COLUMNS = {"dataset", "transform", "band"}
#: Summary attributes of a band in the kurtosis table; the last five only where they apply.
SUMMARY_COLUMNS: tuple[str, ...] = (
    "kurtosis_mean",
    "kurtosis_std",
    "skewness_mean",
    "skewness_std",
    "n_realisations",
    "normalised_kurtosis",
    "normalised_kurtosis_error",
    "kurtosis_over_sigma_gaussian",
    "g_mu",
    "paired_d2_difference_error",
)


def _walk(group: Any, prefix: str = "") -> Iterator[tuple[str, Any]]:
    """Every subgroup below ``group`` with its path, in the order the groups were written."""
    import h5py

    for name, node in group.items():
        if isinstance(node, h5py.Group):
            path = f"{prefix}{name}"
            yield path, node
            yield from _walk(node, path + "/")


def _ordered_group(parent: Any, path: str) -> Any:
    """Create ``path`` below ``parent`` one level at a time, each group keeping write order."""
    node = parent
    for name in path.split("/"):
        node = node[name] if name in node else node.create_group(name, track_order=True)
    return node


def _set_attrs(node: Any, attrs: Mapping[str, Any]) -> None:
    for key, value in attrs.items():
        node.attrs[key] = value


def write_map(path: str | os.PathLike[str], image: np.ndarray, attrs: Mapping[str, Any]) -> None:
    """Store a map as float32 (chunked, gzip 4, shuffle) with provenance attributes."""
    with atomic_h5(path) as handle:
        data = handle.create_dataset(
            "map",
            data=np.asarray(image, dtype=np.float32),
            chunks=True,
            compression="gzip",
            compression_opts=4,
            shuffle=True,
        )
        _set_attrs(data, {"units": "uK", "nongauss_version": __version__, **attrs})


def _open_verified(
    path: str | os.PathLike[str], what: str, remedy: str | None
) -> tuple[Any, dict[str, Any]]:
    """The open file and its datasets' values (by name, read once: for the checksum),
    once its content matches its checksum; else a CorruptFileError naming the file and
    the command that regenerates it."""
    import h5py

    try:
        handle = h5py.File(path, "r")
    except OSError as error:
        hint = f"; regenerate it with: {remedy}" if remedy else ""
        raise CorruptFileError(f"cannot read {what} {os.fspath(path)!r} ({error}){hint}") from None
    try:
        datasets = verify_checksum(handle, path, what, remedy)
    except CorruptFileError:
        handle.close()
        raise
    return handle, datasets


def _open_for_reading(path: str | os.PathLike[str], what: str, remedy: str | None):
    """The open file, once its content matches its checksum (:func:`_open_verified`)."""
    return _open_verified(path, what, remedy)[0]


def _same_value(found: Any, expected: Any) -> bool:
    if isinstance(expected, (tuple, list)) or isinstance(found, np.ndarray):
        return np.array_equal(np.asarray(found).ravel(), np.asarray(expected).ravel())
    if isinstance(found, bytes):
        found = found.decode()
    return found == expected


def _plain(value: Any) -> Any:
    """An attribute as the user wrote it (text, a number, a list), for a message."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value.item() if isinstance(value, np.generic) else value


def _check_identity(
    path: str | os.PathLike[str],
    what: str,
    found: Mapping[str, Any],
    expected: Mapping[str, Any],
    remedy: str | None,
) -> None:
    """Refuse a file whose identity (component, realisation, digest, ...) is not the one
    its path stands for: a file copied over another keeps a valid checksum."""
    for key, value in expected.items():
        if key not in found or not _same_value(found[key], value):
            held = "nothing" if key not in found else repr(_plain(found[key]))
            hint = f"; regenerate it with: {remedy}" if remedy else "; regenerate it"
            raise CorruptFileError(
                f"{what} {os.fspath(path)!r} holds {key} = {held}, expected {value!r} "
                f"for this file (copied or left from another run?){hint}"
            )


def read_map(
    path: str | os.PathLike[str],
    remedy: str | None = None,
    expected: Mapping[str, Any] | None = None,
) -> tuple[np.ndarray, dict[str, Any]]:
    """A stored map as float64 and its attributes.

    With ``expected`` (attributes the map must hold, e.g.
    :func:`nongauss.study.map_identity`) a map of another component, realisation or
    configuration is refused with a :class:`CorruptFileError` naming the file.
    """
    handle, datasets = _open_verified(path, "map file", remedy)
    with handle:  # the values as read for the checksum: the map is decompressed once
        attrs = dict(handle["map"].attrs)
        if expected:
            _check_identity(path, "map file", attrs, expected, remedy)
        return np.asarray(datasets["map"], dtype=np.float64), attrs


def stats_rows(
    dataset: str, alpha: float | None, realisation: int, statistics: Mapping[str, list]
) -> dict[str, list]:
    """Per-map statistics columns of one map (:func:`nongauss.stats.moments.band_moments`)
    with its identity: dataset, α, realisation."""
    n = len(statistics["band"])
    alpha_value = float("nan") if alpha is None else float(alpha)
    return {
        "dataset": [dataset] * n,
        "alpha": [alpha_value] * n,
        "realisation": [realisation] * n,
        **statistics,
    }


def concat_columns(*tables: Mapping[str, list]) -> dict[str, list]:
    """Column-wise concatenation of tables given as mappings of lists."""
    return {key: [value for table in tables for value in table[key]] for key in tables[0]}


def write_stats(
    path: str | os.PathLike[str], frame: Mapping[str, Any] | pd.DataFrame, attrs: Mapping[str, Any]
) -> None:
    """Store a per-map statistics table (columns :data:`STATS_COLUMNS`).

    ``frame`` is a DataFrame or any mapping of column name to a sequence of values.
    """
    missing = set(STATS_COLUMNS) - set(frame.keys())
    if missing:
        raise ValueError(f"statistics table lacks columns {sorted(missing)}")
    with atomic_h5(path) as handle:
        for column in STATS_COLUMNS:
            values = np.asarray(frame[column])
            if column in _TEXT_COLUMNS:
                values = values.astype("S")
            elif column in {"realisation", "n_coefficients"}:
                values = values.astype(np.int64)
            else:
                values = values.astype(np.float64)
            handle.create_dataset(column, data=values)
        _set_attrs(handle, {"nongauss_version": __version__, **attrs})


def _stats_columns(
    path: str | os.PathLike[str],
    remedy: str | None,
    identity: Mapping[str, Any] | None = None,
) -> dict[str, np.ndarray]:
    """The columns of a per-map statistics file, as read for its checksum; with
    ``identity`` (:func:`nongauss.study.stats_identity`) checked to be that file's."""
    handle, datasets = _open_verified(path, "statistics file", remedy)
    with handle:
        try:
            columns = {name: datasets[name] for name in STATS_COLUMNS}
        except KeyError as error:
            hint = f"; regenerate it with: {remedy}" if remedy else ""
            raise CorruptFileError(
                f"statistics file {os.fspath(path)!r} is incomplete ({error}){hint}"
            ) from None
        attrs = dict(handle.attrs)
    for name in _TEXT_COLUMNS:
        columns[name] = columns[name].astype(str)
    if identity:
        alpha = identity["alpha"]
        alphas = np.unique(columns["alpha"])
        found = {
            "config_digest": attrs.get("config_digest"),
            "realisation": sorted(set(columns["realisation"].tolist())),
            "dataset": sorted(set(columns["dataset"].tolist())),
            "alpha": "none" if np.isnan(alphas).all() else alphas.tolist(),
        }
        expected = {
            "config_digest": identity["config_digest"],
            "realisation": [identity["realisation"]],
            "dataset": sorted(identity["datasets"]),
            "alpha": "none" if alpha is None else [float(alpha)],
        }
        _check_identity(path, "statistics file", found, expected, remedy)
    return columns


def read_stats(path: str | os.PathLike[str], remedy: str | None = None) -> pd.DataFrame:
    """A per-map statistics table written by :func:`write_stats`."""
    import pandas as pd

    return pd.DataFrame(_stats_columns(path, remedy))


def read_all_stats(
    paths: Iterable[str | os.PathLike[str]],
    remedy: str | None = None,
    identities: Iterable[Mapping[str, Any]] | None = None,
) -> pd.DataFrame:
    """Every per-map statistics file of ``paths``, one table (in the order given).

    ``remedy`` may hold ``{path}``: the command that regenerates a corrupt file, named
    in the :class:`CorruptFileError`. ``identities``, parallel to ``paths``
    (:func:`nongauss.study.stats_identity`), are what each file must hold: a file of
    another map, realisation, α or configuration is refused, named.
    """
    import pandas as pd

    paths = list(paths)
    identities = list(identities) if identities is not None else [None] * len(paths)
    if len(identities) != len(paths):
        raise ValueError(f"{len(identities)} identities for {len(paths)} statistics files")
    tables = [
        _stats_columns(path, remedy.format(path=os.fspath(path)) if remedy else None, identity)
        for path, identity in zip(paths, identities, strict=True)
    ]
    if not tables:
        return pd.DataFrame({name: [] for name in STATS_COLUMNS})
    # one table of the concatenated columns (a DataFrame a file and their concat: 2x slower)
    return pd.DataFrame({name: np.concatenate([t[name] for t in tables]) for name in STATS_COLUMNS})


def write_kurtosis_table(
    path: str | os.PathLike[str],
    summary: pd.DataFrame,
    per_map: pd.DataFrame,
    attrs: Mapping[str, Any],
) -> None:
    """Write ``results/tables/kurtosis.h5`` (layout in the module docstring).

    ``summary`` has one row per (group, transform, band) with the summary
    columns; ``per_map`` the per-realisation rows with a ``group`` column.
    """
    with atomic_h5(path) as handle:
        _set_attrs(handle, {"nongauss_version": __version__, **attrs})
        by_band = per_map.groupby(["group", "transform", "band"], sort=False)
        for row in summary.itertuples(index=False):
            node = _ordered_group(handle, f"{row.group}/{row.transform}/{row.band}")
            rows = by_band.get_group((row.group, row.transform, row.band)).sort_values(
                "realisation"
            )
            node.create_dataset("realisation", data=rows["realisation"].to_numpy(np.int64))
            for column in ("kurtosis", "skewness"):
                node.create_dataset(column, data=rows[column].to_numpy(np.float64))
            node.create_dataset("n_coefficients", data=rows["n_coefficients"].to_numpy(np.int64))
            for name in summary.columns.difference(["group", "transform", "band"], sort=False):
                value = getattr(row, name)
                if name == "n_realisations":
                    node.attrs[name] = np.int64(value)
                elif np.isfinite(value):  # a quantity that does not apply is left out
                    node.attrs[name] = np.float64(value)


def read_kurtosis_table(path: str | os.PathLike[str], remedy: str | None = None) -> pd.DataFrame:
    """The summary rows of a kurtosis table: group, transform, band and the summaries."""
    import pandas as pd

    rows = []
    with _open_for_reading(path, "kurtosis table", remedy or "snakemake --cores 2") as handle:
        for name, node in _walk(handle):
            if "n_realisations" in node.attrs:  # a band's node (its mean may not apply)
                group, transform, band = name.rsplit("/", 2)
                rows.append(
                    {"group": group, "transform": transform, "band": band}
                    | {key: value.item() for key, value in node.attrs.items()}
                )
    return pd.DataFrame(rows).reindex(columns=["group", "transform", "band", *SUMMARY_COLUMNS])


def write_spectrum(path: str | os.PathLike[str], spectrum: Any, attrs: Mapping[str, Any]) -> None:
    """Cache a :class:`~nongauss.sims.spectrum.CMBSpectrum` (ℓ, C_ℓ in μK², float64)."""
    with atomic_h5(path) as handle:
        handle.create_dataset("ell", data=spectrum.ell)
        handle.create_dataset("cl_tt", data=spectrum.cl_tt)
        _set_attrs(
            handle,
            {
                "units": "uK^2",
                "scalar_amplitude": spectrum.scalar_amplitude,
                "sigma8": spectrum.sigma8,
                "nongauss_version": __version__,
                **attrs,
            },
        )


def read_spectrum(path: str | os.PathLike[str], remedy: str | None = None) -> Any:
    """A cached CMB spectrum written by :func:`write_spectrum`."""

    with _open_for_reading(path, "spectrum file", remedy) as handle:
        return CMBSpectrum(
            ell=handle["ell"][...],
            cl_tt=handle["cl_tt"][...],
            scalar_amplitude=float(handle.attrs["scalar_amplitude"]),
            sigma8=float(handle.attrs["sigma8"]),
        )


def write_cluster_model(path: str | os.PathLike[str], model: Any, attrs: Mapping[str, Any]) -> None:
    """Cache a :class:`~nongauss.sims.ksz.ClusterModel` (arrays as datasets, numbers as attrs)."""
    import dataclasses

    with atomic_h5(path) as handle:
        _set_attrs(handle, {"nongauss_version": __version__, **attrs})
        for field in dataclasses.fields(model):
            value = getattr(model, field.name)
            if isinstance(value, np.ndarray):
                handle.create_dataset(field.name, data=np.asarray(value, dtype=np.float64))
            else:
                handle.attrs[field.name] = np.float64(value)


def read_cluster_model(path: str | os.PathLike[str], remedy: str | None = None) -> Any:
    """A cluster model written by :func:`write_cluster_model` (float64, bit for bit)."""
    import dataclasses

    values = {}
    with _open_for_reading(path, "cluster model", remedy) as handle:
        try:
            for field in dataclasses.fields(ClusterModel):
                if field.name in handle:
                    values[field.name] = handle[field.name][...]
                else:
                    values[field.name] = float(handle.attrs[field.name])
        except (KeyError, OSError) as error:
            hint = f"; regenerate it with: {remedy}" if remedy else ""
            raise CorruptFileError(
                f"cluster model {os.fspath(path)!r} is incomplete ({error}){hint}"
            ) from None
    return ClusterModel(**values)


def write_scalars(path: str | os.PathLike[str], values: Mapping[str, Any]) -> None:
    """A small HDF5 file of named scalars stored as root attributes."""
    with atomic_h5(path) as handle:
        _set_attrs(handle, {"nongauss_version": __version__, **values})


def read_scalars(path: str | os.PathLike[str], remedy: str | None = None) -> dict[str, Any]:
    """The attributes written by :func:`write_scalars`."""
    with _open_for_reading(path, "file", remedy) as handle:
        return {
            key: value.item() if hasattr(value, "item") else value
            for key, value in handle.attrs.items()
        }


def write_products_table(
    path: str | os.PathLike[str], products: pd.DataFrame, attrs: Mapping[str, Any]
) -> None:
    """Write ``results/tables/products.h5`` (layout in the module docstring)."""
    with atomic_h5(path) as handle:
        _set_attrs(handle, {"nongauss_version": __version__, **attrs})
        for (group, product), rows in products.groupby(["group", "product"], sort=False):
            node = _ordered_group(handle, f"{group}/{product}")
            for column in ("band_a", "band_b"):
                node.create_dataset(column, data=rows[column].to_numpy().astype("S"))
            for column in ("value", "error"):
                node.create_dataset(column, data=rows[column].to_numpy(np.float64))


def read_study_tables(
    kurtosis: str | os.PathLike[str], products: str | os.PathLike[str], remedy: str | None = None
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(kurtosis table, products table): both tables of a study's reduction, read with the
    same ``remedy`` (they are written by one job, kurtosis_table)."""
    return read_kurtosis_table(kurtosis, remedy), read_products_table(products, remedy)


def read_products_table(path: str | os.PathLike[str], remedy: str | None = None) -> pd.DataFrame:
    """The rows of a products table: group, product, band_a, band_b, value, error."""
    import pandas as pd

    frames = []
    with _open_for_reading(path, "products table", remedy or "snakemake --cores 2") as handle:
        for name, node in _walk(handle):
            if "value" in node:
                group, product = name.rsplit("/", 1)
                frame = pd.DataFrame(
                    {c: node[c][...] for c in ("band_a", "band_b", "value", "error")}
                )
                frame[["band_a", "band_b"]] = frame[["band_a", "band_b"]].astype(str)
                frames.append(frame.assign(group=group, product=product))
    columns = ["group", "product", "band_a", "band_b", "value", "error"]
    return (
        pd.concat(frames, ignore_index=True)[columns] if frames else pd.DataFrame(columns=columns)
    )


def write_frames(
    path: str | os.PathLike[str], frames: Mapping[str, Any], attrs: Mapping[str, Any]
) -> None:
    """Several tables in one HDF5 file: ``/<name>/<column>`` (text columns as bytes)."""
    with atomic_h5(path) as handle:
        _set_attrs(handle, {"nongauss_version": __version__, **attrs})
        for name, frame in frames.items():
            node = _ordered_group(handle, name)
            for column in frame.columns:
                values = frame[column].to_numpy()
                if values.dtype == object:  # text as UTF-8 bytes (μ, ′), read back decoded
                    values = np.array([str(value).encode("utf-8") for value in values])
                node.create_dataset(column, data=values)


def read_frames(path: str | os.PathLike[str], remedy: str | None = None) -> dict[str, pd.DataFrame]:
    """The tables written by :func:`write_frames`, by name."""
    import h5py
    import pandas as pd

    frames = {}
    with _open_for_reading(path, "table file", remedy or "snakemake --cores 2") as handle:
        for name, node in _walk(handle):
            columns = {k: v[...] for k, v in node.items() if isinstance(v, h5py.Dataset)}
            if columns:
                frame = pd.DataFrame(columns)
                for column in frame.columns:
                    if frame[column].dtype == object:
                        frame[column] = frame[column].str.decode("utf-8")
                frames[name] = frame
    return frames


def read_per_map_kurtosis(
    path: str | os.PathLike[str], groups: list[str], remedy: str | None = None
) -> pd.DataFrame:
    """Per-realisation kurtosis of every band of ``groups`` in a kurtosis table (long format)."""
    import pandas as pd

    frames = []
    with _open_for_reading(path, "kurtosis table", remedy or "snakemake --cores 2") as handle:
        for group in groups:
            if group not in handle:
                raise CorruptFileError(f"kurtosis table {os.fspath(path)!r} has no group {group!r}")
            for transform, bands in handle[group].items():
                if "kurtosis_mean" in bands.attrs or transform.startswith("alpha_"):
                    continue
                for band, node in bands.items():
                    frames.append(
                        pd.DataFrame(
                            {
                                "group": group,
                                "transform": transform,
                                "band": band,
                                "realisation": node["realisation"][...],
                                "kurtosis": node["kurtosis"][...],
                            }
                        )
                    )
    return pd.concat(frames, ignore_index=True)
