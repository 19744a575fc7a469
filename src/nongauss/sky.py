"""Curved skies cut into flat patches: HEALPix and CAR (WCS) maps (docs/masks.md, "Skies").

The transforms work on flat square maps (paper §3: 500² pixels of 1.5′). A sky map is
cut into gnomonic (tangent-plane) patches, each a square of ``n_pixels`` pixels of
``pixel_arcmin`` around a centre. By default a patch pixel is the map's own pixel
(HEALPix: ``nside2resol``) and a patch is at most :data:`MAX_SIDE_DEG` across (500
pixels when they fit), so that the tangent plane stays close to the sphere.

A HEALPix map is resampled harmonically by default: its a_ℓm (``map2alm``, 3
iterations, ℓ < 3·nside) are synthesised exactly at each patch pixel's direction
(``ducc0.sht.synthesis_general``), so that a Gaussian sky gives a Gaussian patch; the
"bilinear" and "nearest" look-ups of the pixels are kept as options (they draw the
pixelisation into the finest bands: measured in docs/masks.md). A CAR map is resampled
by a cubic spline. The patches of :func:`patch_centres` overlap; each direction
belongs to the patch whose centre is nearest (:func:`owned_pixels`), so the patches
analysed are disjoint and cover the sphere. The mask goes with the map: a HEALPix
UNSEEN or NaN pixel, or a 0 of the given mask, is unobserved in the patch (and, with
the harmonic resampling, a margin around it), and so is any patch pixel outside a CAR
map's footprint. Needs ``healpy`` and ``ducc0`` (``pip install -e ".[sky]"``).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from nongauss.analysis import analyse_against_twins
from nongauss.flatsky import HEALPIX_UNSEEN

__all__ = [
    "MAX_SIDE_DEG",
    "MIN_PATCH_PIXELS",
    "Patch",
    "analyse_patches",
    "car_patch",
    "check_patch_geometry",
    "default_patch_pixels",
    "default_pixel_arcmin",
    "healpix_alm",
    "healpix_patch",
    "owned_pixels",
    "patch_centres",
    "patches_of_healpix",
]

#: Largest patch side (degrees): beyond, the gnomonic plane stretches the sky at the
#: patch's corners by more than 1/cos³(~14°) − 1 ≈ 9 % in area.
MAX_SIDE_DEG = 20.0
#: Smallest patch side in pixels (the transforms' own minimum, docs/transforms.md).
MIN_PATCH_PIXELS = 64
#: Ring spacing and along-ring spacing of the tiling, in patch sides. Neighbouring rings
#: hold different numbers of patches, so a centre's nearest-centre cell reaches up to
#: step/2 + step/8 from it (a hexagon's vertex): 0.75 keeps that (0.47 side) inside the
#: patch's half side, and every direction lies in the square of its nearest centre.
TILING_STEP = 0.75


def default_pixel_arcmin(map_pixel_arcmin: float) -> float:
    """The default patch pixel: the map's own pixel (harmonic resampling keeps a
    Gaussian sky Gaussian at it; docs/masks.md)."""
    return float(map_pixel_arcmin)


def default_patch_pixels(pixel_arcmin: float) -> int:
    """500 pixels a side (the paper's), or as many as :data:`MAX_SIDE_DEG` holds."""
    return int(min(500, np.floor(MAX_SIDE_DEG * 60.0 / pixel_arcmin)))


def check_patch_geometry(n_pixels: int, pixel_arcmin: float) -> None:
    """Refuse a patch too large for the tangent plane or too small for the transforms,
    naming the sizes that fit."""
    if not 0 < pixel_arcmin <= 60:
        raise ValueError(f"patch pixel {pixel_arcmin}′: expected (0, 60]′")
    side = n_pixels * pixel_arcmin / 60.0
    fit = int(np.floor(MAX_SIDE_DEG * 60.0 / pixel_arcmin))
    if fit < MIN_PATCH_PIXELS:
        raise ValueError(
            f"patch pixels of {pixel_arcmin:.3g}′: {MIN_PATCH_PIXELS} of them span "
            f"{MIN_PATCH_PIXELS * pixel_arcmin / 60:.1f}°, more than the {MAX_SIDE_DEG:g}° "
            f"a gnomonic patch may; give pixels of at most "
            f"{MAX_SIDE_DEG * 60 / MIN_PATCH_PIXELS:.3g}′ "
            "(a finer map, or --pixel-arcmin)"
        )
    if side > MAX_SIDE_DEG or n_pixels < MIN_PATCH_PIXELS:
        raise ValueError(
            f"patches of {n_pixels} pixels of {pixel_arcmin:.3g}′ ({side:.1f}° a side): "
            f"expected {MIN_PATCH_PIXELS} to {fit} pixels ({MAX_SIDE_DEG:g}° at most: the "
            "tangent plane distorts larger patches)"
        )


@dataclass(frozen=True)
class Patch:
    """A flat patch: its centre (degrees), its map and its observed pixels; ``owned``
    the pixels it owns in a tiling (:func:`owned_pixels`; None: all)."""

    lon: float
    lat: float
    image: np.ndarray
    observed: np.ndarray
    owned: np.ndarray | None = None

    @property
    def observed_fraction(self) -> float:
        """The observed share of the pixels the patch owns."""
        if self.owned is None:
            return float(self.observed.mean())
        return float(self.observed.sum() / max(1, self.owned.sum()))

    def owning(self, owned: np.ndarray) -> Patch:
        """This patch keeping the pixels of ``owned`` only (the others unobserved)."""
        observed = self.observed & owned
        return Patch(self.lon, self.lat, np.where(observed, self.image, 0.0), observed, owned)


def _healpy():
    try:
        import healpy
    except ImportError:
        raise ImportError(
            "sky maps need healpy: pip install -e '.[sky]' (or pip install healpy)"
        ) from None
    return healpy


def _projector(lon: float, lat: float, n_pixels: int, pixel_arcmin: float):
    healpy = _healpy()
    return healpy.projector.GnomonicProj(
        rot=(lon, lat, 0.0), xsize=n_pixels, ysize=n_pixels, reso=pixel_arcmin
    )


def _directions(lon: float, lat: float, n_pixels: int, pixel_arcmin: float) -> np.ndarray:
    """Unit vectors (3, n, n) of the patch's pixel centres."""
    projector = _projector(lon, lat, n_pixels, pixel_arcmin)
    x, y = projector.ij2xy()
    return np.asarray(projector.xy2vec(x, y))


def _unobserved(values: np.ndarray) -> np.ndarray:
    """NaN, ±inf or UNSEEN (to 10⁻⁶, as np.isclose's rtol, without its passes)."""
    unseen = np.abs(values - HEALPIX_UNSEEN) <= 1e-6 * abs(HEALPIX_UNSEEN)
    return ~np.isfinite(values) | unseen


def _healpix_unobserved(sky: np.ndarray, mask: np.ndarray | None) -> np.ndarray:
    bad = _unobserved(sky)
    if mask is not None:
        mask = np.asarray(mask, dtype=np.float64)
        if mask.shape != sky.shape:
            raise ValueError(f"mask has {mask.size} pixels, the HEALPix map {sky.size}")
        bad |= ~(mask > 0.5) | ~np.isfinite(mask)
    return bad


def healpix_alm(sky: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
    """The a_ℓm (healpy's order, ℓ ≤ 3·nside − 1) of HEALPix map ``sky``, its unobserved
    pixels (UNSEEN, NaN, a 0 of ``mask``) filled with the observed mean first."""
    sky = np.asarray(sky, dtype=np.float64)
    return _healpix_alm(sky, _healpix_unobserved(sky, mask))


def _healpix_alm(sky: np.ndarray, bad: np.ndarray) -> np.ndarray:
    healpy = _healpy()
    nside = healpy.npix2nside(sky.size)
    if bad.all():
        raise ValueError("no pixel of the HEALPix map is observed")
    filled = np.where(bad, sky[~bad].mean(), sky)
    return healpy.map2alm(filled, lmax=3 * nside - 1, iter=3, use_pixel_weights=False)


def _synthesis(alm: np.ndarray, theta: np.ndarray, phi: np.ndarray, lmax: int) -> np.ndarray:
    try:
        import ducc0
    except ImportError:
        raise ImportError(
            "harmonic resampling needs ducc0: pip install -e '.[sky]' (or pip install ducc0)"
        ) from None
    location = np.stack([theta, phi], axis=1).astype(np.float64)
    values = ducc0.sht.synthesis_general(
        alm=np.asarray(alm, dtype=np.complex128)[None],
        spin=0,
        lmax=lmax,
        loc=location,
        epsilon=1e-10,
        nthreads=1,  # one thread: the same bits whatever the machine's cores
    )
    return values[0]


#: Patch pixels this close (in patch pixels) to an unobserved one are unobserved too,
#: with the harmonic resampling: the filled hole rings at the band limit's scale.
HARMONIC_MARGIN = 2


def healpix_patch(
    sky: np.ndarray,
    lon: float,
    lat: float,
    n_pixels: int = 500,
    pixel_arcmin: float = 1.5,
    mask: np.ndarray | None = None,
    interpolation: str = "harmonic",
    alm: np.ndarray | None = None,
) -> Patch:
    """The gnomonic patch of HEALPix map ``sky`` (RING order) centred on (lon, lat) in
    degrees; ``mask`` a HEALPix map of 1 (observed) and 0, or None (UNSEEN/NaN only).

    "harmonic" (the default) synthesises the map's a_ℓm (``alm``: :func:`healpix_alm`,
    computed here if not given) at each patch pixel's direction; "bilinear" interpolates
    between the four nearest HEALPix pixels (healpy's ``get_interp_weights``),
    "nearest" takes the pixel holding each direction. A patch pixel is observed when
    every HEALPix pixel it draws on is (harmonic: the four nearest, and
    :data:`HARMONIC_MARGIN` patch pixels around).
    """
    if interpolation not in ("harmonic", "bilinear", "nearest"):
        raise ValueError(
            f"interpolation {interpolation!r}: expected 'harmonic', 'bilinear' or 'nearest'"
        )
    sky = np.asarray(sky, dtype=np.float64)
    bad = _healpix_unobserved(sky, mask)
    directions = _directions(lon, lat, n_pixels, pixel_arcmin)
    return _healpix_patch(sky, bad, lon, lat, directions, interpolation, alm)


def _healpix_patch(
    sky: np.ndarray,
    bad: np.ndarray,
    lon: float,
    lat: float,
    directions: np.ndarray,
    interpolation: str,
    alm: np.ndarray | None,
) -> Patch:
    """:func:`healpix_patch` given the sky's unobserved pixels and the patch's pixel
    directions (3, n, n), which :func:`patches_of_healpix` computes once."""
    healpy = _healpy()
    nside = healpy.npix2nside(sky.size)
    x, y, z = directions
    if interpolation == "nearest":
        pixels = healpy.vec2pix(nside, x, y, z)
        image, observed = sky[pixels], ~bad[pixels]
        return Patch(lon, lat, np.where(observed, image, 0.0), observed)
    theta, phi = healpy.vec2ang(np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1))
    neighbours, weights = healpy.get_interp_weights(nside, theta, phi)
    observed = ~bad[neighbours].any(axis=0).reshape(x.shape)
    if interpolation == "bilinear":
        clean = np.where(bad, 0.0, sky)
        image = (clean[neighbours] * weights).sum(axis=0).reshape(x.shape)
    else:
        if alm is None:
            alm = _healpix_alm(sky, bad)
        image = _synthesis(alm, theta, phi, 3 * nside - 1).reshape(x.shape)
        if not observed.all():
            from scipy.ndimage import binary_dilation

            observed = ~binary_dilation(~observed, iterations=HARMONIC_MARGIN)
    return Patch(lon, lat, np.where(observed, image, 0.0), observed)


def car_patch(
    image: np.ndarray,
    wcs: Any,
    lon: float,
    lat: float,
    n_pixels: int = 500,
    pixel_arcmin: float = 1.5,
    mask: np.ndarray | None = None,
) -> Patch:
    """The gnomonic patch of a map with a celestial ``wcs`` (astropy; CAR or any other
    projection), resampled by a cubic spline; pixels outside the map or within
    :data:`HARMONIC_MARGIN` patch pixels of a masked one (NaN, UNSEEN, a 0 of ``mask``)
    are unobserved."""
    from scipy.ndimage import binary_dilation, map_coordinates

    healpy = _healpy()
    x, y, z = _directions(lon, lat, n_pixels, pixel_arcmin)
    theta, phi = healpy.vec2ang(np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1))
    # (lon, lat) in the map's own celestial frame: the centre is given in that frame
    column, row = wcs.celestial.world_to_pixel_values(np.degrees(phi), 90.0 - np.degrees(theta))
    image = np.asarray(image, dtype=np.float64)
    bad = _unobserved(image)
    if mask is not None:
        mask = np.asarray(mask, dtype=np.float64)
        if mask.shape != image.shape:
            raise ValueError(f"mask has shape {mask.shape}, the map {image.shape}")
        bad |= ~(mask > 0.5)
    shape = (n_pixels, n_pixels)
    inside = (row >= 0) & (row <= image.shape[0] - 1) & (column >= 0)
    inside &= column <= image.shape[1] - 1
    if not inside.any() or bad.all():  # off the map (most of a tiling's centres), or
        # nothing observed in it: nothing to resample
        return Patch(lon, lat, np.zeros(shape), np.zeros(shape, dtype=bool))
    # the spline reads beyond the map's edge as its edge ("nearest"): those pixels are
    # outside, unobserved, so their coordinates need no clipping
    coordinates = np.stack([row, column])
    filled = np.where(bad, image[~bad].mean(), image)
    values = map_coordinates(filled, coordinates, order=3, mode="nearest")
    # a patch pixel is observed when none of its four neighbours in the map is masked,
    # nor any within the spline's reach (the margin)
    touched = map_coordinates(bad.astype(np.float64), coordinates, order=1, mode="nearest")
    observed = ((touched == 0) & inside).reshape(shape)
    if not observed.all():
        observed = ~binary_dilation(~observed, iterations=HARMONIC_MARGIN)
    return Patch(lon, lat, np.where(observed, values.reshape(shape), 0.0), observed)


