"""Rule string_normalisation: one factor for the whole string ensemble."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import numpy as np

from nongauss.io import read_map, read_spectrum, write_scalars
from nongauss.settings import settings_from_config
from nongauss.sims import expected_pixel_variance
from nongauss.sims.mixtures import study_string_factor

settings = settings_from_config(snakemake.params.sky, check_map_size=False)
geometry = (settings.map.n_pixels, settings.map.pixel_arcmin)
cmb_variance = expected_pixel_variance(read_spectrum(snakemake.input.spectrum), *geometry)
variances = np.array([read_map(path)[0].var() for path in snakemake.input.strings])
mode, density = settings.string_normalisation, settings.strings.per_hubble_volume
try:
    factor = study_string_factor(variances, cmb_variance, mode, density)
except ValueError as error:
    sys.exit(f"string_normalisation: {error}")  # the message, without a traceback
scalars = {"factor": factor, "mode": mode, "string_variance_mean": float(variances.mean())}
scalars |= {"cmb_variance": cmb_variance, "config_digest": snakemake.params.digest}
write_scalars(snakemake.output[0], scalars)
print(f"string maps scaled by {factor:.6g} ({mode})", file=sys.stderr)
