"""Cosmic strings against their known answers (docs/simulations.md)."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import stats

from nongauss import simulate
from nongauss.flatsky import binned_power_spectrum
from nongauss.settings import ConfigError, settings_from_config
from nongauss.sims import gaussian_twin
from nongauss.sims.cosmo import MPC_PER_GYR_C
from nongauss.sims.string_painting import Segments, paint_segments
from nongauss.sims.strings import string_slices
from nongauss.stats import excess_kurtosis, moments


def gradient_kurtosis(image):
    """Excess kurtosis of |grad T| (central differences on the torus)."""
    d0 = (np.roll(image, -1, 0) - np.roll(image, 1, 0)) / 2
    d1 = (np.roll(image, -1, 1) - np.roll(image, 1, 1)) / 2
    return excess_kurtosis(np.hypot(d0, d1))


@pytest.fixture(scope="module")
def string_maps(study_settings):
    return [simulate("cs", i, study_settings) for i in range(2)]


def test_slices_double_in_time_from_last_scattering(study_settings):
    slices = string_slices(study_settings.cosmology, study_settings.strings, 0.01)
    assert slices.edges_gyr[0] * 1e3 == pytest.approx(0.374, rel=0.02)  # Myr at z = 1089
    np.testing.assert_allclose(slices.edges_gyr[1:-1] / slices.edges_gyr[:-2], 2.0)
    # Each slice's geometry is taken at its middle in ln t.
    middle = np.sqrt(slices.edges_gyr[1:] * slices.edges_gyr[:-1])
    np.testing.assert_allclose(slices.time_gyr, middle, rtol=1e-12)
    assert 14 <= slices.time_gyr.size <= 17


MAP_SOLID_ANGLE = (500 * math.radians(1.5 / 60)) ** 2


def test_expected_segment_count_is_the_models_integral(study_settings):
    # N_H ∫ Ω D² (c/H) dz / ℓ_H³ from today to last scattering, on a fine grid in
    # ln(1 + z) with D = ∫ c/H dz integrated here: independent of the slices' ln t nodes.
    from scipy.integrate import cumulative_trapezoid, simpson

    from nongauss.sims.cosmo import colossus_cosmology

    cosmology = study_settings.cosmology
    cosmo = colossus_cosmology(cosmology, interpolation=False)
    z = np.expm1(np.linspace(0.0, math.log1p(study_settings.strings.z_last_scattering), 20001))
    c_over_h = 299792.458 / cosmo.Hz(z)  # Mpc
    distance = cumulative_trapezoid(c_over_h, z, initial=0.0)
    # Age t(z) = ∫_z^∞ dz / ((1 + z) H), integrated here in ln(1 + z) up to z = 1e8.
    ln_1pz = np.linspace(math.log1p(z[-1]), math.log(1e8), 20001)
    gyr_km_s_mpc = 3.0856775814913673e19 / 3.15576e16  # 1/H in Gyr for H in km/s/Mpc
    tail = gyr_km_s_mpc * np.trapezoid(1 / cosmo.Hz(np.expm1(ln_1pz)), ln_1pz)
    ln_grid = np.log1p(z)
    inverse_h = gyr_km_s_mpc / cosmo.Hz(z)
    age = tail + (
        np.trapezoid(inverse_h, ln_grid) - cumulative_trapezoid(inverse_h, ln_grid, initial=0.0)
    )
    hubble_length = MPC_PER_GYR_C * age * (1 + z)
    density = distance**2 * c_over_h / hubble_length**3
    integral = simpson(density, x=z)
    expected = study_settings.strings.per_hubble_volume * MAP_SOLID_ANGLE * integral
    slices = string_slices(cosmology, study_settings.strings, MAP_SOLID_ANGLE)
    assert slices.mean_count.sum() == pytest.approx(expected, rel=0.01)
    assert 6_500 < expected < 7_700  # about 7,200 a 500² map at N_H = 10
    # strings.z_start = 15: the same integral from today to z = 15 only
    late = z <= 15.0
    expected_late = (
        study_settings.strings.per_hubble_volume
        * MAP_SOLID_ANGLE
        * simpson(density[late], x=z[late])
    )
    short = replace(study_settings.strings, z_start=15.0)
    counted = string_slices(cosmology, short, MAP_SOLID_ANGLE).mean_count.sum()
    assert counted == pytest.approx(expected_late, rel=0.01)
    assert counted < 0.02 * expected  # ~40 segments: each line of sight crosses few


@pytest.mark.parametrize("z", [0.01, 0.5, 3.0, 30.0, 300.0, 1089.0])
def test_the_background_is_colossuss_exact_integrals(study_settings, z):
    # Age and comoving distance from one trapezoid grid in ln(1 + z) against colossus's
    # adaptive quadrature at each redshift (its Gyr is the tropical year's).
    from nongauss.sims.cosmo import age_gyr, colossus_cosmology, comoving_distance_mpc

    cosmology = study_settings.cosmology
    cosmo = colossus_cosmology(cosmology, interpolation=False)
    colossus_age = float(cosmo.age(z)) * 3.15569252e16 / 3.15576e16
    assert float(age_gyr(cosmology, z)) == pytest.approx(colossus_age, rel=2e-6)
    colossus_distance = float(cosmo.comovingDistance(z_min=0.0, z_max=z)) / cosmology.h
    assert float(comoving_distance_mpc(cosmology, z)) == pytest.approx(colossus_distance, rel=2e-6)


def test_z_start_and_segment_length_set_the_slices_and_the_segments(study_settings):
    from nongauss.seeds import generator
    from nongauss.sims.cosmo import colossus_cosmology
    from nongauss.sims.strings import _draw_segments

    cosmo = colossus_cosmology(study_settings.cosmology, interpolation=False)
    short = replace(study_settings.strings, z_start=9.0)
    slices = string_slices(study_settings.cosmology, short, MAP_SOLID_ANGLE)
    colossus_gyr_per_ours = 3.15576e16 / 3.15569252e16  # Julian years against colossus's
    expected = float(cosmo.age(9.0)) / colossus_gyr_per_ours
    assert slices.edges_gyr[0] == pytest.approx(expected, rel=1e-6)
    assert slices.redshift.max() < 9.0
    # ξ = segment_length: half-length ½ξ(ℓ_H/D)|ŝ_⊥|, half-width ½ℓ_H/D; E|ŝ_⊥| = π/4
    for length in (1.0, 2.0):
        strings = replace(study_settings.strings, segment_length=length)
        slices = string_slices(study_settings.cosmology, strings, MAP_SOLID_ANGLE)
        segments = _draw_segments(
            slices, strings, 500, math.radians(1.5 / 60), 2.725e6, generator(1, "cs", 0)
        )
        ratio = segments.half_length / segments.half_width
        assert ratio.mean() == pytest.approx(length * math.pi / 4, rel=0.02)
        assert ratio.max() <= length
    long = replace(study_settings.strings, segment_length=2.0)
    assert long.density_parameter == 2 * study_settings.strings.density_parameter == 20.0


def test_a_map_draws_its_expected_number_of_segments(study_settings):
    # The segments centred on the map: the model's count, whether they wrap or (too
    # large for the torus, drawn over the map and their reach) are clipped.
    from nongauss.seeds import generator
    from nongauss.sims.strings import _draw_segments

    slices = string_slices(study_settings.cosmology, study_settings.strings, MAP_SOLID_ANGLE)
    counts, clipped = [], []
    for i in range(5):
        segments = _draw_segments(
            slices,
            study_settings.strings,
            500,
            math.radians(1.5 / 60),
            2.725e6,
            generator(1, "cs", i),
        )
        on_map = np.all((segments.centre >= 0) & (segments.centre < 500), axis=1)
        counts.append(on_map.sum())
        clipped.append((~segments.wraps).sum())
    expected = slices.mean_count.sum()
    assert abs(np.mean(counts) - expected) < 3 * math.sqrt(expected / len(counts))
    assert min(clipped) > 0  # the slices z ≲ 20 are larger than the torus


def expected_string_mean_square(settings, n_pixels):
    """The model's mean square a pixel: (1/N²) Σ_slices μ·E[(A/2)²·2L·∫g²] over
    orientations, no segment shrunk, for point values (the pixel average lowers it by
    the ~1/6 pixel the steps smear, under 1 %).

    A = 8πGμ γv T_CMB (v̂ × ŝ)_z, whose square averages to s_⊥²/2 over the velocity's
    phase; L = ½ξ(ℓ_H/D) s_⊥, W = ½ ℓ_H/D, ∫g² = ∫ (1 − |w|/W)² dw = 2W/3; a
    Gauss-Legendre average over cos θ of ŝ. Segments do not interfere on average
    (random signs).
    """
    strings = settings.strings
    dx = math.radians(settings.map.pixel_arcmin / 60)
    slices = string_slices(settings.cosmology, strings, (n_pixels * dx) ** 2)
    nodes, weights = np.polynomial.legendre.leggauss(400)
    cos_theta, weights = 0.5 * (nodes + 1), 0.5 * weights  # on [0, 1]
    s_perp = np.sqrt(1 - cos_theta**2)
    scale = (slices.hubble_length / slices.distance / dx)[:, None]
    half_length, half_width = 0.5 * strings.segment_length * scale * s_perp, 0.5 * scale
    square = s_perp**2 / 2 * 2 * half_length * 2 * half_width / 3
    amplitude = 8 * np.pi * strings.g_mu * strings.gamma_v * settings.cosmology.t_cmb * 1e6
    per_segment = amplitude**2 / 4 * (square * weights).sum(axis=1)
    return float((slices.mean_count * per_segment).sum() / n_pixels**2)


@pytest.mark.slow
def test_pixel_mean_square_per_g_mu_squared_is_the_models_unshrunk_integral():
    # Issue 31: shrinking the segments too large for the torus took a third of the
    # model's power (7,054 → 4,780 μK² at Gμ = 10⁻⁶); none is shrunk now.
    settings = settings_from_config({"map": {"n_pixels": 256}}, check_map_size=False)
    squares = np.array([(simulate("cs", i, settings) ** 2).mean() for i in range(30)])
    expected = expected_string_mean_square(settings, 256)
    error = squares.std(ddof=1) / math.sqrt(squares.size)
    assert error < 0.1 * expected
    assert abs(squares.mean() - expected) < 3 * error, (squares.mean(), expected, error)


def test_rms_for_g_mu_1e6(string_maps, study_settings):
    # About 84 μK for the model's segments on a 500² map (7,054 μK², issue 31).
    expected = math.sqrt(expected_string_mean_square(study_settings, 500))
    assert 80 < expected < 88
    assert np.mean([np.sqrt((m**2).mean()) for m in string_maps]) == pytest.approx(
        expected, rel=0.15
    )


def test_pixel_histogram_is_nearly_gaussian_but_the_edges_are_not(string_maps, study_settings):
    for image in string_maps:
        skewness, kurtosis = moments(image)
        assert abs(skewness) < 0.3
        assert abs(kurtosis) < 0.3
        assert gradient_kurtosis(image) > 0.9  # spec: about 1.5
        twin = gaussian_twin(image, np.random.default_rng(0))
        assert gradient_kurtosis(twin) == pytest.approx(0.245, abs=0.1)


def sky_slope(image, pixel_arcmin, low=2000.0, high=6000.0):
    """The slope of ℓ(ℓ+1)C_ℓ of the sky, the map's power over the square pixel's
    window sinc²(k_x dx/2)·sinc²(k_y dx/2) mode by mode, in 8 log bins."""
    n, dx = image.shape[0], math.radians(pixel_arcmin / 60)
    k = 2 * np.pi * np.fft.fftfreq(n, d=dx)
    kx, ky = np.meshgrid(k, k, indexing="ij")
    ell = np.hypot(kx, ky)
    window = (np.sinc(kx * dx / 2 / np.pi) * np.sinc(ky * dx / 2 / np.pi)) ** 2
    power = np.abs(np.fft.fft2(image)) ** 2 / window
    edges = np.geomspace(low, high, 9)
    centres, spectrum = [], []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        modes = (ell >= lo) & (ell < hi)
        centre = ell[modes].mean()
        centres.append(centre)
        spectrum.append(centre * (centre + 1) * power[modes].mean())
    return np.polyfit(np.log(centres), np.log(spectrum), 1)[0]


#: The sky slope of the pixel-true maps, measured on the study's maps 0-5: −0.916 with
#: a scatter of 0.011 a map (docs/simulations.md; Nambu-Goto maps, Fraisse et al. 2008:
#: −0.889).
SKY_SLOPE, SKY_SLOPE_SCATTER = -0.916, 0.011


def test_the_sky_slope_between_2000_and_6000_is_the_measured_one(string_maps):
    slopes = [sky_slope(image, 1.5) for image in string_maps]
    tolerance = 3 * SKY_SLOPE_SCATTER / math.sqrt(len(slopes))
    assert abs(np.mean(slopes) - SKY_SLOPE) < tolerance, slopes


def test_amplitude_is_linear_in_g_mu():
    config = {"map": {"n_pixels": 128}}
    base = simulate("cs", 1, config)
    double = simulate("cs", 1, config | {"strings": {"g_mu": 2e-6}})
    np.testing.assert_allclose(double, 2 * base, rtol=1e-12, atol=1e-9)


def test_same_seed_same_bytes_and_realisations_differ():
    config = {"map": {"n_pixels": 128}}
    first = simulate("cs", 0, config)
    assert first.tobytes() == simulate("cs", 0, config).tobytes()
    assert not np.array_equal(first, simulate("cs", 1, config))


@pytest.mark.parametrize(
    ("section", "key"),
    [
        ({"per_hubble_volume": 0}, "strings.per_hubble_volume"),
        ({"per_hubble_volume": -1}, "strings.per_hubble_volume"),
        ({"speed": 1.0}, "strings.speed"),
        ({"n_maps": 0}, "strings.n_maps"),
        ({"normalisation": "unit"}, "strings.normalisation"),
        ({"segment_length": 0}, "strings.segment_length"),
        ({"z_start": 2000}, "strings.z_start"),
        ({"z_start": 0}, "strings.z_start"),
        ({"ramp_pixels": 0.5}, "ramp_pixels"),  # gone: the maps are pixel averages
    ],
)
def test_bad_string_config_names_the_key(section, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        settings_from_config({"strings": section})


def _segments(centres, along, half_length, half_width, amplitude=2.0, wraps=True):
    n = len(centres)
    return Segments(
        slice_of=np.zeros(n, dtype=np.int64),
        centre=np.asarray(centres, dtype=float),
        along=np.repeat([along], n, axis=0).astype(float),
        half_length=np.full(n, float(half_length)),
        half_width=np.full(n, float(half_width)),
        amplitude=np.full(n, float(amplitude)),  # A = 2: values run from −1 to 1
        wraps=np.full(n, wraps),
    )


def supersampled(segments, n_pixels, factor):
    """The segments' point values at factor² points a pixel, averaged over each pixel:
    the model evaluated from its definition, segment by segment (the reference), each
    over the samples of the square that holds it (on the torus if it wraps)."""
    size = n_pixels * factor
    image = np.zeros((size, size))
    for k in range(segments.slice_of.size):
        a0, a1 = segments.along[k]
        length, width = segments.half_length[k], segments.half_width[k]
        extent = max(abs(a0) * length + abs(a1) * width, abs(a1) * length + abs(a0) * width)
        axes = []
        for centre in segments.centre[k]:
            first = int(np.floor((centre - extent - 1) * factor))
            index = np.arange(first, int(np.ceil((centre + extent + 1) * factor)) + factor)
            if segments.wraps[k]:
                index = np.unique(index % size)
            else:
                index = index[(index >= 0) & (index < size)]
            axes.append(index)
        if not all(len(a) for a in axes):
            continue
        d0, d1 = (
            (axis + 0.5) / factor - 0.5 - c
            for axis, c in zip(axes, segments.centre[k], strict=True)
        )
        if segments.wraps[k]:  # the nearest image on the torus
            d0, d1 = ((d + n_pixels / 2) % n_pixels - n_pixels / 2 for d in (d0, d1))
        u = d0[:, None] * a0 + d1[None, :] * a1
        w = d1[None, :] * a0 - d0[:, None] * a1
        tent = np.maximum(0.0, 1 - np.abs(w) / width)
        values = 0.5 * segments.amplitude[k] * np.sign(w) * tent * (np.abs(u) <= length)
        image[np.ix_(*axes)] += values
    return image.reshape(n_pixels, factor, n_pixels, factor).mean(axis=(1, 3))


def test_a_segment_along_an_axis_is_the_tent_step_at_the_pixel_centres():
    # Along the columns through row 20.5 (the step on a pixel edge): every pixel's
    # profile is linear, its average its centre's value; u along, w = −(row − 20.5).
    image = paint_segments(_segments([(20.5, 32.0)], (0.0, 1.0), 10.0, 8.0), 64)
    rows = np.arange(64) - 20.5
    expected_column = np.sign(rows) * np.clip(1 - np.abs(rows) / 8.0, 0, None)
    np.testing.assert_allclose(image[:, 32], -expected_column, atol=1e-6)
    # the end at u = 10 cuts pixel 42 in half; pixel 43 is outside (zero to the
    # rounding of the inverse Laplacian's FFTs)
    np.testing.assert_allclose(image[:, 32 + 10], -0.5 * expected_column, atol=1e-12)
    assert np.abs(image[:, [32 - 11, 32 + 11]]).max() < 1e-12


@pytest.mark.parametrize("along", [(0.6, 0.8), (0.995, 0.0998749), (0.0, 1.0)])
def test_a_segment_is_its_pixel_average(along):
    # Against 32² point samples a pixel: exact but at the corners, where the product of
    # the two averages is not the average of the product (a few pixels).
    # (64² samples: 32² leave an error of 1 % of their own along an axis.)
    segments = _segments([(21.3, 30.7)], along, 9.0, 12.0)
    painted, reference = paint_segments(segments, 64), supersampled(segments, 64, 64)
    error = painted - reference
    assert np.sqrt((error**2).sum() / (reference**2).sum()) < 0.006
    assert np.abs(error).max() < 0.04
    assert (np.abs(error) > 0.01).sum() <= 4  # the four corners


def _mixed_segments():
    """Segments of every kind the painters meet: across the torus's edges, clipped ones
    centred outside the map, along an axis and on pixel centres, exactly diagonal,
    shorter than a pixel (both ends in one strip), long and narrow, wide and short."""
    rng = np.random.default_rng(7)
    angles = np.concatenate([[0.0, np.pi / 2, np.pi / 4, 3 * np.pi / 4], rng.uniform(0, np.pi, 16)])
    along = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    centre = rng.uniform(0, 64, (20, 2))
    centre[:2] = [[20.0, 31.0], [17.0, 40.0]]  # on pixel centres, along the axes
    centre[2] = [63.7, 0.2]  # across the torus's corner
    half_length = rng.uniform(0.05, 25, 20)
    half_length[4:6] = [0.1, 0.6]  # shorter than the strips are wide
    half_width = rng.uniform(2.0, 20, 20)
    wraps = np.ones(20, bool)
    wraps[-4:] = False  # clipped, some centred outside the map
    centre[-2:] = [[-30.0, 20.0], [40.0, 90.0]]
    half_length[-4:], half_width[-4:] = [60, 80, 70, 45], [50, 40, 35, 60]
    return Segments(
        slice_of=np.zeros(20, dtype=np.int64),
        centre=centre,
        along=along,
        half_length=half_length,
        half_width=half_width,
        amplitude=rng.normal(0, 50, 20),
        wraps=wraps,
    )


def test_the_painter_by_lines_equals_the_painter_by_windows():
    # The map from each segment's five lines (pixel averages where a line crosses a
    # pixel, the Laplacian's jumps between pixel centres, inverted on the torus, and the
    # mean from one pixel) against the same pixel averages evaluated pixel by pixel
    # over each segment's window (float32 positions there: ~1e-4 of a pixel).
    from nongauss.sims.string_painting import _paint_sparse, _paint_windows

    segments = _mixed_segments()
    by_lines, by_windows = _paint_sparse(segments, 64), _paint_windows(segments, 64)
    scale = np.abs(by_windows).max()
    assert scale > 10
    np.testing.assert_allclose(by_lines, by_windows, atol=2e-5 * scale)
    # one segment at a time: each of them right alone, not only on the whole
    for k in range(segments.slice_of.size):
        one = Segments(*(getattr(segments, f)[k : k + 1] for f in Segments.__dataclass_fields__))
        np.testing.assert_allclose(
            _paint_sparse(one, 64), _paint_windows(one, 64), atol=2e-5 * scale, err_msg=str(k)
        )


def _narrow_segments():
    """Segments narrower than two pixels across (the window painter's), in three slices:
    along the axes and the diagonal, random ones, three clipped at the map's edges."""
    rng = np.random.default_rng(11)
    angles = np.concatenate([[0.0, np.pi / 2, np.pi / 4], rng.uniform(0, np.pi, 21)])
    centre = rng.uniform(0, 48, (24, 2))
    centre[-3:] = [[-3.0, 20.0], [47.5, 50.0], [10.0, 47.9]]
    wraps = np.ones(24, bool)
    wraps[-3:] = False
    return Segments(
        slice_of=rng.integers(0, 3, 24),
        centre=centre,
        along=np.stack([np.cos(angles), np.sin(angles)], axis=1),
        half_length=rng.uniform(0.3, 12, 24),
        half_width=rng.uniform(0.5, 1.9, 24),
        amplitude=rng.normal(0, 50, 24),
        wraps=wraps,
    )


def test_narrow_segments_are_their_pixel_average_in_batches_of_any_size(monkeypatch):
    # Against 64² point samples a pixel: 1.3-1.6 % rms, from the corners' product of
    # averages, a larger share of a segment narrower than two pixels (32² samples: 1.4 %).
    from nongauss.sims import string_painting

    segments = _narrow_segments()
    painted, reference = paint_segments(segments, 48), supersampled(segments, 48, 64)
    error = painted - reference
    assert np.sqrt((error**2).sum() / (reference**2).sum()) < 0.02
    assert np.abs(error).max() < 0.05 * np.abs(reference).max()  # 3.5 %: a corner
    # one segment a batch, or all in one: the same map
    monkeypatch.setattr(string_painting, "_MAX_STAMP_ELEMENTS", 1)
    np.testing.assert_allclose(paint_segments(segments, 48), painted, rtol=0, atol=1e-9)
    monkeypatch.setattr(string_painting, "_MAX_STAMP_ELEMENTS", 10**9)
    np.testing.assert_allclose(paint_segments(segments, 48), painted, rtol=0, atol=1e-9)


def test_wide_and_narrow_segments_go_to_their_own_painters():
    from nongauss.sims.string_painting import _paint_sparse, _paint_windows

    wide, narrow = _mixed_segments(), _narrow_segments()
    fields = Segments.__dataclass_fields__
    both = Segments(*(np.concatenate([getattr(wide, f), getattr(narrow, f)]) for f in fields))
    np.testing.assert_allclose(
        paint_segments(both, 48), _paint_sparse(wide, 48) + _paint_windows(narrow, 48), atol=1e-9
    )


def test_overlapping_windows_of_one_batch_add_up_and_wrap():
    once = paint_segments(_segments([(10.3, 40.7)], (0.6, 0.8), 9.0, 12.0), 48)
    thrice = paint_segments(_segments([(10.3, 40.7)] * 3, (0.6, 0.8), 9.0, 12.0), 48)
    np.testing.assert_allclose(thrice, 3 * once, rtol=1e-6, atol=1e-9)
    # ... and wrap around the torus: the window crosses the right edge (col 40.7 + 12).
    assert np.abs(once[:, :5]).sum() > 0


def test_a_clipped_segment_paints_only_its_part_inside_the_map():
    # A segment larger than the torus, centred outside the map: no wrap, its part in
    # the map as the model has it (point samples of the same part agree).
    segments = _segments([(-40.0, 30.0)], (0.6, 0.8), 70.0, 60.0, wraps=False)
    painted, reference = paint_segments(segments, 64), supersampled(segments, 64, 16)
    assert np.abs(reference).sum() > 100  # the map holds a good part of it
    np.testing.assert_allclose(painted, reference, atol=0.07)
    assert np.sqrt(((painted - reference) ** 2).sum() / (reference**2).sum()) < 0.005


@pytest.mark.slow
def test_string_maps_have_the_power_and_band_variances_of_their_supersampled_render():
    # Issue 31: the ramp's maps had 1.20-2.17× the D_ℓ of the pixel average at ℓ = 3,500
    # to 6,500 and 2.3× the OWT 1,3 variance. The pixel-true maps against their own
    # segments rendered 8× finer and averaged, 4 maps of 128²: D_ℓ to 2 % to ℓ = 7,000.
    from nongauss.seeds import generator
    from nongauss.sims.strings import _draw_segments
    from nongauss.transforms import atrous, owt

    settings = settings_from_config({"map": {"n_pixels": 128}}, check_map_size=False)
    dx = math.radians(1.5 / 60)
    slices = string_slices(settings.cosmology, settings.strings, (128 * dx) ** 2)
    edges = np.array([500, 1500, 3000, 4500, 5500, 6500, 7000])
    power, reference_power, bands, reference_bands = [], [], [], []
    for seed in range(4):
        segments = _draw_segments(
            slices, settings.strings, 128, dx, 2.7255e6, generator(5, "cs", seed)
        )
        for image, spectra, variances in (
            (paint_segments(segments, 128), power, bands),
            (supersampled(segments, 128, 8), reference_power, reference_bands),
        ):
            spectra.append(binned_power_spectrum(image, 1.5, edges)[1])
            finest = owt(image, n_scales=1)[2], atrous(image, n_scales=1)[0]  # 1,3 and 1
            variances.append([band.coefficients.var() for band in finest])
    np.testing.assert_allclose(np.sum(power, axis=0), np.sum(reference_power, axis=0), rtol=0.02)
    np.testing.assert_allclose(np.sum(bands, axis=0), np.sum(reference_bands, axis=0), rtol=0.02)


def test_a_network_too_sparse_for_the_map_paints_an_empty_map():
    # strings.per_hubble_volume is only bounded below by 0: few enough strings and a
    # map gets none (np.split of no segment used to fail on an empty maximum).
    config = {"map": {"n_pixels": 128}, "strings": {"per_hubble_volume": 1.0e-6}}
    image = simulate("cs", 0, config)
    assert image.shape == (128, 128) and image.dtype == np.float64
    assert not image.any()


def test_the_segments_steps_and_directions_have_the_models_distributions(study_settings):
    # ŝ isotropic and v̂ uniform in the plane ⊥ ŝ: (v̂ × ŝ)_z averages to 0, its square
    # to 1/3, and given ŝ_⊥ to ŝ_⊥²/2 (E[A²·ŝ_⊥²] = K²·E[ŝ_⊥⁴]/2 = 4K²/15); the
    # projected direction's angle is uniform; the centres uniform over the map.
    from nongauss.seeds import generator
    from nongauss.sims.strings import _draw_segments

    strings = study_settings.strings
    slices = string_slices(study_settings.cosmology, strings, MAP_SOLID_ANGLE)
    dx = math.radians(1.5 / 60)
    draws = [
        _draw_segments(slices, strings, 500, dx, 2.725e6, generator(1, "cs", i)) for i in range(4)
    ]
    amplitude = np.concatenate([d.amplitude for d in draws])
    s_perp = np.concatenate([2 * d.half_length / (strings.segment_length * 2 * d.half_width)
                             for d in draws])  # fmt: skip
    peak = 8 * math.pi * strings.g_mu * strings.gamma_v * 2.725e6
    unit = amplitude / peak
    n = unit.size
    assert n > 20_000 and np.abs(unit).max() <= 1
    assert abs(unit.mean()) < 4 * math.sqrt(1 / 3 / n)
    # the variances of A² and A²s⊥²: E[x⁴] of (v̂ × ŝ)_z is 1/5
    assert unit.var() == pytest.approx(1 / 3, abs=4 * math.sqrt((1 / 5 - 1 / 9) / n))
    weighted = unit**2 * s_perp**2
    assert weighted.mean() == pytest.approx(4 / 15, abs=4 * weighted.std() / math.sqrt(n))
    along = np.concatenate([d.along for d in draws])
    np.testing.assert_allclose(np.hypot(along[:, 0], along[:, 1]), 1.0, rtol=1e-12)
    angle = np.mod(np.arctan2(along[:, 1], along[:, 0]), 2 * np.pi)
    assert stats.kstest(angle / (2 * np.pi), "uniform").pvalue > 1e-3
    wrapping = np.concatenate([d.centre[d.wraps] for d in draws])
    assert stats.kstest(wrapping.ravel() / 500, "uniform").pvalue > 1e-3
