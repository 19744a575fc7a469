"""The study's per-map jobs: a component map or a mixture, with its twin, to statistics.

What the workflow's simulation and analysis jobs compute for one realisation
(paper §4.1 for the components, §4.2 for the mixtures), as columns ready for
:func:`nongauss.io.write_stats`. Every random draw is keyed on what it is
(:mod:`nongauss.seeds`).
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from typing import Any

import numpy as np

from nongauss.analysis import band_columns
from nongauss.atomic import CorruptFileError
from nongauss.datasets import TWIN_OF
from nongauss.io import (
    concat_columns,
    read_cluster_model,
    read_spectrum,
    read_study_tables,
    stats_rows,
)
from nongauss.masks import fill_masked, study_mask
from nongauss.registry import COMPONENTS
from nongauss.seeds import generator, spawn_key, stream_codes
from nongauss.settings import Settings, settings_from_config
from nongauss.sims.instrument import observe_study
from nongauss.sims.ksz import ClusterModel
from nongauss.sims.mixtures import gaussian_twin, mix
from nongauss.sims.spectrum import CMBSpectrum

__all__ = [
    "MAX_BATCHES",
    "batch_digits",
    "component_statistics",
    "contaminants",
    "map_identity",
    "mixture_statistics",
    "RERUN_VARIABLE",
    "read_sky_context",
    "read_study_tables_or_exit",
    "regenerate_command",
    "rerun_command",
    "simulate",
    "stats_identity",
    "stored_component",
]


def _with_twin(
    datasets: tuple[str, str],
    image: np.ndarray,
    alpha: float | None,
    realisation: int,
    rng: np.random.Generator,
    settings: Settings,
    holes: np.ndarray | None = None,
) -> dict[str, list]:

    observed = study_mask(settings)
    if holes is not None:  # a realisation's own holes (its bright sources) on top
        observed = holes if observed is None else observed & holes
    # with a mask, the twin has the spectrum of the map as observed (its fill), and goes
    # through the same mask, fill and band validity
    seen = image if observed is None else fill_masked(image, observed, settings.mask.fill)
    twin = gaussian_twin(seen, rng)
    return concat_columns(
        *(
            stats_rows(dataset, alpha, realisation, band_columns(map_, settings, None, observed))
            for dataset, map_ in zip(datasets, (image, twin), strict=True)
        )
    )


def component_statistics(
    component: str, image: np.ndarray, realisation: int, settings: Settings, twin: bool
) -> dict[str, list]:
    """Statistics of a component map as stored, and of its twin when ``twin`` (the
    ``statistics.component_twins`` option, "twin" stream of the component); through
    the study's mask when it has one (``mask.enabled``)."""
    if not twin:
        columns = band_columns(image, settings, None, study_mask(settings))
        return stats_rows(component, None, realisation, columns)
    code = stream_codes()[component]
    rng = generator(settings.root_seed, "twin", code, realisation)
    return _with_twin((component, TWIN_OF[component]), image, None, realisation, rng, settings)


def mixture_statistics(
    mixture: str,
    maps: Mapping[str, np.ndarray],
    alpha: float | None,
    realisation: int,
    settings: Settings,
) -> dict[str, list]:
    """Per-map statistics of mixture ``mixture`` (d1, d2, d3) of one realisation and its twin.

    ``maps`` holds the component maps as stored ("cmb", and "ksz" and/or the
    normalised string map "cs" as the mixture needs). D is mixed (paper §4.2), seen
    through the configured instrument (beam; white noise from the "noise" stream),
    given its Gaussian twin (the "twin" stream) and both go through every transform.
    Returns the columns of :func:`nongauss.io.write_stats`, D's rows then the twin's.
    """

    code = stream_codes()[mixture]
    image = mix(mixture, maps["cmb"], maps.get("ksz"), maps.get("cs"), alpha)
    extra, holes = contaminants(settings, realisation)
    if extra is not None:
        image = image + extra
    image = observe_study(
        image, settings, generator(settings.root_seed, "noise", code, realisation)
    )
    rng = generator(settings.root_seed, "twin", code, realisation)
    return _with_twin((mixture, TWIN_OF[mixture]), image, alpha, realisation, rng, settings, holes)


def contaminants(
    settings: Settings, realisation: int, cluster_model: ClusterModel | None = None
) -> tuple[np.ndarray | None, np.ndarray | None]:
    """(the sum of the study's enabled contaminants of ``realisation``, the pixels their
    holes leave observed), each None when there is none: point sources (the "ps"
    stream) and the thermal SZ residual of the realisation's own clusters, the same in
    D1, D2 and D3 of a realisation (they are the sky's)."""
    total, observed = None, None
    context = {"realisation": realisation, "cluster_model": cluster_model}
    for name, component in COMPONENTS.items():
        if not component.contaminant or not component.is_enabled(settings):
            continue
        rng = generator(settings.root_seed, name, realisation)
        image, holes = component.simulate(settings, rng, context)
        total = image if total is None else total + image
        if holes is not None:
            observed = holes if observed is None else observed & holes
    return total, observed


def stored_component(
    component: str,
    realisation: int,
    settings: Settings,
    config_digest: str,
    spectrum: object | None = None,
    cluster_model: object | None = None,
) -> tuple[np.ndarray, dict]:
    """One component map as the study stores it (float32 values) and its provenance.

    The map is returned in float64 holding the float32 values that are written, so
    that it is analysed exactly as the mixture jobs will read it.
    """
    image = simulate(component, realisation, settings, spectrum, cluster_model)
    image = image.astype(np.float32).astype(np.float64)
    attributes = {
        **map_identity(component, realisation, settings.root_seed, config_digest),
        "pixel_arcmin": settings.map.pixel_arcmin,
    }
    return image, attributes


