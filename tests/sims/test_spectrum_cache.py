"""The CAMB spectrum's cache on disk (nongauss.sims.spectrum): computed once per
cosmology and CAMB version, read back bit for bit, rewritten when unreadable, and never
in the way of a read-only home. CAMB itself is replaced by a counted stand-in."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from nongauss.parameters import Cosmology
from nongauss.sims import spectrum as spectra

COSMOLOGY = Cosmology(
    h=0.7, ombh2=0.022, omch2=0.12, tau=0.09, ns=0.99, sigma8=0.9, t_cmb=2.725, lmax=30,
    lensed=False,
)  # fmt: skip


@pytest.fixture
def camb_runs(monkeypatch) -> list[Cosmology]:
    """The cosmologies the stand-in for CAMB was run for, in order; the fresh process
    it runs in is this one (its own test is below)."""
    runs: list[Cosmology] = []

    def compute(cosmology: Cosmology) -> spectra.CMBSpectrum:
        runs.append(cosmology)
        ell = np.arange(cosmology.lmax + 1, dtype=np.float64)
        cl_tt = 1.0 / (1.0 + ell) ** 2 * cosmology.sigma8 + np.pi * 1e-17  # all 53 bits
        return spectra.CMBSpectrum(ell, cl_tt, 2.1e-9 * cosmology.sigma8, cosmology.sigma8)

    def in_this_process(target, cosmology, path, fields):
        assert target == "nongauss.sims.spectrum:run_camb"
        result = compute(cosmology)
        return spectra.write_cache_file(path, {f: getattr(result, f) for f in fields})

    monkeypatch.setattr(spectra, "run_camb", compute)
    monkeypatch.setattr(spectra, "compute_in_fresh_process", in_this_process)
    return runs


def test_the_spectrum_is_computed_once_and_read_back_bit_for_bit(tmp_path, camb_runs):
    computed, path, hit = spectra.cached_cmb_spectrum(COSMOLOGY, tmp_path)
    assert (hit, camb_runs) == (False, [COSMOLOGY])
    assert re.fullmatch(r"cmb-spectrum-[0-9a-f]{16}\.npz", path.name) and path.parent == tmp_path
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]  # no temporary left
    read, again, hit = spectra.cached_cmb_spectrum(COSMOLOGY, tmp_path)
    assert (hit, again, len(camb_runs)) == (True, path, 1)
    np.testing.assert_array_equal(read.ell, computed.ell)
    np.testing.assert_array_equal(read.cl_tt, computed.cl_tt)
    assert read.cl_tt.dtype == np.float64 and not read.cl_tt.flags.writeable
    assert not read.ell.flags.writeable
    assert (read.scalar_amplitude, read.sigma8) == (computed.scalar_amplitude, computed.sigma8)


def test_another_cosmology_or_camb_version_is_another_file(tmp_path, camb_runs, monkeypatch):
    import camb

    _, first, _ = spectra.cached_cmb_spectrum(COSMOLOGY, tmp_path)
    other = dataclasses.replace(COSMOLOGY, sigma8=0.8)
    spectrum, second, hit = spectra.cached_cmb_spectrum(other, tmp_path)
    assert not hit and second != first and spectrum.sigma8 == 0.8
    monkeypatch.setattr(camb, "__version__", camb.__version__ + ".post1")
    _, third, hit = spectra.cached_cmb_spectrum(COSMOLOGY, tmp_path)
    assert not hit and third not in (first, second)
    assert camb_runs == [COSMOLOGY, other, COSMOLOGY]


@pytest.mark.parametrize("damage", ["truncated", "a key missing", "not a zip"])
def test_a_cache_file_that_does_not_read_back_is_computed_and_written_again(
    tmp_path, camb_runs, damage
):
    computed, path, _ = spectra.cached_cmb_spectrum(COSMOLOGY, tmp_path)
    if damage == "truncated":
        path.write_bytes(path.read_bytes()[:100])
    elif damage == "a key missing":
        np.savez(path, ell=computed.ell, cl_tt=computed.cl_tt, sigma8=1.0)
    else:
        path.write_text("CAMB was here")
    spectrum, again, hit = spectra.cached_cmb_spectrum(COSMOLOGY, tmp_path)
    assert (hit, again, len(camb_runs)) == (False, path, 2)
    np.testing.assert_array_equal(spectrum.cl_tt, computed.cl_tt)
    assert spectra.cached_cmb_spectrum(COSMOLOGY, tmp_path)[2]  # readable again


def test_a_cache_folder_that_cannot_be_written_gives_the_spectrum_without_a_file(
    tmp_path, camb_runs
):
    blocked = tmp_path / "a file"
    blocked.write_text("not a folder")
    spectrum, path, hit = spectra.cached_cmb_spectrum(COSMOLOGY, blocked / "cache")
    assert (path, hit, len(camb_runs)) == (None, False, 1) and spectrum.sigma8 == 0.9
    assert not spectra.write_cache_file(blocked / "cache" / "x.npz", {"a": np.zeros(2)})
    assert spectra.write_cache_file(tmp_path / "new" / "x.npz", {"a": np.arange(3.0)})
    with np.load(tmp_path / "new" / "x.npz") as stored:
        np.testing.assert_array_equal(stored["a"], np.arange(3.0))


def test_the_cache_folder_is_the_variable_then_xdg_then_home(monkeypatch, tmp_path, camb_runs):
    monkeypatch.setenv(spectra.CACHE_VARIABLE, str(tmp_path / "mine"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert spectra.cache_folder() == tmp_path / "mine"
    monkeypatch.setenv(spectra.CACHE_VARIABLE, "")  # empty: not set
    assert spectra.cache_folder() == tmp_path / "xdg" / "nongauss"
    monkeypatch.delenv(spectra.CACHE_VARIABLE)
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert spectra.cache_folder() == Path(tmp_path / "home" / ".cache" / "nongauss")
    # no folder given: the cache folder
    monkeypatch.setenv(spectra.CACHE_VARIABLE, str(tmp_path / "mine"))
    _, path, _ = spectra.cached_cmb_spectrum(COSMOLOGY)
    assert path.parent == tmp_path / "mine"


def test_a_fresh_process_writes_the_targets_fields_or_says_why_not(tmp_path):
    # targets that need no CAMB: the child imports the module and calls the function
    fields = ("h", "sigma8")
    path = tmp_path / "copy.npz"
    assert spectra.compute_in_fresh_process("dataclasses:replace", COSMOLOGY, path, fields)
    stored = spectra.read_cache_file(path, fields)
    assert (float(stored["h"]), float(stored["sigma8"])) == (0.7, 0.9)
    blocked = tmp_path / "a file"
    blocked.write_text("")
    unwritable = blocked / "copy.npz"
    assert not spectra.compute_in_fresh_process(
        "dataclasses:replace", COSMOLOGY, unwritable, fields
    )
    with pytest.raises(
        RuntimeError, match=r"^dataclasses:fields failed for Cosmology\(.*\): AttributeError"
    ):
        spectra.compute_in_fresh_process("dataclasses:fields", COSMOLOGY, path, fields)


def test_the_fresh_process_imports_from_where_this_process_does(tmp_path, monkeypatch):
    # a program that put a folder on sys.path (not on PYTHONPATH): its child finds it too
    folder = tmp_path / "modules"
    folder.mkdir()
    (folder / "own_target.py").write_text(
        "import dataclasses\ndef copy(cosmology):\n    return dataclasses.replace(cosmology)\n"
    )
    monkeypatch.syspath_prepend(str(folder))
    monkeypatch.delenv("PYTHONPATH", raising=False)
    path = tmp_path / "copy.npz"
    assert spectra.compute_in_fresh_process("own_target:copy", COSMOLOGY, path, ("h",))
    assert float(spectra.read_cache_file(path, ("h",))["h"]) == 0.7


def test_a_cache_file_is_written_into_folders_made_for_it(tmp_path):
    from nongauss.sims.spectrum import write_cache_file

    path = tmp_path / "a" / "b" / "spectrum.npz"
    assert write_cache_file(path, {"ell": np.arange(3.0)})
    with np.load(path) as numbers:
        np.testing.assert_array_equal(numbers["ell"], [0.0, 1.0, 2.0])
