"""Write tests/data/reference_maps.npz: pinned numbers of each simulated component's map
and of each mixture, for one seed.

    python tests/data/make_reference_maps.py

A sign convention (the KSZ's −v_r, the strings' Kaiser-Stebbins step, a term of a
mixture) leaves every kurtosis as it is, so no statistical test sees it flip; these
numbers do. Run this only when a change of the simulated maps is intended (and say so
in the commit): tests/sims/test_reference_maps.py compares each map with this file.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from nongauss.seeds import generator
from nongauss.settings import settings_from_config
from nongauss.sims.lensing import compute_lensing_spectra, synthesise_lensed_cmb
from nongauss.sims.mixtures import mix
from nongauss.sims.spectrum import compute_cmb_spectrum
from nongauss.study import simulate

HERE = Path(__file__).resolve().parent
#: The study's defaults on a smaller map (1.5′ pixels, 3.2° across).
CONFIG = {"map": {"n_pixels": 128}}
SEED = 7
ALPHA = 0.82
#: Pixels sampled, a spread of rows and columns (the map's corners and middle too).
SAMPLED = (np.array([0, 1, 17, 40, 63, 64, 90, 111, 127]),) * 2


def summary(image: np.ndarray) -> np.ndarray:
    """Sums of x, x², x³ (the third changes sign with the map) and the sampled pixels."""
    rows, cols = np.meshgrid(*SAMPLED, indexing="ij")
    return np.array([image.sum(), (image**2).sum(), (image**3).sum(), *image[rows, cols].ravel()])


#: The maps pinned, components then mixtures.
NAMES = ("cmb", "lensed_cmb", "ksz", "cs", "d1", "d2", "d3")


def reference_maps(spectrum=None, lensing=None, names=NAMES) -> dict[str, np.ndarray]:
    """{component or mixture: its map} for :data:`SEED`, of ``names`` and only what they
    need (``spectrum``, ``lensing``: CAMB's spectra, or run when needed). "lensed_cmb" is
    the CMB map of ``cmb.lensed: true``, from the same generator as "cmb"."""
    settings = settings_from_config(CONFIG, check_map_size=False)
    geometry = (settings.map.n_pixels, settings.map.pixel_arcmin)

    def cmb():
        known = spectrum if spectrum is not None else compute_cmb_spectrum(settings.cosmology)
        return simulate("cmb", SEED, settings, spectrum=known)

    def lensed_cmb():
        known = lensing if lensing is not None else compute_lensing_spectra(settings.cosmology)
        return synthesise_lensed_cmb(known, *geometry, generator(settings.root_seed, "cmb", SEED))

    def strings():  # at unit variance, as the study's normalisation leaves them on average
        return made("cs") / made("cs").std()

    makers = {
        "cmb": cmb,
        "lensed_cmb": lensed_cmb,
        "ksz": lambda: simulate("ksz", SEED, settings),
        "cs": lambda: simulate("cs", SEED, settings),
        "d1": lambda: mix("d1", made("cmb"), made("ksz")),
        "d2": lambda: mix("d2", made("cmb"), strings=strings(), alpha=ALPHA),
        "d3": lambda: mix("d3", made("cmb"), made("ksz"), strings(), ALPHA),
    }
    maps: dict[str, np.ndarray] = {}

    def made(name: str) -> np.ndarray:
        if name not in maps:
            maps[name] = makers[name]()
        return maps[name]

    return {name: made(name) for name in names}


if __name__ == "__main__":
    numbers = {name: summary(image) for name, image in reference_maps().items()}
    np.savez_compressed(HERE / "reference_maps.npz", **numbers)
    print(f"{len(numbers)} maps written to {HERE / 'reference_maps.npz'}")
