"""The thermal SZ residual (docs/simulations.md, "Thermal SZ residual")."""

import numpy as np
import pytest

from nongauss import simulate
from nongauss.sims.ksz import tsz_spectral_factor


def test_the_tsz_spectrum_has_its_null_at_217_ghz_and_its_decrement_below():
    assert tsz_spectral_factor(150.0, 2.7255) == pytest.approx(-0.95, abs=0.01)
    # x = 3.83: the null, 217.5 GHz (Sunyaev & Zel'dovich 1972)
    assert abs(tsz_spectral_factor(217.5, 2.7255)) < 0.01
    assert tsz_spectral_factor(230.0, 2.7255) > 0
    assert tsz_spectral_factor(10.0, 2.7255) == pytest.approx(-2.0, abs=0.01)  # Rayleigh-Jeans


def test_the_tsz_residual_paints_the_very_clusters_of_the_ksz_map(study_settings):
    from nongauss.seeds import generator
    from nongauss.sims.ksz import cluster_model, draw_clusters, map_solid_angle

    config = {"map": {"n_pixels": 128}, "tsz": {"residual": 0.1}}
    tsz = simulate("tsz", 4, config)
    assert tsz.max() < 1e-9 * -tsz.min()  # a decrement at 150 GHz
    half = simulate("tsz", 4, {**config, "tsz": {"residual": 0.05}})
    np.testing.assert_allclose(half, tsz / 2, rtol=1e-12)
    # the deepest decrement sits on one of the heaviest clusters of realisation 4's KSZ
    model = cluster_model(study_settings.cosmology, study_settings.ksz, map_solid_angle(128, 1.5))

    def heaviest(realisation):
        rng = generator(study_settings.root_seed, "ksz", realisation)
        clusters = draw_clusters(model, study_settings.ksz, 128, rng)
        order = np.argsort(clusters.mass)[-5:]
        return np.stack([clusters.x[order], clusters.y[order]], axis=1)

    deepest = np.array(np.unravel_index(np.argmin(tsz), tsz.shape))
    assert np.min(np.abs(heaviest(4) - deepest).max(axis=1)) <= 1.0
    assert np.min(np.abs(heaviest(5) - deepest).max(axis=1)) > 1.0


def test_virial_temperatures_are_those_of_clusters(study_settings):
    from nongauss.sims.ksz import cluster_model, map_solid_angle, virial_temperature_kev

    model = cluster_model(study_settings.cosmology, study_settings.ksz, map_solid_angle(500, 1.5))
    kev = virial_temperature_kev(
        model, study_settings.ksz, np.array([1e15, 1e14]), np.array([0.05, 0.05])
    )
    # a Coma-like 10^15 Msun/h cluster is 5-8 keV, a group of 10^14 1-2 keV
    assert 5 < kev[0] < 8 and 1 < kev[1] < 2.2
    assert kev[0] / kev[1] == pytest.approx(10 ** (2 / 3), rel=1e-6)  # T ∝ M^(2/3)


def _tsz_inputs(study_settings, n_pixels=64):
    from nongauss.sims.ksz import cluster_model, map_solid_angle

    model = cluster_model(
        study_settings.cosmology, study_settings.ksz, map_solid_angle(n_pixels, 1.5)
    )
    return (study_settings.cosmology, study_settings.ksz, n_pixels, 1.5), model


def test_the_tsz_map_holds_each_clusters_integrated_compton_signal(study_settings):
    # the painter conserves every cluster's ∫ΔT dΩ = residual·T_CMB·g(ν)·kT/(m_e c²)·∫τ dΩ:
    # the map's sum times the pixel's solid angle is their sum over the catalogue
    from nongauss.sims.ksz import draw_clusters, synthesise_tsz, virial_temperature_kev

    (cosmology, parameters, n, pixel), model = _tsz_inputs(study_settings)
    tsz = synthesise_tsz(
        cosmology, parameters, n, pixel, np.random.default_rng(8), 0.3, 90.0, model
    )
    clusters = draw_clusters(model, parameters, n, np.random.default_rng(8))
    kev = virial_temperature_kev(model, parameters, clusters.mass, clusters.z)
    g = tsz_spectral_factor(90.0, cosmology.t_cmb)
    expected = 0.3 * model.t_cmb_uk * g * np.sum(kev / 510.99895 * clusters.tau_integral)
    assert tsz.sum() * np.radians(pixel / 60) ** 2 == pytest.approx(expected, rel=1e-10)


def test_the_tsz_residual_must_lie_in_0_to_1(study_settings):
    from nongauss.sims.ksz import synthesise_tsz

    (cosmology, parameters, n, pixel), model = _tsz_inputs(study_settings)

    def tsz(residual):
        rng = np.random.default_rng(8)
        return synthesise_tsz(cosmology, parameters, n, pixel, rng, residual, 150.0, model)

    assert not tsz(0.0).any() and tsz(1.0).min() < 0
    for residual in (-0.1, 1.5):
        with pytest.raises(
            ValueError, match=rf"^tsz.residual must lie in \[0, 1\], got {residual}$"
        ):
            tsz(residual)


def test_the_virial_temperature_is_mu_m_p_g_m_over_2_r_vir_by_hand(study_settings):
    # at two redshifts of the model's table: R_vir from M = (4π/3) Δ_c ρ_c R³ with
    # Bryan & Norman's Δ_c = 18π² + 82x − 39x² (x = Ω_m(z) − 1), then kT = μ m_p G M/(2R)
    import nongauss.sims.cosmo as constants
    from nongauss.sims.ksz import cluster_model, map_solid_angle, virial_temperature_kev

    model = cluster_model(study_settings.cosmology, study_settings.ksz, map_solid_angle(500, 1.5))
    index = np.array([10, 1500])
    z, mass = model.z_table[index], np.array([3e14, 3e14])
    x = model.omega_m[index] - 1
    delta = 18 * np.pi**2 + 82 * x - 39 * x**2
    rho_crit = 3 * model.hubble[index] ** 2 / (8 * np.pi * constants.G_MPC_KMS2_MSUN)
    radius = np.cbrt(3 * (mass / model.h) / (4 * np.pi * delta * rho_crit))  # Mpc
    joules = 0.59 * constants.PROTON_MASS_KG * constants.G_MPC_KMS2_MSUN * (mass / model.h)
    expected = joules / radius * 1e6 / 2 / 1.602176634e-16
    kev = virial_temperature_kev(model, study_settings.ksz, mass, z)
    np.testing.assert_allclose(kev, expected, rtol=1e-9)
    assert z[1] > 1 and kev[1] > 1.5 * kev[0]  # denser and hotter at high z


def test_the_tsz_spectral_factor_is_x_coth_x_over_2_less_4():
    h, k = 6.62607015e-34, 1.380649e-23  # SI, exact since 2019
    for frequency in (30.0, 150.0, 353.0):
        x = h * frequency * 1e9 / (k * 2.7255)
        expected = x * np.cosh(x / 2) / np.sinh(x / 2) - 4
        assert tsz_spectral_factor(frequency, 2.7255) == pytest.approx(expected, rel=1e-13)
