"""KSZ clusters against their known answers (docs/simulations.md)."""

import math

import numpy as np
import pytest

from nongauss import simulate
from nongauss.flatsky import binned_power_spectrum, ell_modulus, pixel_averaged_power
from nongauss.seeds import generator
from nongauss.settings import KSZParameters, settings_from_config
from nongauss.sims.ksz import (
    _offset_count,
    cluster_model,
    draw_clusters,
    one_halo_spectrum,
    paint_profiles,
    profile_transform,
    velocity_dispersion,
)
from nongauss.stats import excess_kurtosis

N_PIXELS = 500
PIXEL = math.radians(1.5 / 60)


@pytest.fixture(scope="module")
def model(study_settings):
    return cluster_model(study_settings.cosmology, study_settings.ksz, (N_PIXELS * PIXEL) ** 2)


@pytest.fixture(scope="module")
def ksz_maps(study_settings):
    return [simulate("ksz", i, study_settings) for i in range(4)]


def test_cluster_counts_per_map(model, study_settings):
    # Spec: about 1.8e5 clusters above 1e13 Msun/h and about 2,500 above 1e14 per map.
    assert 1.6e5 < model.mean_count < 2.0e5
    clusters = draw_clusters(model, study_settings.ksz, N_PIXELS, generator(1, "ksz", 0))
    assert abs(clusters.mass.size - model.mean_count) < 5 * math.sqrt(model.mean_count)
    assert 2000 < np.count_nonzero(clusters.mass > 1e14) < 3000
    assert clusters.mass.min() >= 1e13 and clusters.mass.max() <= 5e15


def test_velocity_dispersion_of_a_1e14_halo_today(model):
    sigma = velocity_dispersion(model, np.array([1e14]), np.array([0.01]))[0]
    assert sigma == pytest.approx(290, rel=0.05)


def test_map_kurtosis_and_peak(ksz_maps):
    kurtosis = np.mean([excess_kurtosis(m) for m in ksz_maps])
    assert 10 < kurtosis < 20  # docs/simulations.md: 12-16
    peak = np.mean([np.abs(m).max() for m in ksz_maps])
    assert 12 < peak < 30  # 20-26 uK; pixel averages of the profiles peak a little lower


KNOWN_ANSWER_MAPS = 40
BAND_CENTRES = (1000, 2000, 3000, 5000, 7000)


@pytest.fixture(scope="module")
def one_halo_prediction(model, study_settings):
    """The model's own one-halo Limber sum with the pixel window and its aliases.

    Computed from the cluster model (mass function, profile, velocities) alone,
    never from a painted map: the painter is what is under test.
    """
    solid_angle = (N_PIXELS * PIXEL) ** 2
    ell_grid = np.geomspace(10, 3e5, 300)
    sky = one_halo_spectrum(model, study_settings.ksz, ell_grid, solid_angle)

    def sky_power(ell):
        return np.exp(np.interp(np.log(np.maximum(ell, 1.0)), np.log(ell_grid), np.log(sky)))

    power = pixel_averaged_power(sky_power, (N_PIXELS, N_PIXELS), 1.5, n_alias=4, real=False)
    power[0, 0] = 0.0
    return power


@pytest.mark.slow
def test_band_power_and_pixel_variance_match_the_one_halo_prediction(
    study_settings, one_halo_prediction
):
    # Known answer (docs/simulations.md): 40 maps against the Limber sum of the same
    # model, within 3 standard errors of their mean (a few %). Cloud-in-cell painting
    # failed this by 10-48 % at l = 2000-7000, nearest-pixel painting by +5-85 %.
    maps = [simulate("ksz", i, study_settings) for i in range(KNOWN_ANSWER_MAPS)]
    ell = ell_modulus((N_PIXELS, N_PIXELS), 1.5, real=False)
    for centre in BAND_CENTRES:
        edges = np.array([0.9 * centre, min(1.1 * centre, 7200.0)])
        inside = (ell >= edges[0]) & (ell < edges[1])
        predicted = one_halo_prediction[inside].mean()
        measured = np.array([binned_power_spectrum(m, 1.5, edges)[1][0] for m in maps])
        error = measured.std(ddof=1) / math.sqrt(len(maps))
        assert error < 0.05 * predicted  # the window is a few %, not a wide one
        assert abs(measured.mean() - predicted) < 3 * error, (centre, measured.mean() / predicted)
    variances = np.array([m.var() for m in maps])
    predicted_variance = one_halo_prediction.sum() / (N_PIXELS * PIXEL) ** 2
    error = variances.std(ddof=1) / math.sqrt(len(maps))
    assert error < 0.05 * predicted_variance
    assert abs(variances.mean() - predicted_variance) < 3 * error


