"""Any finite map: offsets up to 10¹² and scales 10⁻¹⁵⁰..10¹⁵⁰ leave every band's kurtosis.

Every band is linear in the map and kurtosis is scale-free, so a map and the same map
offset and scaled have the same statistics. The only difference allowed is the
transforms' float32 working precision (ridgelets and curvelets): 10⁻⁶.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import nongauss

TRANSFORMS = ["owt", "atrous", "ridgelet16", "ridgelet32", "curvelet"]
TOLERANCE = 1e-6  # float32 working copies; a float32 copy before centring gives 10² at 10⁹


def _map(seed: int) -> np.ndarray:
    """A non-Gaussian 256² map (a Gaussian field plus its cube): bands of kurtosis ≫ 0."""
    field = np.random.default_rng(seed).standard_normal((256, 256))
    return field + 0.3 * field**3


def _kurtosis(image: np.ndarray, transform: str) -> np.ndarray:
    return nongauss.analyse_map(image, transforms=[transform])["kurtosis"].to_numpy()


@pytest.mark.parametrize("transform", TRANSFORMS)
@settings(
    max_examples=6, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    seed=st.integers(0, 2**32 - 1),
    offset=st.floats(-1e12, 1e12),
    exponent=st.integers(-498, 498),  # 2**±498 ≈ 10^±150, an exact scaling
)
def test_an_offset_and_a_scale_leave_every_bands_kurtosis(transform, seed, offset, exponent):
    image = _map(seed)
    offset_map = image + offset
    # the map as given: its values rounded at the offset's precision (what any code sees)
    seen = offset_map - offset
    expected = _kurtosis(seen, transform)
    got = _kurtosis(np.ldexp(offset_map, exponent), transform)
    np.testing.assert_allclose(got, expected, rtol=0, atol=TOLERANCE)


@pytest.mark.parametrize("scale", [1e-150, 3.7e-100, 1e-30, 1e80, 2.9e120, 1e150])
def test_any_finite_scale_gives_the_unscaled_kurtosis(scale):
    image = _map(7)
    for transform in TRANSFORMS:
        np.testing.assert_allclose(
            _kurtosis(scale * image, transform),
            _kurtosis(image, transform),
            rtol=0,
            atol=TOLERANCE,
            err_msg=transform,
        )


def test_absolute_temperature_in_nanokelvin_gives_the_fluctuations_kurtosis():
    """The issue's case: +2.725·10⁹ nK offset gave ridgelet32 K = 510 instead of 0.095."""
    image = 1e5 * _map(3)  # fluctuations of 10⁵ nK
    for transform in TRANSFORMS:
        np.testing.assert_allclose(
            _kurtosis(image + 2.725e9, transform),
            _kurtosis(image, transform),
            rtol=0,
            atol=TOLERANCE,
            err_msg=transform,
        )


def test_a_constant_map_has_nan_bands_with_the_reason():
    table = nongauss.analyse_map(np.full((256, 256), 2.725))
    assert table["kurtosis"].isna().all() and table["skewness"].isna().all()
    assert set(table["note"]) == {"constant band: zero variance"}
