"""The job environment (nongauss.runtime): one BLAS thread, a warm glibc heap."""

import subprocess
import sys

from nongauss.runtime import JOB_ENVIRONMENT, missing_job_environment


def test_missing_variables_are_those_not_set():
    assert missing_job_environment({}) == JOB_ENVIRONMENT
    assert missing_job_environment(dict(JOB_ENVIRONMENT)) == {}
    # A user's own choice is kept, not overwritten.
    assert "OMP_NUM_THREADS" not in missing_job_environment({"OMP_NUM_THREADS": "4"})


def test_a_restarted_program_sees_the_job_environment(tmp_path):
    script = tmp_path / "probe.py"
    script.write_text(
        "import os\n"
        "from nongauss.runtime import reexec_with_job_environment\n"
        "reexec_with_job_environment()\n"
        "print(os.environ['MALLOC_MMAP_MAX_'], os.environ['OPENBLAS_NUM_THREADS'])\n"
    )
    environment = {"PATH": "/usr/bin:/bin"}
    result = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, env=environment, check=True
    )
    assert result.stdout.split() == ["0", "1"]
