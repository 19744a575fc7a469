"""The tiny study that the end-to-end tests share (run once per session)."""

import pytest
from smk_helpers import copy_workflow, run_snakemake


@pytest.fixture(scope="session")
def tiny_run(repo, tmp_path_factory):
    folder = copy_workflow(repo, tmp_path_factory.mktemp("tiny"))
    run_snakemake(folder, "--cores", "2", "--configfile", "config/tiny.yaml")
    return folder
