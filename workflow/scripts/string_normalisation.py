"""Rule string_normalisation: one factor for the whole string ensemble."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import numpy as np

from nongauss.io import read_map, read_spectrum, write_scalars
from nongauss.settings import settings_from_config
from nongauss.sims import expected_pixel_variance, string_normalisation

settings = settings_from_config(snakemake.params.sky, check_map_size=False)
cmb_variance = expected_pixel_variance(
    read_spectrum(snakemake.input.spectrum), settings.map.n_pixels, settings.map.pixel_arcmin
)
variances = np.array([read_map(path)[0].var() for path in snakemake.input.strings])
factor = 1.0
if settings.string_normalisation == "cmb_variance":
    try:
        factor = string_normalisation(variances, cmb_variance)
    except ValueError as error:
        density = settings.config["strings"]["per_hubble_volume"]
        sys.exit(
            f"string_normalisation: {error}; strings.per_hubble_volume = {density:g} draws "
            "no string on these maps: raise it, or set strings.normalisation: g_mu"
        )
write_scalars(
    snakemake.output[0],
    {
        "factor": factor,
        "mode": settings.string_normalisation,
        "string_variance_mean": float(variances.mean()),
        "cmb_variance": cmb_variance,
        "config_digest": snakemake.params.digest,
    },
)
print(f"string maps scaled by {factor:.6g} ({settings.string_normalisation})", file=sys.stderr)
