"""The user-map paths of nongauss.analysis against second computations: a null ensemble
through a mask, twins of one and two, the leave-one-out null at its edges, the notes of
rounding noise, and the refusals, each named."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from nongauss.analysis import (
    analyse_against_null,
    analyse_against_twins,
    analyse_map,
    leave_one_out_normalised,
    run_transforms,
)
from nongauss.masks import point_source_mask
from nongauss.settings import settings_from_config
from nongauss.stats.reduce import kurtosis_products

#: Not the defaults (5 scales): a path that drops the settings shows.
SETTINGS = {"transforms": {"atrous": {"n_scales": 3}, "owt": {"n_scales": 2}}}
SIZE = 128
#: à trous and ridgelet bands: their products (paper Table 7) are made too.
NAMES = ["atrous", "ridgelet16"]


def _maps(count: int, seed: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    # a heavy tail, so that bands differ from map to map and from the Gaussian
    return [rng.standard_t(6, (SIZE, SIZE)) for _ in range(count)]


def _counting_progress():
    calls = []

    def progress(items, total):
        calls.append(total)
        return list(items)

    return calls, progress


def test_a_masked_map_against_given_null_maps_is_each_map_through_the_same_mask():
    image, *null = _maps(6, 1)
    mask = point_source_mask(image.shape, np.random.default_rng(2), 6, (2.0, 4.0), 8)
    hole = tuple(np.argwhere(~mask)[0])
    image[hole] = np.nan  # a NaN under the mask is no matter
    calls, progress = _counting_progress()
    bands, products = analyse_against_null(
        image, null, SETTINGS, NAMES, mask=mask, progress=progress, threshold=1.0
    )
    assert calls == [5] and len(bands) == 3 + 2  # à trous 1-3, ridgelet 1-2
    observed = mask
    mine = analyse_map(np.where(observed, image, 0.0), SETTINGS, NAMES, mask=observed)
    np.testing.assert_array_equal(bands["kurtosis"], mine["kurtosis"])
    each = np.array([analyse_map(m, SETTINGS, NAMES, mask=observed)["kurtosis"] for m in null])
    unmasked = np.array([analyse_map(m, SETTINGS, NAMES)["kurtosis"] for m in null])
    assert np.abs(each - unmasked).max() > 1e-3  # the mask matters to these bands
    np.testing.assert_allclose(bands["null_kurtosis_mean"], each.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(bands["null_kurtosis_std"], each.std(axis=0, ddof=1), rtol=1e-12)
    normalised = (mine["kurtosis"] - each.mean(axis=0)) / each.std(axis=0, ddof=1)
    np.testing.assert_allclose(bands["null_normalised_kurtosis"], normalised, rtol=1e-12)
    # each null map against the other four, beyond the threshold of 1 (not the default 3)
    own = np.empty_like(each)
    for j in range(5):
        others = np.delete(each, j, axis=0)
        own[j] = np.abs(each[j] - others.mean(axis=0)) / others.std(axis=0, ddof=1)
    np.testing.assert_array_equal(bands["null_tail"], (own > 1.0).mean(axis=0))
    assert bands["null_tail"].max() > 0 and bands["null_tail"].min() < 1
    assert bands.attrs["null"] == "5 maps given" and bands.attrs["n_null"] == 5
    assert bands.attrs["null_threshold"] == 1.0
    assert bands.attrs["null_false_alarm_rate"] == (own > 1.0).any(axis=1).mean()
    np.testing.assert_allclose(bands.attrs["null_largest"], own.max(axis=1), rtol=1e-12)
    expected = kurtosis_products(bands[["transform", "band"]], normalised.to_numpy())
    pd.testing.assert_frame_equal(products, expected.drop(columns="error"))
    assert len(products) > 0


def test_the_null_tail_counts_only_beyond_the_threshold():
    image, *null = _maps(4, 3)
    bands, _ = analyse_against_null(image, null, SETTINGS, ["atrous"])
    each = np.array([analyse_map(m, SETTINGS, ["atrous"])["kurtosis"] for m in null])
    own = np.abs(leave_one_out_normalised(each))
    at = float(np.sort(own.ravel())[len(own.ravel()) // 2])  # a value the null reaches
    on, _ = analyse_against_null(image, null, SETTINGS, ["atrous"], threshold=at)
    np.testing.assert_array_equal(on["null_tail"], (own > at).mean(axis=0))  # not ≥
    # the false-alarm rate: the share of null maps with any band beyond the threshold
    middle = float(np.median(own.max(axis=1)))  # one map above, one at, one below
    rate = analyse_against_null(image, null, SETTINGS, ["atrous"], threshold=middle)[0]
    assert rate.attrs["null_false_alarm_rate"] == pytest.approx(1 / 3)
    assert bands.attrs["null_threshold"] == 3.0  # the default


def test_a_null_ensemble_needs_three_maps_of_the_images_shape_without_nans():
    image, *null = _maps(4, 4)
    with pytest.raises(ValueError, match=re.escape("a null ensemble needs at least 3 maps, got 2")):
        analyse_against_null(image, null[:2], SETTINGS, ["atrous"])
    assert analyse_against_null(image, null, SETTINGS, ["atrous"])[0].attrs["n_null"] == 3
    wrong = [*null[:2], np.zeros((SIZE, SIZE + 2))]
    with pytest.raises(ValueError, match=re.escape("null map 2 has shape (128, 130), the image")):
        analyse_against_null(image, wrong, SETTINGS, ["atrous"])
    holed = [*null[:2], np.where(np.eye(SIZE) > 0, np.nan, 0.0)]
    with pytest.raises(ValueError, match="^null map has 128 NaN or infinite pixels"):
        analyse_against_null(image, holed, SETTINGS, ["atrous"])
    for jobs in (0, 1.5):
        with pytest.raises(
            ValueError, match=re.escape(f"jobs must be a whole number >= 1, got {jobs}")
        ):
            analyse_against_null(image, null, SETTINGS, ["atrous"], jobs=jobs)
    with pytest.raises(ValueError, match="leave-one-out needs at least 3 null maps, got 2"):
        leave_one_out_normalised(np.ones((2, 4)))


def test_leave_one_out_of_a_constant_band_is_undefined_not_a_warning():
    kurtosis = np.array([[1.0, 5.0, 0.0], [1.0, 5.0, 1.0], [1.0, 7.0, 2.0]])
    values = leave_one_out_normalised(kurtosis)  # warnings are errors in the suite
    assert np.isnan(values[:, 0]).all()  # 0/0
    assert values[2, 1] == np.inf and np.isnan(values[0, 1]) is np.False_  # 2/0, finite
    # three maps: each against the two others, their scatter of one degree of freedom
    np.testing.assert_allclose(values[:, 2], [-1.5 / np.sqrt(0.5), 0.0, 1.5 / np.sqrt(0.5)])


@pytest.mark.parametrize("n_twins", [0, 1, 2])
def test_too_few_twins_leave_the_scatter_and_products_undefined(n_twins):
    (image,) = _maps(1, 5)
    calls, progress = _counting_progress()
    names = ["atrous", "ridgelet16"]  # the products of à trous and ridgelet bands
    bands, products = analyse_against_twins(
        image, n_twins, np.random.default_rng(6), SETTINGS, names, progress=progress
    )
    assert len(bands) > 3 and bands.attrs["n_twins"] == n_twins and calls == [n_twins]
    assert bands["twin_kurtosis_mean"].notna().all() == (n_twins >= 1)
    assert bands["twin_kurtosis_std"].notna().all() == (n_twins >= 2)
    assert bands["normalised_kurtosis"].notna().all() == (n_twins >= 2)
    assert list(products.columns) == ["product", "band_a", "band_b", "value"]
    assert (len(products) > 0) == (n_twins >= 2)
    if n_twins == 1:
        (generator,) = np.random.default_rng(6).spawn(1)
        from nongauss.sims.mixtures import gaussian_twin

        twin = analyse_map(gaussian_twin(image, generator), SETTINGS, names)
        np.testing.assert_array_equal(bands["twin_kurtosis_mean"], twin["kurtosis"])


def _gradient() -> np.ndarray:
    rows, columns = np.mgrid[:SIZE, :SIZE].astype(np.float64)
    return 0.3 * columns + 0.7 * rows


def test_bands_of_rounding_noise_only_are_noted_with_their_rms():
    # the OWT's wavelets have vanishing moments: a gradient's bands are rounding error
    image = _gradient()
    bands = analyse_map(image, SETTINGS, ["owt", "curvelet"])
    planes = run_transforms(image, settings_from_config(SETTINGS).transforms, names=["owt"])
    deviation = np.abs(image - image.mean()).max()
    notes = list(bands["note"][bands["transform"] == "owt"])
    for band, note in zip(planes["owt"], notes, strict=True):
        ratio = np.std(band.values) / deviation
        assert 0 < ratio < 1e3 * np.finfo(np.float64).eps
        assert note == f"rounding noise only: rms {ratio:.1e} of the map's largest deviation"
    # the MAD-renormalised curvelet bands hide their scale: never noted
    assert (bands["note"][bands["transform"] == "curvelet"] == "").all()
    # the same notes on the twins' and the null's paths
    twins, _ = analyse_against_twins(image, 2, np.random.default_rng(0), SETTINGS, ["owt"])
    null, _ = analyse_against_null(image, _maps(3, 8), SETTINGS, ["owt"])
    assert list(twins["note"]) == notes == list(null["note"])


def test_a_noisy_map_far_from_zero_is_not_rounding_noise():
    # the deviation is from the map's mean: an offset of 10¹³ leaves the noise visible
    (noise,) = _maps(1, 9)
    bands = analyse_map(noise + 1e13, SETTINGS, ["owt", "atrous"])
    assert (bands["note"] == "").all()


def test_a_users_settings_need_not_fit_the_studys_map():
    # the config's map size is the study's, not the user's map's: never checked here
    (image,) = _maps(1, 10)
    small = {"map": {"n_pixels": 64}, **SETTINGS}  # too small for the curvelets' blocks
    bands = analyse_map(image, small, ["atrous"])
    np.testing.assert_array_equal(
        bands["kurtosis"], analyse_map(image, SETTINGS, ["atrous"])["kurtosis"]
    )
    assert len(analyse_against_twins(image, 2, np.random.default_rng(1), small, ["atrous"])[0]) == 3


def test_the_cost_adds_the_transforms_times_and_scales_with_the_maps():
    from nongauss.analysis import estimate_cost

    shape = (256, 256)
    owt, atrous = (estimate_cost(shape, SETTINGS, [name]) for name in ("owt", "atrous"))
    both = estimate_cost(shape, SETTINGS, ["owt", "atrous"])
    assert both.seconds == pytest.approx(owt.seconds + atrous.seconds, rel=1e-12)
    assert both.bytes > max(owt.bytes, atrous.bytes)
    assert estimate_cost(shape, SETTINGS, ["owt"], n_maps=3).seconds == pytest.approx(
        3 * owt.seconds, rel=1e-12
    )
    # the settings say which transforms run: one ridgelet block size costs less than two
    one_block = {"transforms": {"ridgelet": {"block_sizes": [16]}}}
    assert estimate_cost(shape, one_block).seconds < estimate_cost(shape).seconds


def test_a_map_above_the_memory_is_refused_on_every_path_with_its_shape_and_remedy(
    monkeypatch,
):
    from nongauss.analysis import estimate_cost
    from nongauss.limits import MEMORY_VARIABLE, MemoryLimitError

    image = np.random.default_rng(11).standard_normal((128, 192))  # rows × columns
    null = _maps(3, 12)
    null = [np.resize(m, (128, 192)) for m in null]
    needed = estimate_cost(image.shape, SETTINGS, ["atrous"]).bytes / 1e9
    monkeypatch.setenv(MEMORY_VARIABLE, "1e5")
    remedy = (
        "GB available: cut it into patches, run fewer transforms, or pass "
        "ignore_memory_limit=True to go on anyway"
    )
    # (the path, what it says of its parallel jobs): twins and null maps run in
    # min(jobs, their number) processes at once; one job says nothing of jobs
    paths = [
        (lambda **kw: analyse_map(image, SETTINGS, ["atrous"], **kw), ""),
        (
            lambda **kw: analyse_against_twins(
                image, 3, np.random.default_rng(0), SETTINGS, ["atrous"], jobs=2, **kw
            ),
            " × 2 jobs at once",
        ),
        (
            lambda **kw: analyse_against_twins(
                image, 1, np.random.default_rng(0), SETTINGS, ["atrous"], jobs=2, **kw
            ),
            "",
        ),
        (
            lambda **kw: analyse_against_null(image, null, SETTINGS, ["atrous"], jobs=2, **kw),
            " × 2 jobs at once",
        ),
    ]
    for analyse, jobs in paths:
        with pytest.raises(MemoryLimitError) as refused:
            analyse()
        message = str(refused.value)
        start = f"analysing a 128×192 map needs about {needed:.2g} GB{jobs} but this machine"
        assert message.startswith(start) and message.endswith(remedy), message
    # the user's settings are costed, not the defaults: one ridgelet block size is less
    one_block = {"transforms": {"ridgelet": {"block_sizes": [16]}}}
    needed = estimate_cost(image.shape, one_block).bytes / 1e9
    assert needed != pytest.approx(estimate_cost(image.shape).bytes / 1e9, rel=1e-3)
    for analyse in (
        lambda: analyse_map(image, one_block),
        lambda: analyse_against_twins(image, 1, np.random.default_rng(0), one_block),
        lambda: analyse_against_null(image, null, one_block),
    ):
        with pytest.raises(MemoryLimitError, match=f"needs about {needed:.2g} GB but"):
            analyse()
    for analyse, _ in paths[:1] + paths[2:3]:  # the flag goes on under the same limit
        result = analyse(ignore_memory_limit=True)
        assert len(result if isinstance(result, pd.DataFrame) else result[0]) == 3


def test_the_rounding_note_reads_float64_bands_of_two_values_or_more_without_a_note():
    from nongauss.analysis import _note_rounding_noise
    from nongauss.transforms import Band

    tiny = np.array([1e-20, -1e-20, 3e-20])
    bands = [
        Band("a", tiny),  # noted
        Band("b", tiny),  # already has a note: kept
        Band("c", tiny[:1]),  # one value: no rms
        Band("d", tiny.astype(np.float32)),  # float32 (MAD-renormalised): no scale
        Band("e", tiny[:2]),  # two values: noted
        Band("f", np.array([1e200, -1e200])),  # its variance overflows: inf, no note
    ]
    notes = ["", "fewer than 9 unmasked coefficients", "", "", "", ""]
    columns = {"note": list(notes)}
    image = np.array([[0.0, 1.0], [0.5, 0.5]])  # its largest deviation from the mean: 0.5
    _note_rounding_noise(columns, bands, image)
    rms = [np.std(tiny) / 0.5, np.std(tiny[:2]) / 0.5]
    expected = [f"rounding noise only: rms {r:.1e} of the map's largest deviation" for r in rms]
    assert columns["note"] == [expected[0], notes[1], "", "", expected[1], ""]
    # a constant map has no deviation: no band is noted against it (no 1/0)
    columns = {"note": [""] * 6}
    _note_rounding_noise(columns, bands, np.full((2, 2), 3.0))
    assert columns["note"] == [""] * 6


def test_the_twins_of_a_masked_map_are_drawn_from_the_settings_fill():
    from nongauss.masks import fill_masked
    from nongauss.sims.mixtures import gaussian_twin

    (image,) = _maps(1, 13)
    mask = point_source_mask(image.shape, np.random.default_rng(3), 8, (3.0, 6.0), 8)
    mean_fill = {**SETTINGS, "mask": {"fill": "mean"}}  # not the default diffusion
    bands, _ = analyse_against_twins(
        image, 1, np.random.default_rng(4), mean_fill, ["atrous"], mask=mask
    )
    (generator,) = np.random.default_rng(4).spawn(1)
    twin = gaussian_twin(fill_masked(image, mask, "mean"), generator)
    expected = analyse_map(twin, mean_fill, ["atrous"], mask=mask)["kurtosis"]
    np.testing.assert_array_equal(bands["twin_kurtosis_mean"], expected)


def test_null_maps_all_alike_have_no_scatter_and_no_largest_value():
    image, null = _maps(2, 14)
    bands, _ = analyse_against_null(image, [null, null.copy(), null.copy()], SETTINGS, ["atrous"])
    assert bands["null_kurtosis_std"].eq(0).all() and bands["null_tail"].eq(0).all()
    assert np.isnan(bands.attrs["null_largest"]).all()  # not a warning, not -inf
    assert bands.attrs["null_false_alarm_rate"] == 0.0


def test_the_largest_finite_value_of_each_null_map_skips_the_undefined_bands():
    from nongauss.analysis import largest_finite

    values = np.array([[1.0, np.nan, 3.0], [np.nan, np.nan, np.nan], [np.inf, 2.0, 0.0]])
    np.testing.assert_array_equal(largest_finite(values), [3.0, np.nan, 2.0])
