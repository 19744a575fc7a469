"""Local ridgelets: blocks, MAD renormalisation, border rule, bad input (docs/transforms.md)."""

import numpy as np
import pytest

from nongauss.transforms import BOUNDARY_MODES, ridgelet
from nongauss.transforms.ridgelet import block_grid, extract_blocks, local_ridgelet_scales


def test_block_layout_matches_the_spec():
    grid = block_grid((500, 500), 16)
    assert (grid.step, grid.offset, grid.n_blocks) == (8, 4, (63, 63))
    assert block_grid((500, 500), 32).n_blocks == (32, 32)
    assert block_grid((500, 500), 16, overlap=False).n_blocks == (32, 32)
    image = np.arange(40 * 40, dtype=float).reshape(40, 40)
    blocks = extract_blocks(image, block_grid(image.shape, 8), "periodic")
    # Block (a, b) starts at pixel (4a - 2, 4b - 2), wrapped.
    np.testing.assert_array_equal(blocks[1, 2], np.roll(image, (-2, -6), axis=(0, 1))[:8, :8])


def test_band_counts_and_labels():
    image = np.random.default_rng(0).standard_normal((200, 200))
    assert [b.label for b in ridgelet(image, 16)] == ["1", "2"]
    bands = ridgelet(image, 32)
    assert [b.label for b in bands] == ["1", "2", "3"]
    n_interior = (13 - 2) ** 2  # ceil(200/16) = 13 blocks per axis
    assert [b.coefficients.size for b in bands] == [n_interior * 64 * n for n in (32, 16, 8)]
    # MAD-normalised: the float32 working precision; unnormalised: float64 in the map's unit
    assert bands[0].coefficients.dtype == np.float32
    assert ridgelet(image, 32, normalise=False)[0].coefficients.dtype == np.float64


def test_mad_renormalised_white_noise_has_median_0_6745_everywhere():
    image = np.random.default_rng(1).standard_normal((400, 400))
    scales, _ = local_ridgelet_scales(image, 16)
    for scale in scales:
        per_coefficient = np.median(np.abs(scale), axis=(-2, -1))  # over blocks
        np.testing.assert_allclose(per_coefficient, 0.6745, rtol=0.03)
    # Why the renormalisation is needed: on a red spectrum the raw coefficients'
    # size depends strongly on direction and position.
    frequency = np.hypot(*np.meshgrid(np.fft.fftfreq(400), np.fft.fftfreq(400)))
    frequency[0, 0] = 1.0
    red = np.fft.ifft2(np.fft.fft2(image) / frequency**1.5).real
    raw, _ = local_ridgelet_scales(red, 16, normalise=False)
    spread = np.median(np.abs(raw[0]), axis=(-2, -1))
    assert spread.max() / spread.min() > 3
    normalised, _ = local_ridgelet_scales(red, 16)
    np.testing.assert_allclose(np.median(np.abs(normalised[0]), axis=(-2, -1)), 0.6745, rtol=0.03)


def test_border_blocks_are_excluded_on_request():
    image = np.random.default_rng(2).standard_normal((200, 200))
    inner = ridgelet(image, 16)[0].coefficients.size
    every = ridgelet(image, 16, exclude_border=False)[0].coefficients.size
    assert inner / every == pytest.approx((25 - 2) ** 2 / 25**2)


@pytest.mark.parametrize("boundary", sorted(BOUNDARY_MODES))
def test_white_noise_kurtosis_is_the_mad_offset_only(boundary):
    # Dividing by a MAD estimated over n blocks mixes scales: excess kurtosis about
    # 12 Var(MAD)/MAD^2 = 16.2/n for Gaussian data (measured in this project).
    from nongauss.stats import excess_kurtosis

    for block_size in (16, 32):
        values = []
        for seed in range(6):
            image = np.random.default_rng(seed).standard_normal((256, 256))
            values.append(
                excess_kurtosis(ridgelet(image, block_size, boundary=boundary)[0].coefficients)
            )
        n_blocks = np.prod(block_grid((256, 256), block_size).n_blocks)
        offset = 16.2 / n_blocks
        error = np.std(values, ddof=1) / np.sqrt(len(values))
        assert abs(np.mean(values) - offset) < 4 * error + 0.005


