"""Masked maps: the observed pixels, their fill, and each band's valid coefficients.

A mask is 1 where the sky is observed and 0 where it is not (point-source holes,
survey edges, HEALPix UNSEEN pixels). The transforms need every pixel, so the masked
ones are filled first (:func:`fill_masked`); then each band keeps only the coefficients
that the fill cannot reach (docs/masks.md):

- the OWT and the à trous bands: a coefficient is kept when the share of its filter's
  weight (absolute values) on masked pixels is at most ``max_masked_weight`` (0: its
  support does not touch a masked pixel). That share is the same transform with
  absolute-valued filters applied to the indicator of the masked pixels.
- ridgelet and curvelet blocks: every coefficient of a block depends on all its pixels,
  so a block is kept when at least ``min_observed`` of its pixels are observed; the
  MAD renormalisation then runs over the kept blocks only.

A band left with fewer than :data:`MIN_COEFFICIENTS` coefficients is NaN, its note
saying so. A map and its Gaussian twins go through the same mask, fill and validity
(:func:`nongauss.analyse_against_twins`), so 𝒦 compares like with like.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from nongauss.flatsky import HEALPIX_UNSEEN
from nongauss.seeds import generator

if TYPE_CHECKING:
    from nongauss.parameters import Settings

__all__ = [
    "FILL_METHODS",
    "MIN_COEFFICIENTS",
    "MIN_OBSERVED_BLOCKS",
    "MaskRule",
    "check_mask",
    "disc_holes",
    "fill_masked",
    "observed_pixels",
    "point_source_mask",
    "study_mask",
]

#: Fewer surviving coefficients than this make a band's statistics NaN.
MIN_COEFFICIENTS = 100
#: A ridgelet or curvelet band needs this many observed blocks: its MAD renormalisation
#: runs over them, and over fewer it is noise (a Gaussian band's kurtosis then swings by
#: tens of its twins' scatter: measured, docs/masks.md).
MIN_OBSERVED_BLOCKS = 20
#: How masked pixels are filled before the transforms.
FILL_METHODS = ("diffusion", "mean")


@dataclass(frozen=True)
class MaskRule:
    """Which coefficients of a masked map count (docs/masks.md).

    ``observed`` is the mask (True: observed); ``max_masked_weight`` the largest share
    of a wavelet coefficient's filter weight allowed on masked pixels; ``min_observed``
    the smallest observed fraction of a ridgelet or curvelet block.
    """

    observed: np.ndarray
    max_masked_weight: float = 0.0
    min_observed: float = 1.0

    @property
    def masked(self) -> np.ndarray:
        """1.0 on masked pixels, 0.0 on observed ones (float64)."""
        return (~self.observed).astype(np.float64)


def check_mask(mask: Any, shape: tuple[int, ...], name: str = "mask") -> np.ndarray:
    """``mask`` as a boolean array (True: observed), or a ValueError naming the problem:
    not of the map's shape, values other than 0 and 1, NaN, or nothing observed."""
    array = np.asarray(mask)
    if array.shape != tuple(shape):
        raise ValueError(f"{name} has shape {array.shape}, expected the map's {tuple(shape)}")
    if array.dtype != bool:
        if not np.issubdtype(array.dtype, np.number) or np.iscomplexobj(array):
            raise ValueError(f"{name} must hold 0 and 1, got dtype {array.dtype}")
        values = np.unique(array)
        if not np.all(np.isin(values, (0, 1))):
            shown = ", ".join(f"{v:g}" for v in values[~np.isin(values, (0, 1))][:3])
            raise ValueError(f"{name} must hold only 0 (masked) and 1 (observed), found {shown}")
        array = array == 1
    if not array.any():
        raise ValueError(f"{name} observes no pixel (all 0)")
    return array


def fill_masked(
    image: np.ndarray, observed: np.ndarray, method: str = "diffusion", iterations: int = 200
) -> np.ndarray:
    """``image`` with its masked pixels filled, the observed ones untouched (float64).

    "mean": the observed pixels' mean. "diffusion": harmonic inpainting, the masked
    pixels relaxed to the average of their four neighbours (Jacobi, ``iterations``
    sweeps from the mean; a hole of radius r pixels converges in about r² sweeps), so
    that the fill continues the field smoothly into small holes.
    """
    if method not in FILL_METHODS:
        raise ValueError(f"fill method {method!r}: expected one of {list(FILL_METHODS)}")
    filled = np.array(image, dtype=np.float64)
    holes = ~observed
    if not holes.any():
        return filled
    filled[holes] = filled[observed].mean()
    if method == "mean":
        return filled
    rows, cols = np.nonzero(holes)
    n0, n1 = filled.shape
    # neighbours by reflection at the edges (as the transforms' mirror boundary), as
    # flat indices: a 1-D take is ~3x faster than numpy's 2-D fancy indexing
    up, down = np.abs(rows - 1), (n0 - 1) - np.abs(n0 - 2 - rows)
    left, right = np.abs(cols - 1), (n1 - 1) - np.abs(n1 - 2 - cols)
    here = rows * n1 + cols
    above, below = up * n1 + cols, down * n1 + cols
    before, after = rows * n1 + left, rows * n1 + right
    flat = filled.reshape(-1)  # a view: the sweeps write into filled
    for _ in range(iterations):
        flat[here] = 0.25 * (flat[above] + flat[below] + flat[before] + flat[after])
    return filled