def map_identity(
    component: str, realisation: int, root_seed: int, config_digest: str
) -> dict[str, object]:
    """What a stored component map says it is (its provenance attributes), and what a
    reader checks it against (:func:`nongauss.io.read_map`'s ``expected``)."""
    return {
        "component": component,
        "realisation": int(realisation),
        "root_seed": str(root_seed),
        "spawn_key": spawn_key(component, int(realisation)),
        "config_digest": config_digest,
    }


def stats_identity(
    name: str, realisation: int, alpha: float | None, config_digest: str, with_twin: bool = True
) -> dict[str, object]:
    """What a per-map statistics file of map ``name`` (a component or mixture) must hold:
    its rows' datasets (the map and its twin), realisation and α, and the digest of the
    config it was computed with (:func:`nongauss.io.read_all_stats`'s ``identities``)."""
    return {
        "datasets": [name, TWIN_OF[name]] if with_twin else [name],
        "realisation": int(realisation),
        "alpha": None if alpha is None else float(alpha),
        "config_digest": config_digest,
    }


#: Most batches of realisations a study's per-map rules get (docs/outputs.md, "Jobs").
MAX_BATCHES = 100


def batch_digits(n_realisations: int) -> int:
    """How many last digits of a realisation's label its batch leaves out: batches of
    10**k realisations, k the smallest (at least 1) that makes at most
    :data:`MAX_BATCHES` batches, so that the jobs grow no faster than ~4·MAX_BATCHES
    (10 to 1,000 realisations: batches of ten; up to 10,000: of a hundred).

    >>> [batch_digits(n) for n in (3, 100, 1000, 1001, 10000)]
    [1, 1, 1, 2, 2]
    """
    if int(n_realisations) != n_realisations or n_realisations < 1:
        raise ValueError(f"n_realisations must be a whole number >= 1, got {n_realisations!r}")
    digits = 1
    while -(-n_realisations // 10**digits) > MAX_BATCHES:
        digits += 1
    return digits


#: Environment variable: the command that reruns the study (set by the workflow for its
#: jobs, config files included), the remedy of a message about a corrupt intermediate.
RERUN_VARIABLE = "NONGAUSS_RERUN"


def rerun_command() -> str:
    """The study's own command (``$NONGAUSS_RERUN``; plain ``snakemake --cores 2`` outside)."""
    import os

    return os.environ.get(RERUN_VARIABLE, "snakemake --cores 2")


def regenerate_command(rule: str) -> str:
    """The command that regenerates the outputs of the workflow's ``rule`` (the study's
    own command, config files included, forced: a corrupt file's date is still new)."""
    return f"{rerun_command()} --forcerun {rule}"


def read_study_tables_or_exit(job: str, kurtosis: str, products: str) -> tuple[Any, Any]:
    """A table job's (kurtosis table, products table); a corrupt one ends the job with
    its one-line message, the run's own command to regenerate it, and no traceback."""
    try:
        return read_study_tables(kurtosis, products, regenerate_command("kurtosis_table"))
    except CorruptFileError as error:
        sys.exit(f"{job}: {error}")


def read_sky_context(paths: Mapping[str, str], rerun: str | None = None) -> dict[str, object]:
    """The CMB spectrum and the cluster model a sky job was given (``paths`` by name).

    A missing one is None (the job simulates no component that needs it); a corrupt one
    is refused naming the command that regenerates it: ``rerun`` (the study's own
    command, config files included; by default the workflow's ``NONGAUSS_RERUN``).
    """

    rerun = rerun or rerun_command()

    readers = {
        "spectrum": (read_spectrum, "cmb_spectrum"),
        "cluster_model": (read_cluster_model, "cluster_model"),
    }
    return {
        name: reader(paths[name], remedy=f"{rerun} --forcerun {rule}") if name in paths else None
        for name, (reader, rule) in readers.items()
    }


def simulate(
    component: str,
    seed: int,
    config: Settings | dict[str, Any] | None = None,
    spectrum: CMBSpectrum | None = None,
    cluster_model: ClusterModel | None = None,
) -> np.ndarray:
    """One map of ``component`` (a name of :data:`nongauss.registry.COMPONENTS`: "cmb",
    "ksz", "cs") in μK (float64), realisation ``seed``.

    The generator is ``SeedSequence(root_seed, spawn_key=(component, seed))``
    (see :mod:`nongauss.seeds`), so a map is fixed by the config and its number.
    ``config`` overrides the study's settings. For "cmb", ``spectrum`` is a CAMB
    spectrum to use (otherwise CAMB runs, ~5 s, once per cosmology in a process).
    A "cs" map is in μK for the configured ``strings.g_mu``; the study's default
    normalisation (one factor for the whole string ensemble,
    :func:`string_normalisation`) is applied when the mixtures are made. For "ksz",
    ``cluster_model`` reuses the cluster population model of these settings
    (:func:`nongauss.sims.ksz.cluster_model`, ~0.6 s to build).

    >>> simulate("ksz", 0, {"map": {"n_pixels": 64}}).shape
    (64, 64)
    """
    if not isinstance(config, Settings):
        config = settings_from_config(config, check_map_size=False)
    settings = config
    if component not in COMPONENTS:
        raise ValueError(f"component must be one of {tuple(COMPONENTS)}, got {component!r}")
    rng = generator(settings.root_seed, component, seed)
    context = {"spectrum": spectrum, "cluster_model": cluster_model, "realisation": seed}
    image = COMPONENTS[component].simulate(settings, rng, context)
    return image[0] if COMPONENTS[component].contaminant else image
