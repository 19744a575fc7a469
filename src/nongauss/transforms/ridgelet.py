"""Local ridgelet transform (paper §2.3, docs/transforms.md).

The image is cut into B×B blocks (overlapping by default: step ceil(B/2), block
(a, b) starting at pixel (s·a − floor(B/4), s·b − floor(B/4)), ceil(N/s) blocks
per axis, pixels outside the image by the boundary mode). Each block goes through
the RectoPolar Radon transform and the 1-D pyramidal wavelet along its 2B
directions, all blocks at once. Each coefficient T_i(s, t, r) is divided by the
MAD of the same (s, t, r) over all blocks (paper §2.6), and the blocks of the
first and last block row and column are left out of the statistics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from nongauss.blas import one_blas_thread
from nongauss.flatsky import check_map
from nongauss.geometry import MIN_BLOCK_SIZE, block_step, min_pixels_blocks
from nongauss.masks import MIN_OBSERVED_BLOCKS, MaskRule
from nongauss.transforms.bands import Band, centre, check_boundary, working_copy
from nongauss.transforms.radon import half_spectrum_matrices, n_ridgelet_scales, rectopolar_half
from nongauss.transforms.workspace import Workspace, thread_workspace, work_array

__all__ = [
    "WORKING_DTYPE",
    "BlockGrid",
    "block_grid",
    "local_ridgelet_scales",
    "mad",
    "interior_band",
    "observed_blocks",
    "ridgelet",
]

_MAD_SCALE = 0.6745

#: Working precision of the blocks, their Radon transform, the 1-D wavelet and the MAD.
#: Single precision halves the memory traffic of the slowest transforms (curvelet 1.6x
#: faster); coefficients move by ~1e-5 of their scatter, the kurtosis by ~1e-5, far
#: below its sampling error (tests/transforms/test_ridgelet.py). Statistics are float64.
WORKING_DTYPE = np.float32


@dataclass(frozen=True)
class BlockGrid:
    """Block size, step, first offset and number of blocks along each axis."""

    block_size: int
    step: int
    offset: int
    n_blocks: tuple[int, int]


def block_grid(shape: tuple[int, int], block_size: int, overlap: bool = True) -> BlockGrid:
    """The block layout of an image of ``shape``; raises if two interior blocks do not fit.

    With ``exclude_border`` the first and last block of each axis are dropped, so each
    axis needs at least four blocks.
    """
    if int(block_size) != block_size or block_size < MIN_BLOCK_SIZE:
        raise ValueError(f"block_size must be an integer >= {MIN_BLOCK_SIZE}, got {block_size!r}")
    step = block_step(block_size, overlap)
    offset = block_size // 4 if overlap else 0
    n_blocks = tuple(math.ceil(n / step) for n in shape)
    for axis, n in enumerate(shape):
        if n < min_pixels_blocks(block_size, overlap):
            raise ValueError(
                f"image of shape {tuple(shape)} is too small for blocks of {block_size} "
                f"pixels along axis {axis}: expected at least "
                f"{min_pixels_blocks(block_size, overlap)} pixels (four blocks of step "
                f"{step}, two of them interior after the border rule)"
            )
    return BlockGrid(int(block_size), step, offset, n_blocks)


def _block_windows(image: np.ndarray, grid: BlockGrid, boundary: str) -> np.ndarray:
    """All blocks as a strided (n_blocks_0, n_blocks_1, B, B) view of the padded image."""
    mode = check_boundary(boundary)
    size, step, offset = grid.block_size, grid.step, grid.offset
    pads = []
    for n, count in zip(image.shape, grid.n_blocks, strict=True):
        after = step * (count - 1) - offset + size - n
        pads.append((offset, max(after, 0)))
    padded = np.pad(image, pads, mode=mode)
    windows = np.lib.stride_tricks.sliding_window_view(padded, (size, size))
    return windows[::step, ::step][: grid.n_blocks[0], : grid.n_blocks[1]]


def extract_blocks(image: np.ndarray, grid: BlockGrid, boundary: str) -> np.ndarray:
    """All blocks as one (n_blocks_0, n_blocks_1, B, B) array (a copy)."""
    return np.ascontiguousarray(_block_windows(image, grid, boundary))


def blocks_last(
    image: np.ndarray, grid: BlockGrid, boundary: str, workspace: Workspace | None = None
) -> np.ndarray:
    """All blocks as one (B, B, n_blocks_0·n_blocks_1) array, blocks last (a copy, or an
    array of ``workspace``): the layout in which their half-spectrum comes out as the
    Radon gather reads it."""
    windows = _block_windows(image, grid, boundary)
    size, (n0, n1) = grid.block_size, grid.n_blocks
    blocks = work_array(workspace, "blocks", (size, size, n0, n1), image.dtype)
    np.copyto(blocks, windows.transpose(2, 3, 0, 1))
    return blocks.reshape(size, size, n0 * n1)


def _deviation_order_statistics(
    ordered: np.ndarray, centre: np.ndarray, rank: int
) -> tuple[np.ndarray, np.ndarray]:
    """The rank-th and (rank + 1)-th smallest |x − centre| of each sorted row (0-based).

    With the row split at k = n // 2 (centre lies between x[k − 1] and x[k]), the
    deviations are two ascending runs, L[i] = centre − x[k − 1 − i] and
    R[j] = x[k + j] − centre, so the rank-th smallest of their union is found by
    bisection on how many come from L (a dozen vectorised steps), not by sorting the
    deviations again; the values are those |x − centre| would give, bit for bit.
    """
    n_rows, n = ordered.shape
    k = n // 2
    flat = ordered.ravel()
    index = np.int32 if flat.size < 2**31 else np.int64  # half the traffic of int64
    start = np.arange(n_rows, dtype=index) * index(n)

    def left(i: np.ndarray) -> np.ndarray:
        return centre - flat[start + np.clip(k - 1 - i, 0, n - 1)]

    def right(j: np.ndarray) -> np.ndarray:
        return flat[start + np.clip(k + j, 0, n - 1)] - centre

    # The first `taken` of the rank + 1 smallest come from L: lo <= taken <= hi.
    lo = np.full(n_rows, max(0, rank + 1 - (n - k)), dtype=index)
    hi = np.full(n_rows, min(rank + 1, k), dtype=index)
    # L(mid) = centre − flat[left_end − mid], R(rank − mid) = flat[right_end − mid] − centre:
    # within the row while lo < hi (no clipping); a finished row (lo == hi) may read a
    # neighbour's value (at worst flat[−1]), which `& (lo < hi)` discards.
    left_end, right_end = start + index(k - 1), start + index(k + rank)
    for _ in range(int(hi[0] - lo[0]).bit_length()):
        mid = (lo + hi) >> 1
        more = (centre - flat[left_end - mid]) < (flat[right_end - mid] - centre)
        more &= lo < hi
        lo = np.where(more, mid + 1, lo)
        hi = np.where(more, hi, mid)
    taken = lo
    infinity = np.float32(np.inf)
    last = np.maximum(
        np.where(taken > 0, left(taken - 1), -infinity),
        np.where(rank - taken >= 0, right(rank - taken), -infinity),
    )
    following = np.minimum(
        np.where(taken < k, left(taken), infinity),
        np.where(rank + 1 - taken < n - k, right(rank + 1 - taken), infinity),
    )
    return last, following


def mad(values: np.ndarray) -> np.ndarray:
    """median(|x − median(x)|)/0.6745 along the last axis (docs/transforms.md).

    One sort per row gives the median and, through :func:`_deviation_order_statistics`,
    the median deviation (1.2-2.3x faster than two partitions; the same numbers).
    """
    n = values.shape[-1]
    k = n // 2
    # a work array: a fresh one of tens of MB a call is faulted in page by page
    ordered = thread_workspace().array("mad sort", (values.size // n, n), values.dtype)
    np.copyto(ordered, values.reshape(-1, n))
    ordered.sort(axis=-1)
    if n % 2:
        centre = ordered[:, k]
        spread, _ = _deviation_order_statistics(ordered, centre, k)
    else:
        centre = 0.5 * (ordered[:, k - 1] + ordered[:, k])
        below, above = _deviation_order_statistics(ordered, centre, k - 1)
        spread = 0.5 * (below + above)
    return (spread / _MAD_SCALE).reshape(values.shape[:-1])


@one_blas_thread()
def local_ridgelet_scales(
    image: np.ndarray,
    block_size: int,
    overlap: bool = True,
    boundary: str = "mirror",
    normalise: bool = True,
    dtype: type = WORKING_DTYPE,
    keep: np.ndarray | None = None,
    n_scales: int | None = None,
    workspace: Workspace | None = None,
    name: str = "coefficients",
) -> tuple[list[np.ndarray], BlockGrid]:
    """Every 1-D scale (details, then coarse) of the local ridgelet transform, or the
    first ``n_scales`` of them (the ridgelet bands leave the coarse one out: it is not
    computed; the MAD of each coefficient is its own, so the others do not change).

    Scale s is an array (2B directions, ceil(B/2^s) positions, n_blocks_0, n_blocks_1)
    of ``dtype`` (the working precision, :data:`WORKING_DTYPE` unless asked); give it
    a :func:`~nongauss.transforms.bands.working_copy` of a map, not a map of absolute
    values, so that the precision holds the fluctuations.
    All blocks go through one batched half-spectrum DFT
    (:func:`~nongauss.transforms.radon.half_spectrum_planes`), one gather, one matrix
    product for all scales; with ``normalise`` each coefficient is divided by the MAD of its
    (scale, direction, position) over all blocks, in one call; over the blocks ``keep``
    only (an (n_blocks_0, n_blocks_1) boolean array: a masked map's observed blocks) if given.
    With a ``workspace`` the coefficients are its array ``name``
    (:mod:`nongauss.transforms.workspace`): the scales are valid until its next use.
    """
    grid = block_grid(image.shape, block_size, overlap)
    n0, n1 = grid.n_blocks
    # Blocks on the last axis throughout: (2B, 2U, n) samples, (2B, ΣN_s, n) coefficients,
    # so that the MAD runs along contiguous memory in one call.
    # The blocks, their half-spectrum and samples are work arrays, kept for the next call.
    workspace = thread_workspace()
    blocks = blocks_last(np.asarray(image, dtype=dtype), grid, boundary, workspace)
    samples = rectopolar_half(blocks, workspace)
    transform = half_spectrum_matrices(block_size, dtype)
    widths = transform.widths[:n_scales]
    weights = transform.weights[:, : sum(widths)]
    coefficients = work_array(workspace, name, (weights.shape[0], weights.shape[1], n0 * n1), dtype)
    np.matmul(weights, samples, out=coefficients)
    by_coefficient = coefficients.reshape(-1, n0 * n1)
    if normalise and (keep is None or keep.any()):
        scale = mad(by_coefficient if keep is None else by_coefficient[:, keep.ravel()])
        by_coefficient /= np.where(scale > 0, scale, 1.0)[:, None]
    cube = by_coefficient.reshape(2 * block_size, sum(widths), n0, n1)
    edges = np.cumsum((0, *widths))
    scales = [cube[:, start:stop] for start, stop in zip(edges[:-1], edges[1:], strict=True)]
    return scales, grid


def interior_band(
    label: str,
    scale: np.ndarray,
    exclude_border: bool,
    unit: float = 1.0,
    keep: np.ndarray | None = None,
) -> Band:
    """The band of one scale: :func:`interior_coefficients`, counting those of the
    interior blocks that ``keep`` leaves out (a mask's)."""
    coefficients = interior_coefficients(scale, exclude_border, unit, keep)
    per_block = scale.shape[0] * scale.shape[1]
    interior = scale[0, 0, 1:-1, 1:-1] if exclude_border else scale[0, 0]
    return Band(label, coefficients, masked_out=interior.size * per_block - coefficients.size)


def interior_coefficients(
    scale: np.ndarray, exclude_border: bool, unit: float = 1.0, keep: np.ndarray | None = None
) -> np.ndarray:
    """The coefficients of one scale's non-border blocks (and of the blocks ``keep``, if
    given), (directions, positions, blocks...) in the scale's precision: a view into the
    scale when no mask selects blocks (the statistics read it in pieces,
    :mod:`nongauss.stats.moments`; a flat copy of ~20 million coefficients would cost a
    twelfth of an analysis), or float64 times ``unit`` (the working copy's,
    :func:`~nongauss.transforms.bands.working_copy`) when it is not 1."""
    if exclude_border:
        scale = scale[..., 1:-1, 1:-1]
        keep = None if keep is None else keep[1:-1, 1:-1]
    if keep is not None:
        scale = scale[..., keep]
    if unit == 1.0:
        return scale
    return np.multiply(scale, unit, dtype=np.float64)


@one_blas_thread()
def ridgelet(
    image: np.ndarray,
    block_size: int = 16,
    overlap: bool = True,
    boundary: str = "mirror",
    normalise: bool = True,
    exclude_border: bool = True,
    mask: MaskRule | None = None,
    workspace: Workspace | None = None,
) -> list[Band]:
    """Local ridgelet bands "1".."J−1" (detail scales only; r = 1 finest).

    The paper's blocks of 16 give 2 bands, of 32 give 3 (docs/transforms.md). Each
    band holds every coefficient of every non-border block and direction.

    Parameters
    ----------
    image : 2-D array, square or rectangular
    block_size : B, at least 8; the map needs four blocks along each axis
    overlap : blocks overlap by half (step ceil(B/2)); False gives step B
    boundary : "mirror" (default), "edge" or "periodic"
    normalise : divide each coefficient by the MAD of its (scale, direction, position)
    exclude_border : leave out the first and last block row and column
    mask : a :class:`~nongauss.masks.MaskRule` (the map already filled): only the blocks
        with at least ``min_observed`` of their pixels observed count, in the MAD too
    workspace : a :class:`~nongauss.transforms.workspace.Workspace` to hold the
        coefficients: the bands are views of its arrays, valid until the next transform
        with it (``analyse_map`` reuses them map after map; default fresh arrays)

    >>> import numpy as np
    >>> image = np.random.default_rng(1).standard_normal((256, 256))
    >>> [band.label for band in ridgelet(image, block_size=16)]
    ['1', '2']
    """
    image = check_map(image)
    keep = (
        None if mask is None else observed_blocks(mask, image.shape, block_size, overlap, boundary)
    )
    working, unit = working_copy(centre(image), WORKING_DTYPE)
    n_details = n_ridgelet_scales(block_size) - 1
    scales, _ = local_ridgelet_scales(
        working,
        block_size,
        overlap,
        boundary,
        normalise,
        dtype=working.dtype.type,  # the working copy's precision, decided once
        keep=keep,
        n_scales=n_details,
        workspace=workspace,
        name=f"ridgelet {block_size} coefficients",
    )
    unit = 1.0 if normalise else unit  # MAD-normalised coefficients have no unit
    return [
        interior_band(str(r), scales[r - 1], exclude_border, unit, keep)
        for r in range(1, n_details + 1)
    ]


def observed_blocks(
    mask: MaskRule, shape: tuple[int, int], block_size: int, overlap: bool, boundary: str
) -> np.ndarray:
    """(n_blocks_0, n_blocks_1) booleans: the blocks with at least ``mask.min_observed``
    of their pixels observed, the mask extended beyond the map as the map is; when fewer
    than :data:`~nongauss.masks.MIN_OBSERVED_BLOCKS` interior ones are, none (the band
    is then empty: NaN)."""
    grid = block_grid(shape, block_size, overlap)
    fraction = extract_blocks(mask.observed.astype(np.float32), grid, boundary).mean(axis=(2, 3))
    keep = fraction >= mask.min_observed
    if keep[1:-1, 1:-1].sum() < MIN_OBSERVED_BLOCKS:  # too few for the MAD: none counts
        keep[:] = False
    return keep