def test_the_profile_transform_is_the_hankel_transform_of_the_profile():
    # Independent of the table: direct quadrature at a few q, and u(0) = 1.
    from scipy.integrate import quad
    from scipy.special import j0

    from nongauss.sims.ksz import beta_profile

    p = 10.0
    norm = quad(lambda x: x * beta_profile(np.array(x), p), 0, p)[0]
    for q in (0.01, 0.3, 2.0, 15.0):
        exact = quad(lambda x, q=q: x * j0(q * x) * beta_profile(np.array(x), p), 0, p, limit=400)
        assert profile_transform(np.array([q]), p)[0] == pytest.approx(exact[0] / norm, abs=2e-4)
    assert profile_transform(np.array([0.0]), p)[0] == 1.0


def test_a_cluster_inside_one_pixel_stays_in_that_pixel():
    # A profile 0.2 px across, 0.3 px from the pixel's centre, lies wholly inside it:
    # pixel integration puts all of it there (cloud-in-cell spread 30 % over neighbours).
    painted = paint_profiles(
        (16, 16), np.array([5.3]), np.array([9.72]), np.array([0.01]), np.array([1.0]), 10.0
    )
    assert painted[5, 10] == pytest.approx(1.0, abs=1e-12)
    painted = paint_profiles(
        (16, 16), np.array([5.3]), np.array([9.7]), np.array([0.017]), np.array([1.0]), 10.0
    )
    assert painted[5, 10] == pytest.approx(1.0, abs=1e-12)


def _pixel_integrals(shape, x, y, core, core_ratio, sub=48):
    """Brute force: the unit profile integrated over each pixel by a sub×sub midpoint rule.

    Distances are taken to the nearest periodic image (the profile fits in the map).
    """
    from nongauss.sims.ksz import beta_profile

    offsets = (np.arange(sub) + 0.5) / sub - 0.5

    def separation(n, centre):
        fine = (np.arange(n)[:, None] + offsets[None, :]).ravel() - centre
        return (fine + n / 2) % n - n / 2

    d0, d1 = separation(shape[0], x), separation(shape[1], y)
    fine = beta_profile(np.hypot(d0[:, None], d1[None, :]) / core, core_ratio)
    image = fine.reshape(shape[0], sub, shape[1], sub).sum(axis=(1, 3))
    return image / image.sum()


@pytest.mark.parametrize(
    ("core", "x", "y"),
    [(0.3, 10.37, 20.81), (0.06, 5.49, 5.02), (1.7, 31.1, 2.6), (2.5, 3.0, 58.2)],
)
def test_a_painted_cluster_is_its_profile_integrated_over_the_pixels(core, x, y):
    # At its true sub-pixel position: the stamps' offsets (1/32 px) and core bins (±5 %)
    # are the only approximations; bilinear placement was off by up to 40 % of the peak.
    shape = (64, 64) if core > 2 else (40, 40)
    painted = paint_profiles(
        shape, np.array([x]), np.array([y]), np.array([core]), np.array([1.0]), 10.0
    )
    exact = _pixel_integrals(shape, x, y, core, 10.0)
    assert np.abs(painted - exact).max() < 0.1 * exact.max()
    assert np.abs(painted - exact).sum() < 0.1
    # On an offset's centre and a bin's core the stamp is the exact pixel integral.
    step = math.log(1.1)
    centred_core = math.exp((math.floor(math.log(core) / step) + 0.5) * step)
    offsets = _offset_count(2 * math.ceil(10 * centred_core) + 1)
    x0, y0 = 11 + (1.5 / offsets) - 0.5, 7 + (offsets - 0.5) / offsets - 0.5
    painted = paint_profiles(
        shape, np.array([x0]), np.array([y0]), np.array([centred_core]), np.array([1.0]), 10.0
    )
    exact = _pixel_integrals(shape, x0, y0, centred_core, 10.0, sub=64)
    assert np.abs(painted - exact).max() < 2e-3 * exact.max()


