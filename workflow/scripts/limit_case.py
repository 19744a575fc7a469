"""Rule limit_case: one instrument's Gμ thresholds, with or without contaminants."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import numpy as np

from nongauss.io import write_frames
from nongauss.settings import settings_from_config
from nongauss.tension import limit_case

params = snakemake.params
settings = settings_from_config(params.sky, validate=False)
instrument, contaminants = params.cases[snakemake.wildcards.case]
section = settings.config["limits"]
grid = np.geomspace(section["g_mu_min"], section["g_mu_max"], section["points"])
frames = limit_case(settings, instrument, contaminants, section["sims"], grid)
write_frames(snakemake.output[0], frames, {"config_digest": params.digest})
