"""Shared fixtures: the study's CAMB spectrum, computed once per test session."""

import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import Phase, settings

REPO = Path(__file__).resolve().parents[1]

# bench/mutation.sh: a failing property test reports its first example, unshrunk
# (shrinking a mutant's failure costs minutes and kills it no better).
settings.register_profile("mutation", phases=[Phase.explicit, Phase.reuse, Phase.generate])
settings.load_profile(os.environ.get("NONGAUSS_HYPOTHESIS_PROFILE", "default"))


#: Session fixtures too costly to build once per xdist worker: the tests that use one
#: run on a single worker (pyproject's --dist loadgroup), e.g. the tiny study's (~30 s).
SHARED_SESSION_FIXTURES = ("tiny_run",)


@pytest.hookimpl(tryfirst=True)  # before xdist reads the groups
def pytest_collection_modifyitems(items):
    for item in items:
        for name in SHARED_SESSION_FIXTURES:
            if name in getattr(item, "fixturenames", ()):
                item.add_marker(pytest.mark.xdist_group(name))


def _clear_caches() -> None:
    import functools
    import sys

    # the packages and modules bench/mutation.sh mutates (config's schema stays cached)
    packages = ("nongauss.transforms", "nongauss.stats", "nongauss.sims", "nongauss.masks")
    packages += ("nongauss.sky", "nongauss.analysis", "nongauss.tables", "nongauss.paper")
    for name, module in list(sys.modules.items()):
        if name.startswith(packages) and module is not None:
            for value in list(vars(module).values()):
                if isinstance(value, functools._lru_cache_wrapper):
                    value.cache_clear()


@pytest.fixture(scope="session", autouse=True)
def _fresh_caches():
    """Empty the library's functools caches (the Radon tables, the ridgelet matrices, ...)
    as a test session starts: a session forked from one that filled them (mutmut forks a
    process per mutant) would otherwise test the tables of the unmutated code."""
    _clear_caches()


@pytest.fixture(autouse=True)
def _fresh_caches_per_test_under_mutmut():
    """Under mutmut, before every test: its coverage run then records every test that
    needs the cached tables as one that reaches the functions building them (filled
    once, only the session's first test would), and runs them all for those mutants."""
    if os.environ.get("MUTANT_UNDER_TEST"):
        _clear_caches()


#: Where the tests' plugin modules live: the workflow's toy plugin, the temporary folders.
PLUGIN_FOLDERS = (str(REPO / "tests" / "workflow" / "plugins"), tempfile.gettempdir())


def _a_tests_plugin(module) -> bool:
    path = getattr(module, "__file__", None)
    return path is not None and str(Path(path).resolve()).startswith(PLUGIN_FOLDERS)


@pytest.fixture(autouse=True)
def _registry_as_it_was():
    """Each test leaves the process registry (transforms, components, plugins, stream
    codes) as it found it, and forgets the plugin modules it imported: a plugin a test
    imported would otherwise be sent to the worker processes of whichever test runs next
    in the same process (where its folder is not on the path)."""
    import sys

    from nongauss import seeds
    from nongauss.registry import REGISTRY

    transforms, components = dict(REGISTRY.transforms), dict(REGISTRY.components)
    plugins, streams = list(REGISTRY.plugins), dict(seeds._ADDED_STREAM_CODES)
    modules = set(sys.modules)
    yield
    for saved, now in (
        (transforms, REGISTRY.transforms),
        (components, REGISTRY.components),
        (streams, seeds._ADDED_STREAM_CODES),
    ):
        now.clear()
        now.update(saved)
    REGISTRY.plugins[:] = plugins
    for name in set(sys.modules) - modules:
        if _a_tests_plugin(sys.modules[name]):
            del sys.modules[name]


@pytest.fixture(scope="session")
def repo() -> Path:
    """The repository's top folder."""
    return REPO


@pytest.fixture(scope="session")
def study_settings():
    from nongauss.settings import settings_from_config

    return settings_from_config()


#: A folder where the session's CAMB spectra are kept between test runs (bench/mutation.sh
#: sets it: each mutant's run would otherwise call CAMB again, 5 s, and 10 s with the
#: lensing potential, past mutmut's time limit of the fast tests). Unset: the session's
#: cache folder, which the command line and the workflow's jobs then read too.
SPECTRUM_CACHE_VARIABLE = "NONGAUSS_TEST_SPECTRUM_CACHE"


@pytest.fixture(scope="session")
def cmb_spectrum(study_settings, tmp_path_factory):
    from nongauss.sims.spectrum import cached_cmb_spectrum

    return cached_cmb_spectrum(study_settings.cosmology, _spectrum_folder(tmp_path_factory))[0]


@pytest.fixture(scope="session")
def lensing_spectra(study_settings, tmp_path_factory):
    """CAMB's lensed and unlensed spectra and the lensing potential's (~10 s), kept where
    the CMB spectrum is."""
    from nongauss.sims.lensing import cached_lensing_spectra

    return cached_lensing_spectra(study_settings.cosmology, _spectrum_folder(tmp_path_factory))


def _spectrum_folder(tmp_path_factory) -> Path:
    return Path(os.environ.get(SPECTRUM_CACHE_VARIABLE) or tmp_path_factory.getbasetemp() / "cache")


@pytest.fixture(scope="session", autouse=True)
def _session_cache(tmp_path_factory):
    """The CAMB spectra cached by the command line and the workflow's jobs (the session
    fixtures' studies too) go to the session's folder: the tests never read nor write
    the user's ~/.cache."""
    from nongauss.sims.spectrum import CACHE_VARIABLE

    before = os.environ.get(CACHE_VARIABLE)
    os.environ[CACHE_VARIABLE] = str(tmp_path_factory.getbasetemp() / "cache")
    yield
    if before is None:
        os.environ.pop(CACHE_VARIABLE, None)
    else:
        os.environ[CACHE_VARIABLE] = before


@pytest.fixture(autouse=True)
def _private_cache(tmp_path_factory, monkeypatch):
    """The same folder for each test, whatever a test before it set."""
    from nongauss.sims.spectrum import CACHE_VARIABLE

    monkeypatch.setenv(CACHE_VARIABLE, str(tmp_path_factory.getbasetemp() / "cache"))


@pytest.fixture(scope="session")
def data_module():
    """Load a maker script of tests/data (they are scripts, not a package) by name."""
    import importlib.util

    def load(name: str):
        spec = importlib.util.spec_from_file_location(name, REPO / "tests" / "data" / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    return load


@pytest.fixture(scope="session")
def car_wcs():
    """A plain CAR (plate carrée) WCS: ``car_wcs(step, crval, crpix)`` in degrees, RA
    increasing to the left as on the sky."""
    from astropy.wcs import WCS

    def make(step: float, crval: tuple[float, float], crpix: tuple[float, float]):
        wcs = WCS(naxis=2)
        wcs.wcs.ctype = ["RA---CAR", "DEC--CAR"]
        wcs.wcs.cdelt = [-step, step]
        wcs.wcs.crval = list(crval)
        wcs.wcs.crpix = list(crpix)
        return wcs

    return make
