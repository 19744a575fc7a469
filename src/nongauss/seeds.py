"""The one place that turns an output's identity into a random generator.

Every draw of the study comes from ``SeedSequence(root_seed, spawn_key=key)``
where ``key`` names what is being drawn (component, realisation), never the
job order or a file path: the same config gives the same bytes whatever the
number of cores (docs/simulations.md).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "COMPONENT_STREAM_CODES",
    "STREAM_CODES",
    "add_component_stream",
    "bootstrap_generator",
    "generator",
    "spawn_key",
    "stream_codes",
]

#: Integer code of each random stream but the components'; a twin's key also carries
#: the code of the dataset it is the twin of. Never renumber: it would change every map.
STREAM_CODES: dict[str, int] = {
    "d1": 11,
    "d2": 12,
    "d3": 13,
    "twin": 100,
    "bootstrap": 200,
    "noise": 300,
    "mask": 400,
    "null": 500,
}
#: The code of each built-in sky component's stream (its entry in
#: :data:`nongauss.registry.COMPONENTS` carries it). Never renumber.
COMPONENT_STREAM_CODES: dict[str, int] = {"cmb": 1, "ksz": 2, "cs": 3, "ps": 4, "tsz": 5}
#: Components added by a plugin (:func:`nongauss.registry.register_component`).
_ADDED_STREAM_CODES: dict[str, int] = {}


def add_component_stream(name: str, code: int) -> None:
    """Give a registered component ``name`` its stream ``code``, refused when another
    stream has it (two components would draw the same numbers)."""
    taken = {c: n for n, c in stream_codes().items() if n != name}
    if code in taken:
        raise ValueError(f"stream code {code} of {name!r} is taken by {taken[code]!r}")
    if name in STREAM_CODES:
        raise ValueError(f"{name!r} is the name of a stream that is not a component's")
    if COMPONENT_STREAM_CODES.get(name, code) != code:
        raise ValueError(
            f"{name!r} is a built-in component of stream code {COMPONENT_STREAM_CODES[name]}"
        )
    if name not in COMPONENT_STREAM_CODES:
        _ADDED_STREAM_CODES[name] = code


def spawn_key(stream: str, *indices: int) -> tuple[int, ...]:
    """The spawn key of stream ``stream`` (a name of :data:`STREAM_CODES`).

    >>> spawn_key("cmb", 7)
    (1, 7)
    >>> spawn_key("twin", STREAM_CODES["d2"], 7)
    (100, 12, 7)
    """
    codes = stream_codes()
    if stream not in codes:
        raise ValueError(f"unknown random stream {stream!r}: expected one of {sorted(codes)}")
    for index in indices:
        if int(index) != index or index < 0:
            raise ValueError(f"spawn-key indices must be integers >= 0, got {index!r}")
    return (codes[stream], *(int(i) for i in indices))


def stream_codes() -> dict[str, int]:
    """Every stream's code: the components' and :data:`STREAM_CODES`."""
    return COMPONENT_STREAM_CODES | _ADDED_STREAM_CODES | STREAM_CODES


def generator(root_seed: int, stream: str, *indices: int) -> np.random.Generator:
    """``default_rng(SeedSequence(root_seed, spawn_key=spawn_key(stream, *indices)))``."""
    if int(root_seed) != root_seed or root_seed < 0:
        raise ValueError(f"root_seed must be an integer >= 0, got {root_seed!r}")
    sequence = np.random.SeedSequence(int(root_seed), spawn_key=spawn_key(stream, *indices))
    return np.random.default_rng(sequence)


def bootstrap_generator(
    root_seed: int, dataset: str, alpha_label: str | None
) -> np.random.Generator:
    """The bootstrap resamples of one group of a study: (dataset, α) and nothing else.

    Keyed on the group itself, so that its error bars do not change when other groups
    (another α, component twins) join the study. α enters as the bytes of its label
    ("0.82"), read as one integer: exact for every label, no rounding.
    """
    alpha_key = 0 if alpha_label is None else int.from_bytes(alpha_label.encode(), "big")
    return generator(root_seed, "bootstrap", stream_codes()[dataset], alpha_key)
