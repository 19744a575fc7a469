"""Issue 30: docs/extending.md as written: its plugin is the tested one, and its API
example runs it, with and without a mask, to the numbers of a direct computation."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "extending.md"
PLUGIN = ROOT / "tests" / "workflow" / "plugins" / "toy_laplacian.py"


def _python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```\n", PAGE.read_text(), flags=re.S)


def test_the_pages_plugin_is_the_one_the_workflow_test_runs():
    plugin = PLUGIN.read_text()
    assert _python_blocks()[0] == plugin[plugin.index("import numpy as np") :]


@pytest.fixture
def documented_plugin(tmp_path, monkeypatch):
    (tmp_path / "toy_laplacian.py").write_text(_python_blocks()[0])
    monkeypatch.syspath_prepend(str(tmp_path))


def _direct_laplacian(image, step, observed):
    """The 5-point Laplacian at distance `step`, its border dropped, where all 5 pixels
    are observed: computed pixel by pixel from its definition."""
    n = image.shape[0]
    values = []
    for row in range(step, n - step):
        for column in range(step, n - step):
            around = [(row, column), (row + step, column), (row - step, column)]
            around += [(row, column + step), (row, column - step)]
            if all(observed[p] for p in around):
                neighbours = sum(image[p] for p in around[1:])
                values.append(neighbours - 4 * image[row, column])
    return np.array(values)


def test_the_pages_api_example_runs_the_plugin_with_and_without_a_mask(documented_plugin):
    rng = np.random.default_rng(8)
    image = rng.standard_normal((256, 256)) ** 3  # a non-Gaussian map
    observed = np.ones(image.shape, dtype=bool)
    observed[100:140, 60:90] = False
    namespace = {"image": image, "observed": observed}
    exec(_python_blocks()[1], namespace)  # noqa: S102 - the page's example, as written
    table, masked = namespace["table"], namespace["masked"]
    assert {"owt", "atrous", "ridgelet16", "ridgelet32", "curvelet", "laplacian"} <= set(
        table["transform"]
    )
    plain = table[table["transform"] == "laplacian"].iloc[0]
    expected = stats.kurtosis(_direct_laplacian(image, 2, np.ones_like(observed)).ravel())
    assert plain["kurtosis"] == pytest.approx(expected, rel=1e-9)
    # masked: the map is filled first, then only coefficients of observed pixels count
    from nongauss.masks import fill_masked
    from nongauss.settings import settings_from_config

    fill = settings_from_config().mask.fill
    filled = fill_masked(image, observed, fill)
    direct = _direct_laplacian(filled, 2, observed)
    row = masked[masked["transform"] == "laplacian"].iloc[0]
    assert row["n_coefficients"] == direct.size < plain["n_coefficients"]
    assert row["kurtosis"] == pytest.approx(stats.kurtosis(direct), rel=1e-9)
