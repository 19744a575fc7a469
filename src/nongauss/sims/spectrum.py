"""The primary CMB temperature power spectrum, from CAMB (docs/simulations.md)."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import subprocess
import sys
import zipfile
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from nongauss.atomic import atomic_path
from nongauss.parameters import Cosmology

__all__ = [
    "CACHE_VARIABLE",
    "CMBSpectrum",
    "UNREADABLE_CACHE",
    "cache_folder",
    "cached_cmb_spectrum",
    "compute_cmb_spectrum",
    "compute_in_fresh_process",
    "read_cache_file",
    "run_camb",
    "writable_folder",
    "write_cache_file",
]

#: A_s giving σ8 ≈ 0.9 for the WMAP-1 cosmology; the first CAMB run starts here
#: and the amplitude is then rescaled exactly (σ8² ∝ A_s in linear theory).
_PIVOT_AS = 2.567e-9


@dataclass(frozen=True)
class CMBSpectrum:
    """C_ℓ^TT in μK² for ℓ = 0..lmax, with the amplitude that produced it."""

    ell: np.ndarray
    cl_tt: np.ndarray
    scalar_amplitude: float
    sigma8: float

    def at(self, ell: np.ndarray) -> np.ndarray:
        """C(ℓ) interpolated linearly in ℓ; zero for ℓ < 2 and above lmax."""
        values = np.interp(ell, self.ell, self.cl_tt, left=0.0, right=0.0)
        return np.where(ell < 2, 0.0, values)


def _camb_params(cosmology: Cosmology, scalar_amplitude: float):
    import camb

    params = camb.CAMBparams()
    params.set_cosmology(
        H0=100 * cosmology.h,
        ombh2=cosmology.ombh2,
        omch2=cosmology.omch2,
        tau=cosmology.tau,
        mnu=0.0,
        num_massive_neutrinos=0,
        omk=0.0,
        TCMB=cosmology.t_cmb,
    )
    params.InitPower.set_params(As=scalar_amplitude, ns=cosmology.ns)
    params.set_for_lmax(cosmology.lmax, lens_potential_accuracy=1 if cosmology.lensed else 0)
    params.set_matter_power(redshifts=[0.0], kmax=10.0)
    return params


@cache
def compute_cmb_spectrum(cosmology: Cosmology) -> CMBSpectrum:
    """CAMB's C_ℓ^TT for ``cosmology``, A_s tuned so that σ8 equals ``cosmology.sigma8``.

    Unlensed scalar C_ℓ by default, lensed when ``cosmology.lensed``; μK². Read from
    the cache folder, or run by CAMB in a fresh process and kept there
    (:func:`cached_cmb_spectrum`), so that every program on a machine has the same bits;
    once per cosmology in a process (``simulate("cmb", i)`` in a loop pays nothing
    after the first map). The arrays are read-only, being shared.
    """
    return cached_cmb_spectrum(cosmology)[0]


def run_camb(cosmology: Cosmology) -> CMBSpectrum:
    """Run CAMB for ``cosmology`` here (:func:`compute_cmb_spectrum` without its caches:
    in the fresh process that writes the cache file, or where none can be written)."""
    import camb

    trial = camb.get_results(_camb_params(cosmology, _PIVOT_AS))
    amplitude = _PIVOT_AS * (cosmology.sigma8 / trial.get_sigma8_0()) ** 2
    results = camb.get_results(_camb_params(cosmology, amplitude))
    if cosmology.lensed:
        cls = results.get_lensed_scalar_cls(CMB_unit="muK", raw_cl=True, lmax=cosmology.lmax)
    else:
        cls = results.get_unlensed_scalar_cls(CMB_unit="muK", raw_cl=True, lmax=cosmology.lmax)
    ell = np.arange(cls.shape[0], dtype=np.float64)
    cl_tt = np.array(cls[:, 0], dtype=np.float64)
    ell.flags.writeable = cl_tt.flags.writeable = False
    return CMBSpectrum(
        ell=ell,
        cl_tt=cl_tt,
        scalar_amplitude=float(amplitude),
        sigma8=float(results.get_sigma8_0()),
    )


#: What reading a cache file that is not what was written raises (truncated, another
#: layout, not a .npz at all): the file is computed and written again.
UNREADABLE_CACHE: tuple[type[Exception], ...] = (
    OSError,
    KeyError,
    ValueError,
    EOFError,
    zipfile.BadZipFile,
)

#: Environment variable: the folder of the CAMB spectra cached on disk.
CACHE_VARIABLE = "NONGAUSS_CACHE"


def cache_folder() -> Path:
    """``$NONGAUSS_CACHE``, else the user's cache folder: ``$XDG_CACHE_HOME/nongauss``
    or ``~/.cache/nongauss``."""
    if os.environ.get(CACHE_VARIABLE):
        return Path(os.environ[CACHE_VARIABLE])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "nongauss"


def _cache_path(cosmology: Cosmology, folder: Path) -> Path:
    import camb

    key = json.dumps(
        # "fresh": written by a fresh process (compute_in_fresh_process); files of before
        # may hold a spectrum moved by earlier CAMB runs in their process
        {"cosmology": dataclasses.asdict(cosmology), "camb": camb.__version__, "fresh": 1},
        sort_keys=True,
    )
    return folder / f"cmb-spectrum-{hashlib.sha256(key.encode()).hexdigest()[:16]}.npz"


def cached_cmb_spectrum(
    cosmology: Cosmology, folder: Path | None = None
) -> tuple[CMBSpectrum, Path | None, bool]:
    """(spectrum, its cache file, whether it was read from there) for ``cosmology``;
    the cache file is None when it could not be written (the folder is a file or
    read-only).

    CAMB takes 3-16 s; it runs once per cosmology and CAMB version (the file's key:
    both), in a fresh process that writes the file (:func:`compute_in_fresh_process`),
    and every program reads the file afterwards. A file that does not read back
    (truncated, another layout, not an .npz) is computed and written again; the write
    is atomic. Where no file can be written, CAMB runs here (:func:`run_camb`).
    """
    folder = cache_folder() if folder is None else Path(folder)
    path = _cache_path(cosmology, folder)
    fields = ("ell", "cl_tt", "scalar_amplitude", "sigma8")
    try:
        return _spectrum_of(read_cache_file(path, fields)), path, True
    except UNREADABLE_CACHE:
        pass
    target = f"{__name__}:run_camb"
    if writable_folder(folder) and compute_in_fresh_process(target, cosmology, path, fields):
        return _spectrum_of(read_cache_file(path, fields)), path, False
    return run_camb(cosmology), None, False  # a read-only home: no file


def writable_folder(folder: Path) -> bool:
    """Whether cache files can be written in ``folder`` (made if missing): not a file,
    not read-only."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK)


