import re

import pytest
import yaml

from nongauss.settings import (
    ConfigError,
    complete_config,
    default_config,
    settings_from_config,
)


def test_study_config_is_the_schema_defaults(repo):
    # config/config.yaml spells out the paper's study; the schema holds the same defaults.
    with open(repo / "config" / "config.yaml") as handle:
        study = yaml.safe_load(handle)
    assert complete_config(study) == default_config()


def test_tiny_config_is_valid(repo):
    with open(repo / "config" / "tiny.yaml") as handle:
        settings = settings_from_config(yaml.safe_load(handle))
    assert settings.map.n_pixels == 256
    assert settings.realisations == 3


def test_workflow_schema_is_the_package_schema(repo):
    workflow_schema = repo / "workflow" / "schemas" / "config.schema.yaml"
    package_schema = repo / "src" / "nongauss" / "config.schema.yaml"
    assert workflow_schema.read_text() == package_schema.read_text()


@pytest.mark.parametrize(
    ("config", "key", "expected"),
    [
        ({"alphas": [1.5]}, "alphas[0]", "<= 1"),
        ({"alphas": [-0.1]}, "alphas[0]", ">= 0"),
        ({"realisations": -3}, "realisations", ">= 3"),
        ({"map": {"n_pixels": 100.5}}, "map.n_pixels", "integer"),
        ({"boundary": "zero"}, "boundary", "'mirror'"),
        ({"map": {"pixel_arcmin": 0}}, "map.pixel_arcmin", "> 0"),
        ({"results_dir": "out dir"}, "results_dir", "letters, digits and _ . / - only"),
    ],
)
def test_bad_values_name_the_key_and_the_range(config, key, expected):
    with pytest.raises(ConfigError) as caught:
        complete_config(config)
    message = str(caught.value)
    assert repr(key) in message
    assert expected in message


@pytest.mark.parametrize(
    ("text", "hint"),
    [
        ("2e13", "YAML reads 2e13 as text: write it with a dot and a signed exponent, 2.0e+13"),
        ("1.5e-3", "write it with a dot and a signed exponent, 1.5e-3"),
        ("0.1", "'0.1' is text: write it without quotes"),
    ],
)
def test_a_number_that_yaml_read_as_text_says_how_to_write_it(text, hint):
    # `mass_min: 2e13` in a config file is a string to PyYAML (YAML 1.1 wants 2.0e+13).
    with pytest.raises(ConfigError, match=re.escape(hint)):
        complete_config({"ksz": {"gas_fraction": text}})
    written = hint.rsplit(" ", 1)[-1]
    if "exponent" in hint:
        value = yaml.safe_load(f"x: {written}")["x"]
        assert isinstance(value, float) and value == float(text)


def test_an_integer_written_as_a_float_becomes_an_int():
    # JSON Schema counts 10.0 as an integer; it reached range() and np.zeros() as a float.
    config = complete_config(
        {
            "realisations": 10.0,
            "map": {"n_pixels": 256.0},
            "transforms": {"ridgelet": {"block_sizes": [16.0, 32]}},
        }
    )
    assert type(config["realisations"]) is int and type(config["map"]["n_pixels"]) is int
    assert config["transforms"]["ridgelet"]["block_sizes"] == [16, 32]
    assert all(type(b) is int for b in config["transforms"]["ridgelet"]["block_sizes"])
    small = settings_from_config({"map": {"n_pixels": 128.0}}, check_map_size=False)
    assert type(small.map.n_pixels) is int
    with pytest.raises(ConfigError, match="'1e3' is text: write it as an integer, 1000"):
        complete_config({"realisations": "1e3"})


def test_unknown_key_is_an_error():
    with pytest.raises(ConfigError, match="realizations"):
        complete_config({"realizations": 10})


def test_map_too_small_for_largest_scale():
    with pytest.raises(
        ConfigError, match=r"'map.n_pixels' = 200 is too small.*owt.*expected >= 224"
    ):
        complete_config({"map": {"n_pixels": 200}})


@pytest.mark.parametrize(
    ("wavelet", "reason"),
    [("bogus", "unknown wavelet 'bogus'"), ("db4", "cannot be aligned with the reference")],
)
def test_a_wavelet_the_owt_cannot_use_is_refused_before_any_work(wavelet, reason):
    # db4 is a PyWavelets wavelet, but its coefficients cannot be placed where the
    # reference's are: it used to pass the config check and fail inside every job.
    with pytest.raises(ConfigError, match=rf"'transforms.owt.wavelet': .*{reason}"):
        complete_config({"transforms": {"owt": {"wavelet": wavelet}}})


