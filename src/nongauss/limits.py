"""What a map's analysis will cost, said before it starts (docs/costs.md, "Limits").

The transforms' peak memory and time grow with the number of pixels. Each registry
entry carries its transform's figures (:class:`TransformCost`), measured on the
reference machine (2 cores, one job a core) with ``tracemalloc`` and ``perf_counter``
over a 1000² map, each transform alone (docs/costs.md gives the measurement): they
give an estimate, said before the work, and a refusal when the estimate exceeds the
memory the machine has, rather than a MemoryError a minute into the work.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass

__all__ = [
    "MEMORY_VARIABLE",
    "Estimate",
    "MemoryLimitError",
    "TransformCost",
    "analysis_estimate",
    "available_memory",
    "check_memory",
    "study_estimate",
]


@dataclass(frozen=True)
class TransformCost:
    """What a pixel of one transform costs, alone with the moments of its bands, one core:
    measured over a 1000² map with ``tracemalloc`` and ``perf_counter`` (docs/costs.md).
    Each transform's own is in its registry entry (:mod:`nongauss.registry`)."""

    #: Peak bytes a pixel while it runs.
    peak_bytes: float
    #: Bytes a pixel of the bands it leaves behind (kept until their moments): the
    #: transforms run one after the other, so the peak of several is that of one of
    #: them with the others' bands beside it (the five measured: 603 B, estimated 680).
    retained_bytes: float
    #: Nanoseconds a pixel.
    nanoseconds: float


class MemoryLimitError(MemoryError):
    """An analysis would need more memory than the machine has available."""


@dataclass(frozen=True)
class Estimate:
    """Peak memory (bytes) and time (seconds, one core) of analysing maps."""

    bytes: float
    seconds: float

    def describe(self) -> str:
        return f"about {self.bytes / 1e9:.2g} GB and {self.seconds:.2g} s"


def analysis_estimate(
    shape: tuple[int, ...], costs: Iterable[TransformCost], n_maps: int = 1
) -> Estimate:
    """Estimated peak memory and one-core time of transforms of ``costs`` (one each, from
    their registry entries) of ``n_maps`` maps of ``shape``, one map at a time.

    >>> analysis_estimate((1000, 1000), [TransformCost(30.0, 8.0, 40.0)]).bytes
    54000000.0
    """
    pixels = float(shape[0]) * float(shape[1])
    costs = list(costs)
    kept = [cost.retained_bytes for cost in costs]
    per_pixel = max(
        (cost.peak_bytes + sum(kept) - cost.retained_bytes for cost in costs), default=0.0
    )
    per_pixel_ns = sum(cost.nanoseconds for cost in costs)
    # the map itself, its float64 copy and the twin (8 B each)
    return Estimate(pixels * (per_pixel + 24.0), n_maps * pixels * per_pixel_ns * 1e-9)


#: A study job's memory beside its maps' analysis: the interpreter, numpy, the libraries
#: and the simulators' catalogues (measured: the 500² study's largest job, 627 MB).
JOB_BASELINE_BYTES = 4e8


def study_estimate(
    shape: tuple[int, int], n_maps: int, costs: Iterable[TransformCost]
) -> tuple[Estimate, Estimate]:
    """(one job, the whole study) of a study analysing ``n_maps`` maps of ``shape`` with
    the transforms of ``costs`` (one a table: two ridgelet block sizes, two): a job's
    peak memory, and the study's CPU time."""
    costs = list(costs)
    one = analysis_estimate(shape, costs)
    whole = analysis_estimate(shape, costs, n_maps)
    return Estimate(one.bytes + JOB_BASELINE_BYTES, one.seconds), whole


#: Environment variable: bytes to plan for at most (a share of a shared node, "8e9").
MEMORY_VARIABLE = "NONGAUSS_MEMORY_LIMIT"


def available_memory() -> float:
    """Bytes of memory available to a new process (MemAvailable; else all the RAM), at
    most ``$NONGAUSS_MEMORY_LIMIT`` when set."""
    have = float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    have = float(line.split()[1]) * 1024.0
    except OSError:
        pass
    limit = os.environ.get(MEMORY_VARIABLE)
    if limit:
        try:
            bytes_allowed = float(limit)
        except ValueError:
            bytes_allowed = math.nan
        # nan would compare False with every need and so disable the limit silently
        if not math.isfinite(bytes_allowed) or bytes_allowed <= 0:
            raise ValueError(
                f"{MEMORY_VARIABLE}={limit!r}: expected a positive number of bytes, e.g. 8e9"
            )
        have = min(have, bytes_allowed)
    return have


def check_memory(needed: float, what: str, remedy: str, in_parallel: int = 1) -> None:
    """Refuse, before the work, ``in_parallel`` jobs of ``needed`` bytes each when
    together they exceed the available memory; the message gives both numbers."""
    have = available_memory()
    total = needed * in_parallel
    if total > have:
        jobs = f" × {in_parallel} jobs at once" if in_parallel > 1 else ""
        raise MemoryLimitError(
            f"{what} needs about {needed / 1e9:.2g} GB{jobs} but this machine has "
            f"{have / 1e9:.2g} GB available: {remedy}"
        )
