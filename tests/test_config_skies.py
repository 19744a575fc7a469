"""The config keys of the realistic skies (issue 32): refused in one line when wrong."""

import pytest

from nongauss.settings import ConfigError, settings_from_config


@pytest.mark.parametrize(
    ("config", "message"),
    [
        (
            {"cmb": {"lensed": True}, "cosmology": {"lensed": True}},
            "'cmb.lensed' = true remaps the unlensed CMB",
        ),
        ({"instrument": {"preset": "bicep"}}, "'instrument.preset' = 'bicep': expected one of"),
        (
            {"instrument": {"preset": "so_lat", "beam_fwhm_arcmin": 2.0}},
            "'instrument.beam_fwhm_arcmin' = 2.0 is set by instrument.preset = 'so_lat' to 1.4",
        ),
        ({"sources": {"flux_cut_mjy": 0.01}}, "sources.flux_cut_mjy (0.01) must be above"),
        ({"tsz": {"residual": 1.5}}, "tsz.residual"),
        ({"instrument": {"frequency_ghz": 40}}, "instrument.frequency_ghz"),
        ({"instrument": {"hits": "no/such/file.npy"}}, "'instrument.hits' = 'no/such/file.npy'"),
        ({"limits": {"instruments": ["bicep"]}}, "limits.instruments"),
        ({"limits": {"sims": 5}}, "limits.sims"),
    ],
)
def test_bad_sky_keys_are_refused_naming_the_key(config, message):
    with pytest.raises(ConfigError) as error:
        settings_from_config(config, check_map_size=False)
    assert message in str(error.value) and "\n" not in str(error.value)


def test_a_preset_fills_its_keys_and_yields_to_nothing():
    settings = settings_from_config({"instrument": {"preset": "so_lat"}})
    section = settings.config["instrument"]
    assert (section["beam_fwhm_arcmin"], section["noise_uk_arcmin"]) == (1.4, 10.0)
    assert (section["knee_ell"], section["knee_index"], section["frequency_ghz"]) == (
        1000,
        3.5,
        145,
    )
    # the paper's config spells the instrument's keys at their defaults: they yield
    paper = {"beam_fwhm_arcmin": 0, "noise_uk_arcmin": 0, "preset": "act_dr6"}
    assert (
        settings_from_config({"instrument": paper}).config["instrument"]["noise_uk_arcmin"] == 15.0
    )


def test_the_papers_study_keeps_its_digests_with_the_new_keys_at_their_defaults():
    from nongauss.config import complete_config, config_digest, sections_used

    full = complete_config(None)
    used = sections_used(full, "map", "root_seed", "instrument", "cmb")
    assert used["instrument"] == {"beam_fwhm_arcmin": 0, "noise_uk_arcmin": 0}
    assert "cmb" not in used
    lensed = complete_config({"cmb": {"lensed": True}})
    assert config_digest(sections_used(lensed, "cmb")) != config_digest(sections_used(full, "cmb"))
