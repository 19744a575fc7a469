"""The two string painters agree segment by segment on the geometries that stress the
painter by lines (nongauss.sims.string_painting, docs/simulations.md): a map of odd
side, segments along each axis and a hair off it, segments about a pixel long (both
ends within one pixel's reach), and clipped segments along an axis beside each edge of
the map, whose outer lines lie off the map."""

import numpy as np
import pytest

from nongauss.sims.string_painting import Segments, _paint_sparse, _paint_windows

N_PIXELS = 45  # odd: the inverse Laplacian's half spectrum has no Nyquist column


def _one(centre, along, half_length, half_width, amplitude, wraps) -> Segments:
    along = np.asarray(along, dtype=float)
    return Segments(
        slice_of=np.zeros(1, np.int64),
        centre=np.array([centre], dtype=float),
        along=np.array([along / np.linalg.norm(along)]),
        half_length=np.array([float(half_length)]),
        half_width=np.array([float(half_width)]),
        amplitude=np.array([float(amplitude)]),
        wraps=np.array([wraps]),
    )


def _cases():
    """(name, segment) of every geometry the painter by lines must get right."""
    rng = np.random.default_rng(2024)
    cases = []
    # along each axis both ways and a hair off them (the box formulas, b < 1e-6)
    for k, along in enumerate([(1, 0), (0, 1), (-1, 0), (0, -1), (1, 1e-7), (1e-7, -1)]):
        centre = (20.3 + k, 17.6 + 2 * k)
        cases.append((f"axis {along}", _one(centre, along, 9.3, 2.6, 30.0 - 7 * k, True)))
    # about a pixel long, in random directions: the ends' deviations from the nearer
    # and the farther end
    for k in range(8):
        angle = rng.uniform(0, np.pi)
        cases.append(
            (
                f"short {k}",
                _one(
                    rng.uniform(5, 40, 2),
                    (np.cos(angle), np.sin(angle)),
                    rng.uniform(0.3, 1.6),
                    rng.uniform(2.0, 4.0),
                    rng.normal(0, 40),
                    True,
                ),
            )
        )
    # wrapping over the torus's edges and corner, random directions
    for k, centre in enumerate([(44.6, 20.0), (0.3, 30.0), (22.0, 44.8), (44.5, 0.4)]):
        angle = rng.uniform(0, np.pi)
        cases.append(
            (
                f"wrapped {k}",
                _one(centre, (np.cos(angle), np.sin(angle)), 12.0, 3.1, -25.0 + 5 * k, True),
            )
        )
    # clipped, along an axis, beside each edge: the outer line off the map by more
    # than a pixel (an empty interval of rows or columns for that line's strips)
    for k, (centre, along) in enumerate(
        [
            ((-1.5, 22.0), (0, 1)),
            ((45.8, 18.0), (0, 1)),
            ((20.0, -1.2), (1, 0)),
            ((26.0, 46.1), (1, 0)),
            ((-1.5, 22.0), (1e-8, 1)),
        ]
    ):
        cases.append((f"clipped beside {k}", _one(centre, along, 70.0, 2.7, 35.0 - 9 * k, False)))
    # clipped, random directions, centred off the map across each edge
    for k, centre in enumerate([(-8.0, 21.0), (48.0, 25.0), (23.0, -6.0), (19.0, 50.0)]):
        angle = rng.uniform(0, np.pi)
        cases.append(
            (
                f"clipped across {k}",
                _one(centre, (np.cos(angle), np.sin(angle)), 40.0, 3.4, 20.0 + 3 * k, False),
            )
        )
    # clipped, steep across the top edge, centred just off it: the edge lattices' rows
    # beyond the map, whose far ends are in it, and the owners of their edges
    for k, (centre, along, half_length, half_width) in enumerate(
        [((-0.91, 24.26), (-0.902, 0.431), 31.0, 2.64), ((-3.46, 5.43), (-0.975, 0.221), 4.8, 2.78)]
    ):
        cases.append(
            (f"clipped steep {k}", _one(centre, along, half_length, half_width, 30.0, False))
        )
    return cases


CASES = _cases()


@pytest.mark.parametrize("segment", [c[1] for c in CASES], ids=[c[0] for c in CASES])
def test_the_painter_by_lines_equals_the_painter_by_windows_segment_by_segment(segment):
    # each against its own step: the window painter's float32 positions (~1e-4 of a
    # pixel) move a pixel by ~1e-6 of the step; a lost line, end or edge moves a few
    # pixels by a good part of it
    by_lines = _paint_sparse(segment, N_PIXELS)
    by_windows = _paint_windows(segment, N_PIXELS)
    step = abs(segment.amplitude[0])
    assert np.abs(by_windows).max() > 0.05 * step  # the segment is on the map
    np.testing.assert_allclose(by_lines, by_windows, atol=1e-5 * step)


def test_the_short_segments_are_shorter_than_their_ends_strips():
    # what the short cases are for: both ends within a pixel's reach of some pixels
    # (the half-length below a pixel's projection, (|a0| + |a1|)/2, for some, above
    # it for others)
    short = [c[1] for c in CASES if c[0].startswith("short")]
    reach = [0.5 * np.abs(s.along[0]).sum() for s in short]
    below = [s.half_length[0] < r for s, r in zip(short, reach, strict=True)]
    assert any(below) and not all(below)


def _random_segments(count: int, seed: int = 5):
    """``count`` single segments of random direction (a fifth along an axis or a
    diagonal), length (below 3 pixels or up to 60), width (2 to 8) and place, half
    wrapped (fitting the torus) and half clipped (centred up to 10 pixels off the map),
    each reaching the map."""
    rng = np.random.default_rng(seed)
    found = []
    while len(found) < count:
        angle = rng.uniform(0, np.pi)
        if len(found) % 5 == 0:
            angle = rng.choice([0, np.pi / 2, np.pi / 4, np.pi, 3 * np.pi / 4])
        wraps = bool(rng.random() < 0.5)
        centre = rng.uniform(0, 45, 2) if wraps else rng.uniform(-10, 55, 2)
        length = rng.choice([rng.uniform(0.2, 3), rng.uniform(3, 60)])
        segment = _one(
            centre, (np.cos(angle), np.sin(angle)), length, rng.uniform(2, 8), 1.0, wraps
        )
        if wraps and 2 * (length + segment.half_width[0]) + 4 > N_PIXELS:
            continue
        if np.abs(_paint_windows(segment, N_PIXELS)).max() < 0.05:
            continue
        found.append(segment)
    return found


def test_the_two_painters_agree_on_random_segments():
    for k, segment in enumerate(_random_segments(150)):
        np.testing.assert_allclose(
            _paint_sparse(segment, N_PIXELS),
            _paint_windows(segment, N_PIXELS),
            atol=1e-5,
            err_msg=f"random segment {k}",
        )
