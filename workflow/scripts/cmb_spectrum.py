"""Rule cmb_spectrum: CAMB's C_l for the study's cosmology, as HDF5.

CAMB takes ~10 s; its spectrum is kept in the user's cache ($NONGAUSS_CACHE, else
~/.cache/nongauss), keyed on the cosmology and CAMB's version, so a second study of the
same cosmology (another results folder, a clean rerun) reads it: the same numbers.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import write_spectrum
from nongauss.settings import settings_from_config
from nongauss.sims.spectrum import cached_cmb_spectrum

settings = settings_from_config({"cosmology": snakemake.params.cosmology}, check_map_size=False)
spectrum, cache, hit = cached_cmb_spectrum(settings.cosmology)
write_spectrum(snakemake.output[0], spectrum, {"config_digest": snakemake.params.digest})
if hit:
    where = f"read from {cache}"
else:
    where = "computed by CAMB, " + (f"cached in {cache}" if cache else "not cached")
print(
    f"A_s = {spectrum.scalar_amplitude:.4e}, sigma8 = {spectrum.sigma8:.4f} ({where})",
    file=sys.stderr,
)
