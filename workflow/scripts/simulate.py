"""Rule simulate: one map of a sky component, stored as float32 HDF5 with provenance."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import read_spectrum, write_map
from nongauss.seeds import spawn_key
from nongauss.settings import settings_from_config
from nongauss.sims import simulate

component = snakemake.wildcards.component
realisation = int(snakemake.wildcards.realisation)
settings = settings_from_config(snakemake.params.sky, check_map_size=False)
spectrum = None
if component == "cmb":
    spectrum = read_spectrum(snakemake.input.spectrum, remedy="snakemake --forcerun cmb_spectrum")
image = simulate(component, realisation, settings, spectrum=spectrum)
write_map(
    snakemake.output[0],
    image,
    {
        "component": component,
        "realisation": realisation,
        "root_seed": str(settings.root_seed),
        "spawn_key": spawn_key(component, realisation),
        "config_digest": snakemake.params.digest,
        "pixel_arcmin": settings.map.pixel_arcmin,
    },
)
