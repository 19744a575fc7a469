"""Population moments: known answers within their standard errors."""

import numpy as np
import pytest

from nongauss.stats import ConstantSampleError, excess_kurtosis, moments, skewness

N = 400_000


def test_gaussian_samples_have_zero_excess_kurtosis_and_skewness():
    x = np.random.default_rng(5).standard_normal(N)
    assert abs(excess_kurtosis(x)) < 4 * np.sqrt(24 / N)
    assert abs(skewness(x)) < 4 * np.sqrt(6 / N)


def test_laplace_samples_have_excess_kurtosis_three():
    x = np.random.default_rng(6).laplace(size=N)
    # Var of the sample kurtosis of a Laplace law: (mu8/mu4^2 ... ) ~ 900/N; 4 sigma.
    assert excess_kurtosis(x) == pytest.approx(3.0, abs=4 * np.sqrt(900 / N))


def test_exponential_skewness_is_two():
    x = np.random.default_rng(7).exponential(size=N)
    assert skewness(x) == pytest.approx(2.0, abs=0.05)


def test_population_moments_by_hand():
    x = np.array([0.0, 0.0, 0.0, 4.0])
    # mean 1, deviations -1,-1,-1,3: m2 = 3, m3 = 6, m4 = 21
    skew, kurt = moments(x)
    assert skew == pytest.approx(6 / 3**1.5)
    assert kurt == pytest.approx(21 / 9 - 3)


def test_float32_input_agrees_with_float64_to_float32_precision():
    # float32 work within chunks, float64 across them and for the mean: an offset of 10⁴
    # (the mean's float32 rounding, corrected through the first power sum) costs nothing
    x = (np.random.default_rng(8).standard_normal(N) + 1e4).astype(np.float32)
    assert moments(x) == pytest.approx(moments(x.astype(np.float64)), abs=1e-6)
    heavy = (np.random.default_rng(9).standard_normal(N) ** 3).astype(np.float32)
    assert moments(heavy) == pytest.approx(moments(heavy.astype(np.float64)), rel=1e-5)


def test_constant_sample_is_refused():
    with pytest.raises(ConstantSampleError, match="zero variance"):
        moments(np.ones(10))


def test_chunked_sums_equal_the_one_pass_moments_of_scipy():
    # Several chunks and a partial last one, off-centre: every chunk must be counted
    # and centred on the mean of the whole sample.
    from scipy import stats

    from nongauss.stats.moments import _CHUNK

    x = np.random.default_rng(9).gamma(2.0, size=3 * _CHUNK + 5) + 50.0
    skew, kurt = moments(x)
    assert skew == pytest.approx(stats.skew(x, bias=True), rel=1e-10)
    assert kurt == pytest.approx(stats.kurtosis(x, fisher=True, bias=True), rel=1e-10)


@pytest.mark.parametrize("scale", [1e-310, 1e-300, 1e-160, 1e-100, 1e100, 1e160, 1e300])
def test_moments_of_tiny_and_huge_samples(scale):
    # m2² of 10⁻¹⁶⁰ values underflows and m4 of 10¹⁶⁰ overflows unless the deviations
    # are scaled first (issue 21: ZeroDivisionError at 10⁻¹⁰⁰, OverflowError at 10⁸⁰)
    values = np.random.default_rng(0).standard_normal(10_000) ** 3
    np.testing.assert_allclose(moments(scale * values), moments(values), rtol=1e-12)


