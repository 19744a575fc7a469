"""The validity rule of a masked map keeps every coefficient the masked pixels cannot
reach, and no other: against the reach measured by perturbing the masked pixels (a
coefficient is reached when it changes), with holes at the map's border and corners,
for every boundary, and for the curvelets where they share the à trous planes.

``test_masks.py`` checks one direction (a kept coefficient never changes); this checks
the count, so a rule that drops too much (a reach one pixel too wide, a border frame
counted twice, a mirror or wrap-around image of a hole forgotten) fails too.
"""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest

from nongauss.masks import MIN_OBSERVED_BLOCKS, MaskRule
from nongauss.transforms import atrous, curvelet, owt, ridgelet
from nongauss.transforms.atrous import starlet_planes

SIDE = 256


def _observed() -> np.ndarray:
    observed = np.ones((SIDE, SIDE), dtype=bool)
    observed[0:3, 100:110] = False  # on the top edge
    observed[SIDE - 2 :, 40:44] = False  # on the bottom edge
    observed[120:126, SIDE - 1] = False  # a column on the right edge
    observed[:2, :2] = False  # a corner
    observed[60:64, 180:183] = False  # interior holes
    observed[200, 90] = False
    return observed


def _maps() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    observed = _observed()
    image = np.random.default_rng(0).standard_normal((SIDE, SIDE))
    other = image.copy()
    change = 1e6 * np.random.default_rng(9).standard_normal((~observed).sum())
    # of zero sum: the map's mean, which every transform takes out first, stays
    other[~observed] += change - change.mean()
    return observed, image, other


def _changed(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    # The masked pixels move by ~1e6 the map's scale: a reached coefficient moves by far
    # more than 1e-9 of the band's largest, even through a filter tail of weight 1e-12,
    # and an unreached one by its rounding only (~1e-10, in float64).
    return np.abs(first - second) > 1e-9 * max(np.abs(first).max(), 1e-300)


@pytest.mark.parametrize("boundary", ["mirror", "periodic", "edge"])
@pytest.mark.parametrize("transform", [owt, atrous], ids=["owt", "atrous"])
def test_a_wavelet_band_keeps_exactly_the_coefficients_the_masked_pixels_do_not_reach(
    transform, boundary
):
    observed, image, other = _maps()
    kept = transform(image, boundary=boundary, mask=MaskRule(observed))
    first = transform(image, boundary=boundary)
    second = transform(other, boundary=boundary)
    for band, a, b in zip(kept, first, second, strict=True):
        unreached = ~_changed(a.coefficients, b.coefficients)
        # the kept ones are the unreached ones, in the same order
        np.testing.assert_array_equal(band.coefficients, a.coefficients[unreached], band.label)


@pytest.fixture
def float64_blocks(monkeypatch):
    """Ridgelets in float64: the float32 working copy's unit, which the masked pixels
    set, would move every coefficient by its rounding (the rule is the same)."""
    for transform in (ridgelet, curvelet):  # the globals of the functions this file calls
        monkeypatch.setitem(inspect.unwrap(transform).__globals__, "WORKING_DTYPE", np.float64)


def _blocks_moved(first: list, second: list, n_blocks: int) -> np.ndarray:
    """Per interior block, whether any coefficient of any of the bands ``first`` moved in
    ``second`` (a band's coefficients run (directions, positions, blocks, blocks))."""
    moved = np.zeros((n_blocks, n_blocks), dtype=bool)
    for a, b in zip(first, second, strict=True):
        moved |= _changed(a, b).reshape(-1, n_blocks, n_blocks).any(axis=0)
    return moved


def _expected_kept(moved: np.ndarray, per_block: int) -> int:
    unreached = int((~moved).sum())
    return 0 if unreached < MIN_OBSERVED_BLOCKS else unreached * per_block


@pytest.mark.parametrize("boundary", ["mirror", "periodic"])
@pytest.mark.parametrize("block_size", [16, 32])
def test_a_ridgelet_band_keeps_exactly_the_blocks_the_masked_pixels_do_not_reach(
    block_size, boundary, float64_blocks
):
    observed, image, other = _maps()
    options = {"block_size": block_size, "boundary": boundary, "normalise": False}
    kept = ridgelet(image, mask=MaskRule(observed), **options)
    first = [band.coefficients.copy() for band in ridgelet(image, **options)]
    second = [band.coefficients.copy() for band in ridgelet(other, **options)]
    n_blocks = math.ceil(SIDE / (block_size // 2)) - 2  # half-overlapping, border dropped
    moved = _blocks_moved(first, second, n_blocks)
    assert moved.any() and not moved.all()
    for band, whole in zip(kept, first, strict=True):
        assert band.coefficients.size == _expected_kept(moved, whole.size // n_blocks**2)
        assert band.masked_out == whole.size - band.coefficients.size


@pytest.mark.parametrize("shared_planes", [False, True], ids=["own planes", "shared planes"])
def test_a_curvelet_band_keeps_exactly_the_blocks_its_planes_reach_not(
    shared_planes, float64_blocks
):
    observed, image, other = _maps()
    rule = MaskRule(observed)
    planes = starlet_planes(image - image.mean(), 5, "mirror") if shared_planes else None
    kept = curvelet(image, normalise=False, mask=rule, planes=planes)
    first = [band.coefficients.copy() for band in curvelet(image, normalise=False)]
    second = [band.coefficients.copy() for band in curvelet(other, normalise=False)]
    labels = [band.label for band in kept]
    checked = 0
    for j, size in enumerate((17, 33, 33, 65, 65), start=1):  # B_j = 16·2^⌊j/2⌋ + 1
        index = [i for i, label in enumerate(labels) if label.startswith(f"{j},")]
        n_blocks = math.ceil(SIDE / math.ceil(size / 2)) - 2  # step ⌈B/2⌉
        moved = _blocks_moved([first[i] for i in index], [second[i] for i in index], n_blocks)
        for i in index:
            expected = _expected_kept(moved, first[i].size // n_blocks**2)
            assert kept[i].coefficients.size == expected, labels[i]
            checked += expected > 0
    assert checked >= 7  # scales 1 and 2 keep blocks: the rule is tested where it keeps
