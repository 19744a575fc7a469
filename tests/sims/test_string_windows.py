"""The window painter's windows for clipped segments (nongauss.sims.string_painting):
segments too large for the torus, crossing each edge of the map, whose windows must
start inside the map and hold every pixel they paint there, whatever the other segments
of their group (docs/simulations.md, "Cosmic strings")."""

import numpy as np

from nongauss.sims.string_painting import (
    Segments,
    _paint_sparse,
    _paint_windows,
    paint_segments,
    segment_extent,
)

from .test_strings import supersampled

N_PIXELS = 48


def _clipped_segments(widen: float = 0.0) -> Segments:
    """Four clipped segments of one slice: X across the bottom edge and Z across the
    right one, both mostly along the other axis (the window's longer side is across
    the edge) and in one group of windows (sides 43 and 39); Y across the top edge and
    one across the top-left corner."""
    along = np.array([[0.3, 0.95], [0.2, 0.98], [0.95, -0.3], [0.7, 0.7]])
    return Segments(
        slice_of=np.zeros(4, np.int64),
        centre=np.array([[50.0, 24.3], [-3.0, 23.6], [20.2, 50.5], [-2.5, -1.5]]),
        along=along / np.linalg.norm(along, axis=1, keepdims=True),
        half_length=np.array([20.0, 22.0, 18.0, 10.0]),
        half_width=np.array([1.5, 1.3, 1.8, 1.2]) + widen,
        amplitude=np.array([40.0, -30.0, 25.0, -45.0]),
        wraps=np.zeros(4, bool),
    )


def test_the_clipped_segments_windows_are_what_this_test_needs():
    # the windows' sides (the longer side of each segment's square within the map) and
    # their groups (steps of 25 %): X and Z share one, of side 43 for both
    segments = _clipped_segments()
    reach = np.ceil(segment_extent(segments)).astype(np.int64) + 1
    base = np.floor(segments.centre).astype(np.int64)
    low = np.clip(base - reach[:, None], 0, N_PIXELS)
    high = np.clip(base + reach[:, None] + 1, 0, N_PIXELS)
    overlap = high - low
    side = overlap.max(axis=1)
    np.testing.assert_array_equal(side, [43, 47, 39, 8])
    assert overlap[0, 0] < overlap[0, 1] and overlap[2, 1] < overlap[2, 0]
    group = np.ceil(np.log(side) / np.log(1.25)).astype(int)
    assert group[0] == group[2] != group[1]


def test_clipped_segments_across_every_edge_are_their_pixel_average():
    # against 64² point samples a pixel of the same part of each segment: 1.0 % rms
    # (the corners), where a window wrapped over an edge or started inside the map
    # would paint a strip of the segment at the wrong side or miss the map's first row
    segments = _clipped_segments()
    painted = paint_segments(segments, N_PIXELS)
    reference = supersampled(segments, N_PIXELS, 64)
    error = painted - reference
    assert np.sqrt((error**2).sum() / (reference**2).sum()) < 0.015
    assert np.abs(error).max() < 0.05 * np.abs(reference).max()
    for k in range(4):  # each alone too: a window of its own side
        one = Segments(*(getattr(segments, f)[k : k + 1] for f in Segments.__dataclass_fields__))
        alone = paint_segments(one, N_PIXELS) - supersampled(one, N_PIXELS, 64)
        assert np.abs(alone).max() < 0.05 * np.abs(reference).max(), k
    # every row and column at the edges holds some of the segments
    assert all(np.abs(edge).max() > 1 for edge in (painted[0], painted[-1], painted[:, -1]))


def test_wide_clipped_segments_are_the_same_by_windows_and_by_lines():
    segments = _clipped_segments(widen=1.5)
    by_windows = _paint_windows(segments, N_PIXELS)
    scale = np.abs(by_windows).max()
    np.testing.assert_allclose(_paint_sparse(segments, N_PIXELS), by_windows, atol=2e-5 * scale)
