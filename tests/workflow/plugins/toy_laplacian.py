"""A toy transform added from outside the package: the discrete Laplacian of a map.

The example of docs/extending.md: one module that defines the function and registers
it; a config that names the module under ``plugins`` and gives it a section under
``transforms`` runs it in every job of the study, beside the paper's five.
"""

from __future__ import annotations

import numpy as np

from nongauss.masks import MaskRule
from nongauss.registry import Transform, register_transform
from nongauss.transforms import Band
from nongauss.transforms.bands import border_frame, check_boundary, kept_band


def _stencil(plane: np.ndarray, s: int) -> np.ndarray:
    return (
        plane[2 * s :, s:-s]
        + plane[: -2 * s, s:-s]
        + plane[s:-s, 2 * s :]
        + plane[s:-s, : -2 * s]
        - 4 * plane[s:-s, s:-s]
    )


def laplacian(
    image: np.ndarray, step: int = 1, boundary: str = "mirror", mask: MaskRule | None = None
) -> list[Band]:
    """One band "1": T(x+s) + T(x−s) + T(y+s) + T(y−s) − 4T, its border of ``step`` dropped;
    with a ``mask``, only the coefficients whose five pixels are all observed."""
    mode = check_boundary(boundary)
    value = _stencil(np.pad(np.asarray(image, dtype=np.float64), step, mode=mode), step)
    coefficients = border_frame(value, step)
    if mask is None:
        return [Band(label="1", coefficients=coefficients)]
    reach = _stencil(np.pad(mask.masked, step, mode=mode), step) + 5 * mask.masked
    return [kept_band("1", coefficients, border_frame(reach, step) == 0)]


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
