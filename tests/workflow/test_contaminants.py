"""config/contaminants.yaml end to end on a tiny config: the skies a real search faces
in D1-D3 and the false-detection table (issue 32)."""

from pathlib import Path

import pandas as pd
import pytest
import yaml
from smk_helpers import copy_workflow, run_snakemake

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def contaminants_run(repo, tmp_path_factory):
    folder = copy_workflow(repo, tmp_path_factory.mktemp("contaminants"))
    preset = yaml.safe_load((folder / "config" / "contaminants.yaml").read_text())
    preset["false_detections"]["maps"] = 4
    preset["results_dir"] = "results/tiny_contaminants"
    (folder / "config" / "small.yaml").write_text(yaml.safe_dump(preset))
    run_snakemake(folder, "--cores", "2", "--configfile", "config/tiny.yaml", "config/small.yaml")
    return folder / "results" / "tiny_contaminants"


def test_the_false_detection_table_has_every_sky_and_band(contaminants_run):
    table = pd.read_csv(contaminants_run / "tables" / "false_detections.csv")
    assert list(dict.fromkeys(table["level"])) == ["lensed", "ksz", "sources", "tsz", "noise"]
    assert len(table) == 5 * 44 and set(table["n_maps"]) == {4}
    text = (contaminants_run / "tables" / "false_detections.md").read_text()
    assert "Simons Observatory LAT baseline" in text and "## False detections per transform" in text


def test_the_mixtures_bright_sources_are_cut_out_of_the_map_and_its_twin(contaminants_run):
    from nongauss.io import read_stats

    stats = read_stats(contaminants_run / "stats" / "d1" / "0000.h5")
    first = stats[(stats["transform"] == "owt") & (stats["band"] == "1,1")]
    counts = dict(zip(first["dataset"], first["n_coefficients"], strict=True))
    # 256² maps: 128² coefficients in OWT band 1,1 unmasked; the holes take some, the
    # same ones from D1 and its twin
    assert counts["d1"] == counts["g1"] < 128 * 128
    logs = sorted(Path(contaminants_run / "logs").rglob("*.log"))
    assert logs and not any("Traceback" in log.read_text() for log in logs)
