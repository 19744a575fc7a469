"""À trous wavelet: the checks of docs/transforms.md."""

import numpy as np
import pytest

from nongauss.transforms import BOUNDARY_MODES, atrous, starlet_planes

WHITE_NOISE_SIGMAS = [0.889, 0.200, 0.086, 0.041, 0.020]


@pytest.mark.parametrize("boundary", sorted(BOUNDARY_MODES))
def test_planes_sum_to_the_image(boundary):
    image = np.random.default_rng(1).standard_normal((150, 97))
    planes = starlet_planes(image, 5, boundary)
    assert len(planes) == 6
    np.testing.assert_allclose(sum(planes), image, atol=1e-12)


def test_white_noise_band_sigmas():
    # Exact: the L2 norm of each band's impulse response; the spec quotes 3 digits.
    delta = np.zeros((256, 256))
    delta[128, 128] = 1.0
    norms = [np.sqrt((p**2).sum()) for p in starlet_planes(delta, 5, "periodic")[:-1]]
    np.testing.assert_allclose(norms, WHITE_NOISE_SIGMAS, rtol=0.025)
    # Measured on noise: the sample sigma of band j scatters by ~2^j/(2 N) relative.
    image = np.random.default_rng(2).standard_normal((512, 512))
    sigmas = [band.coefficients.std() for band in atrous(image, 5)]
    np.testing.assert_allclose(sigmas, norms, rtol=0.05)


def test_border_rule_drops_a_frame_of_two_to_the_j():
    bands = atrous(np.random.default_rng(3).standard_normal((200, 120)), 5)
    assert [b.label for b in bands] == ["1", "2", "3", "4", "5"]
    for j, band in enumerate(bands, start=1):
        assert band.coefficients.size == (200 - 2 * 2**j) * (120 - 2 * 2**j)
        assert band.coefficients.dtype == np.float64


def test_periodic_mode_commutes_with_cyclic_shifts():
    image = np.random.default_rng(4).standard_normal((64, 64))
    shifted = np.roll(image, (5, -9), axis=(0, 1))
    a = starlet_planes(image, 3, "periodic")[2]
    b = starlet_planes(shifted, 3, "periodic")[2]
    np.testing.assert_allclose(np.roll(a, (5, -9), axis=(0, 1)), b, atol=1e-12)


def test_mirror_mode_does_not_repeat_the_edge_sample():
    # A linear ramp is kept exactly by a symmetric kernel only if the extension is a
    # reflection about the edge sample; check the first smoothing on a 1-row ramp.
    ramp = np.tile(np.arange(20.0), (20, 1))
    smooth = ramp - starlet_planes(ramp, 1, "mirror")[0]
    # Reflection without repeat: the extension of 0,1,2 is 2,1 | 0,1,2, so c(0) = (2*1+8*1+6*0)/16.
    assert smooth[5, 0] == pytest.approx((1 * 2 + 4 * 1 + 6 * 0 + 4 * 1 + 1 * 2) / 16)


@pytest.mark.parametrize(
    ("image", "message"),
    [
        (np.zeros(100), "2-D"),
        (np.full((80, 80), np.nan), "NaN or infinite"),
        (np.zeros((40, 200)), "too small"),
    ],
)
def test_bad_input_is_refused(image, message):
    with pytest.raises(ValueError, match=message):
        atrous(image, 5)


def test_unknown_boundary_is_refused():
    with pytest.raises(ValueError, match="boundary must be one of"):
        atrous(np.zeros((100, 100)), 3, boundary="zero")
