"""Rule cmb_spectrum: run CAMB once and cache C_l as HDF5."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import write_spectrum
from nongauss.settings import settings_from_config
from nongauss.sims.spectrum import compute_cmb_spectrum

settings = settings_from_config({"cosmology": snakemake.params.cosmology}, check_map_size=False)
spectrum = compute_cmb_spectrum(settings.cosmology)
write_spectrum(snakemake.output[0], spectrum, {"config_digest": snakemake.params.digest})
print(
    f"A_s = {spectrum.scalar_amplitude:.4e}, sigma8 = {spectrum.sigma8:.4f}",
    file=sys.stderr,
)