def test_band_moments_rows_and_the_notes_of_undefined_bands():
    from nongauss.stats.moments import (
        CONSTANT_BAND,
        STATISTICS_COLUMNS,
        TOO_FEW_COEFFICIENTS,
        band_moments,
    )
    from nongauss.transforms.bands import Band

    x = np.array([0.0, 0.0, 0.0, 4.0])
    bands = {
        "a": [Band("1", x), Band("2", np.full(5, 3.0))],
        "b": [Band("1,1", np.array([1.0])), Band("1,2", -x)],
    }
    columns = band_moments(bands)
    assert tuple(columns) == STATISTICS_COLUMNS
    assert columns["transform"] == ["a", "a", "b", "b"]
    assert columns["band"] == ["1", "2", "1,1", "1,2"]
    assert columns["n_coefficients"] == [4, 5, 1, 4]
    assert columns["note"] == ["", CONSTANT_BAND, TOO_FEW_COEFFICIENTS, ""]
    assert columns["kurtosis"][0] == pytest.approx(21 / 9 - 3)
    assert columns["skewness"][0] == pytest.approx(6 / 3**1.5)
    assert columns["skewness"][3] == pytest.approx(-6 / 3**1.5)
    assert np.isnan(columns["kurtosis"][1:3]).all() and np.isnan(columns["skewness"][1:3]).all()


def test_two_values_are_the_smallest_sample_and_one_is_refused():
    # two values ±d: m3 = 0 and m4 = m2², so skewness 0 and excess kurtosis −2
    assert moments(np.array([3.0, 5.0])) == pytest.approx((0.0, -2.0))
    with pytest.raises(ValueError, match="at least 2 values, got 1"):
        moments(np.array([1.0]))


def test_pieces_cover_a_strided_view_once_in_c_order():
    # a ridgelet band is a strided view of its cube: every value once, in C order
    import importlib

    moments_module = importlib.import_module("nongauss.stats.moments")
    cube = np.arange(2 * 5 * 40 * 60, dtype=np.float32).reshape(2, 5, 40, 60)
    for view in (cube[:, 1:4, 1:-1, 1:-1], cube[:, :, 1:-1, 2:-3], cube[0, 0, 1:-1, 1:-1]):
        pieces = moments_module._pieces(view)
        assert max(piece.size for piece in pieces) <= moments_module._CHUNK
        np.testing.assert_array_equal(np.concatenate([p.ravel() for p in pieces]), view.ravel())


def test_a_strided_band_has_the_moments_of_its_flat_copy():
    from nongauss.stats.moments import band_moments
    from nongauss.transforms.bands import Band

    cube = np.random.default_rng(3).standard_normal((6, 9, 30, 30)) ** 3
    view = cube[:, 2:7, 1:-1, 1:-1]
    band = Band("1", view)
    assert band.size == view.size and band.coefficients.ndim == 1
    np.testing.assert_array_equal(band.coefficients, view.ravel())
    columns = band_moments({"t": [band]})
    skew, kurt = moments(view.ravel())
    assert columns["kurtosis"][0] == pytest.approx(kurt, rel=1e-12)
    assert columns["skewness"][0] == pytest.approx(skew, rel=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_a_first_piece_far_from_the_mean_is_not_the_centre(seed):
    # The power sums start about the first piece's mean; here it lies ~7 standard
    # deviations off (a map with a strong gradient), which in float32 work costs the
    # kurtosis ~1e-5 (measured without the second pass: 0.8-8.5e-5 for these seeds):
    # they are taken again about the mean, and then agree with float64 work to ~1e-6.
    from nongauss.stats.moments import _CHUNK

    rng = np.random.default_rng(seed)
    x = np.concatenate([rng.normal(8.0, 0.1, _CHUNK), rng.standard_normal(300 * _CHUNK)]) + 1
    skew, kurt = moments(x)
    skew32, kurt32 = moments(x.astype(np.float32))
    assert abs(kurt32 - kurt) < 3e-6 and abs(skew32 - skew) < 1e-6


def test_moments_of_subnormal_samples_are_finite_and_scale_free():
    # a map of 10⁻³⁰⁰'s rounding-noise bands hold values of ~10⁻³¹⁶: 1/largest overflows,
    # so the deviations are divided by it, not multiplied by its reciprocal (no warning)
    values = np.random.default_rng(0).standard_normal(10_000) ** 3
    subnormal = 1e-318 * values  # ~5 significant digits left
    np.testing.assert_allclose(moments(subnormal), moments(values), rtol=1e-3)
