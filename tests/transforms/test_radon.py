"""RectoPolar Radon tables and the 1-D pyramidal wavelet (docs/transforms.md)."""

import numpy as np
import pytest

from nongauss.transforms.radon import (
    DFT_BY_PRODUCTS_MAX,
    half_spectrum_matrices,
    n_ridgelet_scales,
    radon_tables,
    rectopolar,
    rectopolar_half,
    rectopolar_reference,
    ridgelet_1d,
    ridgelet_1d_reference,
)


@pytest.mark.parametrize("block_size", [16, 17, 32, 33, 65])
def test_tables_have_2b_directions_covering_zero_to_pi(block_size):
    tables = radon_tables(block_size)
    assert tables.theta.shape == (2 * block_size,)
    assert tables.rows.shape == (2 * block_size, block_size)
    assert tables.theta[0] == 0.0
    # Ordered; odd blocks repeat the diagonals (45 and 135 degrees), as the reference does.
    assert np.all(np.diff(tables.theta) >= 0)
    assert np.unique(tables.theta).size == 2 * block_size - 2 * (block_size % 2)
    assert tables.theta[-1] < np.pi
    assert tables.theta[block_size] == pytest.approx(np.pi / 2)
    assert tables.valid.mean() > 0.98  # almost every sample falls inside the square


def test_tables_are_computed_once():
    assert radon_tables(16) is radon_tables(16)


# Up to DFT_BY_PRODUCTS_MAX the half-spectrum comes from matrix products, beyond from
# pocketfft's rfft2: both paths, whatever the constant.
@pytest.mark.parametrize(
    "block_size", [16, 17, 32, 33, 65, DFT_BY_PRODUCTS_MAX + 1, DFT_BY_PRODUCTS_MAX + 2]
)
def test_fast_paths_equal_the_spec_steps(block_size):
    blocks = np.random.default_rng(0).standard_normal((7, block_size, block_size))
    fast = rectopolar(blocks)
    np.testing.assert_allclose(fast, rectopolar_reference(blocks), atol=1e-10)
    for ours, theirs in zip(ridgelet_1d(fast), ridgelet_1d_reference(fast), strict=True):
        np.testing.assert_allclose(ours, theirs.real, atol=1e-12)
    # The workflow's path: the rfft2 half-spectrum, blocks last, the phase and the
    # mirror half of each line folded into the matrices.
    transform = half_spectrum_matrices(block_size)
    samples = rectopolar_half(np.moveaxis(blocks, 0, -1))
    folded = transform.weights @ samples  # (2B, ΣN_s, n)
    direct = np.concatenate(ridgelet_1d(fast), axis=-1)  # (n, 2B, ΣN_s)
    np.testing.assert_allclose(np.moveaxis(folded, -1, 0), direct, atol=1e-10)
    assert sum(transform.widths) == direct.shape[-1]
    # Each line's two mirror halves share their samples: B//2 + 1 of them, not B
    # (their real and imaginary parts stacked).
    assert samples.shape == (2 * block_size, 2 * (block_size // 2 + 1), blocks.shape[0])


def test_number_of_scales_and_band_lengths():
    assert [n_ridgelet_scales(b) for b in (16, 17, 32, 33, 64, 65)] == [3, 3, 4, 4, 4, 4]
    bands = ridgelet_1d(np.ones((2, 32), dtype=complex))
    assert [b.shape[-1] for b in bands] == [32, 16, 8, 4]


@pytest.mark.parametrize(
    ("line", "normal_deg"),
    [
        (lambda b: np.eye(b)[:, ::-1], 45.0),  # anti-diagonal x + y = const
        (lambda b: np.eye(b), 135.0),
        (lambda b: np.outer(np.ones(b), np.eye(b)[5]), 0.0),  # a column: constant along axis 0
        (lambda b: np.outer(np.eye(b)[5], np.ones(b)), 90.0),  # a row
    ],
)
def test_a_straight_line_peaks_at_its_direction(line, normal_deg):
    # The Radon direction of the largest coefficient is the line's normal.
    block_size = 16
    tables = radon_tables(block_size)
    finest = ridgelet_1d(rectopolar(line(block_size)[None].astype(float)))[0][0]
    direction = np.unravel_index(np.abs(finest).argmax(), finest.shape)[0]
    step = 180 / (2 * block_size) * 2
    assert abs(np.degrees(tables.theta[direction]) - normal_deg) <= step


def test_the_cubic_b_spline_has_its_textbook_values():
    from nongauss.transforms.radon import _b3_spline

    # B3(0) = 2/3, B3(±1) = 1/6, B3(±2) = 0, B3(±1/2) = 23/48, and unit area
    x = np.array([0.0, 1.0, -1.0, 2.0, -2.0, 0.5, -0.5, 3.0])
    expected = [2 / 3, 1 / 6, 1 / 6, 0.0, 0.0, 23 / 48, 23 / 48, 0.0]
    np.testing.assert_allclose(_b3_spline(x), expected, atol=1e-15)
    grid = np.linspace(-2, 2, 40001)
    assert np.trapezoid(_b3_spline(grid), grid) == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("block_size", [16, 33])
def test_a_constant_slice_lands_in_the_coarse_band_at_one_over_b(block_size):
    # Only the zero frequency: every detail filter G(0) = 1 - H(0) = 0 removes it, every
    # low-pass H(0) = 1 keeps it, and the centred inverse FFT of a unit delta over N_s
    # samples, times N_s/B, is 1/B at every position of the coarse band.
    line = np.zeros((1, block_size), dtype=complex)
    line[0, block_size // 2] = 1.0
    *details, coarse = ridgelet_1d_reference(line)
    for band in details:
        np.testing.assert_allclose(band, 0.0, atol=1e-15)
    np.testing.assert_allclose(coarse, 1.0 / block_size, atol=1e-15)
    *fast_details, fast_coarse = ridgelet_1d(line)
    np.testing.assert_allclose(fast_coarse, 1.0 / block_size, atol=1e-15)
