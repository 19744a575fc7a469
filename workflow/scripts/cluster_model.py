"""Rule cluster_model: the KSZ cluster population model, built once for every map."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import write_cluster_model
from nongauss.settings import settings_from_config
from nongauss.sims.ksz import cluster_model, map_solid_angle

settings = settings_from_config(snakemake.params.sky, check_map_size=False, validate=False)
model = cluster_model(
    settings.cosmology,
    settings.ksz,
    map_solid_angle(settings.map.n_pixels, settings.map.pixel_arcmin),
)
write_cluster_model(snakemake.output[0], model, {"config_digest": snakemake.params.digest})
print(f"{model.mean_count:.6g} clusters expected per map", file=sys.stderr)
