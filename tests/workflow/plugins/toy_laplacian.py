"""A toy transform added from outside the package: the discrete Laplacian of a map.

The example of docs/extending.md: one module that defines the function and registers
it; a config that names the module under ``plugins`` and gives it a section under
``transforms`` runs it in every job of the study, beside the paper's five.
"""

from __future__ import annotations

import numpy as np

from nongauss.registry import Transform, register_transform
from nongauss.transforms import Band
from nongauss.transforms.bands import border_frame, check_boundary


def laplacian(image: np.ndarray, step: int = 1, boundary: str = "mirror") -> list[Band]:
    """One band "1": T(x+s) + T(x−s) + T(y+s) + T(y−s) − 4T, its border of ``step`` dropped."""
    padded = np.pad(np.asarray(image, dtype=np.float64), step, mode=check_boundary(boundary))
    s = step
    value = (
        padded[2 * s :, s:-s]
        + padded[: -2 * s, s:-s]
        + padded[s:-s, 2 * s :]
        + padded[s:-s, : -2 * s]
        - 4 * padded[s:-s, s:-s]
    )
    return [Band(label="1", coefficients=border_frame(value, s))]


register_transform(
    Transform(
        name="laplacian",
        function=laplacian,
        band_labels=lambda options: ["1"],
        min_pixels=lambda options: (2 * options["step"] + 1, "transforms.laplacian.step"),
        title=lambda name: "Laplacian (toy)",
        short=lambda name: "LAP",
        schema={
            "type": "object",
            "additionalProperties": False,
            "properties": {"step": {"type": "integer", "minimum": 1, "default": 1}},
        },
    ),
    replace=True,
)