def patch_centres(n_pixels: int = 500, pixel_arcmin: float = 1.5) -> list[tuple[float, float]]:
    """Centres (lon, lat) in degrees of patches tiling the sphere with overlap: a patch
    at each pole, rings of latitude at most :data:`TILING_STEP` sides apart, and along
    each ring enough patches that their spacing at the ring's edge nearer the equator
    is at most that much; with :func:`owned_pixels` the patches cover every direction
    once."""
    side = n_pixels * pixel_arcmin / 60.0
    step = TILING_STEP * side
    n_steps = max(2, int(np.ceil(180.0 / step)))
    spacing = 180.0 / n_steps
    centres = [(0.0, -90.0)]
    for lat in -90.0 + spacing * np.arange(1, n_steps):
        edge = max(abs(lat) - spacing / 2, 0.0)
        count = max(1, int(np.ceil(360.0 * np.cos(np.radians(edge)) / step)))
        centres += [(float(k * 360.0 / count), float(lat)) for k in range(count)]
    centres.append((0.0, 90.0))
    return centres


def _unit_vectors(centres: list[tuple[float, float]]) -> np.ndarray:
    lon, lat = np.radians(np.asarray(centres, dtype=np.float64)).T
    return np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)])


def owned_pixels(
    lon: float,
    lat: float,
    n_pixels: int,
    pixel_arcmin: float,
    centres: list[tuple[float, float]],
) -> np.ndarray:
    """The pixels of the patch centred on (lon, lat) whose direction is nearer its centre
    than any other of ``centres`` (ties to the first): disjoint patches that, with
    :func:`patch_centres`, cover the sphere."""
    directions = _directions(lon, lat, n_pixels, pixel_arcmin)
    return _owned_pixels(lon, lat, n_pixels, pixel_arcmin, centres, directions)


