import numpy as np
import pytest

from nongauss.seeds import generator, spawn_key


def test_same_identity_same_stream():
    a = generator(5, "cmb", 3).standard_normal(10)
    b = generator(5, "cmb", 3).standard_normal(10)
    assert np.array_equal(a, b)


def test_identity_changes_the_stream():
    base = generator(5, "cmb", 3).standard_normal(10)
    for other in (
        generator(5, "cmb", 4),
        generator(5, "ksz", 3),
        generator(6, "cmb", 3),
    ):
        assert not np.array_equal(base, other.standard_normal(10))


def test_bad_keys_are_refused():
    with pytest.raises(ValueError, match="unknown random stream 'cbm'"):
        spawn_key("cbm", 1)
    with pytest.raises(ValueError, match="integers >= 0"):
        spawn_key("cmb", -1)
    with pytest.raises(ValueError, match="root_seed"):
        generator(-2, "cmb", 1)
