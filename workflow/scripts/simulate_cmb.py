"""Rule simulate_cmb: one Gaussian CMB realisation, stored as float32 HDF5."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import read_spectrum, write_map
from nongauss.seeds import spawn_key
from nongauss.settings import settings_from_config
from nongauss.sims import simulate

settings = settings_from_config(snakemake.params.sky)
realisation = int(snakemake.wildcards.realisation)
spectrum = read_spectrum(
    snakemake.input.spectrum, remedy="snakemake --cores 2 --forcerun cmb_spectrum"
)
image = simulate("cmb", realisation, settings, spectrum=spectrum)
write_map(
    snakemake.output[0],
    image,
    {
        "component": "cmb",
        "root_seed": str(settings.root_seed),
        "spawn_key": spawn_key("cmb", realisation),
        "config_digest": snakemake.params.digest,
        "pixel_arcmin": settings.map.pixel_arcmin,
    },
)
