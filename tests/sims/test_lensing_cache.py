"""The lensing spectra's cache on disk (nongauss.sims.lensing.cached_lensing_spectra):
computed once per cosmology and CAMB version, by name of the lensing run, read back bit
for bit, rewritten when unreadable, and computed without a file in a read-only folder.
CAMB is replaced by a counted stand-in (the CMB cache's tests: test_spectrum_cache.py)."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from nongauss.parameters import Cosmology
from nongauss.sims import lensing
from nongauss.sims import spectrum as spectra

COSMOLOGY = Cosmology(
    h=0.7, ombh2=0.022, omch2=0.12, tau=0.09, ns=0.99, sigma8=0.9, t_cmb=2.725, lmax=40,
    lensed=True,
)  # fmt: skip
FIELDS = ("ell", "cl_tt_unlensed", "cl_tt_lensed", "cl_pp", "cl_tp")


@pytest.fixture
def camb_runs(monkeypatch) -> list[Cosmology]:
    """The cosmologies the stand-in was run for; it runs in this process."""
    runs: list[Cosmology] = []

    def compute(cosmology: Cosmology) -> lensing.LensingSpectra:
        runs.append(cosmology)
        ell = np.arange(cosmology.lmax + 1, dtype=np.float64)
        base = cosmology.sigma8 / (1.0 + ell) ** 2 + np.pi * 1e-17  # all 53 bits
        return lensing.LensingSpectra(ell, base, 1.01 * base, 1e-9 * base, -3.0 * base)

    def in_this_process(target, cosmology, path, fields):
        assert target == "nongauss.sims.lensing:compute_lensing_spectra"
        assert tuple(fields) == FIELDS
        result = compute(cosmology)
        return spectra.write_cache_file(path, {f: getattr(result, f) for f in fields})

    monkeypatch.setattr(lensing, "compute_lensing_spectra", compute)
    monkeypatch.setattr(lensing, "compute_in_fresh_process", in_this_process)
    return runs


def _assert_same(read, computed):
    for field in FIELDS:
        np.testing.assert_array_equal(getattr(read, field), getattr(computed, field))


def test_the_lensing_spectra_are_computed_once_and_read_back_bit_for_bit(tmp_path, camb_runs):
    computed = lensing.cached_lensing_spectra(COSMOLOGY, tmp_path)
    assert camb_runs == [COSMOLOGY]
    (stored,) = tmp_path.iterdir()  # one file, no temporary left
    assert re.fullmatch(r"lensing-spectra-[0-9a-f]{16}\.npz", stored.name)
    read = lensing.cached_lensing_spectra(COSMOLOGY, str(tmp_path))  # a str folder too
    assert len(camb_runs) == 1
    _assert_same(read, computed)
    assert all(not getattr(read, f).flags.writeable for f in FIELDS)
    assert read.cl_tp[3] == -3.0 * read.cl_tt_unlensed[3]  # each field in its place


def test_another_cosmology_or_camb_version_is_another_lensing_file(
    tmp_path, camb_runs, monkeypatch
):
    import camb

    lensing.cached_lensing_spectra(COSMOLOGY, tmp_path)
    other = dataclasses.replace(COSMOLOGY, sigma8=0.8)
    assert lensing.cached_lensing_spectra(other, tmp_path).cl_tt_unlensed[0] == pytest.approx(0.8)
    monkeypatch.setattr(camb, "__version__", camb.__version__ + ".post1")
    lensing.cached_lensing_spectra(COSMOLOGY, tmp_path)
    assert camb_runs == [COSMOLOGY, other, COSMOLOGY]
    assert len(list(tmp_path.iterdir())) == 3
    # the CMB cache's file of the same cosmology is another file
    assert lensing._cache_path(COSMOLOGY, tmp_path) != spectra._cache_path(COSMOLOGY, tmp_path)


def test_an_unreadable_lensing_file_is_computed_again(tmp_path, camb_runs):
    computed = lensing.cached_lensing_spectra(COSMOLOGY, tmp_path)
    (stored,) = tmp_path.iterdir()
    stored.write_text("not an archive")
    _assert_same(lensing.cached_lensing_spectra(COSMOLOGY, tmp_path), computed)
    assert len(camb_runs) == 2
    np.savez(stored, ell=computed.ell)  # a field missing
    lensing.cached_lensing_spectra(COSMOLOGY, tmp_path)
    assert len(camb_runs) == 3


def test_a_read_only_cache_folder_gives_the_lensing_spectra_without_a_file(
    tmp_path, camb_runs, monkeypatch
):
    blocked = tmp_path / "a file"
    blocked.write_text("not a folder")
    result = lensing.cached_lensing_spectra(COSMOLOGY, blocked / "cache")
    assert len(camb_runs) == 1 and result.cl_tt_unlensed[0] == pytest.approx(0.9 + np.pi * 1e-17)
    # no folder given: the cache folder of the CMB spectra
    monkeypatch.setenv(spectra.CACHE_VARIABLE, str(tmp_path / "mine"))
    lensing.cached_lensing_spectra(COSMOLOGY)
    assert [p.parent for p in (tmp_path / "mine").iterdir()] == [tmp_path / "mine"]