def test_rectangular_map():
    bands = ridgelet(np.random.default_rng(3).standard_normal((300, 200)), 16)
    assert bands[0].coefficients.size == (38 - 2) * (25 - 2) * 32 * 16


@pytest.mark.parametrize(
    ("image", "block_size", "message"),
    [
        (np.zeros((10, 10, 3)), 16, "2-D"),
        (np.where(np.eye(100) > 0, np.inf, 0.0), 16, "NaN or infinite"),
        (np.zeros((300, 20)), 16, "too small for blocks of 16 pixels along axis 1"),
        (np.zeros((300, 300)), 4, "block_size must be an integer >= 8"),
    ],
)
def test_bad_input(image, block_size, message):
    with pytest.raises(ValueError, match=message):
        ridgelet(image, block_size)


@pytest.mark.parametrize("block_size", [16, 33])
def test_single_precision_moves_the_kurtosis_by_far_less_than_its_error(block_size):
    # The Radon transform, 1-D wavelet and MAD run in float32 (half the memory traffic);
    # the statistics in float64. Against a float64 run: coefficients agree to ~1e-5 of
    # their scatter, the kurtosis to ~1e-5, 100x below its sampling error sqrt(24/n).
    from nongauss.stats import excess_kurtosis
    from nongauss.transforms.ridgelet import interior_coefficients

    rng = np.random.default_rng(5)
    image = rng.standard_normal((240, 240)) + 30 * (rng.random((240, 240)) > 0.999)
    single, _ = local_ridgelet_scales(image, block_size)
    double, _ = local_ridgelet_scales(image, block_size, dtype=np.float64)
    assert single[0].dtype == np.float32 and double[0].dtype == np.float64
    for ours, exact in zip(single, double, strict=True):
        assert np.abs(ours - exact).max() < 1e-4 * exact.std()
        a, b = (excess_kurtosis(interior_coefficients(s, True)) for s in (ours, exact))
        assert abs(a - b) < 1e-3 * np.sqrt(24 / exact.size)


@pytest.mark.parametrize("length", [1, 2, 3, 8, 17, 256, 257])
def test_mad_is_the_median_absolute_deviation_of_numpy(length):
    # One sort and a bisection over the two runs of deviations: the same numbers as
    # the definition, for odd and even rows, ties and constant rows, any leading shape.
    from nongauss.transforms.ridgelet import mad

    random = np.random.default_rng(length)
    values = random.standard_t(4, size=(3, 4, length)).astype(np.float32)
    values[0] = np.round(values[0])  # ties
    values[1, 0] = 2.5  # a constant row
    centre = np.median(values, axis=-1, keepdims=True)
    expected = np.median(np.abs(values - centre), axis=-1) / 0.6745
    np.testing.assert_array_equal(mad(values), expected.astype(np.float32))


def test_threads_analysing_at_once_get_each_their_own_bands():
    # the MAD's sort buffer is kept between calls: one per thread, never shared
    from concurrent.futures import ThreadPoolExecutor

    images = [np.random.default_rng(seed).standard_normal((200, 200)) ** 3 for seed in range(4)]
    alone = [ridgelet(image, 16)[0].coefficients for image in images]
    with ThreadPoolExecutor(4) as pool:
        together = list(pool.map(lambda image: ridgelet(image, 16)[0].coefficients, images * 3))
    for index, coefficients in enumerate(together):
        np.testing.assert_array_equal(coefficients, alone[index % 4])


def test_masked_out_counts_exactly_the_coefficients_a_mask_takes_away():
    from nongauss.masks import MaskRule
    from nongauss.transforms import curvelet

    image = np.random.default_rng(5).standard_normal((256, 256))
    for band in ridgelet(image, 16) + ridgelet(image, 32) + curvelet(image):
        assert band.masked_out == 0, band.label  # no mask: nothing taken away
    observed = np.ones(image.shape, dtype=bool)
    observed[100:140, 60:90] = False
    rule = MaskRule(observed, 0.0, 1.0)
    for block_size in (16, 32):
        full, masked = ridgelet(image, block_size), ridgelet(image, block_size, mask=rule)
        for whole, kept in zip(full, masked, strict=True):
            assert kept.masked_out > 0
            assert kept.masked_out + kept.coefficients.size == whole.coefficients.size
