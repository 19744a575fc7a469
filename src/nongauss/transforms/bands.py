"""What every transform returns, and the rules shared by all of them.

A :class:`Band` is one named band of a multi-scale transform: its ``label``
as the paper prints it ("3" for an à trous scale, "1,3" for an OWT band) and
exactly the coefficients that enter the statistics, after the border rule (paper
§2.6, docs/transforms.md): float64, or float32 for the MAD-normalised ridgelet and
curvelet bands (their working precision; the statistics are summed in float64),
1-D as ``coefficients``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["BOUNDARY_MODES", "Band", "border_frame", "centre", "kept_band", "pad", "working_copy"]

#: Boundary modes (docs/transforms.md) and the numpy ``pad`` mode of each.
BOUNDARY_MODES: dict[str, str] = {
    "mirror": "reflect",
    "edge": "edge",
    "periodic": "wrap",
}


class Band:
    """One band of a transform: its paper label and the coefficients used in statistics.

    ``coefficients`` may come in any shape: the band's coefficients are its values in C
    order. The ridgelet and curvelet bands are strided views of their transform's
    coefficient cube (the interior blocks of one 1-D scale), ~20 million values in all:
    the statistics read :attr:`values` piece by piece (:mod:`nongauss.stats.moments`),
    and the flat copy :attr:`coefficients` is made only when asked for (then kept).
    ``masked_out``: coefficients the border rule kept but a mask took away
    (:mod:`nongauss.masks`).

    >>> import numpy as np
    >>> Band("1", np.arange(6.0).reshape(2, 3))
    Band(label='1', size=6, masked_out=0)
    """

    __slots__ = ("label", "values", "masked_out", "_flat")

    def __init__(self, label: str, coefficients: np.ndarray, masked_out: int = 0) -> None:
        values = np.asarray(coefficients)
        if values.ndim == 0:
            raise ValueError(f"band {label!r}: coefficients must be an array, not a scalar")
        for name, value in (("label", label), ("values", values), ("masked_out", masked_out)):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_flat", None)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"Band is immutable: cannot set {name!r}")

    def __repr__(self) -> str:
        return f"Band(label={self.label!r}, size={self.size}, masked_out={self.masked_out})"

    @property
    def size(self) -> int:
        """Number of coefficients."""
        return int(self.values.size)

    @property
    def coefficients(self) -> np.ndarray:
        """The coefficients, 1-D (a view when :attr:`values` is contiguous, else a copy
        made once)."""
        if self._flat is None:
            object.__setattr__(self, "_flat", np.ascontiguousarray(self.values).reshape(-1))
        return self._flat


def check_boundary(boundary: str) -> str:
    """Return the numpy pad mode of ``boundary`` or raise naming the allowed modes."""
    try:
        return BOUNDARY_MODES[boundary]
    except KeyError:
        raise ValueError(
            f"boundary must be one of {sorted(BOUNDARY_MODES)}, got {boundary!r}"
        ) from None


def pad(array: np.ndarray, width: int, boundary: str, axis: int) -> np.ndarray:
    """Pad ``array`` by ``width`` samples on both sides of ``axis`` by the boundary mode."""
    widths = [(0, 0)] * array.ndim
    widths[axis] = (width, width)
    return np.pad(array, widths, mode=check_boundary(boundary))


def border_frame(plane: np.ndarray, width: int) -> np.ndarray:
    """The coefficients of ``plane`` at distance >= ``width`` from every edge (a view, in
    float64)."""
    if 2 * width >= min(plane.shape):
        raise ValueError(
            f"a border frame of {width} pixels leaves nothing of a band of shape {plane.shape}"
        )
    inner = plane[width : plane.shape[0] - width, width : plane.shape[1] - width]
    return np.asarray(inner, dtype=np.float64)


def centre(image: np.ndarray) -> np.ndarray:
    """``image`` in float64 less its mean: what every transform starts from.

    Detail bands do not see a constant, but rounding does: an offset of 10¹² (a map of
    absolute temperatures) carried through the filters adds rounding noise of 10¹²·ε
    to every coefficient (docs/transforms.md, "Numerics").
    """
    array = np.asarray(image, dtype=np.float64)
    return array - np.add.reduce(array, axis=None, dtype=np.float64) / array.size


def working_copy(image: np.ndarray, dtype: type) -> tuple[np.ndarray, float]:
    """(``image``/u in ``dtype``, u), u the largest absolute value (1 if all are 0).

    The ridgelets' float32 working copy is made of a centred map (:func:`centre`) or a
    starlet plane scaled to unit size: float32 then keeps 7 digits of the fluctuations,
    and a map of 10⁻¹⁵⁰ or 10¹⁵⁰ neither underflows nor overflows. Multiply by u to go
    back. (A plane is not centred: its mean enters the curvelets' coarse ridgelet band.)
    """
    array = np.asarray(image, dtype=np.float64)
    # the largest |x| without a temporary |x| (two reductions, one pass each)
    unit = max(float(array.max()), -float(array.min())) if array.size else 0.0
    if not np.isfinite(unit) or unit == 0:
        unit = 1.0
    # divided in float64 and rounded once into the working precision, no float64 copy
    return np.divide(array, unit, out=np.empty(array.shape, dtype), casting="same_kind"), unit


def kept_band(label: str, coefficients: np.ndarray, kept: np.ndarray) -> Band:
    """The band of the ``coefficients`` a mask keeps (booleans ``kept``), counting the others
    (all of them kept: the same band as without a mask, no copy)."""
    lost = int(kept.size - np.count_nonzero(kept))
    return Band(label, coefficients if lost == 0 else coefficients[kept], masked_out=lost)
