"""Mixtures D1, D2, D3 and their Gaussian twins (paper §4.2, docs/simulations.md)."""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "gaussian_twin",
    "mix",
    "string_map_index",
    "string_normalisation",
    "string_tension",
    "study_string_factor",
]


def string_map_index(realisation: int, n_string_maps: int) -> int:
    """The string map k = i mod n_cs used by mixture realisation i (the paper: 3 maps)."""
    return realisation % n_string_maps


def string_normalisation(string_variances: np.ndarray, cmb_variance: float) -> float:
    """One factor for the whole string ensemble: its mean pixel variance becomes the CMB's.

    Never map by map (docs/simulations.md): the factor is
    sqrt(cmb_variance / mean(string_variances)).
    """
    variances = np.asarray(string_variances, dtype=np.float64)
    if variances.size == 0:
        raise ValueError("string normalisation needs at least one string map")
    if not np.all(np.isfinite(variances) & (variances >= 0)):
        raise ValueError(f"string map variances must be finite and >= 0, got {variances}")
    # An empty map (a sparse network) is a member of the ensemble like any other.
    if variances.mean() == 0:
        raise ValueError("every string map is empty (variance 0): nothing to normalise")
    return math.sqrt(cmb_variance / variances.mean())


def study_string_factor(
    string_variances: np.ndarray, cmb_variance: float, mode: str, per_hubble_volume: float
) -> float:
    """The study's factor for its string maps, by ``strings.normalisation`` (``mode``).

    "cmb_variance": :func:`string_normalisation` against the CMB's expected pixel
    variance; "g_mu": 1, the maps as simulated. Raises ValueError saying which key to
    change when every string map is empty.
    """
    if mode != "cmb_variance":
        return 1.0
    try:
        return string_normalisation(string_variances, cmb_variance)
    except ValueError as error:
        raise ValueError(
            f"{error}; strings.per_hubble_volume = {per_hubble_volume:g} draws no "
            "string on these maps: raise it, or set strings.normalisation: g_mu"
        ) from None


def string_tension(alpha: float | np.ndarray, factor: float, g_mu: float) -> float | np.ndarray:
    """The string tension Gμ of the strings in a mixture of mixing ratio ``alpha``.

    A mixture holds √(1 − α)·``factor``·CS, CS the string maps made for ``g_mu``
    (``strings.g_mu``) and ``factor`` the ensemble normalisation
    (:func:`string_normalisation`, 1 with ``strings.normalisation: g_mu``). The maps
    are linear in Gμ, and the mixture as a whole has the observed CMB's power (the
    paper's section 3), so its strings are those of Gμ = √(1 − α)·factor·g_mu: the
    number to set beside published limits on Gμ.
    """
    if not factor > 0 or not g_mu > 0:
        raise ValueError(f"factor and g_mu must be > 0, got {factor!r} and {g_mu!r}")
    return np.sqrt(1.0 - np.asarray(alpha, dtype=np.float64)) * factor * g_mu


def mix(
    mixture: str,
    cmb: np.ndarray,
    ksz: np.ndarray | None = None,
    strings: np.ndarray | None = None,
    alpha: float | None = None,
) -> np.ndarray:
    """D1 = CMB + KSZ; D2 = √α CMB + √(1−α) CS; D3 = √α CMB + √(1−α) CS + KSZ.

    ``strings`` is the (already normalised) string map; all maps in μK, float64.
    """
    cmb = np.asarray(cmb, dtype=np.float64)
    if mixture == "d1":
        if ksz is None:
            raise ValueError("d1 needs the ksz map")
        return cmb + ksz
    if mixture not in {"d2", "d3"}:
        raise ValueError(f"mixture must be 'd1', 'd2' or 'd3', got {mixture!r}")
    if strings is None or alpha is None:
        raise ValueError(f"{mixture} needs the string map and alpha")
    if not 0.0 <= alpha <= 1.0:
        raise ValueError(f"alpha must lie in [0, 1], got {alpha}")
    image = math.sqrt(alpha) * cmb + math.sqrt(1.0 - alpha) * np.asarray(strings, np.float64)
    if mixture == "d3":
        if ksz is None:
            raise ValueError("d3 needs the ksz map")
        image += ksz
    return image


def gaussian_twin(image: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A Gaussian field with exactly the 2-D periodogram of ``image`` (phase randomisation).

    G = irfft2(|rfft2(D)|·e^{iφ}) with φ the phases of the FFT of a fresh white-noise
    map, so that Hermitian symmetry holds; the ℓ = 0 coefficient is kept as it is.
    The whole 2-D periodogram is kept, anisotropy included (docs/simulations.md).
    """
    image = np.asarray(image, dtype=np.float64)
    spectrum = np.fft.rfft2(image)
    noise = np.fft.rfft2(rng.standard_normal(image.shape))
    modulus = np.abs(noise)
    phases = np.divide(noise, modulus, out=np.ones_like(noise), where=modulus > 0)
    twin = np.abs(spectrum) * phases
    twin[0, 0] = spectrum[0, 0]
    return np.fft.irfft2(twin, s=image.shape)