def test_painting_conserves_the_summed_optical_depth(model, study_settings):
    clusters = draw_clusters(model, study_settings.ksz, N_PIXELS, generator(2, "ksz", 0))
    tau_map = paint_profiles(
        (N_PIXELS, N_PIXELS),
        clusters.x,
        clusters.y,
        clusters.core_radius / PIXEL,
        clusters.tau_integral / PIXEL**2,
        study_settings.ksz.core_ratio,
    )
    painted = tau_map.sum() * PIXEL**2
    assert painted == pytest.approx(clusters.tau_integral.sum(), rel=1e-6)
    assert tau_map.min() > -1e-12 * tau_map.max()  # FFT rounding only


def test_profiles_wrap_periodically():
    shape = (64, 64)
    centre = paint_profiles(
        shape, np.array([32.0]), np.array([32.0]), np.array([2.0]), np.array([1.0]), 10.0
    )
    corner = paint_profiles(
        shape, np.array([0.0]), np.array([0.0]), np.array([2.0]), np.array([1.0]), 10.0
    )
    assert centre.sum() == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(np.roll(centre, (-32, -32), axis=(0, 1)), corner, atol=1e-12)


def test_a_map_without_point_like_clusters_keeps_every_cluster():
    # Every cluster resolved (none deposited as a point): numpy's bincount of no weight
    # is int64, and the patches painted onto it were cut to integers (a map of zeros).
    rng = np.random.default_rng(5)
    n = 40
    x, y = rng.random(n) * 64, rng.random(n) * 64
    core = rng.uniform(0.3, 3.0, n)
    weights = rng.uniform(0.1, 0.9, n)
    painted = paint_profiles((64, 64), x, y, core, weights, 10.0)
    assert painted.dtype == np.float64
    assert painted.sum() == pytest.approx(weights.sum(), rel=1e-12)


def test_massive_nearby_clusters_only_make_a_real_map():
    # A valid config whose clusters are all resolved at 1.5': above 1e14 Msun/h, z < 1.
    config = {"map": {"n_pixels": 128}, "ksz": {"mass_min": 1.0e14, "z_max": 1.0}}
    image = simulate("ksz", 0, config)
    assert image.dtype == np.float64
    signal = image[image != 0]  # the clusters' patches; the rest of the map is empty
    assert signal.size > 100
    assert np.all(signal != np.round(signal))  # no value cut to an integer


def test_gas_fraction_scales_the_power(study_settings):
    config = {"map": {"n_pixels": 128}}
    base = simulate("ksz", 3, config)
    doubled = simulate("ksz", 3, config | {"ksz": {"gas_fraction": 0.2}})
    np.testing.assert_allclose(doubled, 2 * base, rtol=1e-9, atol=1e-12)


def test_sheth_tormen_has_more_massive_clusters(study_settings):
    solid_angle = (N_PIXELS * PIXEL) ** 2
    tormen = KSZParameters(**(study_settings.config["ksz"] | {"mass_function": "sheth_tormen"}))
    counts_ps = cluster_model(study_settings.cosmology, study_settings.ksz, solid_angle)
    counts_st = cluster_model(study_settings.cosmology, tormen, solid_angle)
    massive = counts_ps.ln_mass_edges[:-1] > math.log(1e15)
    assert counts_st.expected_counts[:, massive].sum() > counts_ps.expected_counts[:, massive].sum()


def test_same_seed_same_bytes_and_realisations_differ():
    config = {"map": {"n_pixels": 128}}
    first = simulate("ksz", 5, config)
    assert first.tobytes() == simulate("ksz", 5, config).tobytes()
    assert not np.array_equal(first, simulate("ksz", 6, config))


@pytest.mark.parametrize(
    ("section", "key"),
    [
        ({"gas_fraction": 0.0}, "ksz.gas_fraction"),
        ({"gas_fraction": -0.1}, "ksz.gas_fraction"),
        ({"mass_min": 1e15, "mass_max": 1e14}, "ksz.mass_min"),
        ({"z_min": 2.0, "z_max": 1.0}, "ksz.z_min"),
        ({"mass_function": "tinker"}, "ksz.mass_function"),
    ],
)
def test_bad_cluster_config_names_the_key(section, key):
    from nongauss.settings import ConfigError

    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        settings_from_config({"ksz": section})


