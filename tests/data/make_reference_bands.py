"""Write tests/data/reference_bands.npz: pinned numbers of every transform's bands.

    python tests/data/make_reference_bands.py

Run it only when a change of the transforms' numbers is intended (and say so in the
commit): tests/transforms/test_reference_bands.py compares every band with this file,
so that any other change of numbers is seen.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from nongauss.analysis import run_transforms
from nongauss.settings import settings_from_config

HERE = Path(__file__).resolve().parent


def reference_image() -> np.ndarray:
    """256² white noise with a line and a blob: every band has structure to show."""
    rng = np.random.default_rng(20040109)
    image = rng.standard_normal((256, 256))
    image[100, 30:220] += 6.0
    y, x = np.mgrid[:256, :256]
    image += 8.0 * np.exp(-((x - 180) ** 2 + (y - 60) ** 2) / 18.0)
    return image


def reference_numbers() -> dict[str, np.ndarray]:
    settings = settings_from_config({"map": {"n_pixels": 256}})
    bands = run_transforms(reference_image(), settings.transforms, settings.boundary)
    out = {}
    for name, table in bands.items():
        for band in table:
            c = band.coefficients.astype(np.float64)
            key = f"{name}/{band.label}"
            out[key] = np.array([c.size, c.sum(), (c * c).sum(), *c[:8]])
    return out


if __name__ == "__main__":
    numbers = reference_numbers()
    np.savez_compressed(HERE / "reference_bands.npz", **numbers)
    print(f"{len(numbers)} bands written to {HERE / 'reference_bands.npz'}")
