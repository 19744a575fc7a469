"""Curvelets (docs/transforms.md) and how the transforms tell lines from blobs."""

import numpy as np
import pytest

from nongauss.geometry import curvelet_block_sizes
from nongauss.seeds import generator
from nongauss.sims import synthesise_cmb
from nongauss.stats import excess_kurtosis
from nongauss.transforms import atrous, curvelet, ridgelet

N = 256


def test_block_sizes_and_band_labels():
    assert curvelet_block_sizes(5, 16) == [17, 33, 33, 65, 65]
    bands = curvelet(np.random.default_rng(0).standard_normal((N, N)))
    labels = [b.label for b in bands]
    expected = [f"1,{r}" for r in (1, 2, 3)] + [
        f"{j},{r}" for j in range(2, 6) for r in range(1, 5)
    ]
    assert labels == expected  # 3, 4, 4, 4, 4 bands


@pytest.fixture(scope="module")
def cmb_curvelet_kurtosis(cmb_spectrum):
    maps = [synthesise_cmb(cmb_spectrum, N, 1.5, generator(77, "cmb", i)) for i in range(16)]
    return np.array([[excess_kurtosis(b.coefficients) for b in curvelet(m)] for m in maps])


def test_gaussian_field_offset_is_pinned(cmb_curvelet_kurtosis):
    # Measured on 3 x 24 CMB maps of 256^2 pixels (mirror boundary): j = 4 bands carry
    # K = 0.23-0.28 (standard error 0.02-0.03), as in the paper's tables (0.26 at j = 4, 5);
    # band 1,1 carries 0.11-0.13 (0.01). It is the scale mixture of dividing by a MAD
    # estimated over few blocks, ~16.2/n_blocks (64 blocks of 65 pixels here), plus the
    # CMB's own block-to-block variance. The study removes it with Gaussian twins.
    mean = cmb_curvelet_kurtosis.mean(axis=0)
    labels = [b.label for b in curvelet(np.random.default_rng(0).standard_normal((N, N)))]
    by_label = dict(zip(labels, mean, strict=True))
    coarse = np.mean([by_label[f"4,{r}"] for r in (1, 2, 3)])
    assert coarse == pytest.approx(0.25, abs=0.1)
    assert by_label["1,1"] == pytest.approx(0.12, abs=0.05)
    assert all(abs(by_label[f"{j},1"]) < 0.2 for j in (1, 2, 3))


def _segments(n, length, rng):
    image = np.zeros((N, N))
    centre = rng.random((n, 2)) * N
    angle = rng.random(n) * np.pi
    sign = rng.choice([-1.0, 1.0], n)
    t = np.arange(-length / 2, length / 2, 0.5)
    rows = np.round(centre[:, :1] + t * np.cos(angle)[:, None]).astype(int) % N
    cols = np.round(centre[:, 1:] + t * np.sin(angle)[:, None]).astype(int) % N
    pairs = np.unique(
        np.stack([np.repeat(np.arange(n), t.size), (rows * N + cols).ravel()]), axis=1
    )
    np.add.at(image.ravel(), pairs[1], sign[pairs[0]])
    return image


def _blobs(n, sigma, rng):
    image = np.zeros((N, N))
    centre = (rng.random((n, 2)) * N).astype(int)
    np.add.at(image, (centre[:, 0], centre[:, 1]), rng.choice([-1.0, 1.0], n))
    k2 = np.fft.fftfreq(N)[:, None] ** 2 + np.fft.fftfreq(N)[None, :] ** 2
    return np.fft.ifft2(np.fft.fft2(image) * np.exp(-2 * np.pi**2 * sigma**2 * k2)).real


def test_ridgelets_and_curvelets_prefer_lines_to_blobs():
    rng = np.random.default_rng(0)
    field = rng.standard_normal((N, N))
    lines = _segments(40, 40, rng)
    blobs = _blobs(400, 1.0, rng)
    ratios = {}
    for name, signal in (("lines", lines), ("blobs", blobs)):
        image = field + signal * np.sqrt(0.3 / signal.var())  # the same power
        reference = excess_kurtosis(atrous(image)[0].coefficients)
        ratios[name] = (
            excess_kurtosis(ridgelet(image, 16)[0].coefficients) / reference,
            excess_kurtosis(curvelet(image)[0].coefficients) / reference,
        )
    assert ratios["lines"][0] > ratios["blobs"][0]
    assert ratios["lines"][1] > ratios["blobs"][1]


def test_too_small_map_is_refused_before_work():
    with pytest.raises(ValueError, match="too small for blocks of 65 pixels"):
        curvelet(np.zeros((300, 90)))
