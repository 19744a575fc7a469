"""Curved skies cut into flat patches: HEALPix and CAR (WCS) maps (docs/masks.md, "Skies").

The transforms work on flat square maps (paper §3: 500² pixels of 1.5′). A sky map is
cut into gnomonic (tangent-plane) patches, each a square of ``n_pixels`` pixels of
``pixel_arcmin`` around a centre, sampled at each patch pixel's direction (the nearest
HEALPix pixel; a CAR map bilinearly). The mask goes with the map: a HEALPix UNSEEN or
NaN pixel, or a 0 of the given mask, is unobserved in the patch, and so is any patch
pixel outside a CAR map's footprint. Needs ``healpy`` (``pip install -e ".[sky]"``).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "MAP_PIXELS_PER_PATCH_PIXEL",
    "Patch",
    "default_pixel_arcmin",
    "analyse_patches",
    "car_patch",
    "healpix_patch",
    "patch_centres",
    "patches_of_healpix",
]


#: A patch pixel spans this many of the sky map's pixels by default: a pixelised sky
#: sampled finer is not Gaussian at the finest scales (Gaussian CMB at nside 1024, 23
#: patches combined: à trous scale 1 𝒦 = 4.8 at 2 map pixels a patch pixel, 1.2 at 3).
MAP_PIXELS_PER_PATCH_PIXEL = 3.0


def default_pixel_arcmin(map_pixel_arcmin: float) -> float:
    """The default patch pixel: :data:`MAP_PIXELS_PER_PATCH_PIXEL` of the map's pixels."""
    return MAP_PIXELS_PER_PATCH_PIXEL * map_pixel_arcmin


@dataclass(frozen=True)
class Patch:
    """A flat patch: its centre (degrees), its map and its observed pixels."""

    lon: float
    lat: float
    image: np.ndarray
    observed: np.ndarray

    @property
    def observed_fraction(self) -> float:
        return float(self.observed.mean())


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
    from nongauss.flatsky import HEALPIX_UNSEEN

    with np.errstate(invalid="ignore"):
        return ~np.isfinite(values) | np.isclose(values, HEALPIX_UNSEEN, rtol=1e-6)


def healpix_patch(
    sky: np.ndarray,
    lon: float,
    lat: float,
    n_pixels: int = 500,
    pixel_arcmin: float = 1.5,
    mask: np.ndarray | None = None,
    interpolation: str = "bilinear",
) -> Patch:
    """The gnomonic patch of HEALPix map ``sky`` (RING order) centred on (lon, lat) in
    degrees; ``mask`` a HEALPix map of 1 (observed) and 0, or None (UNSEEN/NaN only).

    "bilinear" interpolates between the four nearest HEALPix pixels (healpy's
    ``get_interp_val``), "nearest" takes the pixel holding each direction; a patch pixel
    is observed when every HEALPix pixel it draws on is.
    """
    healpy = _healpy()
    sky = np.asarray(sky, dtype=np.float64)
    nside = healpy.npix2nside(sky.size)
    x, y, z = _directions(lon, lat, n_pixels, pixel_arcmin)
    bad = _unobserved(sky)
    if mask is not None:
        mask = np.asarray(mask)
        if mask.shape != sky.shape:
            raise ValueError(f"mask has {mask.size} pixels, the HEALPix map {sky.size}")
        bad |= mask < 0.5
    if interpolation == "nearest":
        pixels = healpy.vec2pix(nside, x, y, z)
        image, observed = sky[pixels], ~bad[pixels]
    elif interpolation == "bilinear":
        theta, phi = healpy.vec2ang(np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1))
        neighbours, weights = healpy.get_interp_weights(nside, theta, phi)
        clean = np.where(bad, 0.0, sky)
        image = (clean[neighbours] * weights).sum(axis=0).reshape(x.shape)
        observed = ~bad[neighbours].any(axis=0).reshape(x.shape)
    else:
        raise ValueError(f"interpolation {interpolation!r}: expected 'bilinear' or 'nearest'")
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
    projection), sampled bilinearly; pixels outside the map or near a masked one (NaN,
    UNSEEN, a 0 of ``mask``) are unobserved."""
    from scipy.ndimage import map_coordinates

    healpy = _healpy()
    x, y, z = _directions(lon, lat, n_pixels, pixel_arcmin)
    theta, phi = healpy.vec2ang(np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1))
    # (lon, lat) in the map's own celestial frame: the centre is given in that frame
    column, row = wcs.celestial.world_to_pixel_values(np.degrees(phi), 90.0 - np.degrees(theta))
    image = np.asarray(image, dtype=np.float64)
    bad = _unobserved(image)
    if mask is not None:
        mask = np.asarray(mask)
        if mask.shape != image.shape:
            raise ValueError(f"mask has shape {mask.shape}, the map {image.shape}")
        bad |= mask < 0.5
    coordinates = np.stack([row, column])
    values = map_coordinates(np.where(bad, 0.0, image), coordinates, order=1, cval=np.nan)
    # a patch pixel is observed when none of its four neighbours in the map is masked
    touched = map_coordinates(bad.astype(np.float64), coordinates, order=1, cval=1.0)
    observed = (touched == 0) & np.isfinite(values)
    shape = (n_pixels, n_pixels)
    observed = observed.reshape(shape)
    return Patch(lon, lat, np.where(observed, values.reshape(shape), 0.0), observed)


def patch_centres(n_pixels: int = 500, pixel_arcmin: float = 1.5) -> list[tuple[float, float]]:
    """Centres (lon, lat) in degrees of patches tiling the sphere: rings of latitude one
    patch side apart, and along each ring as many patches as its circumference holds."""
    side = n_pixels * pixel_arcmin / 60.0
    centres = []
    for lat in np.arange(-90.0 + side / 2, 90.0, side):
        count = max(1, int(np.floor(360.0 * np.cos(np.radians(lat)) / side)))
        centres += [(float(lon), float(lat)) for lon in np.arange(count) * 360.0 / count]
    return centres


def patches_of_healpix(
    sky: np.ndarray,
    n_pixels: int = 500,
    pixel_arcmin: float = 1.5,
    mask: np.ndarray | None = None,
    min_observed: float = 0.5,
    centres: list[tuple[float, float]] | None = None,
) -> Iterator[Patch]:
    """The patches of ``centres`` (default: :func:`patch_centres`, tiling the sphere)
    with at least ``min_observed`` of their pixels observed."""
    for lon, lat in centres if centres is not None else patch_centres(n_pixels, pixel_arcmin):
        patch = healpix_patch(sky, lon, lat, n_pixels, pixel_arcmin, mask)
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

    from nongauss.analysis import analyse_against_twins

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