def test_a_cached_cluster_model_gives_the_same_map(tmp_path):
    # The workflow builds the cluster model once (rule cluster_model) and every KSZ job
    # reads it back: the maps must be those of a model built in the job itself.
    from nongauss.io import read_cluster_model, write_cluster_model
    from nongauss.sims.ksz import map_solid_angle

    settings = settings_from_config({"map": {"n_pixels": 128}}, check_map_size=False)
    built = cluster_model(settings.cosmology, settings.ksz, map_solid_angle(128, 1.5))
    write_cluster_model(tmp_path / "model.h5", built, {"config_digest": "x"})
    cached = read_cluster_model(tmp_path / "model.h5")
    assert np.array_equal(cached.expected_counts, built.expected_counts)
    assert cached.h == built.h and cached.t_cmb_uk == built.t_cmb_uk
    fresh = simulate("ksz", 3, settings)
    assert simulate("ksz", 3, settings, cluster_model=cached).tobytes() == fresh.tobytes()


def test_a_truncated_cluster_model_names_itself(tmp_path):
    from nongauss.io import CorruptFileError, read_cluster_model

    path = tmp_path / "model.h5"
    path.write_bytes(b"not hdf5")
    with pytest.raises(CorruptFileError, match="model.h5.*snakemake --forcerun cluster_model"):
        read_cluster_model(path, remedy="snakemake --forcerun cluster_model")


def test_a_map_without_any_cluster_is_empty_and_says_so():
    # Valid: clusters above 3e15 Msun/h are rarer than one a map.
    config = {"map": {"n_pixels": 128}, "ksz": {"mass_min": 3.0e15}}
    with pytest.warns(UserWarning, match="KSZ map without any cluster"):
        image = simulate("ksz", 0, config)
    assert image.dtype == np.float64
    assert not image.any()


def test_the_one_halo_sum_scales_as_the_gas_fraction_squared_and_converges_in_its_cells(
    model, study_settings
):
    # Analytic properties of C_ℓ = (1/Ω) Σ λ (T σ_v/c)² (∫τ dΩ)² u²(ℓθ_c): τ ∝ f_gas
    # (the core radius does not depend on it), u(0) = 1 and u falls with ℓθ_c, and the
    # Limber sum over the cells' midpoints converges as the points a cell grow.
    import dataclasses

    solid_angle = (N_PIXELS * PIXEL) ** 2
    ell = np.array([1.0, 300.0, 3000.0, 10000.0, 30000.0])
    base = one_halo_spectrum(model, study_settings.ksz, ell, solid_angle)
    doubled = dataclasses.replace(
        study_settings.ksz, gas_fraction=2 * study_settings.ksz.gas_fraction
    )
    np.testing.assert_allclose(
        one_halo_spectrum(model, doubled, ell, solid_angle), 4 * base, rtol=1e-12
    )
    np.testing.assert_allclose(
        one_halo_spectrum(model, study_settings.ksz, ell, 2 * solid_angle), base / 2, rtol=1e-12
    )
    assert np.all(np.diff(base) < 0) and base[-1] < 0.1 * base[0]
    # from the map's fundamental (ℓ ≈ 290) up; at ℓ → 0 the rarest, heaviest clusters'
    # cells dominate and three points a cell are 38 % off (no map holds that ℓ)
    finer = one_halo_spectrum(model, study_settings.ksz, ell, solid_angle, points_per_cell=6)
    np.testing.assert_allclose(finer[1:], base[1:], rtol=0.02)
    assert base.shape == ell.shape
    grid = one_halo_spectrum(model, study_settings.ksz, ell.reshape(1, 5), solid_angle)
    np.testing.assert_array_equal(grid.reshape(5), base)


def test_the_one_halo_sum_with_one_point_a_cell_is_the_sum_over_the_cell_midpoints(
    model, study_settings
):
    # C_ℓ = (1/Ω) Σ_cells λ (T_CMB σ_v/c · ∫τ dΩ)² u²(ℓθ_c) at each cell's midpoint in
    # (z, ln M), written out from the cluster tables; the default is three points a cell
    import nongauss.sims.cosmo as constants
    from nongauss.sims.ksz import cluster_profiles

    solid_angle = (N_PIXELS * PIXEL) ** 2
    parameters = study_settings.ksz
    ell = np.array([300.0, 3000.0, 10000.0])
    z_mid = 0.5 * (model.z_edges[1:] + model.z_edges[:-1])
    ln_mass_mid = 0.5 * (model.ln_mass_edges[1:] + model.ln_mass_edges[:-1])
    z, mass = (a.ravel() for a in np.meshgrid(z_mid, np.exp(ln_mass_mid), indexing="ij"))
    core, tau = cluster_profiles(model, parameters, mass, z)
    signal = model.t_cmb_uk * velocity_dispersion(model, mass, z) / constants.C_KM_S * tau
    u = profile_transform(ell[:, None] * core[None, :], parameters.core_ratio)
    by_hand = (u**2 * (model.expected_counts.ravel() * signal**2)).sum(axis=1) / solid_angle
    one_point = one_halo_spectrum(model, parameters, ell, solid_angle, points_per_cell=1)
    np.testing.assert_allclose(one_point, by_hand, rtol=1e-12)
    np.testing.assert_array_equal(
        one_halo_spectrum(model, parameters, ell, solid_angle),
        one_halo_spectrum(model, parameters, ell, solid_angle, points_per_cell=3),
    )
    assert one_halo_spectrum(model, parameters, ell.reshape(3, 1), solid_angle).shape == (3, 1)


