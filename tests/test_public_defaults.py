"""The defaults of the functions a library user calls are the paper's, pinned one by one.

The config's defaults are pinned elsewhere; a user calling ``owt(image)`` never sees the
config, so each public function's own defaults are pinned here, and the OWT's against
PyWavelets itself.
"""

import inspect

import numpy as np
import pytest

from nongauss import analyse_map
from nongauss.config import default_config
from nongauss.transforms import atrous, curvelet, owt, ridgelet

PAPER_DEFAULTS = {
    owt: {"n_scales": 5, "wavelet": "rbio4.4", "boundary": "mirror", "mask": None},
    atrous: {"n_scales": 5, "boundary": "mirror", "planes": None, "mask": None},
    ridgelet: {
        "block_size": 16,
        "overlap": True,
        "boundary": "mirror",
        "normalise": True,
        "exclude_border": True,
        "mask": None,
        "workspace": None,
    },
    curvelet: {
        "n_scales": 5,
        "min_block_size": 16,
        "overlap": True,
        "boundary": "mirror",
        "normalise": True,
        "exclude_border": True,
        "planes": None,
        "mask": None,
        "workspace": None,
    },
}


@pytest.mark.parametrize("function", list(PAPER_DEFAULTS), ids=lambda f: f.__name__)
def test_each_transform_defaults_to_the_papers_settings(function):
    parameters = inspect.signature(function).parameters
    defaults = {name: p.default for name, p in parameters.items() if p.default is not p.empty}
    assert defaults == PAPER_DEFAULTS[function]


@pytest.mark.parametrize("function", list(PAPER_DEFAULTS), ids=lambda f: f.__name__)
def test_the_functions_and_the_config_agree(function):
    # A user calling the function and a study run from config/config.yaml see the same.
    section = default_config()["transforms"][function.__name__]
    defaults = PAPER_DEFAULTS[function]
    for key, value in section.items():
        if key in defaults:
            assert defaults[key] == value, key
    assert default_config()["boundary"] == defaults["boundary"]


def test_owt_of_a_map_is_pywt_rbio44_band_by_band():
    # Periodic boundary, where pywt's "periodization" is the same transform: every band
    # of owt(image) (its default wavelet) equals pywt's rbio4.4 detail band, border
    # frame of 3 left out; bior4.4, the same pair the other way round, differs.
    import warnings

    import pywt

    image = np.random.default_rng(0).standard_normal((256, 256))
    bands = {band.label: band.coefficients for band in owt(image, boundary="periodic")}
    for name, equal in (("rbio4.4", True), ("bior4.4", False)):
        with warnings.catch_warnings():  # pywt warns that level 5 feels the boundary
            warnings.simplefilter("ignore", UserWarning)
            levels = pywt.wavedec2(image, name, mode="periodization", level=5)[1:][::-1]
        for j, (horizontal, vertical, diagonal) in enumerate(levels, start=1):
            # d = 1: high-pass along the columns (pywt's cV); 2: along the rows (cH).
            for d, detail in ((1, vertical), (2, horizontal), (3, diagonal)):
                inner = detail[3:-3, 3:-3].ravel()
                same = np.allclose(np.abs(bands[f"{j},{d}"]), np.abs(inner), atol=1e-9)
                assert same is equal, (name, j, d)
                if not equal:
                    break


def test_analyse_map_without_settings_runs_the_papers_five_transforms():
    image = np.random.default_rng(1).standard_normal((256, 256))
    table = analyse_map(image)
    assert list(dict.fromkeys(table["transform"])) == [
        "owt",
        "atrous",
        "ridgelet16",
        "ridgelet32",
        "curvelet",
    ]
    assert table.groupby("transform", sort=False).size().tolist() == [15, 5, 2, 3, 19]


def test_a_band_of_rounding_noise_only_is_noted_and_a_gaussian_map_has_none():
    # issue 29: a pure gradient's OWT bands (its wavelets have vanishing moments) hold
    # only rounding error, yet got a kurtosis with no note
    rows, columns = np.mgrid[:256, :256]
    gradient = analyse_map(0.3 * columns + 0.7 * rows, transforms=["owt"])
    assert gradient["note"].str.startswith("rounding noise only").all(), gradient
    noise = np.random.default_rng(5).standard_normal((256, 256))
    assert (analyse_map(noise, transforms=["owt", "atrous"])["note"] == "").all()
