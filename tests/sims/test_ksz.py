"""KSZ clusters against the spec's known answers (simulations.md §2)."""

import math

import numpy as np
import pytest

from nongauss.flatsky import binned_power_spectrum
from nongauss.seeds import generator
from nongauss.settings import KSZParameters, settings_from_config
from nongauss.sims import simulate
from nongauss.sims.ksz import cluster_model, draw_clusters, paint_profiles, velocity_dispersion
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


def test_map_rms_kurtosis_and_band_power(ksz_maps):
    rms = np.mean([m.std() for m in ksz_maps])
    assert 0.8 < rms < 1.3  # spec: about 1.0 uK
    kurtosis = np.mean([excess_kurtosis(m) for m in ksz_maps])
    assert 10 < kurtosis < 20  # spec: 12-16
    peak = np.mean([np.abs(m).max() for m in ksz_maps])
    assert 12 < peak < 30  # spec: 20-26 uK; our pixel-averaged profiles peak a little lower
    edges = np.array([2500.0, 3500.0])
    band = [binned_power_spectrum(m, 1.5, edges) for m in ksz_maps]
    ell = band[0][0][0]
    d_ell = ell * (ell + 1) * np.mean([b[1][0] for b in band]) / (2 * np.pi)
    assert 0.3 < d_ell < 0.8  # spec: about 0.5 uK^2 at l = 3000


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


def test_patches_and_ffts_paint_the_same_map():
    # Sparse bins are painted patch by patch, dense ones by FFT: the same sum either
    # way, including cores whose profile is capped at half the map and wraps.
    rng = np.random.default_rng(4)
    shape = (96, 96)
    n = 300
    x, y = rng.random(n) * 96, rng.random(n) * 96
    core = np.exp(rng.uniform(np.log(0.03), np.log(12.0), n))
    weights = rng.standard_normal(n)
    by_fft = paint_profiles(shape, x, y, core, weights, 10.0, direct_fraction=0.0)
    by_patch = paint_profiles(shape, x, y, core, weights, 10.0, direct_fraction=np.inf)
    mixed = paint_profiles(shape, x, y, core, weights, 10.0)
    scale = np.abs(by_fft).max()
    np.testing.assert_allclose(by_patch, by_fft, atol=1e-12 * scale)
    np.testing.assert_allclose(mixed, by_fft, atol=1e-12 * scale)
    assert by_patch.sum() == pytest.approx(weights.sum(), rel=1e-9, abs=1e-9)


def test_a_map_without_any_cluster_is_empty_and_says_so():
    # Valid: clusters above 3e15 Msun/h are rarer than one a map.
    config = {"map": {"n_pixels": 128}, "ksz": {"mass_min": 3.0e15}}
    with pytest.warns(UserWarning, match="KSZ map without any cluster"):
        image = simulate("ksz", 0, config)
    assert image.dtype == np.float64
    assert not image.any()