def disc_holes(shape: tuple[int, int], centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """True on the pixels whose centre lies within ``radii`` of ``centres`` (n × 2, in
    pixels, pixel i spanning [i, i + 1) along each axis); discs are clipped at the map's
    edges (the transforms do not wrap). One batch over every disc, no loop."""
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    radii = np.broadcast_to(np.asarray(radii, dtype=np.float64), (centres.shape[0],))
    holes = np.zeros(shape, dtype=bool)
    if centres.shape[0] == 0:
        return holes
    reach = int(np.ceil(radii.max())) + 1
    offsets = np.arange(-reach, reach + 1)
    d0, d1 = np.meshgrid(offsets, offsets, indexing="ij")
    pixels = np.floor(centres)[:, None, :] + np.stack([d0.ravel(), d1.ravel()], axis=1)
    distance = np.hypot(*(pixels + 0.5 - centres[:, None, :]).transpose(2, 0, 1))
    inside = distance <= radii[:, None]
    rows, cols = pixels[inside].astype(int).T
    keep = (rows >= 0) & (rows < shape[0]) & (cols >= 0) & (cols < shape[1])
    holes[rows[keep], cols[keep]] = True
    return holes


def point_source_mask(
    shape: tuple[int, int],
    rng: np.random.Generator,
    n_holes: int = 200,
    radius_pixels: tuple[float, float] = (2.0, 6.7),
    edge_pixels: int = 0,
) -> np.ndarray:
    """A mask of ``n_holes`` discs of radius drawn uniformly in ``radius_pixels`` at
    uniform positions (point sources cut out), and a survey edge: the last
    ``edge_pixels`` columns unobserved. True: observed."""
    observed = np.ones(shape, dtype=bool)
    if n_holes:
        centres = rng.uniform(0, 1, (n_holes, 2)) * np.array(shape)
        radii = rng.uniform(*radius_pixels, n_holes)
        observed &= ~disc_holes(shape, centres, radii)
    if edge_pixels:
        observed[:, shape[1] - edge_pixels :] = False
    return observed


def observed_pixels(image: Any, mask: Any = None) -> tuple[np.ndarray, np.ndarray | None]:
    """(the map with its masked pixels set to 0, the observed pixels or None if no mask).

    The mask is ``mask`` (1 observed, 0 not; any array of the map's shape), the string
    "unseen" (the map's own NaN, infinite and HEALPix UNSEEN pixels), and a numpy masked
    array's own mask, combined. A map without a mask is returned as it is.
    """

    observed = None
    if isinstance(image, np.ma.MaskedArray):
        observed = ~np.ma.getmaskarray(image)
        image = np.ma.getdata(image)
    array = np.asarray(image)
    if isinstance(mask, str):
        if mask != "unseen":
            raise ValueError(f"mask {mask!r}: expected an array of 0 and 1, or 'unseen'")
        if not np.issubdtype(array.dtype, np.number):
            raise ValueError(f"image must hold real numbers, got dtype {array.dtype}")
        given = np.isfinite(array) & ~np.isclose(array, HEALPIX_UNSEEN, rtol=1e-6)
        observed = given if observed is None else observed & given
    elif mask is not None:
        given = check_mask(mask, array.shape)
        observed = given if observed is None else observed & given
    if observed is None:
        return array, None
    if array.ndim != 2 or observed.shape != array.shape:
        raise ValueError(f"image must be a 2-D array of the mask's shape, got {array.shape}")
    if not observed.any():
        raise ValueError("the mask observes no pixel of the map")
    return np.where(observed, array, 0.0), observed


def study_mask(settings: Settings) -> np.ndarray | None:
    """The study's mask (``mask`` section), fixed by the root seed; None when off."""

    rule = settings.mask
    if not rule.enabled:
        return None
    pixel = settings.map.pixel_arcmin
    side = settings.map.n_pixels
    rng = generator(settings.root_seed, "mask", 0)
    return point_source_mask(
        (side, side),
        rng,
        rule.holes,
        (rule.radius_arcmin[0] / pixel, rule.radius_arcmin[1] / pixel),
        int(round(rule.edge_arcmin / pixel)),
    )
