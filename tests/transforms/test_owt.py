"""OWT: the checks of docs/transforms.md."""

import numpy as np
import pytest
import pywt

from nongauss.transforms import owt
from nongauss.transforms.owt import owt_bands


def test_rbio44_is_the_reference_7_9_bank():
    analysis_low = np.array(pywt.Wavelet("rbio4.4").dec_lo)
    reference = [
        -0.0645388826,
        -0.0406894176,
        0.4180922732,
        0.7884856164,
        0.4180922732,
        -0.0406894176,
        -0.0645388826,
    ]
    np.testing.assert_allclose(analysis_low[np.abs(analysis_low) > 0], reference, atol=1e-9)


# pywt warns that 5 levels of a 10-tap filter see the boundary everywhere at level 5.
@pytest.mark.filterwarnings("ignore:Level value of 5 is too high")
def test_waverec2_restores_the_image():
    image = np.random.default_rng(0).standard_normal((500, 500))
    coefficients = pywt.wavedec2(image, "rbio4.4", mode="reflect", level=5)
    np.testing.assert_allclose(
        pywt.waverec2(coefficients, "rbio4.4", mode="reflect"), image, atol=1e-10
    )
    # Our level-1 bands are pywt's, cropped to the reference sizes: d1 = cV, d2 = cH, d3 = cD.
    horizontal, vertical, diagonal = coefficients[-1]
    level_1 = owt_bands(image)[0]
    for ours, theirs in ((level_1[1], vertical), (level_1[2], horizontal), (level_1[3], diagonal)):
        np.testing.assert_allclose(ours, theirs[2:252, 2:252], atol=1e-12)


@pytest.mark.filterwarnings("ignore:Level value of 5 is too high")
def test_periodic_mode_is_pywt_periodization():
    image = np.random.default_rng(1).standard_normal((256, 256))
    reference = pywt.wavedec2(image, "rbio4.4", mode="periodization", level=5)
    for level, (horizontal, vertical, diagonal) in zip(
        owt_bands(image, boundary="periodic"), reversed(reference[1:]), strict=True
    ):
        np.testing.assert_allclose(level[1], vertical, atol=1e-12)
        np.testing.assert_allclose(level[2], horizontal, atol=1e-12)
        np.testing.assert_allclose(level[3], diagonal, atol=1e-12)


def test_band_shapes_for_n_500():
    levels = owt_bands(np.zeros((500, 500)))
    shapes = [(lv[1].shape, lv[2].shape, lv[3].shape) for lv in levels]
    assert shapes == [
        ((250, 250),) * 3,
        ((125, 125),) * 3,
        ((63, 62), (62, 63), (62, 62)),
        ((32, 31), (31, 32), (31, 31)),
        ((16, 16),) * 3,
    ]


def test_labels_and_border_rule():
    bands = owt(np.random.default_rng(2).standard_normal((500, 500)))
    assert [b.label for b in bands] == [f"{j},{d}" for j in range(1, 6) for d in (1, 2, 3)]
    sizes = {b.label: b.coefficients.size for b in bands}
    assert sizes["1,1"] == 244 * 244
    assert sizes["3,1"] == (63 - 6) * (62 - 6)
    assert sizes["5,3"] == 10 * 10


def test_rectangular_map():
    bands = owt(np.random.default_rng(3).standard_normal((300, 240)))
    assert bands[0].coefficients.size == (150 - 6) * (120 - 6)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"image": np.zeros((200, 300))}, "too small for 5 OWT levels"),
        ({"image": np.zeros((300, 300)), "wavelet": "bogus"}, "unknown wavelet 'bogus'"),
        ({"image": np.zeros((300, 300)), "boundary": "zero"}, "boundary must be one of"),
    ],
)
def test_bad_input(kwargs, message):
    with pytest.raises(ValueError, match=message):
        owt(**kwargs)
