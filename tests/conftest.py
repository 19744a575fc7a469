"""Shared fixtures: the study's CAMB spectrum, computed once per test session."""

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    """The repository's top folder."""
    return REPO


@pytest.fixture(scope="session")
def study_settings():
    from nongauss.settings import settings_from_config

    return settings_from_config()


@pytest.fixture(scope="session")
def cmb_spectrum(study_settings):
    from nongauss.sims.spectrum import compute_cmb_spectrum

    return compute_cmb_spectrum(study_settings.cosmology)


@pytest.fixture(autouse=True)
def _private_cache(tmp_path_factory, monkeypatch):
    """The CAMB spectra the command line caches go to the session's folder, not ~/.cache."""
    from nongauss.sims.spectrum import CACHE_VARIABLE

    monkeypatch.setenv(CACHE_VARIABLE, str(tmp_path_factory.getbasetemp() / "cache"))