def test_the_profile_transform_is_one_below_its_table_and_zero_beyond():
    # u(q) = 1 as q → 0 and 0 beyond q = 3000 (where it has fallen below 1e-5)
    values = profile_transform(np.array([0.0, 1e-4, 3.1e3, 1e5]), 5.0)
    np.testing.assert_array_equal(values, [1.0, 1.0, 0.0, 0.0])


def test_a_500_pixel_map_of_1_5_arcmin_covers_12_5_degrees_squared():
    from nongauss.sims.ksz import map_solid_angle

    assert map_solid_angle(500, 1.5) == pytest.approx(np.radians(12.5) ** 2, rel=1e-14)


def test_the_ksz_map_holds_each_clusters_integrated_doppler_signal(study_settings):
    # ∫ΔT dΩ = −T_CMB (v_r/c) ∫τ dΩ a cluster (receding: a decrement): the map's sum
    # times the pixel's solid angle is their sum over the catalogue of the same draws
    import nongauss.sims.cosmo as constants
    from nongauss.sims.ksz import map_solid_angle, synthesise_ksz

    parameters, n = study_settings.ksz, 64
    small = cluster_model(study_settings.cosmology, parameters, map_solid_angle(n, 1.5))
    image = synthesise_ksz(
        study_settings.cosmology, parameters, n, 1.5, np.random.default_rng(5), small
    )
    clusters = draw_clusters(small, parameters, n, np.random.default_rng(5))
    doppler = -small.t_cmb_uk * clusters.velocity / constants.C_KM_S * clusters.tau_integral
    assert image.sum() * PIXEL**2 == pytest.approx(doppler.sum(), rel=1e-9)
    assert abs(doppler.sum()) > 0.01 * np.abs(doppler).sum()  # a flipped sign would show


def test_clusters_are_uniform_in_z_and_ln_m_within_their_cells(model, study_settings):
    # each cluster's position within its cell, (z − z_low)/Δz and (ln M − ln M_low)/Δln M,
    # is uniform on [0, 1): a Kolmogorov-Smirnov test of a map's clusters
    from scipy import stats

    clusters = draw_clusters(model, study_settings.ksz, N_PIXELS, np.random.default_rng(6))
    for values, edges in (
        (clusters.z, model.z_edges),
        (np.log(clusters.mass), model.ln_mass_edges),
    ):
        cell = np.clip(np.searchsorted(edges, values, side="right") - 1, 0, edges.size - 2)
        fraction = (values - edges[cell]) / np.diff(edges)[cell]
        assert values.size > 1000
        assert stats.kstest(fraction, "uniform").pvalue > 1e-3


def test_clusters_smaller_than_a_twentieth_of_a_pixel_are_points_in_their_pixel():
    # truncated within 0.05 pixel of their centre: all of a cluster's weight in the pixel
    # that holds it (pixel i spans [i − ½, i + ½)), wrapped at the map's edges, added up
    x = np.array([10.4, 10.6, 63.7, 10.4, 30.0])
    y = np.array([5.2, 5.2, 20.0, 5.2, 63.6])
    weights = np.array([1.0, 2.0, 4.0, 8.0, 16.0])
    image = paint_profiles((64, 64), x, y, np.full(5, 0.009), weights, core_ratio=5.0)
    expected = np.zeros((64, 64))
    expected[10, 5] = 9.0
    expected[11, 5] = 2.0
    expected[0, 20] = 4.0
    expected[30, 0] = 16.0
    np.testing.assert_array_equal(image, expected)
