"""RectoPolar Radon transform and the 1-D pyramidal wavelet in Fourier space.

What the authors' C++ code computes (docs/transforms.md): the 2-D FFT of a B×B
block sampled along 2B lines through the origin of a pseudo-polar ("linogram")
grid, B samples each by nearest-neighbour look-up; then, along each line, a
pyramidal 1-D wavelet transform computed in Fourier space with the cubic
B-spline scaling function. Index tables depend only on B and are cached.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from nongauss.transforms.workspace import Workspace, work_array

__all__ = [
    "RadonTables",
    "n_ridgelet_scales",
    "radon_tables",
    "rectopolar",
    "rectopolar_reference",
    "direction_matrices",
    "half_spectrum_matrices",
    "HalfSpectrumTransform",
    "half_spectrum_planes",
    "rectopolar_half",
    "ridgelet_1d",
    "ridgelet_1d_reference",
    "ridgelet_matrices",
    "wavelet_filters",
]


def _round_half_away(values: np.ndarray) -> np.ndarray:
    return (np.sign(values) * np.floor(np.abs(values) + 0.5)).astype(np.int64)


@dataclass(frozen=True)
class RadonTables:
    """Where the samples of each direction sit in the centred block FFT.

    ``rows[t, r]`` and ``cols[t, r]`` index ``F`` (zero frequency at ``B//2``);
    ``valid[t, r]`` is False where the sample falls outside the square (value 0).
    ``theta[t]`` is the direction of line t, covering [0, π).
    """

    block_size: int
    theta: np.ndarray
    rows: np.ndarray
    cols: np.ndarray
    valid: np.ndarray
    #: The same samples taken from the plain ``fft2`` of the block: the shifts of
    #: F = fftshift(fft2(ifftshift(X))) become an index offset and a phase, so no
    #: array is rolled (F[i] = e^{2πi k h/B}·fft(X)[k], k = (i − h) mod B).
    plain_rows: np.ndarray
    plain_cols: np.ndarray
    phase: np.ndarray


@cache
def radon_tables(block_size: int) -> RadonTables:
    """The RectoPolar index tables for blocks of side ``block_size`` (computed once)."""
    if block_size < 2:
        raise ValueError(f"block_size must be >= 2, got {block_size}")
    size = block_size
    half = size // 2
    n_directions = 2 * size
    theta = np.zeros(n_directions)
    for t in range(half + 1):  # O(B) table construction, once per block size
        angle = math.atan(t / half)
        theta[t] = angle
        theta[size - t] = math.pi / 2 - angle
        theta[size + t] = math.pi / 2 + angle
        if t > 0:
            theta[2 * size - t] = math.pi - angle
    t = np.arange(n_directions)
    u = np.where(t <= half, half, np.where(t <= size + half, (size + 1) // 2 - t + half, -half))
    v = np.where(t <= half, t, np.where(t <= size + half, half, 2 * size - t))
    step = 2 * np.hypot(u, v) / size
    extent = size * step / 2
    flip = (-extent * np.cos(theta) >= half) & (-extent * np.sin(theta) < half) & (theta != 0)
    direction_sign = np.where(flip, -1.0, 1.0)

    radius = np.arange(half + 1)
    rho = direction_sign[:, None] * (radius[None, :] - half) * step[:, None]
    x = _round_half_away(rho * np.cos(theta)[:, None])
    y = _round_half_away(rho * np.sin(theta)[:, None])
    rows = np.zeros((n_directions, size), dtype=np.int64)
    cols = np.zeros((n_directions, size), dtype=np.int64)
    valid = np.zeros((n_directions, size), dtype=bool)
    # T[t, r] = F[h + y, h + x] and T[t, 2h - r] = F[h - y, h - x] (the second pass
    # skips 2h - r = B, which exists only for odd B).
    for sign, target in ((1, radius), (-1, 2 * half - radius)):
        keep = target < size
        r_index = half + sign * y[:, keep]
        c_index = half + sign * x[:, keep]
        inside = (r_index >= 0) & (r_index < size) & (c_index >= 0) & (c_index < size)
        rows[:, target[keep]] = np.where(inside, r_index, 0)
        cols[:, target[keep]] = np.where(inside, c_index, 0)
        valid[:, target[keep]] = inside
    plain_rows = np.mod(rows - half, size)
    plain_cols = np.mod(cols - half, size)
    phase = np.exp(2j * np.pi * (plain_rows + plain_cols) * half / size) * valid
    return RadonTables(size, theta, rows, cols, valid, plain_rows, plain_cols, phase)


def rectopolar(blocks: np.ndarray) -> np.ndarray:
    """Pseudo-polar samples of the centred FFT of each block: (..., 2B, B) complex.

    ``blocks`` is (..., B, B); the samples of F = fftshift(fft2(ifftshift(X))) are
    gathered from one batched ``fft2`` with the cached tables.
    """
    tables = radon_tables(blocks.shape[-1])
    spectrum = np.fft.fft2(blocks, axes=(-2, -1))
    return spectrum[..., tables.plain_rows, tables.plain_cols] * tables.phase


def rectopolar_reference(blocks: np.ndarray) -> np.ndarray:
    """:func:`rectopolar` spelt out with the shifts, as docs/transforms.md states it."""
    tables = radon_tables(blocks.shape[-1])
    axes = (-2, -1)
    spectrum = np.fft.fftshift(np.fft.fft2(np.fft.ifftshift(blocks, axes=axes)), axes=axes)
    return spectrum[..., tables.rows, tables.cols] * tables.valid


def n_ridgelet_scales(block_size: int) -> int:
    """1-D scales including the coarse one: round(ln(0.75·B / ln 2)) (docs/transforms.md)."""
    return int(round(math.log(0.75 * block_size / math.log(2))))


def _b3_spline(x: np.ndarray) -> np.ndarray:
    return (
        np.abs(x - 2) ** 3
        - 4 * np.abs(x - 1) ** 3
        + 6 * np.abs(x) ** 3
        - 4 * np.abs(x + 1) ** 3
        + np.abs(x + 2) ** 3
    ) / 12


@cache
def wavelet_filters(block_size: int) -> tuple[tuple[np.ndarray, np.ndarray, int, int], ...]:
    """Per 1-D scale s: (G(u_s), H(u_s), N_s, crop start) for a slice of length B."""
    size = block_size
    filters = []
    length = size
    for scale in range(n_ridgelet_scales(size) - 1):
        u = 2.0**scale * (np.arange(length) - length // 2)
        phi = 1.5 * _b3_spline(4 * u / size)
        phi_2u = 1.5 * _b3_spline(8 * u / size)
        inside = (-size / 2 <= 2 * u) & (2 * u < size / 2)
        low = np.divide(phi_2u, phi, out=np.zeros_like(u), where=inside & (phi > 0))
        filters.append((1.0 - low, low, length, length // 4))
        length = int(math.ceil(length / 2))
    filters.append((np.ones(length), np.ones(length), length, 0))
    return tuple(filters)


def _to_real_space(fourier: np.ndarray, length: int, size: int) -> np.ndarray:
    centred = np.fft.ifftshift(fourier, axes=-1)
    return np.fft.fftshift(np.fft.ifft(centred, axis=-1), axes=-1) * (length / size)


def ridgelet_1d_reference(slices: np.ndarray) -> list[np.ndarray]:
    """The pyramidal 1-D wavelet of Fourier slices (..., B), step by step (complex).

    docs/transforms.md: at scale s, band_s = D·G(u), D ← D·H(u), coefficients
    fftshift(ifft(ifftshift(band_s)))·N_s/N, then D keeps its centre ceil(N_s/2)
    samples; the last D is the coarse band. The real part is the ridgelet coefficient.
    """
    size = slices.shape[-1]
    filters = wavelet_filters(size)
    bands = []
    current = slices
    for high, low, length, crop in filters[:-1]:
        bands.append(_to_real_space(current * high, length, size))
        current = (current * low)[..., crop : crop + int(math.ceil(length / 2))]
    bands.append(_to_real_space(current, filters[-1][2], size))
    return bands


@cache
def ridgelet_matrices(block_size: int) -> tuple[np.ndarray, ...]:
    """Per 1-D scale, the (B, N_s) complex matrix of the whole linear chain above.

    Filters, crops and the centred inverse FFT are linear in the slice, so
    band_s = slice @ M_s: built once per block size from the identity.
    """
    return tuple(ridgelet_1d_reference(np.eye(block_size, dtype=np.complex128)))


@cache
def direction_matrices(
    block_size: int, dtype: type = np.float64
) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    """Per direction t, the (ΣN_s, B) matrix from unphased samples to all 1-D scales.

    Real and imaginary parts, (2B, ΣN_s, B) each in ``dtype`` (built in float64),
    and the width N_s of each scale:
    coefficients[t] = Re(W[t] @ samples[t]) with W[t] = (phase[t] · M)^T.
    """
    stacked = np.concatenate(ridgelet_matrices(block_size), axis=1)  # (B, ΣN_s)
    phase = radon_tables(block_size).phase  # (2B, B)
    folded = np.swapaxes(phase[:, :, None] * stacked[None, :, :], 1, 2)
    widths = tuple(m.shape[1] for m in ridgelet_matrices(block_size))
    return (
        np.ascontiguousarray(folded.real, dtype=dtype),
        np.ascontiguousarray(folded.imag, dtype=dtype),
        widths,
    )


@dataclass(frozen=True)
class HalfSpectrumTransform:
    """Blocks to all 1-D scales of every direction from their ``rfft2`` half-spectrum.

    A block is real, so its FFT is Hermitian, F[−k] = conj(F[k]), and the two halves
    of each RectoPolar line (T[t, r] and T[t, 2h − r], mirror images) carry the same
    numbers. Each sample is read where ``rfft2`` keeps it, conjugated if it was in the
    discarded half, and the weights of a line's samples that land on the same
    frequency are summed: about B/2 + 1 samples per line instead of B, from an FFT of
    half the size, for the same coefficients. Real and imaginary parts are stacked, so
    that each line is one real matrix product:
    coefficients[t] = weights[t] @ samples[t], samples[t] = [Re H[t]; Im H[t]] the
    2U values :func:`rectopolar_half` gathers (U samples H[t] of line t).
    """

    weights: np.ndarray  # (2B, ΣN_s, 2U): [Re W | −Im W] of the folded complex weights
    index: np.ndarray  # (2B, 2U) into the half-spectrum's planes (Re, Im) × B × (B//2 + 1)
    widths: tuple[int, ...]  # N_s of each 1-D scale


@cache
def half_spectrum_matrices(block_size: int, dtype: type = np.float64) -> HalfSpectrumTransform:
    """:func:`direction_matrices` folded onto the half-spectrum (computed once per B).

    Lines with fewer distinct frequencies than the longest are padded with weight 0
    on frequency (0, 0).
    """
    size = block_size
    width = size // 2 + 1  # columns of the rfft2 half-spectrum
    tables = radon_tables(size)
    real, imag, widths = direction_matrices(size)
    weights = real + 1j * imag  # coefficients[t] = Re(weights[t] @ samples[t])
    rows, cols = tables.plain_rows, tables.plain_cols  # (2B, B)
    # rfft2 keeps columns 0..B//2; columns 0 (and B/2 for even B) whole, of which
    # the rows above B//2 are the conjugates of those below.
    whole_column = (cols == 0) | ((size % 2 == 0) & (cols == size // 2))
    mirrored = (cols > size // 2) | (whole_column & (rows > size // 2))
    kept = np.where(mirrored, -rows % size, rows) * width + np.where(mirrored, -cols % size, cols)
    # Re(w·conj(h)) = Re(conj(w)·h): a conjugated sample conjugates its weight.
    weights = np.where(mirrored[:, None, :], np.conj(weights), weights)
    n_lines = rows.shape[0]
    line = np.broadcast_to(np.arange(n_lines)[:, None], rows.shape)
    unique_keys, slot = np.unique(line * size * width + kept, return_inverse=True)
    slot = slot.reshape(kept.shape) - np.searchsorted(unique_keys // (size * width), line)
    n_slots = int(slot.max()) + 1
    merged = np.zeros((n_lines, n_slots, weights.shape[1]), dtype=np.complex128)
    np.add.at(merged, (line, slot), np.swapaxes(weights, 1, 2))
    merged = np.swapaxes(merged, 1, 2)  # (2B, ΣN_s, U)
    frequency = np.zeros((n_lines, n_slots), dtype=np.int64)
    frequency[line, slot] = kept
    # Re(w·h) = Re w·Re h − Im w·Im h: real weights, then minus imaginary ones.
    return HalfSpectrumTransform(
        weights=np.ascontiguousarray(np.concatenate([merged.real, -merged.imag], axis=2), dtype),
        index=np.concatenate([frequency, frequency + size * width], axis=1),
        widths=widths,
    )


#: Blocks up to this side get their half-spectrum from two matrix products (the DFT of
#: the columns, then of the rows), which write it blocks last as the gather reads it:
#: measured 1.3-2.6x faster than pocketfft's rfft2 and its transposition at B = 16, 17,
#: 32, 33 (B = 17, a prime, is pocketfft's slowest), as fast at 65; beyond, the
#: products' O(B³) a block loses to the FFT's O(B² log B).
DFT_BY_PRODUCTS_MAX = 65


@cache
def _real_dft_matrices(block_size: int, dtype: type) -> tuple[np.ndarray, np.ndarray]:
    """The half-spectrum H[q, w] = Σ_r Σ_c X[r, c]·e^{−2πi(qr + wc)/B} as real products.

    ``columns`` (2W, B), W = B//2 + 1: [cos; −sin](2πwc/B), so that columns @ X[r] is
    [Re; Im] of the columns' DFT Y[r, w]. ``rows`` (2B, 2B) takes (Y[r] re, Y[r] im)
    pairs, r major, to [Re H; Im H]: e^{−iθ}(a + ib) = (a cos θ + b sin θ) + i(b cos θ
    − a sin θ), θ = 2πqr/B.
    """
    size = block_size
    width = size // 2 + 1
    angle = 2 * np.pi * np.outer(np.arange(size), np.arange(size)) / size  # θ[q, r]
    column_angle = angle[:width]  # 2πwc/B, w < W
    columns = np.concatenate([np.cos(column_angle), -np.sin(column_angle)])
    rows = np.empty((2, size, size, 2))  # (part out, q, r, part in)
    rows[0, :, :, 0], rows[0, :, :, 1] = np.cos(angle), np.sin(angle)
    rows[1, :, :, 0], rows[1, :, :, 1] = -np.sin(angle), np.cos(angle)
    return columns.astype(dtype), rows.reshape(2 * size, 2 * size).astype(dtype)


def half_spectrum_planes(blocks: np.ndarray, workspace: Workspace | None = None) -> np.ndarray:
    """[Re; Im] of the ``rfft2`` of each block, blocks last: (2, B·(B//2 + 1), n).

    ``blocks`` is (B, B, n), blocks last, real, in the working precision. Up to
    :data:`DFT_BY_PRODUCTS_MAX` two matrix products, else one batched ``rfft2`` over the
    first two axes and its real and imaginary parts copied apart. With a ``workspace``
    the result is one of its arrays (:mod:`nongauss.transforms.workspace`).
    """
    size, n = blocks.shape[0], blocks.shape[-1]
    width = size // 2 + 1
    dtype = blocks.dtype.type
    planes = work_array(workspace, "half-spectrum", (2, size * width, n), dtype)
    if size <= DFT_BY_PRODUCTS_MAX:
        columns, rows = _real_dft_matrices(size, dtype)
        transformed = work_array(workspace, "column DFT", (size, 2 * width, n), dtype)
        np.matmul(columns, blocks, out=transformed)  # (B rows r, 2W, n): Re, Im of Y[r, w]
        np.matmul(rows, transformed.reshape(2 * size, width * n), out=planes.reshape(2 * size, -1))
        return planes
    import scipy.fft  # here only: its import costs a job 0.17 s, and blocks this large are rare

    spectrum = scipy.fft.rfft2(blocks, axes=(0, 1)).reshape(size * width, n)
    planes[0], planes[1] = spectrum.real, spectrum.imag
    return planes


def rectopolar_half(blocks: np.ndarray, workspace: Workspace | None = None) -> np.ndarray:
    """The samples that :class:`HalfSpectrumTransform` reads: (2B, 2U, n) for n blocks.

    ``blocks`` is (B, B, n), blocks last, real; its half-spectrum
    (:func:`half_spectrum_planes`) in its precision, laid out so that every sample is a
    contiguous run of n values to gather. With a ``workspace`` the result is one of its
    arrays, and so are the half-spectrum's.
    """
    planes = half_spectrum_planes(blocks, workspace)
    # The index alone is needed: take the cache entry of the caller's precision.
    transform = half_spectrum_matrices(blocks.shape[0], planes.dtype.type)
    n = blocks.shape[-1]
    samples = work_array(workspace, "radon samples", (*transform.index.shape, n), planes.dtype)
    # mode "clip" (the indices are valid) spares take the buffered copy of `out`
    return np.take(planes.reshape(-1, n), transform.index, axis=0, out=samples, mode="clip")


def ridgelet_1d(slices: np.ndarray) -> list[np.ndarray]:
    """Ridgelet coefficients of Fourier slices (..., B): real detail bands, then coarse.

    Band s has ceil(B/2^s) coefficients per slice; one matrix product per scale.
    """
    return [np.real(slices @ matrix) for matrix in ridgelet_matrices(slices.shape[-1])]