def _owned_pixels(
    lon: float,
    lat: float,
    n_pixels: int,
    pixel_arcmin: float,
    centres: list[tuple[float, float]],
    directions: np.ndarray,
) -> np.ndarray:
    directions = directions.reshape(3, -1)
    vectors = _unit_vectors(centres)
    own = _unit_vectors([(lon, lat)])[:, 0]
    # only the centres whose patch can reach this one's (two diagonals apart)
    side = np.radians(n_pixels * pixel_arcmin / 60.0)
    near = vectors.T @ own > np.cos(min(np.pi, 2 * np.sqrt(2) * side))
    nearest = np.argmax(vectors[:, near].T @ directions, axis=0)
    mine = np.flatnonzero(near)[nearest]
    index = int(np.argmax(vectors.T @ own))
    return (mine == index).reshape(n_pixels, n_pixels)


def patches_of_healpix(
    sky: np.ndarray,
    n_pixels: int = 500,
    pixel_arcmin: float = 1.5,
    mask: np.ndarray | None = None,
    min_observed: float = 0.5,
    centres: list[tuple[float, float]] | None = None,
    interpolation: str = "harmonic",
) -> Iterator[Patch]:
    """The patches of ``centres`` with at least ``min_observed`` of their pixels observed.

    By default the centres tile the sphere (:func:`patch_centres`) and each patch keeps
    only the pixels it owns (:func:`owned_pixels`), so that the patches are disjoint;
    given ``centres`` are cut whole. The a_ℓm are computed once for all patches.
    """
    if interpolation not in ("harmonic", "bilinear", "nearest"):
        raise ValueError(
            f"interpolation {interpolation!r}: expected 'harmonic', 'bilinear' or 'nearest'"
        )
    healpy = _healpy()
    sky = np.asarray(sky, dtype=np.float64)
    bad = _healpix_unobserved(sky, mask)  # once: a full sky's pass costs ~0.1 s
    nside = healpy.npix2nside(sky.size)
    # a patch pixel's nearest HEALPix pixel lies within the patch's half-diagonal and
    # one HEALPix pixel of its centre: a disc without an observed pixel is skipped whole
    half_diagonal = np.arctan(np.sqrt(2) * np.radians(n_pixels * pixel_arcmin / 120.0))
    reach = float(half_diagonal) + 2 * healpy.nside2resol(nside)
    tiled = centres is None
    centres = patch_centres(n_pixels, pixel_arcmin) if tiled else centres
    alm = _healpix_alm(sky, bad) if interpolation == "harmonic" else None
    for lon, lat in centres:
        disc = healpy.query_disc(nside, healpy.ang2vec(lon, lat, lonlat=True), reach)
        if bad[disc].all():
            continue
        directions = _directions(lon, lat, n_pixels, pixel_arcmin)
        owned = None
        if tiled:
            owned = _owned_pixels(lon, lat, n_pixels, pixel_arcmin, centres, directions)
        # a cheap look-up first: a patch too little observed is not synthesised
        probe = _healpix_patch(sky, bad, lon, lat, directions, "nearest", None)
        if (probe if owned is None else probe.owning(owned)).observed_fraction < min_observed:
            continue
        patch = _healpix_patch(sky, bad, lon, lat, directions, interpolation, alm)
        if owned is not None:
            patch = patch.owning(owned)
        if patch.observed_fraction >= min_observed:
            yield patch


