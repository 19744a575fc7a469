"""The one list of the study's transforms and sky components, and how to add to it.

A **transform** entry says what the rest of the code needs to know of a multi-scale
transform (paper section 2): the function, the config section under ``transforms``
that holds its arguments, the table names it appears under (one per ridgelet block
size), its band labels, the smallest map it accepts and the setting that sets that
size, its names in the paper's tables, and whether it enters the kurtosis products
(paper section 4.3: a wavelet band times the directional bands of the same scale).
The analysis, the reduction, the tables, the plots, the findings, the CLI and the
config checks read this registry; nothing else lists transforms.

A **component** entry names a simulated sky (paper section 3): its seed stream, its
simulator, whether its maps come one per realisation (CMB, KSZ) or from a small
ensemble shared by the realisations (the strings) and its title.

The registry is an object, :class:`Registry`: :func:`default_registry` makes one of
the built-in entries, and :data:`REGISTRY` is the one this process's analysis reads.
Nothing is read from the environment: plugins arrive only through a config's
``plugins: [my_module]`` and the ``nongauss.plugins`` entry points of installed
packages, both imported when a config is loaded, and sent with every job to the
worker processes. Extending (docs/extending.md): write the function in a module of
its own, then ``register_transform(Transform(...))`` in it.
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from nongauss import geometry
from nongauss.limits import TransformCost
from nongauss.seeds import COMPONENT_STREAM_CODES, add_component_stream, generator
from nongauss.sims.cmb import synthesise_cmb
from nongauss.sims.instrument import synthesise_study_sources, synthesise_study_tsz
from nongauss.sims.ksz import synthesise_ksz
from nongauss.sims.lensing import cached_lensing_spectra, synthesise_lensed_cmb
from nongauss.sims.spectrum import compute_cmb_spectrum
from nongauss.sims.strings import synthesise_strings
from nongauss.transforms import atrous, curvelet, owt, ridgelet
from nongauss.transforms.owt import check_wavelet
from nongauss.transforms.radon import n_ridgelet_scales

__all__ = [
    "BUILT_IN_COMPONENTS",
    "BUILT_IN_TRANSFORMS",
    "COMPONENTS",
    "ENTRY_POINT_GROUP",
    "IMPORTED_PLUGINS",
    "REGISTRY",
    "TRANSFORMS",
    "Component",
    "Registry",
    "Transform",
    "TransformInstance",
    "default_registry",
    "entry_point_plugins",
    "import_plugins",
    "product_pairs",
    "register_component",
    "register_transform",
    "transform_cost",
    "transform_instances",
    "transform_of",
]

Options = Mapping[str, Any]


@dataclass(frozen=True)
class Transform:
    """One multi-scale transform of the study.

    ``function(image, boundary=..., **options)`` returns a list of
    :class:`~nongauss.transforms.Band`; ``options`` are the config section
    ``transforms.<name>`` (after :attr:`expand` has picked an instance's own).
    """

    name: str
    function: Callable[..., list]
    #: Band labels of one instance, in the paper's order, from its options.
    band_labels: Callable[[Options], list[str]]
    #: (smallest map side, the config key that sets it) for the whole section.
    min_pixels: Callable[[Options], tuple[int, str]]
    #: The paper's row name of an instance (``{table name: title}`` by a function).
    title: Callable[[str], str]
    #: Short name in products: 𝒦_AT × 𝒦_CUR.
    short: Callable[[str], str]
    #: Split a section into (table name, options) instances; default one, ``name``.
    expand: Callable[[str, Options], list[tuple[str, dict]]] | None = None
    #: "wavelet" (first factor of the products), "directional" (second) or None.
    product_role: str | None = None
    #: Takes the à trous planes as ``planes=`` (shared, made once per map).
    shares_planes: bool = False
    #: Takes ``workspace=`` (:mod:`nongauss.transforms.workspace`) for its work arrays
    #: and returns bands that are views of them, valid until the workspace's next use.
    takes_workspace: bool = False
    #: JSON schema of the config section, for transforms added by a plugin (the
    #: built-in ones are described in config.schema.yaml).
    schema: Mapping[str, Any] | None = None
    #: The smallest map side of one instance (of ``expand``), from its own options;
    #: default ``min_pixels`` of the options.
    instance_min_pixels: Callable[[Options], int] | None = None
    #: Its measured cost a pixel (:mod:`nongauss.limits`); None (a plugin's, unmeasured):
    #: planned as the costliest measured transform, :func:`transform_cost`.
    cost: TransformCost | None = None
    #: Checks of its config section beyond the schema, run by the config check before
    #: any work: raise ValueError("<key>: <what is wrong>").
    check_options: Callable[[Options], None] | None = None

    def instances(self, options: Options) -> list[tuple[str, dict]]:
        if self.expand is None:
            return [(self.name, dict(options))]
        return self.expand(self.name, options)


@dataclass(frozen=True)
class TransformInstance:
    """One table name of the study (``ridgelet16``) with its transform and arguments."""

    table_name: str
    transform: Transform
    options: dict = field(default_factory=dict)

    @property
    def title(self) -> str:
        return self.transform.title(self.table_name)

    @property
    def band_labels(self) -> list[str]:
        return self.transform.band_labels(self.options)

    @property
    def min_pixels(self) -> int:
        """The smallest map side this table accepts."""
        if self.transform.instance_min_pixels is not None:
            return self.transform.instance_min_pixels(self.options)
        return self.transform.min_pixels(self.options)[0]


@dataclass(frozen=True)
class Component:
    """One simulated sky component (paper section 3)."""

    name: str
    title: str
    #: Seed stream code (``nongauss.seeds``); never renumber, it changes every map.
    stream_code: int
    #: ``simulate(settings, rng, context)`` → map in μK; ``context`` holds what the
    #: caller has at hand (``spectrum``, ``cluster_model``).
    simulate: Callable[..., Any]
    #: One map per realisation (CMB, KSZ), or ``strings.n_maps`` maps shared by them.
    per_realisation: bool = True
    #: The config sections its maps depend on (editing one reruns its simulations).
    config_sections: tuple[str, ...] = ("map", "root_seed", "cosmology")
    #: A contaminant (point sources, thermal SZ): never stored nor analysed alone, but
    #: drawn in each mixture job and added to D1-D3 when ``enabled(settings)``; its
    #: ``simulate`` returns (map, observed pixels or None: the holes it asks for).
    contaminant: bool = False
    enabled: Callable[[Any], bool] | None = None

    def is_enabled(self, settings: Any) -> bool:
        """Whether the study of ``settings`` has this component (always, but for a
        contaminant whose section turns it off)."""
        return self.enabled is None or bool(self.enabled(settings))


class Registry:
    """The transforms and sky components of a study, and the plugins that added to them.

    :func:`default_registry` makes one holding the paper's five transforms and three
    components; :data:`REGISTRY` is this process's, which the analysis, the reduction,
    the tables and the config checks read, and to which plugins add.

    Examples
    --------
    >>> registry = default_registry()
    >>> list(registry.transforms)
    ['owt', 'atrous', 'ridgelet', 'curvelet']
    >>> sections = {"ridgelet": {"block_sizes": [16, 32]}}
    >>> [instance.table_name for instance in registry.transform_instances(sections)]
    ['ridgelet16', 'ridgelet32']
    """

    def __init__(self) -> None:
        self.transforms: dict[str, Transform] = {}
        self.components: dict[str, Component] = {}
        #: The plugin modules imported into it, in order (worker processes import them too).
        self.plugins: list[str] = []

    def register_transform(self, transform: Transform, replace: bool = False) -> Transform:
        """Add ``transform`` (after the built-in ones, in the tables' order)."""
        if transform.name in self.transforms and not replace:
            raise ValueError(f"a transform named {transform.name!r} is already registered")
        if transform.product_role not in (None, "wavelet", "directional"):
            raise ValueError(
                "product_role must be 'wavelet', 'directional' or None, "
                f"got {transform.product_role!r}"
            )
        self.transforms[transform.name] = transform
        return transform

    def register_component(self, component: Component, replace: bool = False) -> Component:
        """Add a sky component (its seed stream code must be new)."""
        if component.name in self.components and not replace:
            raise ValueError(f"a component named {component.name!r} is already registered")
        add_component_stream(component.name, component.stream_code)
        self.components[component.name] = component
        return component

    def transform_instances(
        self, sections: Mapping[str, Options], names: Sequence[str] | None = None
    ) -> list[TransformInstance]:
        """The study's table names in order, each with its transform and arguments.

        ``sections`` is the config's ``transforms`` mapping; a registered transform
        without a section there is not run. ``names`` picks some table names (default:
        all).
        """
        instances = [
            TransformInstance(table_name, transform, options)
            for transform in self.transforms.values()
            if transform.name in sections
            for table_name, options in transform.instances(sections[transform.name])
        ]
        if names is None:
            return instances
        known = [instance.table_name for instance in instances]
        unknown = [name for name in names if name not in known]
        if unknown:
            raise ValueError(f"unknown transforms {unknown}: expected some of {known}")
        return [instance for instance in instances if instance.table_name in names]

    def transform_cost(self, transform: Transform) -> TransformCost:
        """The cost a pixel of ``transform``: its own, or for one of no measured cost the
        largest figures of the measured ones (an estimate errs on the safe side)."""
        if transform.cost is not None:
            return transform.cost
        measured = [t.cost for t in self.transforms.values() if t.cost is not None]
        return TransformCost(
            max(c.peak_bytes for c in measured),
            max(c.retained_bytes for c in measured),
            max(c.nanoseconds for c in measured),
        )

    def transform_of(self, table_name: str) -> Transform:
        """The registered transform a table name belongs to ("ridgelet32" → ridgelet)."""
        for transform in self.transforms.values():
            if table_name == transform.name or (
                transform.expand is not None and table_name.startswith(transform.name)
            ):
                return transform
        raise ValueError(f"no registered transform makes the table {table_name!r}")

    def product_pairs(self, table_names: Sequence[str]) -> list[tuple[str, str]]:
        """The kurtosis products among ``table_names``: every wavelet × every directional.

        In the paper's order (section 4.3): the à trous first, then the OWT; curvelets,
        then ridgelets by block size.
        """
        roles = {}
        for name in table_names:
            try:
                roles[name] = self.transform_of(name)
            except ValueError:  # a table of no registered transform takes no part
                continue

        def factors(role: str) -> list[str]:
            names = [n for n, t in roles.items() if t.product_role == role]
            # A stable sort: the table order within a transform (block sizes) is kept.
            last = len(_PRODUCT_ORDER)
            return sorted(names, key=lambda n: _PRODUCT_ORDER.get(roles[n].name, last))

        return [(a, b) for a in factors("wavelet") for b in factors("directional")]

    def import_plugins(self, modules: Iterable[str], entry_points: bool = True) -> None:
        """Import the modules a config names under ``plugins`` (each registers its
        entries in :data:`REGISTRY`), after those installed packages declare as entry
        points (:func:`entry_point_plugins`) unless ``entry_points`` is False."""
        installed = entry_point_plugins() if entry_points else []
        for module in [*installed, *modules]:
            try:
                importlib.import_module(module)
            except ImportError as error:
                origin = f" (an entry point of {ENTRY_POINT_GROUP!r})" * (module in installed)
                raise ValueError(
                    f"plugin module {module!r}{origin} cannot be imported: {error}"
                ) from None
            if module not in self.plugins:
                self.plugins.append(module)


#: The entry-point group an installed package names its plugin modules under
#: (``[project.entry-points."nongauss.plugins"] toy = "toy_package.transform"``).
ENTRY_POINT_GROUP = "nongauss.plugins"


def entry_point_plugins() -> list[str]:
    """The plugin modules installed packages declare under :data:`ENTRY_POINT_GROUP`,
    sorted by entry-point name (one order on every machine)."""
    points = sorted(importlib.metadata.entry_points(group=ENTRY_POINT_GROUP), key=lambda p: p.name)
    return [point.module for point in points]


#: The paper lists the à trous products before the OWT's, curvelets before ridgelets.
_PRODUCT_ORDER = {"atrous": 0, "owt": 1, "curvelet": 0, "ridgelet": 1}


# The built-in transforms, in the order of the paper's tables.


def _ridgelet_instances(name: str, options: Options) -> list[tuple[str, dict]]:
    shared = {k: v for k, v in options.items() if k != "block_sizes"}
    return [(f"{name}{size}", shared | {"block_size": size}) for size in options["block_sizes"]]


def _check_owt_options(options: Options) -> None:
    try:
        check_wavelet(options["wavelet"])
    except ValueError as error:
        raise ValueError(f"wavelet: {error}") from None


def _curvelet_labels(options: Options) -> list[str]:
    sizes = geometry.curvelet_block_sizes(options["n_scales"], options["min_block_size"])
    return [
        f"{j},{r}" for j, size in enumerate(sizes, 1) for r in range(1, n_ridgelet_scales(size) + 1)
    ]


def _curvelet_pixels(options: Options) -> tuple[int, str]:
    sizes = geometry.curvelet_block_sizes(options["n_scales"], options["min_block_size"])
    blocks = max(geometry.min_pixels_blocks(size, options["overlap"]) for size in sizes)
    return max(blocks, geometry.min_pixels_atrous(options["n_scales"])), "transforms.curvelet"


#: The paper's transforms (section 2), in the order of its tables.
BUILT_IN_TRANSFORMS: tuple[Transform, ...] = (
    Transform(
        name="owt",
        function=owt,
        band_labels=lambda o: [f"{j},{d}" for j in range(1, o["n_scales"] + 1) for d in (1, 2, 3)],
        min_pixels=lambda o: (geometry.min_pixels_owt(o["n_scales"]), "transforms.owt.n_scales"),
        title=lambda name: "Bi-orthogonal Wavelet",
        short=lambda name: "OWT",
        product_role="wavelet",
        cost=TransformCost(peak_bytes=30.0, retained_bytes=8.0, nanoseconds=40.0),
        check_options=_check_owt_options,
    ),
    Transform(
        name="atrous",
        function=atrous,
        band_labels=lambda o: [str(j) for j in range(1, o["n_scales"] + 1)],
        min_pixels=lambda o: (
            geometry.min_pixels_atrous(o["n_scales"]),
            "transforms.atrous.n_scales",
        ),
        title=lambda name: "à trous WT",
        short=lambda name: "AT",
        product_role="wavelet",
        shares_planes=True,
        cost=TransformCost(peak_bytes=95.0, retained_bytes=40.0, nanoseconds=120.0),
    ),
    Transform(
        name="ridgelet",
        function=ridgelet,
        band_labels=lambda o: [str(r) for r in range(1, n_ridgelet_scales(o["block_size"]))],
        min_pixels=lambda o: (
            max(geometry.min_pixels_blocks(size, o["overlap"]) for size in o["block_sizes"]),
            "transforms.ridgelet.block_sizes",
        ),
        title=lambda name: f"Local ridgelets (B = {name.removeprefix('ridgelet')})",
        short=lambda name: name.replace("ridgelet", "R"),
        expand=_ridgelet_instances,
        product_role="directional",
        takes_workspace=True,
        instance_min_pixels=lambda o: geometry.min_pixels_blocks(o["block_size"], o["overlap"]),
        cost=TransformCost(peak_bytes=180.0, retained_bytes=62.0, nanoseconds=130.0),
    ),
    Transform(
        name="curvelet",
        function=curvelet,
        band_labels=_curvelet_labels,
        min_pixels=_curvelet_pixels,
        title=lambda name: "Curvelets",
        short=lambda name: "CUR",
        product_role="directional",
        shares_planes=True,
        takes_workspace=True,
        cost=TransformCost(peak_bytes=520.0, retained_bytes=256.0, nanoseconds=700.0),
    ),
)


# The built-in sky components (paper section 3; docs/simulations.md).


def _simulate_cmb(settings, rng, context):
    geometry_ = (settings.map.n_pixels, settings.map.pixel_arcmin)
    if settings.cmb_lensed:
        spectra = context.get("lensing") or cached_lensing_spectra(settings.cosmology)
        return synthesise_lensed_cmb(spectra, *geometry_, rng)
    spectrum = context.get("spectrum") or compute_cmb_spectrum(settings.cosmology)
    return synthesise_cmb(spectrum, *geometry_, rng)


def _simulate_ksz(settings, rng, context):
    geometry_ = (settings.map.n_pixels, settings.map.pixel_arcmin)
    return synthesise_ksz(
        settings.cosmology, settings.ksz, *geometry_, rng, context.get("cluster_model")
    )


def _simulate_strings(settings, rng, context):
    geometry_ = (settings.map.n_pixels, settings.map.pixel_arcmin)
    return synthesise_strings(settings.cosmology, settings.strings, *geometry_, rng)


def _simulate_sources(settings, rng, context):
    return synthesise_study_sources(settings, rng)


def _simulate_tsz(settings, rng, context):
    # the very clusters of the realisation's KSZ map: the KSZ's stream, not its own
    ksz_rng = generator(settings.root_seed, "ksz", context["realisation"])
    return synthesise_study_tsz(settings, ksz_rng, context.get("cluster_model")), None


_SKY = ("map", "root_seed", "cosmology")
_CODE = COMPONENT_STREAM_CODES
#: The paper's sky components (section 3).
BUILT_IN_COMPONENTS: tuple[Component, ...] = (
    Component("cmb", "CMB", _CODE["cmb"], _simulate_cmb, config_sections=(*_SKY, "cmb")),
    Component("ksz", "KSZ", _CODE["ksz"], _simulate_ksz, config_sections=(*_SKY, "ksz")),
    Component(
        "cs",
        "CS",
        _CODE["cs"],
        _simulate_strings,
        per_realisation=False,
        config_sections=(*_SKY, "strings"),
    ),
    Component(
        "ps",
        "point sources",
        _CODE["ps"],
        _simulate_sources,
        config_sections=(*_SKY, "sources", "instrument"),
        contaminant=True,
        enabled=lambda settings: settings.sources.enabled,
    ),
    Component(
        "tsz",
        "tSZ residual",
        _CODE["tsz"],
        _simulate_tsz,
        config_sections=(*_SKY, "ksz", "tsz", "instrument"),
        contaminant=True,
        enabled=lambda settings: settings.tsz_residual > 0,
    ),
)


def default_registry() -> Registry:
    """A new registry of the paper's five transforms (four entries: the ridgelet's block
    sizes are instances of one) and its three sky components, and no plugin.

    Examples
    --------
    >>> registry = default_registry()
    >>> sorted(registry.components)
    ['cmb', 'cs', 'ksz', 'ps', 'tsz']
    >>> registry.transform_of("ridgelet32").name
    'ridgelet'
    """
    registry = Registry()
    for transform in BUILT_IN_TRANSFORMS:
        registry.register_transform(transform)
    for component in BUILT_IN_COMPONENTS:
        registry.register_component(component)
    return registry


#: This process's registry: the built-ins and what the imported plugins added.
REGISTRY: Registry = default_registry()
TRANSFORMS: dict[str, Transform] = REGISTRY.transforms
COMPONENTS: dict[str, Component] = REGISTRY.components
IMPORTED_PLUGINS: list[str] = REGISTRY.plugins
# What a plugin module calls (docs/extending.md): the process registry's methods.
register_transform = REGISTRY.register_transform
register_component = REGISTRY.register_component
import_plugins = REGISTRY.import_plugins
transform_instances = REGISTRY.transform_instances
transform_cost = REGISTRY.transform_cost
transform_of = REGISTRY.transform_of
product_pairs = REGISTRY.product_pairs