def test_an_alpha_with_more_digits_than_its_file_names_is_refused():
    # 0.8200001 used to be accepted and run as 0.82, under the same name as 0.82.
    with pytest.raises(ConfigError, match=r"'alphas\[1\]' = 0.8200001 .* expected 0.82"):
        complete_config({"alphas": [0.82, 0.8200001]})
    assert complete_config({"alphas": [0.82, 0.823457]})["alphas"] == [0.82, 0.823457]


def test_pixels_finer_than_any_lmax_allows_name_the_pixel_size():
    # No cosmology.lmax (at most 20000) reaches the Nyquist multipole of 0.1' pixels:
    # the message used to ask for lmax >= 108000, a value the schema refuses.
    with pytest.raises(ConfigError, match=r"'map.pixel_arcmin' = 0.1 .* at least 0.54 arcmin"):
        complete_config({"map": {"pixel_arcmin": 0.1}})


def test_a_single_value_where_a_list_is_expected_says_so():
    with pytest.raises(ConfigError, match=r"write a list, \[0.82\]"):
        complete_config({"alphas": 0.82})


def test_lmax_below_nyquist():
    with pytest.raises(ConfigError, match="'cosmology.lmax' = 6000"):
        complete_config({"cosmology": {"lmax": 6000}})


def test_trusted_configs_get_the_same_defaults(repo):
    # Workflow jobs skip the validation the Snakefile already did; the filled config
    # must be the validated one.
    with open(repo / "config" / "tiny.yaml") as handle:
        tiny = yaml.safe_load(handle)
    assert complete_config(tiny, validate=False) == complete_config(tiny)
    assert complete_config({}, validate=False) == default_config()


@pytest.mark.parametrize("folder", ["/", "/home", "/usr/local/results", "..", "../elsewhere", "."])
def test_results_dir_that_is_no_place_for_a_study_is_refused(folder):
    with pytest.raises(ConfigError, match="results_dir"):
        settings_from_config({"results_dir": folder})


@pytest.mark.parametrize(
    "folder", ["results", "results/planck", "/scratch/me/results", "out/../results"]
)
def test_results_dir_inside_the_project_or_of_the_user_is_accepted(folder):
    assert settings_from_config({"results_dir": folder}).config["results_dir"] == folder


@pytest.mark.parametrize("relative", ["", "/", "/..", "/../"])
def test_results_dir_that_is_the_project_as_an_absolute_path_is_refused(
    tmp_path, monkeypatch, relative
):
    # issue 29: "." was refused but the same folder as an absolute path was accepted
    project = tmp_path / "project"
    project.mkdir()
    monkeypatch.chdir(project)
    with pytest.raises(ConfigError, match="is the project folder or holds it"):
        settings_from_config({"results_dir": f"{project}{relative}"})
    assert settings_from_config({"results_dir": f"{project}/results"})


def test_numbers_given_on_the_command_line_are_numbers():
    # `snakemake --config 'alphas=[0.9]'` hands over the text "0.9"; it was refused with
    # "'0.9' is text: write it without quotes", though no quotes were written.
    from nongauss.config import complete_config, numbers_from_command_line

    config = {"alphas": ["0.9"], "map": {"n_pixels": "256"}, "results_dir": "results/x"}
    command_line = {"alphas": ["0.9"], "map": {"n_pixels": "256"}}
    converted = numbers_from_command_line(config, command_line)
    assert converted["alphas"] == [0.9] and converted["map"]["n_pixels"] == 256
    assert converted["results_dir"] == "results/x"  # text keys stay text
    assert complete_config(converted, check_map_size=False)["alphas"] == [0.9]
    # Keys the command line did not give keep a config file's rules: text is refused.
    untouched = numbers_from_command_line({"alphas": ["0.9"]}, {})
    with pytest.raises(ConfigError, match="is text"):
        complete_config(untouched)


def test_realisations_stop_at_the_most_a_dry_run_plans_in_a_minute():
    # 100 000 realisations could not even be dry-run (unfinished after 180 s); 10 000
    # plan in 32 s and 0.5 GB (docs/costs.md): the schema's maximum is 10 000.
    from nongauss.settings import ConfigError, complete_config

    assert complete_config({"realisations": 10_000})["realisations"] == 10_000
    with pytest.raises(ConfigError, match="realisations.*10000"):
        complete_config({"realisations": 10_001})
