"""config/limits.yaml end to end on a tiny config (issue 33): the cases, the table
beside the literature, the figure."""

import pandas as pd
import pytest
import yaml
from smk_helpers import copy_workflow, run_snakemake

pytestmark = pytest.mark.slow


def test_the_limits_study_writes_its_table_and_figure(repo, tmp_path):
    folder = copy_workflow(repo, tmp_path / "limits")
    preset = yaml.safe_load((folder / "config" / "limits.yaml").read_text())
    preset["limits"].update(instruments=["none", "so_lat"], contaminants=[True], sims=20)
    preset["limits"]["points"] = 5
    preset["results_dir"] = "results/tiny_limits"
    (folder / "config" / "small.yaml").write_text(yaml.safe_dump(preset))
    run_snakemake(folder, "--cores", "2", "--configfile", "config/tiny.yaml", "config/small.yaml")
    results = folder / "results" / "tiny_limits"
    table = pd.read_csv(results / "tables" / "gmu_limits.csv")
    assert list(table["instrument"]) == ["none", "so_lat"]
    assert table["patches"].iloc[1] == pytest.approx(16_500 / (256 * 1.5 / 60) ** 2)
    assert {"survey_combined_fine", "survey_best_band", "survey_expected_limit"} <= set(table)
    assert {"survey_combined_alpha", "patch_best_band_alpha"} <= set(table)
    text = (results / "tables" / "gmu_limits.md").read_text()
    assert "Planck 2013 XXV" in text and "| so_lat | with |" in text
    assert (results / "figures" / "gmu_limits.png").read_bytes()[:4] == b"\x89PNG"
    # the paper's study is not run
    assert not (results / "tables" / "kurtosis.h5").exists()
