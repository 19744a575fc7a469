"""Issue 30: the reading of a map's bands: the look-elsewhere threshold against a Monte
Carlo of the null, and the verdict's kind from which family of transforms leads."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from nongauss.cli import main
from nongauss.verdict import detection_threshold, reading


@pytest.mark.parametrize(("n_bands", "n_twins"), [(44, 20), (44, 10), (10, 50)])
def test_the_threshold_gives_the_stated_family_wise_false_alarm_rate(n_bands, n_twins):
    # the null drawn directly: a band's K and its twins' K from one normal law, 𝒦 the
    # map's K against the twins' mean and scatter; the largest |𝒦| of n_bands bands
    rng = np.random.default_rng(n_bands * n_twins)
    trials = 20_000
    maps = rng.standard_normal((trials, n_bands))
    twins = rng.standard_normal((trials, n_twins, n_bands))
    normalised = (maps - twins.mean(axis=1)) / twins.std(axis=1, ddof=1)
    rate = np.mean(np.abs(normalised).max(axis=1) > detection_threshold(n_bands, n_twins))
    # Bonferroni over independent bands: 1 − (1 − 0.05/n)^n = 4.9 %; binomial sd 0.15 %
    assert rate == pytest.approx(1 - (1 - 0.05 / n_bands) ** n_bands, abs=0.006)


def _table(rows):
    return pd.DataFrame(rows, columns=["transform", "band", "normalised_kurtosis"])


def test_the_kind_follows_the_family_of_the_largest_significant_band():
    quiet = _table([("owt", "1,3", 1.0), ("atrous", "1", -2.0), ("curvelet", "1,1", 2.5)])
    assert reading(quiet, n_twins=20).kind == "Gaussian"
    # the study's D1: the OWT far ahead, a curvelet band just significant
    clusters = _table([("owt", "1,3", 62.0), ("atrous", "1", 2.0), ("curvelet", "2,4", 4.1)])
    assert reading(clusters, n_twins=20).kind == "cluster-like"
    strings = _table([("owt", "1,3", 79.0), ("ridgelet32", "1", 12.8), ("curvelet", "1,1", 309)])
    found = reading(strings, n_twins=20)
    assert found.kind == "string-like" and list(found.significant["transform"]) == [
        "curvelet",
        "owt",
        "ridgelet32",
    ]
    # a negative excess counts as much as a positive one
    assert reading(_table([("ridgelet16", "1", -40.0)]), n_twins=20).kind == "string-like"
    with pytest.raises(ValueError, match="give n_twins"):
        reading(quiet)


def test_nongauss_analyse_ends_with_the_reading(tmp_path, capsys):
    from nongauss import simulate

    sky = {"map": {"n_pixels": 256}}
    image = simulate("cmb", 3, sky) + 3.0 * simulate("cs", 0, sky)
    np.save(tmp_path / "strings.npy", image)
    assert main(["analyse", str(tmp_path / "strings.npy"), "--twins", "20", "--jobs", "2"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-2:]
    assert last[0].startswith("reading: non-Gaussian in ") and "|𝒦| > 3.9" in last[0]
    assert last[1].startswith("reading: string-like"), last