def _spectrum_of(stored: dict[str, np.ndarray]) -> CMBSpectrum:
    amplitude, sigma8 = float(stored["scalar_amplitude"]), float(stored["sigma8"])
    return CMBSpectrum(stored["ell"], stored["cl_tt"], amplitude, sigma8)


#: What the fresh process of :func:`compute_in_fresh_process` runs: the target of a
#: cosmology, its fields written to the cache file (exit status 3: cannot write there).
_FRESH_PROCESS_CODE = """
import importlib, json, sys
from pathlib import Path
from nongauss.parameters import Cosmology
from nongauss.sims.spectrum import write_cache_file
target, cosmology, path, fields = sys.argv[1:]
module, _, name = target.partition(":")
result = getattr(importlib.import_module(module), name)(Cosmology(**json.loads(cosmology)))
arrays = {field: getattr(result, field) for field in fields.split(",")}
sys.exit(0 if write_cache_file(Path(path), arrays) else 3)
"""


def compute_in_fresh_process(
    target: str, cosmology: Cosmology, path: Path, fields: tuple[str, ...]
) -> bool:
    """Run ``target`` ("module:function" of a cosmology: CAMB) in a new Python process and
    write the ``fields`` of its result to the cache file ``path``; False when that file
    cannot be written.

    CAMB's C_ℓ move by ~10⁻¹¹ after other CAMB runs in the same process (its Fortran
    state): computed in a fresh process, every cache file of a cosmology has the same
    bits, whichever program asked first, so the study's tables do too (docs/costs.md).
    """
    command = [sys.executable, "-c", _FRESH_PROCESS_CODE, target]
    command += [json.dumps(dataclasses.asdict(cosmology)), str(path), ",".join(fields)]
    # the child finds nongauss where this process did (installed, or on a path it added)
    environment = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    result = subprocess.run(command, capture_output=True, text=True, check=False, env=environment)
    if result.returncode == 3:
        return False
    if result.returncode != 0:
        last = (result.stderr.strip().splitlines() or ["no message"])[-1]
        raise RuntimeError(f"{target} failed for {cosmology}: {last}")
    return True


def read_cache_file(path: Path, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The arrays ``names`` of the .npz cache file ``path``, read-only; raises one of
    :data:`UNREADABLE_CACHE` when the file is missing or not what was written (the file
    is closed whatever it holds)."""
    with open(path, "rb") as handle:
        stored = np.load(handle, allow_pickle=False)
        if not isinstance(stored, np.lib.npyio.NpzFile):  # a lone .npy array
            raise ValueError(f"{path} is not an .npz archive")
        with stored:
            arrays = {name: np.array(stored[name]) for name in names}
    for array in arrays.values():
        array.flags.writeable = False
    return arrays


def write_cache_file(path: Path, arrays: dict) -> bool:
    """Write ``arrays`` to the .npz cache file ``path`` atomically (its folder made);
    False when the folder cannot be written (a read-only home: no cache)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path, suffix=".npz") as temporary, open(temporary, "wb") as handle:
            np.savez(handle, **arrays)
    except OSError:
        return False
    return True
