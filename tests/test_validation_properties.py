"""Property tests: random invalid configs and maps always meet the named error (issue 8)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from nongauss.io import InputError, check_user_map
from nongauss.settings import ConfigError, complete_config

KEYS = {
    "alphas": st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=3),
    # A float is invalid unless it is a whole number in range (10.0 is the integer 10).
    "realisations": st.one_of(
        st.integers(-(10**6), 1),
        st.floats().filter(lambda f: not (f.is_integer() and 3 <= f <= 10_000)),
        st.text(max_size=3),
    ),
    "root_seed": st.one_of(st.integers(max_value=-1), st.text(max_size=3), st.none()),
    "boundary": st.text(max_size=8).filter(lambda b: b not in {"mirror", "edge", "periodic"}),
    "map": st.fixed_dictionaries({"n_pixels": st.integers(-100, 223)}),
    "ksz": st.fixed_dictionaries({"gas_fraction": st.floats(max_value=0.0)}),
    "strings": st.fixed_dictionaries({"per_hubble_volume": st.floats(max_value=0.0)}),
    "transforms": st.fixed_dictionaries(
        {
            "ridgelet": st.fixed_dictionaries(
                {"block_sizes": st.lists(st.integers(-5, 7), min_size=1)}
            )
        }
    ),
    "typo_key": st.integers(),
}


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(KEYS)).flatmap(lambda key: KEYS[key].map(lambda v: {key: v})))
def test_invalid_configs_raise_config_error_only(config):
    alphas = config.get("alphas")
    # Keep only invalid alpha lists (a valid one may be drawn: not this test's case).
    assume(not (alphas and all(0 <= a <= 1 for a in alphas) and len(set(alphas)) == len(alphas)))
    with pytest.raises(ConfigError):
        complete_config(config)


bad_values = st.sampled_from([np.nan, np.inf, -np.inf, -1.6375e30])  # any finite value is a map


@settings(max_examples=100, deadline=None)
@given(
    shape=st.tuples(st.integers(1, 40), st.integers(1, 40)),
    bad=bad_values,
    where=st.tuples(st.integers(0, 39), st.integers(0, 39)),
)
def test_maps_with_bad_pixels_raise_input_error(shape, bad, where):
    image = np.zeros(shape)
    image[where[0] % shape[0], where[1] % shape[1]] = bad
    with pytest.raises(InputError):
        check_user_map(image)


@settings(max_examples=50, deadline=None)
@given(ndim=st.sampled_from([0, 1, 3, 4]))
def test_maps_of_wrong_dimension_raise_input_error(ndim):
    with pytest.raises(InputError, match="2-D"):
        check_user_map(np.zeros((3,) * ndim))


@settings(max_examples=60, deadline=None)
@given(rows=st.integers(8, 140), cols=st.integers(8, 140))
def test_small_maps_raise_value_error_naming_the_size(rows, cols):
    import nongauss

    image = np.random.default_rng(rows * 1000 + cols).standard_normal((rows, cols))
    with pytest.raises(ValueError, match="too small"):
        nongauss.analyse_map(image)
