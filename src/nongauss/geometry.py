"""How large a map each transform needs: the one home of these size rules.

Pure arithmetic (no numpy), so that the config check at workflow start-up and
the transforms themselves apply the same rules (docs/transforms.md); and the
geometry of the study's maps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "MIN_BLOCK_SIZE",
    "MapGeometry",
    "OWT_BORDER",
    "block_step",
    "curvelet_block_sizes",
    "min_pixels_atrous",
    "min_pixels_blocks",
    "min_pixels_owt",
]


@dataclass(frozen=True)
class MapGeometry:
    """A square periodic flat-sky map: side in pixels and pixel size.

    >>> MapGeometry(n_pixels=500, pixel_arcmin=1.5)
    MapGeometry(n_pixels=500, pixel_arcmin=1.5)
    """

    n_pixels: int
    pixel_arcmin: float

    @property
    def pixel_radians(self) -> float:
        return math.radians(self.pixel_arcmin / 60.0)


#: Smallest ridgelet block side accepted.
MIN_BLOCK_SIZE = 8
#: OWT border rule: coefficients closer than this to a band edge are dropped.
OWT_BORDER = 3
#: Blocks along each axis needed to keep two interior ones after the border rule.
MIN_BLOCKS_PER_AXIS = 4


def min_pixels_atrous(n_scales: int) -> int:
    """À trous: scale J drops a frame of 2^J pixels per side and must keep one."""
    return 2 * 2**n_scales + 1


def min_pixels_owt(n_scales: int) -> int:
    """OWT: level-J bands need 2·3 + 1 coefficients per axis after the border rule."""
    return (2 * OWT_BORDER + 1) * 2**n_scales


def block_step(block_size: int, overlap: bool) -> int:
    """Step between blocks: ceil(B/2) when they overlap, B otherwise."""
    return math.ceil(block_size / 2) if overlap else block_size


def min_pixels_blocks(block_size: int, overlap: bool) -> int:
    """Smallest axis length that holds four blocks (two interior after the border rule)."""
    return (MIN_BLOCKS_PER_AXIS - 1) * block_step(block_size, overlap) + 1


def curvelet_block_sizes(n_scales: int, min_block_size: int) -> list[int]:
    """Block size of starlet plane j = 1..J: B_min·2^floor(j/2), made odd (17, 33, 33, 65, 65)."""
    return [min_block_size * 2 ** (j // 2) + 1 for j in range(1, n_scales + 1)]