def analyse_patches(
    patches: Iterator[Patch] | list[Patch],
    n_twins: int,
    rng: np.random.Generator,
    settings: Any = None,
    transforms: Any = None,
    progress: Any = None,
    jobs: int = 1,
) -> tuple[Any, Any]:
    """Every patch against its own twins (through its mask), and the patches combined.

    Returns ``(per_patch, combined)``: the rows of
    :func:`nongauss.analysis.analyse_against_twins` with the patch's number, centre and
    observed fraction (``jobs``: processes for each patch's twins); and per band the
    patches' mean kurtosis, its error (scatter/√n),
    and, with twins, Stouffer's combination Σ𝒦/√n of the normalised kurtosis (a
    standard normal for a Gaussian sky).
    """
    import pandas as pd

    frames = []
    patches = list(patches)
    if not patches:
        raise ValueError("no patch is observed enough: lower the minimum observed fraction")
    steps = range(len(patches)) if progress is None else progress(range(len(patches)), len(patches))
    for index in steps:
        patch = patches[index]
        mask = None if patch.observed.all() else patch.observed
        table, _ = analyse_against_twins(
            patch.image, n_twins, rng, settings, transforms, mask=mask, jobs=jobs
        )
        table.insert(0, "observed_fraction", patch.observed_fraction)
        table.insert(0, "lat", patch.lat)
        table.insert(0, "lon", patch.lon)
        table.insert(0, "patch", index)
        frames.append(table)
    per_patch = pd.concat(frames, ignore_index=True)
    grouped = per_patch.groupby(["transform", "band"], sort=False)
    combined = grouped.agg(
        n_patches=("kurtosis", "count"),
        kurtosis=("kurtosis", "mean"),
        kurtosis_std=("kurtosis", "std"),
        normalised_kurtosis_sum=("normalised_kurtosis", "sum"),
        n_normalised=("normalised_kurtosis", "count"),
    ).reset_index()
    combined["kurtosis_error"] = combined.pop("kurtosis_std") / np.sqrt(combined["n_patches"])
    combined["combined_normalised_kurtosis"] = combined.pop("normalised_kurtosis_sum") / np.sqrt(
        combined.pop("n_normalised").where(lambda n: n > 0)
    )
    return per_patch, combined
